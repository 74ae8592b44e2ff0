//! gnss-ins-sim output folders (Aceinna's simulator): one CSV per quantity, one header row with
//! the unit in parentheses (`gyro_x (deg/s)`), files of one rate read in lockstep row by row.
//!
//! | reader | files | record |
//! |---|---|---|
//! | [`GnssInsSim::imu`] | `time.csv`, `gyro-K.csv` (°/s or rad/s), `accel-K.csv` (m/s²), `mag-K.csv` (µT or nT, optional) | [`ImuRecord`] with [`ImuData::Rates`] |
//! | [`GnssInsSim::gnss`] | `gps_time.csv`, `gps-K.csv` (lat, lon °, alt m, vN vE vD m/s), `gps_visibility.csv` (optional) | [`GnssRecord`], invisible epochs skipped and reported as [`GnssOutage`]s |
//! | [`GnssInsSim::truth`] | `time.csv`, `ref_pos.csv`, `ref_vel.csv` (NED), `ref_att_euler.csv` (yaw, pitch, roll) | [`TruthRecord`] |
//!
//! `K` is the simulation run (0 unless [`GnssInsSim::with_run`]). Times are the simulator's
//! seconds from the start of the run; the files have no σ and no solution quality
//! (`None` / [`GnssQuality::Unknown`]).

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use sextant::sensors::units::{DEG_PER_RAD, RAD_PER_DEG};

use super::error::{quote, NavInputError, NavInputErrorKind};
use super::records::{GnssQuality, GnssRecord, ImuData, ImuRecord, RecordSource, TruthRecord};
use super::text::{check_time, Fields, LineReader};

/// A gnss-ins-sim output folder.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GnssInsSim {
    dir: PathBuf,
    run: usize,
    magnetometer: bool,
}

impl GnssInsSim {
    /// The folder `dir`, simulation run 0 (files `gyro-0.csv`, `gps-0.csv`, …).
    pub fn new(dir: impl AsRef<Path>) -> Self {
        Self {
            dir: dir.as_ref().to_path_buf(),
            run: 0,
            magnetometer: true,
        }
    }

    /// Does not read `mag-K.csv` even if present (`mag_ut` is `None`): three files instead of
    /// four, about a third faster.
    pub fn without_magnetometer(mut self) -> Self {
        self.magnetometer = false;
        self
    }

