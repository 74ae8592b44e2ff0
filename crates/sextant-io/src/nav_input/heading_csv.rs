//! Dual-antenna heading CSV → [`HeadingRecord`] (e.g. `sextant simulate`'s dual_antenna.csv).
//!
//! | column | unit | |
//! |---|---|---|
//! | `t_s` | s | required; same time scale as the IMU file |
//! | `heading_deg` (or `_rad`) | ° | required: azimuth of the baseline from north |
//! | `sigma_heading_deg` (or `_rad`) | ° | required 1-σ (eq. 1.5: carrier-phase error / baseline) |
//! | `pitch_deg`, `sigma_pitch_deg` (or `_rad`) | ° | optional, both or neither |
//! | `valid` (or `fix`) | – | optional: rows with 0 are skipped (their fields may be `NaN`) |

use std::path::Path;

use super::error::{NavInputError, NavInputErrorKind};
use super::gnss_csv::{want, T_S};
use super::named_csv::{NamedCsv, Want};
use super::records::RecordSource;
use super::text::check_time;

/// One dual-antenna heading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingRecord {
    /// Time of validity, s.
    pub t_s: f64,
    /// Baseline azimuth from north, rad.
    pub heading_rad: f64,
    /// Its 1-σ, rad.
    pub sigma_heading_rad: f64,
    /// Baseline elevation, rad, if given.
    pub pitch_rad: Option<f64>,
    /// Its 1-σ, rad (NaN without a pitch).
    pub sigma_pitch_rad: f64,
    /// 1-based source line.
    pub line: u64,
}

const RAD: f64 = 1.0;
const DEG: f64 = core::f64::consts::PI / 180.0;

static WANTS: [Want; 6] = [
    T_S,
    want(
        &[("heading_deg", DEG), ("heading_rad", RAD)],
        false,
        "heading_",
        "heading_deg, heading_rad",
    ),
    want(
        &[("sigma_heading_deg", DEG), ("sigma_heading_rad", RAD)],
        false,
        "sigma_heading_",
        "sigma_heading_deg, sigma_heading_rad",
    ),
    want(
        &[("pitch_deg", DEG), ("pitch_rad", RAD)],
        false,
        "pitch_",
        "pitch_deg, pitch_rad",
    ),
    want(
        &[("sigma_pitch_deg", DEG), ("sigma_pitch_rad", RAD)],
        false,
        "sigma_pitch_",
        "sigma_pitch_deg, sigma_pitch_rad",
    ),
    want(&[("valid", 1.0), ("fix", 1.0)], false, "", ""),
];

/// Streams a heading CSV file; see the module documentation.
pub struct HeadingCsvReader {
    csv: NamedCsv<6>,
    previous_t: Option<f64>,
}

impl HeadingCsvReader {
    /// Opens `path` and checks its header.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, NavInputError> {
        let csv = NamedCsv::open(
            path.as_ref(),
            &WANTS,
            "a header row: t_s, heading_deg, sigma_heading_deg, …",
        )?;
        for slot in [1, 2] {
            if !csv.has(slot) {
                return Err(NavInputError::new(
                    csv.lines.file(),
                    1,
                    Some(WANTS[slot].names[0].0),
                    NavInputErrorKind::MissingColumn {
                        expected: WANTS[slot].accepted.to_string(),
                    },
                ));
            }
        }
        csv.all_or_none(&[3, 4])?;
        Ok(Self {
            csv,
            previous_t: None,
        })
    }

    fn required(&self, v: &[f64; 6], slot: usize) -> Result<f64, NavInputError> {
        if v[slot].is_nan() {
            Err(self
                .csv
                .lines
                .error(Some(self.csv.name(slot)), NavInputErrorKind::EmptyField))
        } else {
            Ok(v[slot])
        }
    }
}

impl RecordSource for HeadingCsvReader {
    type Item = HeadingRecord;

    fn next_record(&mut self) -> Result<Option<HeadingRecord>, NavInputError> {
        loop {
            let Some(v) = self.csv.next_row()? else {
                return Ok(None);
            };
            check_time(&mut self.previous_t, v[0], false)
                .map_err(|k| self.csv.lines.error(Some(self.csv.name(0)), k))?;
            if v[5] == 0.0 {
                continue;
            }
            let sigma = self.required(&v, 2)?;
            if sigma <= 0.0 {
                return Err(self.csv.lines.error(
                    Some(self.csv.name(2)),
                    NavInputErrorKind::BadValue {
                        text: sigma.to_string(),
                        expected: "a positive 1-σ".to_string(),
                    },
                ));
            }
            let pitch = (!v[3].is_nan()).then_some(v[3]);
            return Ok(Some(HeadingRecord {
                t_s: v[0],
                heading_rad: self.required(&v, 1)?,
                sigma_heading_rad: sigma,
                pitch_rad: pitch,
                sigma_pitch_rad: if pitch.is_some() {
                    self.required(&v, 4)?
                } else {
                    f64::NAN
                },
                line: self.csv.lines.line_no(),
            }));
        }
    }
}
