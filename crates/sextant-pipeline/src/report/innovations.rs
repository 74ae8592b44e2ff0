//! The innovation panels of a tightly coupled run and of a run with dual-antenna headings,
//! from the run's own records ([`SatelliteUpdate`], [`ScalarUpdate`]):
//!
//! - per kind (pseudorange, range rate), every satellite's innovation normalized by its own
//!   `√S` (`S = H P Hᵀ + R` with the nominal noise, primer eq. 2.49), so that all satellites
//!   share the axis: ±1 is ±√S and ±√g the χ²(1) gate `g` on the NIS `y²/S`; the updates the
//!   gate excluded drawn apart;
//! - the heading innovation in degrees with its ±√S band and the gate's ±√g·√S.

use sextant::fusion::ins::RangeKind;
use sextant::gnss::SatId;

use super::downsample::{bucket_ranges, reduce_x, reduce_y};
use super::{since, Chart, Panel, Series, PALETTE, TIME_BUCKETS};
use crate::ins::innovations::{SatelliteUpdate, ScalarUpdate};
use crate::ins::Report;

/// The per-satellite panels, one per kind the run has.
pub fn satellite_charts(run: &Report, t0_s: f64) -> Vec<Panel> {
    [
        (RangeKind::Pseudorange, "Pseudorange"),
        (RangeKind::RangeRate, "Range-rate (Doppler)"),
    ]
    .into_iter()
    .filter_map(|(kind, name)| {
        let updates: Vec<&SatelliteUpdate> = run
            .satellite_updates
            .iter()
            .filter(|u| u.kind == kind && u.update.innovation.is_finite())
            .collect();
        (!updates.is_empty()).then(|| satellite_chart(&updates, name, t0_s))
    })
    .collect()
}

/// One kind's chart: `updates` in epoch order (one per satellite per epoch).
fn satellite_chart(updates: &[&SatelliteUpdate], name: &str, t0_s: f64) -> Panel {
    let mut epoch_t_s: Vec<f64> = Vec::new();
    let mut epoch_of = Vec::with_capacity(updates.len());
    for u in updates {
        if epoch_t_s.last() != Some(&u.update.t_valid_s) {
            epoch_t_s.push(u.update.t_valid_s);
        }
        epoch_of.push(epoch_t_s.len() - 1);
    }
    let mut sats: Vec<SatId> = updates.iter().map(|u| u.sat).collect();
    sats.sort_unstable();
    sats.dedup();
    let n = epoch_t_s.len();
    let mut normalized = vec![vec![f64::NAN; n]; sats.len()];
    let mut excluded = vec![f64::NAN; n];
    let (mut outside, mut n_excluded) = (0usize, 0usize);
    for (u, &e) in updates.iter().zip(&epoch_of) {
        let z = u.update.innovation / u.update.sigma;
        outside += usize::from(z.abs() > 1.0);
        if u.update.excluded {
            n_excluded += 1;
            if excluded[e].is_nan() || z.abs() > excluded[e].abs() {
                excluded[e] = z;
            }
        } else if let Ok(k) = sats.binary_search(&u.sat) {
            normalized[k][e] = z;
        }
    }
    let ranges = bucket_ranges(n, TIME_BUCKETS / 2);
    let x = reduce_x(&since(t0_s, epoch_t_s.iter().copied()), &ranges);
    let gate = updates[0].update.gate_nis.sqrt() as f32;
    let mut c = Chart::new(
        &format!("{name} innovation per satellite, y/√S, against ±√S and the χ² gate"),
        "t − t0 (s)",
        "y/√S",
        x.clone(),
    );
    for (k, (sat, y)) in sats.iter().zip(&normalized).enumerate() {
        c.series.push(
            Series::line(
                sat.to_string(),
                PALETTE[k % PALETTE.len()],
                reduce_y(y, &ranges),
            )
            .dots(),
        );
    }
    if n_excluded > 0 {
        c.series.push(
            Series::line(
                "excluded by the gate",
                "#d62728",
                reduce_y(&excluded, &ranges),
            )
            .dots(),
        );
    }
    for (label, v) in [
        ("+√S", 1.0),
        ("−√S", -1.0),
        ("+gate", gate),
        ("−gate", -gate),
    ] {
        c.series
            .push(Series::line(label, "#7f7f7f", vec![v; x.len()]).thin());
    }
    c.note = format!(
        "{n} epochs, {} satellites, {} updates{}: {n_excluded} excluded by the χ²(1) gate \
         (±{gate:.2}); {outside} outside ±√S ({:.1} %; about 32 % for a consistent filter)",
        sats.len(),
        updates.len(),
        if x.len() < n {
            format!(
                ", drawn as {} points (minimum and maximum per bucket)",
                x.len()
            )
        } else {
            String::new()
        },
        100.0 * outside as f64 / updates.len() as f64
    );
    c.panel()
}