    /// Selects simulation run `run` (files `gyro-{run}.csv`, …).
    pub fn with_run(mut self, run: usize) -> Self {
        self.run = run;
        self
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Opens the IMU reader: `time.csv`, `gyro-K.csv`, `accel-K.csv` and, if present,
    /// `mag-K.csv`, read in lockstep.
    pub fn imu(&self) -> Result<GnssInsSimImuReader, NavInputError> {
        let k = self.run;
        let mag_path = self.dir.join(format!("mag-{k}.csv"));
        Ok(GnssInsSimImuReader {
            time: SimFile::open(&self.dir.join("time.csv"), &[TIME])?,
            gyro: SimFile::open(&self.dir.join(format!("gyro-{k}.csv")), &GYRO)?,
            accel: SimFile::open(&self.dir.join(format!("accel-{k}.csv")), &ACCEL)?,
            mag: if self.magnetometer && mag_path.exists() {
                Some(SimFile::open(&mag_path, &MAG)?)
            } else {
                None
            },
            previous_t: None,
            done: false,
        })
    }

    /// Opens the GNSS reader: `gps_time.csv`, `gps-K.csv` and, if present,
    /// `gps_visibility.csv` (epochs with visibility 0 are skipped).
    pub fn gnss(&self) -> Result<GnssInsSimGnssReader, NavInputError> {
        let vis_path = self.dir.join("gps_visibility.csv");
        Ok(GnssInsSimGnssReader {
            time: SimFile::open(&self.dir.join("gps_time.csv"), &[GPS_TIME])?,
            gps: SimFile::open(&self.dir.join(format!("gps-{}.csv", self.run)), &GPS)?,
            visibility: if vis_path.exists() {
                Some(SimFile::open(&vis_path, &[VISIBILITY])?)
            } else {
                None
            },
            previous_t: None,
            outages: Vec::new(),
            open_outage: None,
            done: false,
        })
    }

    /// Opens the truth reader: `time.csv`, `ref_pos.csv`, `ref_vel.csv`, `ref_att_euler.csv`.
    pub fn truth(&self) -> Result<GnssInsSimTruthReader, NavInputError> {
        Ok(GnssInsSimTruthReader {
            time: SimFile::open(&self.dir.join("time.csv"), &[TIME])?,
            pos: SimFile::open(&self.dir.join("ref_pos.csv"), &REF_POS)?,
            vel: SimFile::open(&self.dir.join("ref_vel.csv"), &REF_VEL)?,
            att: SimFile::open(&self.dir.join("ref_att_euler.csv"), &REF_ATT)?,
            previous_t: None,
            done: false,
        })
    }
}

/// A unit accepted in a header and its factor to the reader's unit.
struct Unit {
    name: &'static str,
    scale: f64,
}

/// An expected header column: its name and accepted units.
struct Column {
    name: &'static str,
    units: &'static [Unit],
    accepted: &'static str,
}

const SECONDS: &[Unit] = &[
    Unit {
        name: "sec",
        scale: 1.0,
    },
    Unit {
        name: "s",
        scale: 1.0,
    },
];
const DEG_S: &[Unit] = &[
    Unit {
        name: "deg/s",
        scale: RAD_PER_DEG,
    },
    Unit {
        name: "rad/s",
        scale: 1.0,
    },
];
const M_S2: &[Unit] = &[
    Unit {
        name: "m/s^2",
        scale: 1.0,
    },
    Unit {
        name: "m/s2",
        scale: 1.0,
    },
];
const MICRO_T: &[Unit] = &[
    Unit {
        name: "uT",
        scale: 1.0,
    },
    Unit {
        name: "nT",
        scale: 1e-3,
    },
];
/// Angles are returned in degrees.
const ANGLE: &[Unit] = &[
    Unit {
        name: "deg",
        scale: 1.0,
    },
    Unit {
        name: "rad",
        scale: DEG_PER_RAD,
    },
];
const METRES: &[Unit] = &[Unit {
    name: "m",
    scale: 1.0,
}];
const M_S: &[Unit] = &[Unit {
    name: "m/s",
    scale: 1.0,
}];
const NO_UNIT: &[Unit] = &[Unit {
    name: "",
    scale: 1.0,
}];

const fn col(name: &'static str, units: &'static [Unit], accepted: &'static str) -> Column {
    Column {
        name,
        units,
        accepted,
    }
}

const TIME: Column = col("time", SECONDS, "sec, s");
const GPS_TIME: Column = col("gps_time", SECONDS, "sec, s");
const VISIBILITY: Column = col("gps_visibility", NO_UNIT, "none: \"()\"");
const GYRO: [Column; 3] = [
    col("gyro_x", DEG_S, "deg/s, rad/s"),
    col("gyro_y", DEG_S, "deg/s, rad/s"),
    col("gyro_z", DEG_S, "deg/s, rad/s"),
];
const ACCEL: [Column; 3] = [
    col("accel_x", M_S2, "m/s^2"),
    col("accel_y", M_S2, "m/s^2"),
    col("accel_z", M_S2, "m/s^2"),
];
const MAG: [Column; 3] = [
    col("mag_x", MICRO_T, "uT, nT"),
    col("mag_y", MICRO_T, "uT, nT"),
    col("mag_z", MICRO_T, "uT, nT"),
];
const GPS: [Column; 6] = [
    col("gps_lat", ANGLE, "deg, rad"),
    col("gps_lon", ANGLE, "deg, rad"),
    col("gps_alt", METRES, "m"),
    col("gps_vN", M_S, "m/s"),
    col("gps_vE", M_S, "m/s"),
    col("gps_vD", M_S, "m/s"),
];
const REF_POS: [Column; 3] = [
    col("ref_pos_lat", ANGLE, "deg, rad"),
    col("ref_pos_lon", ANGLE, "deg, rad"),
    col("ref_pos_alt", METRES, "m"),
];
const REF_VEL: [Column; 3] = [
    col("ref_vel_x", M_S, "m/s"),
    col("ref_vel_y", M_S, "m/s"),
    col("ref_vel_z", M_S, "m/s"),
];
const REF_ATT: [Column; 3] = [
    col("ref_Yaw", ANGLE, "deg, rad"),
    col("ref_Pitch", ANGLE, "deg, rad"),
    col("ref_Roll", ANGLE, "deg, rad"),
];

/// One file of `N` columns with its header checked and unit factors resolved.
struct SimFile<const N: usize> {
    lines: LineReader,
    scale: [f64; N],
    names: [String; N],
}

/// Splits `name (unit)` into its name and unit (empty if there are no parentheses).
fn name_and_unit(field: &str) -> (&str, &str) {
    match field.split_once('(') {
        Some((name, rest)) => (
            name.trim(),
            rest.trim_end().strip_suffix(')').unwrap_or(rest).trim(),
        ),
        None => (field.trim(), ""),
    }
}

impl<const N: usize> SimFile<N> {
    fn open(path: &Path, columns: &[Column; N]) -> Result<Self, NavInputError> {
        let mut lines = LineReader::open(path)?;
        if !lines.next_line()? {
            return Err(lines.error(
                None,
                NavInputErrorKind::Empty {
                    expected: "a header row of column names with units in parentheses",
                },
            ));
        }
        let header: Vec<&str> = lines.text()?.split(',').collect();
        let mut scale = [1.0; N];
        let mut names: [String; N] = std::array::from_fn(|i| columns[i].name.to_string());
        for (i, c) in columns.iter().enumerate() {
            let expected = || format!("'{} ({})'", c.name, c.accepted);
            let Some(field) = header.get(i) else {
                return Err(lines.error(
                    Some(c.name),
                    NavInputErrorKind::MissingColumn {
                        expected: format!("{} as column {}", expected(), i + 1),
                    },
                ));
            };
            let (name, unit) = name_and_unit(field);
            if !name.eq_ignore_ascii_case(c.name) {
                return Err(lines.error(
                    Some(field.trim()),
                    NavInputErrorKind::UnexpectedColumn {
                        found: field.trim().to_string(),
                        expected: format!("{} as column {}", expected(), i + 1),
                    },
                ));
            }
            let u = c
                .units
                .iter()
                .find(|u| u.name.eq_ignore_ascii_case(unit))
                .ok_or_else(|| {
                    lines.error(
                        Some(field.trim()),
                        NavInputErrorKind::UnknownUnit {
                            unit: unit.to_string(),
                            accepted: c.accepted,
                        },
                    )
                })?;
            scale[i] = u.scale;
            names[i] = field.trim().to_string();
        }
        if header.len() > N {
            return Err(lines.error(
                None,
                NavInputErrorKind::FieldCount {
                    expected: N.to_string(),
                    found: header.len(),
                },
            ));
        }
        Ok(Self {
            lines,
            scale,
            names,
        })
    }

