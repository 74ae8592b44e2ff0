//! The project's GNSS CSV schema → [`GnssRecord`].
//!
//! | column | unit | |
//! |---|---|---|
//! | `t_s` | s | required; same time scale as the IMU file |
//! | `lat_deg`, `lon_deg` (or `_rad`) | ° | required |
//! | `alt_m` | m | required, ellipsoidal height |
//! | `vn_m_s`, `ve_m_s`, `vd_m_s` | m/s | optional, all three or none |
//! | `sigma_n_m`, `sigma_e_m`, `sigma_d_m` | m | optional 1-σ, all three or none |
//! | `sigma_vn_m_s`, `sigma_ve_m_s`, `sigma_vd_m_s` | m/s | optional 1-σ, all three or none |
//! | `fix_quality` | – | optional, RTKLIB Q codes: 1 fix, 2 float, 3 SBAS, 4 DGPS, 5 single, 6 PPP |
//! | `n_sat` (or `num_sats`) | – | optional |
//! | `fix` (or `valid`) | – | optional: rows with 0 (no fix; their fields may be `NaN`) are skipped, as `sextant simulate` writes them |
//!
//! Other columns are ignored. In the optional groups an empty or `NaN` field means "not given
//! at this epoch" (the whole group must then be empty); infinity is an error.

use std::path::Path;

use nalgebra::Vector3;
use sextant::sensors::units::DEG_PER_RAD;

use super::error::{NavInputError, NavInputErrorKind};
use super::named_csv::{NamedCsv, Want};
use super::records::{GnssQuality, GnssRecord, RecordSource};
use super::text::check_time;

/// A wanted column (`named_csv::Want`) from its parts.
pub(crate) const fn want(
    names: &'static [(&'static str, f64)],
    required: bool,
    prefix: &'static str,
    accepted: &'static str,
) -> Want {
    Want {
        names,
        required,
        prefix,
        accepted,
    }
}

pub(crate) const LAT: Want = want(
    &[("lat_deg", 1.0), ("lat_rad", DEG_PER_RAD)],
    true,
    "lat_",
    "lat_deg, lat_rad",
);
pub(crate) const LON: Want = want(
    &[("lon_deg", 1.0), ("lon_rad", DEG_PER_RAD)],
    true,
    "lon_",
    "lon_deg, lon_rad",
);
pub(crate) const ALT: Want = want(&[("alt_m", 1.0)], true, "alt_", "alt_m");
pub(crate) const T_S: Want = want(&[("t_s", 1.0)], true, "", "t_s");

/// The velocity column of `axis` (0 north, 1 east, 2 down), required or optional.
pub(crate) const fn velocity_want(axis: usize, required: bool) -> Want {
    let (names, prefix): (&'static [(&'static str, f64)], &'static str) = match axis {
        0 => (&[("vn_m_s", 1.0)], "vn_"),
        1 => (&[("ve_m_s", 1.0)], "ve_"),
        _ => (&[("vd_m_s", 1.0)], "vd_"),
    };
    want(names, required, prefix, "m_s")
}

/// Latitude, longitude and height are required columns, but a row without a fix may leave
/// them empty: their presence is checked at the header and their values per row.
static WANTS: [Want; 16] = [
    T_S,
    Want {
        required: false,
        ..LAT
    },
    Want {
        required: false,
        ..LON
    },
    Want {
        required: false,
        ..ALT
    },
    velocity_want(0, false),
    velocity_want(1, false),
    velocity_want(2, false),
    want(&[("sigma_n_m", 1.0)], false, "sigma_n_", "m"),
    want(&[("sigma_e_m", 1.0)], false, "sigma_e_", "m"),
    want(&[("sigma_d_m", 1.0)], false, "sigma_d_", "m"),
    want(&[("sigma_vn_m_s", 1.0)], false, "sigma_vn_", "m_s"),
    want(&[("sigma_ve_m_s", 1.0)], false, "sigma_ve_", "m_s"),
    want(&[("sigma_vd_m_s", 1.0)], false, "sigma_vd_", "m_s"),
    want(&[("fix_quality", 1.0)], false, "", ""),
    want(&[("n_sat", 1.0), ("num_sats", 1.0)], false, "", ""),
    want(&[("fix", 1.0), ("valid", 1.0)], false, "", ""),
];

/// Slot of the fix flag.
const FIX: usize = 15;

