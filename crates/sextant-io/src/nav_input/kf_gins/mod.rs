//! KF-GINS (i2Nav-WHU's loosely coupled GNSS/INS) inputs and output: its YAML configuration
//! ([`KfGinsConfig`], converted to SI units), its IMU text file (Δθ/Δv increments), its GNSS
//! text file (position with σ) and its `.nav` solution (for comparisons).
//!
//! KF-GINS's configuration units, converted here: positions in degrees and metres,
//! attitudes and their σ in degrees, gyroscope biases in °/h, accelerometer biases in mGal
//! (10⁻⁵ m/s²), scale factors in ppm, ARW in °/√h, VRW in m/s/√h, the Gauss–Markov
//! correlation time in hours, the lever arm in metres (body frame: forward, right, down).
//! KF-GINS times are GPS seconds of week; the readers keep them as they are.

mod files;
mod yaml;

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use sextant::earth::Lla;
use sextant::sensors::units::{PPM, RAD_PER_DEG, SQRT_S_PER_SQRT_HOUR, S_PER_HOUR};

use super::error::{NavInputError, NavInputErrorKind};
pub use files::{KfGinsGnssReader, KfGinsImuReader, KfGinsNavReader};
use yaml::{Entry, Value};

/// 1 mGal in m/s².
const MGAL_M_S2: f64 = 1e-5;

/// KF-GINS's IMU error model (`imunoise:`), in SI units, per axis x, y, z.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KfGinsImuNoise {
    /// Angle random walk (`arw`, °/√h), rad/√s.
    pub arw_rad_per_sqrt_s: Vector3<f64>,
    /// Velocity random walk (`vrw`, m/s/√h), m/s/√s.
    pub vrw_m_s_per_sqrt_s: Vector3<f64>,
    /// Gyroscope bias instability σ of the Gauss–Markov process (`gbstd`, °/h), rad/s.
    pub gyr_bias_std_rad_s: Vector3<f64>,
    /// Accelerometer bias instability σ (`abstd`, mGal), m/s².
    pub acc_bias_std_m_s2: Vector3<f64>,
    /// Gyroscope scale-factor σ (`gsstd`, ppm), dimensionless.
    pub gyr_scale_std: Vector3<f64>,
    /// Accelerometer scale-factor σ (`asstd`, ppm), dimensionless.
    pub acc_scale_std: Vector3<f64>,
    /// Gauss–Markov correlation time of biases and scale factors (`corrtime`, h), s.
    pub corr_time_s: f64,
}