/// The heading panel, when the run processed a dual-antenna heading.
pub fn heading_chart(run: &Report, t0_s: f64) -> Option<Panel> {
    let u: &[ScalarUpdate] = &run.heading_updates;
    if u.is_empty() {
        return None;
    }
    let ranges = bucket_ranges(u.len(), TIME_BUCKETS);
    let x = reduce_x(&since(t0_s, u.iter().map(|u| u.t_valid_s)), &ranges);
    let deg = |f: &dyn Fn(&ScalarUpdate) -> f64| -> Vec<f32> {
        reduce_y(
            &u.iter().map(|u| f(u).to_degrees()).collect::<Vec<_>>(),
            &ranges,
        )
    };
    let mut c = Chart::new(
        "Dual-antenna heading innovation with ±√S and the χ² gate",
        "t − t0 (s)",
        "°",
        x.clone(),
    );
    let used = Series::line(
        "heading (°)",
        PALETTE[0],
        deg(&|u| if u.excluded { f64::NAN } else { u.innovation }),
    )
    .dots();
    c.with_band_about(used, Some(0.0), &deg(&|u| u.sigma), 1.0, "√S");
    let gate = deg(&|u| u.gate_nis.sqrt() * u.sigma);
    c.series
        .push(Series::line("+gate", "#7f7f7f", gate.clone()).thin());
    c.series
        .push(Series::line("−gate", "#7f7f7f", gate.iter().map(|g| -g).collect()).thin());
    let excluded = u.iter().filter(|u| u.excluded).count();
    if excluded > 0 {
        c.series.push(
            Series::line(
                "excluded by the gate (°)",
                "#d62728",
                deg(&|u| if u.excluded { u.innovation } else { f64::NAN }),
            )
            .dots(),
        );
    }
    let outside = u.iter().filter(|u| u.innovation.abs() > u.sigma).count();
    c.note =
        format!(
        "{} headings{}, {excluded} excluded by the χ²(1) gate; {outside} outside ±√S ({:.1} %; \
         about 32 % for a consistent filter)",
        u.len(),
        if x.len() < u.len() {
            format!(" drawn as {} points (minimum and maximum per bucket)", x.len())
        } else {
            String::new()
        },
        100.0 * outside as f64 / u.len() as f64
    );
    Some(c.panel())
}

#[cfg(test)]
mod tests {
    use super::*;
    use sextant::gnss::Constellation;

    fn update(t_valid_s: f64, innovation: f64, sigma: f64, excluded: bool) -> ScalarUpdate {
        ScalarUpdate {
            t_valid_s,
            innovation,
            sigma,
            gate_nis: 9.0,
            used: !excluded,
            excluded,
        }
    }

    // Hand-made epochs: G05 and G12 at t = 1 and 2 s, G12's second pseudorange 5σ off and
    // excluded; one range rate.
    #[test]
    fn satellites_share_a_normalized_axis_and_exclusions_are_drawn_apart() {
        let sat = |prn| SatId::new(Constellation::Gps, prn).unwrap();
        let pr = |s, u| SatelliteUpdate {
            sat: sat(s),
            kind: RangeKind::Pseudorange,
            update: u,
        };
        let run = Report {
            satellite_updates: vec![
                pr(12, update(1.0, 2.0, 4.0, false)),
                pr(5, update(1.0, -3.0, 2.0, false)),
                pr(5, update(2.0, 1.0, 2.0, false)),
                pr(12, update(2.0, 20.0, 4.0, true)),
                SatelliteUpdate {
                    kind: RangeKind::RangeRate,
                    ..pr(5, update(2.0, 0.1, 0.2, false))
                },
            ],
            ..Report::default()
        };
        let panels = satellite_charts(&run, 1.0);
        assert_eq!(panels.len(), 2);
        let Panel::Chart(c) = &panels[0] else {
            unreachable!()
        };
        assert_eq!(c.x, [0.0, 1.0]);
        let series = |label: &str| &c.series.iter().find(|s| s.label == label).unwrap().y;
        assert_eq!(series("G05"), &[-1.5, 0.5]);
        assert_eq!(series("G12")[0], 0.5);
        assert!(
            series("G12")[1].is_nan(),
            "an excluded update is not drawn as used"
        );
        assert!(series("excluded by the gate")[0].is_nan());
        assert_eq!(series("excluded by the gate")[1], 5.0);
        assert_eq!(series("+gate"), &[3.0, 3.0]);
        assert!(
            c.note
                .contains("2 epochs, 2 satellites, 4 updates: 1 excluded"),
            "{}",
            c.note
        );
        assert!(c.note.contains("2 outside ±√S (50.0 %"), "{}", c.note);
    }

    #[test]
    fn heading_innovations_in_degrees_with_the_gate() {
        let run = Report {
            heading_updates: vec![
                update(10.0, 0.01, 0.02, false),
                update(11.0, 0.2, 0.02, true),
            ],
            ..Report::default()
        };
        let Some(Panel::Chart(c)) = heading_chart(&run, 10.0) else {
            panic!("no heading chart")
        };
        let series = |label: &str| &c.series.iter().find(|s| s.label == label).unwrap().y;
        assert!((series("heading (°)")[0] - 0.01f64.to_degrees() as f32).abs() < 1e-6);
        assert!((series("+gate")[0] - 0.06f64.to_degrees() as f32).abs() < 1e-6);
        assert!((series("excluded by the gate (°)")[1] - 0.2f64.to_degrees() as f32).abs() < 1e-5);
        assert!(c.note.contains("2 headings, 1 excluded"), "{}", c.note);
        assert!(heading_chart(&Report::default(), 0.0).is_none());
    }
}