/// Streams a GNSS CSV file as [`GnssRecord`]s; see the module documentation.
pub struct GnssCsvReader {
    csv: NamedCsv<16>,
    has_velocity: bool,
    previous_t: Option<f64>,
}

impl GnssCsvReader {
    /// Opens `path` and checks its header.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, NavInputError> {
        let csv = NamedCsv::open(
            path.as_ref(),
            &WANTS,
            "a header row: t_s, lat_deg, lon_deg, alt_m, …",
        )?;
        for (slot, want) in [(1, &LAT), (2, &LON), (3, &ALT)] {
            if !csv.has(slot) {
                let names: Vec<&str> = want.names.iter().map(|(n, _)| *n).collect();
                return Err(NavInputError::new(
                    csv.lines.file(),
                    1,
                    Some(want.names[0].0),
                    NavInputErrorKind::MissingColumn {
                        expected: names.join(" or "),
                    },
                ));
            }
        }
        let has_velocity = csv.all_or_none(&[4, 5, 6])?;
        csv.all_or_none(&[7, 8, 9])?;
        csv.all_or_none(&[10, 11, 12])?;
        Ok(Self {
            csv,
            has_velocity,
            previous_t: None,
        })
    }

    /// Whether the file has velocity columns.
    pub fn has_velocity(&self) -> bool {
        self.has_velocity
    }

    /// An optional triad: all NaN → None, all finite → Some, mixed → error.
    fn group(&self, v: &[f64; 16], first: usize) -> Result<Option<Vector3<f64>>, NavInputError> {
        let g = &v[first..first + 3];
        match g.iter().filter(|x| x.is_nan()).count() {
            3 => Ok(None),
            0 => Ok(Some(Vector3::new(g[0], g[1], g[2]))),
            _ => {
                let k = first + g.iter().position(|x| x.is_nan()).unwrap_or(0);
                Err(self
                    .csv
                    .lines
                    .error(Some(self.csv.name(k)), NavInputErrorKind::EmptyField))
            }
        }
    }

    fn count(&self, v: f64, slot: usize) -> Result<Option<u32>, NavInputError> {
        if v.is_nan() {
            return Ok(None);
        }
        if v >= 0.0 && v.fract() == 0.0 && v <= f64::from(u32::MAX) {
            Ok(Some(v as u32))
        } else {
            Err(self.csv.lines.error(
                Some(self.csv.name(slot)),
                NavInputErrorKind::BadValue {
                    text: v.to_string(),
                    expected: "a non-negative integer".to_string(),
                },
            ))
        }
    }
}

impl RecordSource for GnssCsvReader {
    type Item = GnssRecord;

    fn next_record(&mut self) -> Result<Option<GnssRecord>, NavInputError> {
        let v = loop {
            let Some(v) = self.csv.next_row()? else {
                return Ok(None);
            };
            check_time(&mut self.previous_t, v[0], false)
                .map_err(|k| self.csv.lines.error(Some(self.csv.name(0)), k))?;
            match self.count(v[FIX], FIX)? {
                Some(0) => continue,
                Some(1) | None => break v,
                Some(_) => {
                    return Err(self.csv.lines.error(
                        Some(self.csv.name(FIX)),
                        NavInputErrorKind::BadValue {
                            text: v[FIX].to_string(),
                            expected: "0 (no fix) or 1".to_string(),
                        },
                    ))
                }
            }
        };
        for (slot, value) in v.iter().enumerate().take(4).skip(1) {
            if value.is_nan() {
                return Err(self.csv.lines.error(
                    Some(self.csv.name(slot)),
                    NavInputErrorKind::BadValue {
                        text: "NaN or empty".to_string(),
                        expected: "a finite value (rows without a fix need fix = 0)".to_string(),
                    },
                ));
            }
        }
        Ok(Some(GnssRecord {
            t_s: v[0],
            lat_deg: v[1],
            lon_deg: v[2],
            alt_m: v[3],
            v_ned_m_s: self.group(&v, 4)?,
            sigma_ned_m: self.group(&v, 7)?,
            sigma_v_ned_m_s: self.group(&v, 10)?,
            quality: self
                .count(v[13], 13)?
                .map_or(GnssQuality::Unknown, GnssQuality::from_code),
            n_sat: self.count(v[14], 14)?,
            line: self.csv.lines.line_no(),
        }))
    }
}
