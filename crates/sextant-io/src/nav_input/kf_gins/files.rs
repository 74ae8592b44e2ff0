//! KF-GINS's whitespace-separated text files: `imu.txt`, `gnss.txt` and the `.nav` solution.

use std::path::Path;

use nalgebra::Vector3;

use super::super::error::{NavInputError, NavInputErrorKind};
use super::super::records::{
    GnssQuality, GnssRecord, ImuData, ImuRecord, RecordSource, TruthRecord,
};
use super::super::text::{check_time, Fields, LineReader};

/// A headerless numeric table read `N` leading columns at a time, time in column `time`
/// (0-based), with an optional time window.
struct Table<const N: usize> {
    lines: LineReader,
    names: &'static [&'static str; N],
    time: usize,
    previous_t: Option<f64>,
    strictly_increasing: bool,
    start_s: f64,
    end_s: Option<f64>,
}

impl<const N: usize> Table<N> {
    fn open(
        path: &Path,
        names: &'static [&'static str; N],
        time: usize,
        strictly_increasing: bool,
    ) -> Result<Self, NavInputError> {
        Ok(Self {
            lines: LineReader::open(path)?,
            names,
            time,
            previous_t: None,
            strictly_increasing,
            start_s: f64::NEG_INFINITY,
            end_s: None,
        })
    }

    fn next_row(&mut self) -> Result<Option<[f64; N]>, NavInputError> {
        loop {
            if !self.lines.next_line()? {
                return Ok(None);
            }
            let mut row = [0.0; N];
            let mut fields = Fields::blank(self.lines.line());
            let mut count = 0;
            for (i, r) in row.iter_mut().enumerate() {
                let Some(v) = fields.next_finite() else { break };
                *r = v.map_err(|bad| self.lines.error(Some(self.names[i]), bad.kind()))?;
                count = i + 1;
            }
            if count < N {
                return Err(self.lines.error(
                    None,
                    NavInputErrorKind::FieldCount {
                        expected: format!("at least {N}"),
                        found: count,
                    },
                ));
            }
            let t = row[self.time];
            check_time(&mut self.previous_t, t, self.strictly_increasing)
                .map_err(|k| self.lines.error(Some(self.names[self.time]), k))?;
            if t < self.start_s {
                continue;
            }
            if self.end_s.is_some_and(|end| t > end) {
                return Ok(None);
            }
            return Ok(Some(row));
        }
    }
}

const IMU_NAMES: [&str; 7] = [
    "column 1 (time, s of week)",
    "column 2 (dtheta x, rad)",
    "column 3 (dtheta y, rad)",
    "column 4 (dtheta z, rad)",
    "column 5 (dv x, m/s)",
    "column 6 (dv y, m/s)",
    "column 7 (dv z, m/s)",
];

const GNSS_NAMES: [&str; 7] = [
    "column 1 (time, s of week)",
    "column 2 (latitude, deg)",
    "column 3 (longitude, deg)",
    "column 4 (height, m)",
    "column 5 (sigma north, m)",
    "column 6 (sigma east, m)",
    "column 7 (sigma down, m)",
];

const NAV_NAMES: [&str; 11] = [
    "column 1 (GPS week)",
    "column 2 (time, s of week)",
    "column 3 (latitude, deg)",
    "column 4 (longitude, deg)",
    "column 5 (height, m)",
    "column 6 (velocity north, m/s)",
    "column 7 (velocity east, m/s)",
    "column 8 (velocity down, m/s)",
    "column 9 (roll, deg)",
    "column 10 (pitch, deg)",
    "column 11 (yaw, deg)",
];

/// Streams KF-GINS `imu.txt` (time s of week, Δθ x y z rad, Δv x y z m/s; extra columns
/// ignored) as [`ImuRecord`]s with [`ImuData::Increments`]. Times must increase.
pub struct KfGinsImuReader {
    table: Table<7>,
}