    /// Parses the current line.
    #[inline]
    fn row(&self) -> Result<[f64; N], NavInputError> {
        let mut out = [0.0; N];
        let mut fields = Fields::comma(self.lines.line());
        let mut count = 0;
        for (i, o) in out.iter_mut().enumerate() {
            let Some(v) = fields.next_finite() else { break };
            *o = v.map_err(|bad| self.lines.error(Some(&self.names[i]), bad.kind()))?
                * self.scale[i];
            count = i + 1;
        }
        count += fields.count_rest();
        if count != N {
            return Err(self.lines.error(
                None,
                NavInputErrorKind::FieldCount {
                    expected: N.to_string(),
                    found: count,
                },
            ));
        }
        Ok(out)
    }

    /// The next row of the file that drives the lockstep, or `None` at its end.
    #[inline]
    fn lead(&mut self) -> Result<Option<[f64; N]>, NavInputError> {
        if self.lines.next_line()? {
            self.row().map(Some)
        } else {
            Ok(None)
        }
    }

    /// The row matching the lead file's current row.
    #[inline]
    fn follow(&mut self, lead: &LineReader) -> Result<[f64; N], NavInputError> {
        if self.lines.next_line()? {
            self.row()
        } else {
            Err(lead.error(
                None,
                NavInputErrorKind::LengthMismatch {
                    other: self.lines.file().to_string(),
                    line_in_other: self.lines.line_no() + 1,
                },
            ))
        }
    }

