//! Truth (or any reference solution) in the navigation output schema → [`TruthRecord`]:
//! `t_s, lat_deg, lon_deg, alt_m, vn_m_s, ve_m_s, vd_m_s, roll_deg, pitch_deg, yaw_deg`
//! (all required, any order; `_rad` variants of the angles accepted; other columns such as σ
//! and flags ignored).

use std::path::Path;

use nalgebra::Vector3;
use sextant::sensors::units::DEG_PER_RAD;

use super::error::NavInputError;
use super::gnss_csv::{velocity_want, ALT, LAT, LON, T_S};
use super::named_csv::{NamedCsv, Want};
use super::records::{RecordSource, TruthRecord};
use super::text::check_time;

const fn angle(names: &'static [(&'static str, f64)], prefix: &'static str) -> Want {
    Want {
        names,
        required: true,
        prefix,
        accepted: "deg, rad",
    }
}

static WANTS: [Want; 10] = [
    T_S,
    LAT,
    LON,
    ALT,
    velocity_want(0, true),
    velocity_want(1, true),
    velocity_want(2, true),
    angle(&[("roll_deg", 1.0), ("roll_rad", DEG_PER_RAD)], "roll_"),
    angle(&[("pitch_deg", 1.0), ("pitch_rad", DEG_PER_RAD)], "pitch_"),
    angle(&[("yaw_deg", 1.0), ("yaw_rad", DEG_PER_RAD)], "yaw_"),
];

/// Streams a truth CSV file as [`TruthRecord`]s; see the module documentation.
pub struct TruthCsvReader {
    csv: NamedCsv<10>,
    previous_t: Option<f64>,
}

impl TruthCsvReader {
    /// Opens `path` and checks its header.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, NavInputError> {
        Ok(Self {
            csv: NamedCsv::open(
                path.as_ref(),
                &WANTS,
                "a header row: t_s, lat_deg, lon_deg, alt_m, vn_m_s, …, yaw_deg",
            )?,
            previous_t: None,
        })
    }
}

impl RecordSource for TruthCsvReader {
    type Item = TruthRecord;

    fn next_record(&mut self) -> Result<Option<TruthRecord>, NavInputError> {
        let Some(v) = self.csv.next_row()? else {
            return Ok(None);
        };
        check_time(&mut self.previous_t, v[0], false)
            .map_err(|k| self.csv.lines.error(Some(self.csv.name(0)), k))?;
        Ok(Some(TruthRecord {
            t_s: v[0],
            lat_deg: v[1],
            lon_deg: v[2],
            alt_m: v[3],
            v_ned_m_s: Vector3::new(v[4], v[5], v[6]),
            roll_deg: v[7],
            pitch_deg: v[8],
            yaw_deg: v[9],
            line: self.csv.lines.line_no(),
        }))
    }
}
