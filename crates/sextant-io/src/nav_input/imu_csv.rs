//! IMU samples from the project's sensor CSV schema ([`crate::sensor_csv`]) → [`ImuRecord`]:
//! rates (`gyr_*` and `acc_*` columns in any supported unit) or increments
//! (`dtheta_x_rad, dtheta_y_rad, dtheta_z_rad, dv_x_m_s, dv_y_m_s, dv_z_m_s`, as written by
//! `sextant simulate` with `output = "increments"`), plus the magnetometer if present.
//! The sensor CSV reader does the parsing (increment columns are its extra columns); this
//! reader picks the layout, requires finite increments and increasing times.

use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use nalgebra::Vector3;

use super::error::{NavInputError, NavInputErrorKind};
use super::records::{ImuData, ImuRecord, RecordSource};
use super::text::check_time;
use crate::sensor_csv::{BadRowPolicy, SensorCsvReader, SensorSample};

/// The increment columns of an IMU CSV, in the order Δθ x y z, Δv x y z (after `t_s`).
pub const INCREMENTS: [&str; 6] = [
    "dtheta_x_rad",
    "dtheta_y_rad",
    "dtheta_z_rad",
    "dv_x_m_s",
    "dv_y_m_s",
    "dv_z_m_s",
];

/// Streams a sensor CSV file as [`ImuRecord`]s; see the module documentation.
pub struct ImuCsvReader {
    reader: SensorCsvReader<BufReader<File>>,
    sample: SensorSample,
    /// Extra-column indices of the increments, when the file has them.
    increments: Option<[usize; 6]>,
    time_column: String,
    previous_t: Option<f64>,
}

impl ImuCsvReader {
    /// Opens `path` and checks that it has either rates or increments.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, NavInputError> {
        Self::open_with(path, BadRowPolicy::Stop)
    }

    /// Like [`open`](Self::open), with `policy` for bad rows: under [`BadRowPolicy::Skip`]
    /// the rows the sensor CSV reader skips, and rows with a non-finite increment or a time
    /// that does not increase, are skipped and counted in one summary.
    pub fn open_with(path: impl AsRef<Path>, policy: BadRowPolicy) -> Result<Self, NavInputError> {
        let mut reader = SensorCsvReader::open(path)?;
        reader.set_bad_row_policy(policy);
        let schema = reader.schema();
        let header_error =
            |field: &str, kind| NavInputError::new(reader.source_name(), 1, Some(field), kind);
        for name in schema.extra_names() {
            let lower = name.to_ascii_lowercase();
            let known = INCREMENTS.contains(&lower.as_str());
            if !known && (lower.starts_with("dtheta_") || lower.starts_with("dv_")) {
                return Err(header_error(
                    name,
                    NavInputErrorKind::UnknownUnit {
                        unit: name.to_string(),
                        accepted: "dtheta_x_rad … and dv_x_m_s … (rad and m/s)",
                    },
                ));
            }
        }
        let found: Vec<Option<usize>> = INCREMENTS.iter().map(|n| schema.extra_index(n)).collect();
        let n_found = found.iter().flatten().count();
        let increments = match n_found {
            0 => None,
            6 => Some(std::array::from_fn(|i| found[i].unwrap_or(0))),
            _ => {
                let missing = INCREMENTS[found.iter().position(Option::is_none).unwrap_or(0)];
                return Err(header_error(
                    missing,
                    NavInputErrorKind::MissingColumn {
                        expected: format!("all six increment columns {}", INCREMENTS.join(", ")),
                    },
                ));
            }
        };
        let rates = (schema.gyr.is_some(), schema.acc.is_some());
        match (rates, increments.is_some()) {
            ((true, true), false) | ((false, false), true) => {}
            ((true, true), true) => {
                return Err(header_error(
                    INCREMENTS[0],
                    NavInputErrorKind::Syntax {
                        problem: "the file has both rates (gyr_*, acc_*) and increments \
                                  (dtheta_*, dv_*); keep one"
                            .to_string(),
                    },
                ))
            }
            ((g, _), _) => {
                return Err(header_error(
                    if g { "acc_x_m_s2" } else { "gyr_x_rad_s" },
                    NavInputErrorKind::MissingColumn {
                        expected: "rates (gyr_{x,y,z}_rad_s or _deg_s and acc_{x,y,z}_m_s2, _g \
                                   or _mg) or increments (dtheta_{x,y,z}_rad and dv_{x,y,z}_m_s)"
                            .to_string(),
                    },
                ))
            }
        }
        let time_column = schema.columns[schema.time.0].clone();
        Ok(Self {
            reader,
            sample: SensorSample::default(),
            increments,
            time_column,
            previous_t: None,
        })
    }

    fn error(&self, field: &str, kind: NavInputErrorKind) -> NavInputError {
        NavInputError::new(
            self.reader.source_name(),
            self.reader.line_number(),
            Some(field),
            kind,
        )
    }
}

impl RecordSource for ImuCsvReader {
    type Item = ImuRecord;

    fn next_record(&mut self) -> Result<Option<ImuRecord>, NavInputError> {
        loop {
            if !self.reader.read_sample(&mut self.sample)? {
                return Ok(None);
            }
            match self.check_row() {
                Ok(data) => return Ok(Some(self.record(data))),
                Err(err) if self.reader.skip_row(&err) => continue,
                Err(err) => return Err(err),
            }
        }
    }
}

impl ImuCsvReader {
    /// The current sample's IMU data, once its increments are finite and its time increases.
    fn check_row(&mut self) -> Result<ImuData, NavInputError> {
        let s = &self.sample;
        let data = match self.increments {
            Some(idx) => {
                let mut v = [0.0; 6];
                for (k, &i) in idx.iter().enumerate() {
                    v[k] = s.extras[i];
                    if !v[k].is_finite() {
                        return Err(self.error(
                            INCREMENTS[k],
                            NavInputErrorKind::NotFinite {
                                text: format!("{} (or empty)", v[k]),
                            },
                        ));
                    }
                }
                ImuData::Increments {
                    dtheta_rad: Vector3::new(v[0], v[1], v[2]),
                    dv_m_s: Vector3::new(v[3], v[4], v[5]),
                }
            }
            None => ImuData::Rates {
                gyr_rad_s: s.gyr_rad_s.unwrap_or_default(),
                acc_m_s2: s.acc_m_s2.unwrap_or_default(),
            },
        };
        check_time(&mut self.previous_t, s.t_s, true)
            .map_err(|k| self.error(&self.time_column, k))?;
        Ok(data)
    }

    fn record(&self, data: ImuData) -> ImuRecord {
        let s = &self.sample;
        ImuRecord {
            t_s: s.t_s,
            data,
            mag_ut: s.mag_ut,
            line: self.reader.line_number(),
        }
    }
}