    /// Checks that this file ends where the lead file ended.
    fn finish(&mut self, lead: &LineReader) -> Result<(), NavInputError> {
        if self.lines.next_line()? {
            return Err(self.lines.error(
                None,
                NavInputErrorKind::LengthMismatch {
                    other: lead.file().to_string(),
                    line_in_other: lead.line_no() + 1,
                },
            ));
        }
        Ok(())
    }
}

fn vector(v: [f64; 3]) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

fn check(
    lead: &LineReader,
    column: &str,
    previous: &mut Option<f64>,
    t_s: f64,
    strict: bool,
) -> Result<(), NavInputError> {
    check_time(previous, t_s, strict).map_err(|kind| lead.error(Some(column), kind))
}

/// Streams [`ImuRecord`]s (rates) from a gnss-ins-sim folder; see [`GnssInsSim::imu`].
pub struct GnssInsSimImuReader {
    time: SimFile<1>,
    gyro: SimFile<3>,
    accel: SimFile<3>,
    mag: Option<SimFile<3>>,
    previous_t: Option<f64>,
    done: bool,
}

impl GnssInsSimImuReader {
    /// Whether the folder has a magnetometer file.
    pub fn has_magnetometer(&self) -> bool {
        self.mag.is_some()
    }
}

impl RecordSource for GnssInsSimImuReader {
    type Item = ImuRecord;

    fn next_record(&mut self) -> Result<Option<ImuRecord>, NavInputError> {
        if self.done {
            return Ok(None);
        }
        let Some([t_s]) = self.time.lead()? else {
            self.done = true;
            let lead = &self.time.lines;
            self.gyro.finish(lead)?;
            self.accel.finish(lead)?;
            if let Some(mag) = &mut self.mag {
                mag.finish(lead)?;
            }
            return Ok(None);
        };
        let lead = &self.time.lines;
        check(lead, &self.time.names[0], &mut self.previous_t, t_s, true)?;
        let gyr = self.gyro.follow(lead)?;
        let acc = self.accel.follow(lead)?;
        let mag_ut = match &mut self.mag {
            Some(mag) => Some(vector(mag.follow(lead)?)),
            None => None,
        };
        Ok(Some(ImuRecord {
            t_s,
            data: ImuData::Rates {
                gyr_rad_s: vector(gyr),
                acc_m_s2: vector(acc),
            },
            mag_ut,
            line: lead.line_no(),
        }))
    }
}

/// A GNSS outage in a gnss-ins-sim run: the first and last epochs with visibility 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GnssOutage {
    /// Time of the first invisible epoch, s.
    pub start_s: f64,
    /// Time of the last invisible epoch, s.
    pub end_s: f64,
    /// Number of invisible epochs.
    pub epochs: u64,
}