/// A KF-GINS configuration in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct KfGinsConfig {
    /// The configuration file.
    pub path: PathBuf,
    /// IMU file (`imupath`), resolved (see [`KfGinsConfig::from_file`]).
    pub imu_path: PathBuf,
    /// GNSS file (`gnsspath`), resolved.
    pub gnss_path: PathBuf,
    /// Output folder (`outputpath`), resolved, if given.
    pub output_path: Option<PathBuf>,
    /// Number of columns of the IMU file (`imudatalen`, 7 if absent; only the first 7 are read).
    pub imu_columns: usize,
    /// IMU sample rate (`imudatarate`), Hz.
    pub imu_rate_hz: f64,
    /// First time processed (`starttime`), s of GPS week.
    pub start_time_s: f64,
    /// Last time processed (`endtime`), s of GPS week; `None` for `-1` (to the end).
    pub end_time_s: Option<f64>,
    /// Initial position (`initpos`: latitude °, longitude °, height m).
    pub init_position: Lla,
    /// Initial velocity north, east, down (`initvel`), m/s.
    pub init_v_ned_m_s: Vector3<f64>,
    /// Initial roll, pitch, yaw (`initatt`, °), rad.
    pub init_rpy_rad: Vector3<f64>,
    /// Initial gyroscope bias (`initgyrbias`, °/h), rad/s.
    pub init_gyr_bias_rad_s: Vector3<f64>,
    /// Initial accelerometer bias (`initaccbias`, mGal), m/s².
    pub init_acc_bias_m_s2: Vector3<f64>,
    /// Initial gyroscope scale-factor error (`initgyrscale`, ppm), dimensionless.
    pub init_gyr_scale: Vector3<f64>,
    /// Initial accelerometer scale-factor error (`initaccscale`, ppm), dimensionless.
    pub init_acc_scale: Vector3<f64>,
    /// Initial position σ north, east, down (`initposstd`), m.
    pub init_pos_std_ned_m: Vector3<f64>,
    /// Initial velocity σ north, east, down (`initvelstd`), m/s.
    pub init_vel_std_ned_m_s: Vector3<f64>,
    /// Initial roll, pitch, yaw σ (`initattstd`, °), rad.
    pub init_att_std_rad: Vector3<f64>,
    /// Initial gyroscope bias σ (`initbgstd`, °/h; default `imunoise.gbstd`), rad/s.
    pub init_gyr_bias_std_rad_s: Vector3<f64>,
    /// Initial accelerometer bias σ (`initbastd`, mGal; default `imunoise.abstd`), m/s².
    pub init_acc_bias_std_m_s2: Vector3<f64>,
    /// Initial gyroscope scale-factor σ (`initsgstd`, ppm; default `imunoise.gsstd`).
    pub init_gyr_scale_std: Vector3<f64>,
    /// Initial accelerometer scale-factor σ (`initsastd`, ppm; default `imunoise.asstd`).
    pub init_acc_scale_std: Vector3<f64>,
    /// The IMU error model.
    pub imu_noise: KfGinsImuNoise,
    /// GNSS antenna lever arm in the body frame, forward, right, down (`antlever`), m.
    pub antenna_lever_arm_b_m: Vector3<f64>,
}

/// Looks keys up in the parsed entries and converts them, with errors naming file, line, key.
struct Keys<'a> {
    entries: &'a [Entry],
    file: &'a str,
}

impl Keys<'_> {
    fn get(&self, key: &str) -> Option<&Entry> {
        self.entries.iter().find(|e| e.key == key)
    }

    fn missing(&self, key: &str, expected: &'static str) -> NavInputError {
        NavInputError::new(
            self.file,
            0,
            Some(key),
            NavInputErrorKind::MissingKey { expected },
        )
    }

    fn bad(&self, e: &Entry, text: &str, expected: &str) -> NavInputError {
        NavInputError::new(
            self.file,
            e.line,
            Some(&e.key),
            NavInputErrorKind::BadValue {
                text: text.to_string(),
                expected: expected.to_string(),
            },
        )
    }

    fn number(&self, e: &Entry, text: &str) -> Result<f64, NavInputError> {
        super::text::finite_f64(text.as_bytes())
            .map_err(|kind| NavInputError::new(self.file, e.line, Some(&e.key), kind))
    }

    fn scalar(&self, key: &str, expected: &'static str) -> Result<Option<f64>, NavInputError> {
        let Some(e) = self.get(key) else {
            return Ok(None);
        };
        match &e.value {
            Value::Scalar(s) => self.number(e, s).map(Some),
            Value::List(_) => Err(self.bad(e, "[...]", expected)),
        }
    }

    fn required_scalar(&self, key: &str, expected: &'static str) -> Result<f64, NavInputError> {
        self.scalar(key, expected)?
            .ok_or_else(|| self.missing(key, expected))
    }

    fn vector(
        &self,
        key: &str,
        expected: &'static str,
        scale: f64,
    ) -> Result<Option<Vector3<f64>>, NavInputError> {
        let Some(e) = self.get(key) else {
            return Ok(None);
        };
        match &e.value {
            Value::List(items) if items.len() == 3 => Ok(Some(Vector3::new(
                self.number(e, &items[0])? * scale,
                self.number(e, &items[1])? * scale,
                self.number(e, &items[2])? * scale,
            ))),
            Value::List(items) => Err(self.bad(
                e,
                &format!("[{}]", items.join(", ")),
                &format!("a list of 3 numbers: {expected}"),
            )),
            Value::Scalar(s) => Err(self.bad(e, s, &format!("a list [x, y, z]: {expected}"))),
        }
    }

    fn required_vector(
        &self,
        key: &str,
        expected: &'static str,
        scale: f64,
    ) -> Result<Vector3<f64>, NavInputError> {
        self.vector(key, expected, scale)?
            .ok_or_else(|| self.missing(key, expected))
    }

    fn path(&self, key: &str, base: &Path) -> Result<Option<PathBuf>, NavInputError> {
        let Some(e) = self.get(key) else {
            return Ok(None);
        };
        match &e.value {
            Value::Scalar(s) if !s.is_empty() => Ok(Some(resolve(Path::new(s), base))),
            Value::Scalar(s) => Err(self.bad(e, s, "a file path")),
            Value::List(_) => Err(self.bad(e, "[...]", "a file path")),
        }
    }
}