impl KfGinsImuReader {
    /// Opens `path`.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, NavInputError> {
        Ok(Self {
            table: Table::open(path.as_ref(), &IMU_NAMES, 0, true)?,
        })
    }

    /// Keeps only samples with `start_s ≤ t` and, if `end_s` is given, `t ≤ end_s`.
    pub fn with_time_window(mut self, start_s: f64, end_s: Option<f64>) -> Self {
        self.table.start_s = start_s;
        self.table.end_s = end_s;
        self
    }
}

impl RecordSource for KfGinsImuReader {
    type Item = ImuRecord;

    fn next_record(&mut self) -> Result<Option<ImuRecord>, NavInputError> {
        Ok(self.table.next_row()?.map(|r| ImuRecord {
            t_s: r[0],
            data: ImuData::Increments {
                dtheta_rad: Vector3::new(r[1], r[2], r[3]),
                dv_m_s: Vector3::new(r[4], r[5], r[6]),
            },
            mag_ut: None,
            line: self.table.lines.line_no(),
        }))
    }
}

/// Streams KF-GINS `gnss.txt` (time s of week, latitude °, longitude °, height m, σ north,
/// east, down m) as [`GnssRecord`]s (no velocity, quality unknown).
pub struct KfGinsGnssReader {
    table: Table<7>,
}

impl KfGinsGnssReader {
    /// Opens `path`.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, NavInputError> {
        Ok(Self {
            table: Table::open(path.as_ref(), &GNSS_NAMES, 0, false)?,
        })
    }

    /// Keeps only fixes with `start_s ≤ t` and, if `end_s` is given, `t ≤ end_s`.
    pub fn with_time_window(mut self, start_s: f64, end_s: Option<f64>) -> Self {
        self.table.start_s = start_s;
        self.table.end_s = end_s;
        self
    }
}

impl RecordSource for KfGinsGnssReader {
    type Item = GnssRecord;

    fn next_record(&mut self) -> Result<Option<GnssRecord>, NavInputError> {
        let Some(r) = self.table.next_row()? else {
            return Ok(None);
        };
        for (i, s) in r[4..7].iter().enumerate() {
            if *s <= 0.0 {
                return Err(self.table.lines.error(
                    Some(GNSS_NAMES[4 + i]),
                    NavInputErrorKind::BadValue {
                        text: s.to_string(),
                        expected: "a positive standard deviation in metres".to_string(),
                    },
                ));
            }
        }
        Ok(Some(GnssRecord {
            t_s: r[0],
            lat_deg: r[1],
            lon_deg: r[2],
            alt_m: r[3],
            v_ned_m_s: None,
            sigma_ned_m: Some(Vector3::new(r[4], r[5], r[6])),
            sigma_v_ned_m_s: None,
            quality: GnssQuality::Unknown,
            n_sat: None,
            line: self.table.lines.line_no(),
        }))
    }
}

/// Streams a KF-GINS `.nav` solution (week, s of week, latitude °, longitude °, height m,
/// velocity north, east, down m/s, roll, pitch, yaw °) as [`TruthRecord`]s. `t_s` is the
/// second of week (KF-GINS writes week 0), the time scale of its `imu.txt`.
pub struct KfGinsNavReader {
    table: Table<11>,
}

impl KfGinsNavReader {
    /// Opens `path`.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, NavInputError> {
        Ok(Self {
            table: Table::open(path.as_ref(), &NAV_NAMES, 1, false)?,
        })
    }
}

impl RecordSource for KfGinsNavReader {
    type Item = TruthRecord;

    fn next_record(&mut self) -> Result<Option<TruthRecord>, NavInputError> {
        let Some(r) = self.table.next_row()? else {
            return Ok(None);
        };
        Ok(Some(TruthRecord {
            t_s: r[1],
            lat_deg: r[2],
            lon_deg: r[3],
            alt_m: r[4],
            v_ned_m_s: Vector3::new(r[5], r[6], r[7]),
            roll_deg: r[8],
            pitch_deg: r[9],
            yaw_deg: r[10],
            line: self.table.lines.line_no(),
        }))
    }
}
