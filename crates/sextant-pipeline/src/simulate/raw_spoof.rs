//! `[[gnss_raw.spoofing]]`: a spoofer that takes over the signals of some constellations in the
//! raw measurements (primer section 5.2), leaving the others true.
//!
//! Its signals are those a receiver would track at a false antenna position that leaves the
//! truth at `drift_m_s` towards `azimuth_deg` from `start_s` on: at `t` the false antenna is at
//! `r + δr`, `δr = d (t − t₀) (cos α, sin α, 0)` NED, moving at `v + δv`. A spoofed satellite's
//! pseudorange and carrier then change by `δρ = −eᵀ δr` and its Doppler by `−δρ̇/λ` with
//! `δρ̇ = −eᵀ δv` (`e` the NED unit vector to the satellite from its elevation and azimuth,
//! `λ` the wavelength): the first order of the range from the false position, whose second
//! order `|δr|²/(2ρ)` is below a millimetre for a drag under 3 km. The spoofer keeps the
//! receiver clock of the true signals (its clock offset would be absorbed by the inter-system
//! bias). Every other term (noise, multipath, atmosphere, C/N0) stays as simulated, and the
//! `truth_*` columns keep the true geometry; `gnss_raw.csv` gets a `truth_spoofed` column
//! (1 on a spoofed satellite's rows) when the scenario has a spoofer.

use anyhow::anyhow;
use nalgebra::Vector3;
use sextant::gnss::{Constellation, SPEED_OF_LIGHT_M_S};
use sextant::sim::gnss_raw::RawEpoch;

use super::scenario::{line_of, table_line, GnssRawToml, Located};

/// One spoofer of the raw measurements.
#[derive(Debug, Clone, PartialEq)]
pub struct RawSpoof {
    /// The constellations it transmits.
    pub constellations: Vec<Constellation>,
    /// Start, scenario seconds.
    pub start_s: f64,
    /// End, scenario seconds.
    pub end_s: f64,
    /// Speed of the false antenna away from the truth, m/s.
    pub drift_m_s: f64,
    /// Direction of the drag, azimuth from north, rad.
    pub azimuth_rad: f64,
}

impl RawSpoof {
    /// The false antenna's offset from the truth at `t_s` and its rate (NED, m and m/s), when
    /// the spoofer transmits then.
    fn offset_ned(&self, t_s: f64) -> Option<(Vector3<f64>, Vector3<f64>)> {
        if !(self.start_s..=self.end_s).contains(&t_s) {
            return None;
        }
        let v = Vector3::new(self.azimuth_rad.cos(), self.azimuth_rad.sin(), 0.0) * self.drift_m_s;
        Some((v * (t_s - self.start_s), v))
    }
}

/// A constellation name of a scenario (`"GPS"`/`"G"`, `"Galileo"`/`"E"`).
pub(super) fn parse_constellation(name: &str) -> Option<Constellation> {
    match name.to_ascii_lowercase().as_str() {
        "gps" | "g" => Some(Constellation::Gps),
        "galileo" | "e" => Some(Constellation::Galileo),
        _ => None,
    }
}

/// The `[[gnss_raw.spoofing]]` tables, checked against the simulated `systems`.
pub(super) fn raw_spoofing(
    t: &GnssRawToml,
    systems: &[Constellation],
    at: &Located,
) -> anyhow::Result<Vec<RawSpoof>> {
    let header = "[[gnss_raw.spoofing]]";
    let bad = |i: usize, key: &str, problem: String| {
        let line = table_line(at.text, header, i, key)
            .or_else(|| line_of(at.text, key))
            .map_or(String::new(), |l| format!("{l}:"));
        anyhow!(
            "{}:{line} `gnss_raw.spoofing` table {}: `{key}`: {problem}",
            at.path.display(),
            i + 1
        )
    };
    let mut out = Vec::new();
    for (i, s) in t.spoofing.iter().flatten().enumerate() {
        if s.constellations.is_empty() {
            return Err(bad(i, "constellations", "expected at least one".into()));
        }
        let mut constellations = Vec::new();
        for name in &s.constellations {
            let c = parse_constellation(name).ok_or_else(|| {
                bad(
                    i,
                    "constellations",
                    format!("`{name}`: expected \"GPS\" or \"Galileo\""),
                )
            })?;
            if !systems.contains(&c) {
                return Err(bad(
                    i,
                    "constellations",
                    format!("`{name}` is not simulated (add it to [gnss_raw] constellations)"),
                ));
            }
            constellations.push(c);
        }
        if !(s.start_s.is_finite() && s.end_s.is_finite() && 0.0 <= s.start_s) {
            return Err(bad(
                i,
                "start_s",
                format!("{} s: expected a finite time ≥ 0", s.start_s),
            ));
        }
        if s.end_s < s.start_s {
            return Err(bad(
                i,
                "end_s",
                format!("{} s is before start_s = {} s", s.end_s, s.start_s),
            ));
        }
        if !(s.drift_m_s.is_finite() && s.drift_m_s >= 0.0) {
            return Err(bad(
                i,
                "drift_m_s",
                format!("{}: expected a finite speed ≥ 0", s.drift_m_s),
            ));
        }
        if !s.azimuth_deg.is_finite() {
            return Err(bad(
                i,
                "azimuth_deg",
                format!("{}: expected a finite angle", s.azimuth_deg),
            ));
        }
        out.push(RawSpoof {
            constellations,
            start_s: s.start_s,
            end_s: s.end_s,
            drift_m_s: s.drift_m_s,
            azimuth_rad: s.azimuth_deg.to_radians(),
        });
    }
    Ok(out)
}

/// Applies the spoofers transmitting at scenario time `t_s` to epoch `e` (module docs);
/// `spoofed[i]` says whether observation `i` was taken over.
pub(super) fn apply(spoofs: &[RawSpoof], t_s: f64, e: &mut RawEpoch, spoofed: &mut Vec<bool>) {
    spoofed.clear();
    for o in &mut e.observations {
        let offset = spoofs
            .iter()
            .filter(|s| s.constellations.contains(&o.sat.system))
            .find_map(|s| s.offset_ned(t_s));
        spoofed.push(offset.is_some());
        let Some((dr, dv)) = offset else {
            continue;
        };
        let (el, az) = (o.elevation_rad, o.azimuth_rad);
        let e_ned = Vector3::new(el.cos() * az.cos(), el.cos() * az.sin(), -el.sin());
        let lambda_m = SPEED_OF_LIGHT_M_S / o.frequency_hz;
        let (d_range_m, d_rate_m_s) = (-e_ned.dot(&dr), -e_ned.dot(&dv));
        o.pseudorange_m += d_range_m;
        o.carrier_cycles += d_range_m / lambda_m;
        o.doppler_hz -= d_rate_m_s / lambda_m;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_drag_is_the_range_change_seen_from_the_false_position() {
        let s = RawSpoof {
            constellations: vec![Constellation::Galileo],
            start_s: 10.0,
            end_s: 20.0,
            drift_m_s: 0.5,
            azimuth_rad: 0.0,
        };
        assert_eq!(s.offset_ned(9.0), None);
        let (dr, dv) = s.offset_ned(14.0).unwrap();
        assert_eq!((dr.x, dv.x), (2.0, 0.5));
        // A satellite due north at 30° elevation: the false antenna 2 m north is
        // 2 cos 30° m closer.
        let el = 30f64.to_radians();
        let e = Vector3::new(el.cos(), 0.0, -el.sin());
        assert!((-e.dot(&dr) + 2.0 * el.cos()).abs() < 1e-12);
    }
}