/// A path as given if it exists, else relative to the configuration's folder.
fn resolve(p: &Path, base: &Path) -> PathBuf {
    if p.is_absolute() || p.exists() {
        p.to_path_buf()
    } else {
        base.join(p)
    }
}

impl KfGinsConfig {
    /// Reads a KF-GINS YAML configuration. Relative paths (`imupath`, `gnsspath`,
    /// `outputpath`) are taken as given when they exist from the current directory, otherwise
    /// relative to the configuration file's folder.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, NavInputError> {
        let path = path.as_ref();
        let name = path.display().to_string();
        let text = crate::whole_file::read_text(
            path,
            crate::whole_file::MAX_CONFIG_BYTES,
            "KF-GINS configuration",
        )
        .map_err(|e| NavInputError::io(&name, 0, e))?;
        Self::from_text(&text, path)
    }

    /// Parses configuration text as if read from `path` (used for error messages and to
    /// resolve relative paths).
    pub fn from_text(text: &str, path: &Path) -> Result<Self, NavInputError> {
        let name = path.display().to_string();
        let entries = yaml::parse(text, &name)?;
        let k = Keys {
            entries: &entries,
            file: &name,
        };
        let base = path.parent().unwrap_or(Path::new("."));
        let deg = RAD_PER_DEG;
        let deg_h = RAD_PER_DEG / S_PER_HOUR;
        let imu_path = k
            .path("imupath", base)?
            .ok_or_else(|| k.missing("imupath", "the IMU file path"))?;
        let gnss_path = k
            .path("gnsspath", base)?
            .ok_or_else(|| k.missing("gnsspath", "the GNSS file path"))?;
        let imu_columns = match k.get("imudatalen") {
            None => 7,
            Some(e) => {
                let n = k.number(e, scalar_text(e))?;
                if n.fract() != 0.0 || n < 7.0 {
                    return Err(k.bad(e, scalar_text(e), "an integer number of columns ≥ 7"));
                }
                n as usize
            }
        };
        let imu_rate_hz = k.required_scalar("imudatarate", "the IMU rate in Hz")?;
        if imu_rate_hz <= 0.0 {
            let e = k
                .get("imudatarate")
                .ok_or_else(|| k.missing("imudatarate", ""))?;
            return Err(k.bad(e, scalar_text(e), "a positive rate in Hz"));
        }
        let end = k.required_scalar("endtime", "the last time, s of week (-1: to the end)")?;
        let init_pos = k.required_vector("initpos", "latitude °, longitude °, height m", 1.0)?;
        let init_position =
            Lla::from_degrees(init_pos.x, init_pos.y, init_pos.z).map_err(|err| {
                let e = k.get("initpos");
                NavInputError::new(
                    &name,
                    e.map_or(0, |e| e.line),
                    Some("initpos"),
                    NavInputErrorKind::BadValue {
                        text: format!("[{}, {}, {}]", init_pos.x, init_pos.y, init_pos.z),
                        expected: err.to_string(),
                    },
                )
            })?;
        let imu_noise = KfGinsImuNoise {
            arw_rad_per_sqrt_s: k.required_vector(
                "imunoise.arw",
                "angle random walk, °/√h",
                deg / SQRT_S_PER_SQRT_HOUR,
            )?,
            vrw_m_s_per_sqrt_s: k.required_vector(
                "imunoise.vrw",
                "velocity random walk, m/s/√h",
                1.0 / SQRT_S_PER_SQRT_HOUR,
            )?,
            gyr_bias_std_rad_s: k.required_vector(
                "imunoise.gbstd",
                "gyroscope bias σ, °/h",
                deg_h,
            )?,
            acc_bias_std_m_s2: k.required_vector(
                "imunoise.abstd",
                "accelerometer bias σ, mGal",
                MGAL_M_S2,
            )?,
            gyr_scale_std: k.required_vector("imunoise.gsstd", "gyroscope scale σ, ppm", PPM)?,
            acc_scale_std: k.required_vector(
                "imunoise.asstd",
                "accelerometer scale σ, ppm",
                PPM,
            )?,
            corr_time_s: k.required_scalar("imunoise.corrtime", "correlation time, h")?
                * S_PER_HOUR,
        };
        let zero = Vector3::zeros();
        Ok(Self {
            path: path.to_path_buf(),
            imu_path,
            gnss_path,
            output_path: k.path("outputpath", base)?,
            imu_columns,
            imu_rate_hz,
            start_time_s: k.required_scalar("starttime", "the first time, s of week")?,
            end_time_s: (end != -1.0).then_some(end),
            init_position,
            init_v_ned_m_s: k.required_vector("initvel", "north, east, down m/s", 1.0)?,
            init_rpy_rad: k.required_vector("initatt", "roll, pitch, yaw °", deg)?,
            init_gyr_bias_rad_s: k
                .vector("initgyrbias", "gyroscope bias, °/h", deg_h)?
                .unwrap_or(zero),
            init_acc_bias_m_s2: k
                .vector("initaccbias", "accelerometer bias, mGal", MGAL_M_S2)?
                .unwrap_or(zero),
            init_gyr_scale: k
                .vector("initgyrscale", "gyroscope scale, ppm", PPM)?
                .unwrap_or(zero),
            init_acc_scale: k
                .vector("initaccscale", "accelerometer scale, ppm", PPM)?
                .unwrap_or(zero),
            init_pos_std_ned_m: k.required_vector("initposstd", "north, east, down σ m", 1.0)?,
            init_vel_std_ned_m_s: k.required_vector(
                "initvelstd",
                "north, east, down σ m/s",
                1.0,
            )?,
            init_att_std_rad: k.required_vector("initattstd", "roll, pitch, yaw σ °", deg)?,
            init_gyr_bias_std_rad_s: k
                .vector("initbgstd", "gyroscope bias σ, °/h", deg_h)?
                .unwrap_or(imu_noise.gyr_bias_std_rad_s),
            init_acc_bias_std_m_s2: k
                .vector("initbastd", "accelerometer bias σ, mGal", MGAL_M_S2)?
                .unwrap_or(imu_noise.acc_bias_std_m_s2),
            init_gyr_scale_std: k
                .vector("initsgstd", "gyroscope scale σ, ppm", PPM)?
                .unwrap_or(imu_noise.gyr_scale_std),
            init_acc_scale_std: k
                .vector("initsastd", "accelerometer scale σ, ppm", PPM)?
                .unwrap_or(imu_noise.acc_scale_std),
            imu_noise,
            antenna_lever_arm_b_m: k.required_vector("antlever", "forward, right, down m", 1.0)?,
        })
    }

    /// Opens the IMU file, limited to `starttime ..= endtime`.
    pub fn imu_reader(&self) -> Result<KfGinsImuReader, NavInputError> {
        Ok(KfGinsImuReader::open(&self.imu_path)?
            .with_time_window(self.start_time_s, self.end_time_s))
    }

    /// Opens the GNSS file, limited to `starttime ..= endtime`.
    pub fn gnss_reader(&self) -> Result<KfGinsGnssReader, NavInputError> {
        Ok(KfGinsGnssReader::open(&self.gnss_path)?
            .with_time_window(self.start_time_s, self.end_time_s))
    }
}

fn scalar_text(e: &Entry) -> &str {
    match &e.value {
        Value::Scalar(s) => s,
        Value::List(_) => "[...]",
    }
}