/// Streams visible [`GnssRecord`]s from a gnss-ins-sim folder; see [`GnssInsSim::gnss`].
pub struct GnssInsSimGnssReader {
    time: SimFile<1>,
    gps: SimFile<6>,
    visibility: Option<SimFile<1>>,
    previous_t: Option<f64>,
    outages: Vec<GnssOutage>,
    open_outage: Option<GnssOutage>,
    done: bool,
}

impl GnssInsSimGnssReader {
    /// The outages (runs of invisible epochs) completed so far; all of them once the reader has
    /// returned `None`.
    pub fn outages(&self) -> &[GnssOutage] {
        &self.outages
    }

    fn close_outage(&mut self) {
        if let Some(o) = self.open_outage.take() {
            self.outages.push(o);
        }
    }
}

impl RecordSource for GnssInsSimGnssReader {
    type Item = GnssRecord;

    fn next_record(&mut self) -> Result<Option<GnssRecord>, NavInputError> {
        while !self.done {
            let Some([t_s]) = self.time.lead()? else {
                self.done = true;
                self.close_outage();
                let lead = &self.time.lines;
                self.gps.finish(lead)?;
                if let Some(vis) = &mut self.visibility {
                    vis.finish(lead)?;
                }
                break;
            };
            let lead = &self.time.lines;
            check(lead, &self.time.names[0], &mut self.previous_t, t_s, false)?;
            let g = self.gps.follow(lead)?;
            let visible = match &mut self.visibility {
                Some(vis) => match vis.follow(lead)? {
                    [1.0] => true,
                    [0.0] => false,
                    [v] => {
                        return Err(vis.lines.error(
                            Some(&vis.names[0]),
                            NavInputErrorKind::BadValue {
                                text: quote(v.to_string().as_bytes()),
                                expected: "1 (visible) or 0 (invisible)".to_string(),
                            },
                        ))
                    }
                },
                None => true,
            };
            if !visible {
                let o = self.open_outage.get_or_insert(GnssOutage {
                    start_s: t_s,
                    end_s: t_s,
                    epochs: 0,
                });
                o.end_s = t_s;
                o.epochs += 1;
                continue;
            }
            self.close_outage();
            return Ok(Some(GnssRecord {
                t_s,
                lat_deg: g[0],
                lon_deg: g[1],
                alt_m: g[2],
                v_ned_m_s: Some(Vector3::new(g[3], g[4], g[5])),
                sigma_ned_m: None,
                sigma_v_ned_m_s: None,
                quality: GnssQuality::Unknown,
                n_sat: None,
                line: self.time.lines.line_no(),
            }));
        }
        Ok(None)
    }
}

/// Streams [`TruthRecord`]s from a gnss-ins-sim folder; see [`GnssInsSim::truth`].
pub struct GnssInsSimTruthReader {
    time: SimFile<1>,
    pos: SimFile<3>,
    vel: SimFile<3>,
    att: SimFile<3>,
    previous_t: Option<f64>,
    done: bool,
}

impl RecordSource for GnssInsSimTruthReader {
    type Item = TruthRecord;

    fn next_record(&mut self) -> Result<Option<TruthRecord>, NavInputError> {
        if self.done {
            return Ok(None);
        }
        let Some([t_s]) = self.time.lead()? else {
            self.done = true;
            let lead = &self.time.lines;
            self.pos.finish(lead)?;
            self.vel.finish(lead)?;
            self.att.finish(lead)?;
            return Ok(None);
        };
        let lead = &self.time.lines;
        check(lead, &self.time.names[0], &mut self.previous_t, t_s, false)?;
        let p = self.pos.follow(lead)?;
        let v = self.vel.follow(lead)?;
        let [yaw_deg, pitch_deg, roll_deg] = self.att.follow(lead)?;
        Ok(Some(TruthRecord {
            t_s,
            lat_deg: p[0],
            lon_deg: p[1],
            alt_m: p[2],
            v_ned_m_s: vector(v),
            yaw_deg,
            pitch_deg,
            roll_deg,
            line: lead.line_no(),
        }))
    }
}
