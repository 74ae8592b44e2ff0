//! The `[imu.noise]` table: IMU noise terms as datasheet strings with their units, written by
//! `sextant allan --noise-toml` and read by `ahrs --config`, `simulate` (inside `[imu]`) and
//! `ins --config`. The format is documented once, in docs/calibration.md.
//!
//! Every value is a string of a number and a unit, parsed by the core's datasheet parser
//! ([`sextant::sensors::quantity::parse_quantity`]), so any spelling of a unit works
//! (`0.0038 deg/s/rtHz` ≡ `0.228 deg/rt-hr`). Rate random walk and rate ramp — a rate per
//! √time and per time, kinds the parser does not know — are a rate followed by `/<√time>` or
//! `/<time>` (`0.6 deg/h/rt-hr`, `2e-5 m/s2/rt-hr`, `0.1 deg/h/h`): the rate part and the
//! time part are each parsed by the same parser.

use serde::Deserialize;
use sextant::sensors::quantity::{parse_quantity, Quantity};

/// The table as written in TOML (strings with units); unknown keys are an error.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct NoiseTableToml {
    /// Gyro white rate noise: density or angle random walk (`0.0038 deg/s/rtHz`, `0.2 deg/rt-hr`).
    pub gyro_noise: Option<String>,
    /// Gyro bias instability (`5 deg/h`).
    pub gyro_bias_instability: Option<String>,
    /// Correlation time of the gyro bias (`120 s`).
    pub gyro_bias_corr_time: Option<String>,
    /// Gyro rate random walk (`0.6 deg/h/rt-hr`).
    pub gyro_rate_random_walk: Option<String>,
    /// Angle quantization (`12 urad`).
    pub gyro_quantization: Option<String>,
    /// Gyro rate ramp (`0.1 deg/h/h`).
    pub gyro_rate_ramp: Option<String>,
    /// Accelerometer white noise: density or velocity random walk (`60 ug/rtHz`, `0.03 m/s/rt-hr`).
    pub accel_noise: Option<String>,
    /// Accelerometer bias instability (`0.05 mg`).
    pub accel_bias_instability: Option<String>,
    /// Correlation time of the accelerometer bias (`300 s`).
    pub accel_bias_corr_time: Option<String>,
    /// Acceleration random walk (`2e-4 m/s2/rt-hr`).
    pub accel_rate_random_walk: Option<String>,
    /// Velocity quantization (`1e-4 m/s`).
    pub accel_quantization: Option<String>,
    /// Acceleration ramp (`1e-6 m/s2/s`).
    pub accel_rate_ramp: Option<String>,
}

/// The table in SI: rad/s/√Hz (≡ rad/√s), rad/s, s, rad/s/√s, rad, rad/s²; m/s²/√Hz, m/s², s,
/// m/s²/√s, m/s, m/s³. `None`: not given.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct NoiseTable {
    /// Gyro noise density, rad/s/√Hz.
    pub gyro_noise: Option<f64>,
    /// Gyro bias instability, rad/s.
    pub gyro_bias_instability: Option<f64>,
    /// Gyro bias correlation time, s.
    pub gyro_bias_corr_time: Option<f64>,
    /// Gyro rate random walk, rad/s/√s.
    pub gyro_rate_random_walk: Option<f64>,
    /// Angle quantization, rad.
    pub gyro_quantization: Option<f64>,
    /// Gyro rate ramp, rad/s².
    pub gyro_rate_ramp: Option<f64>,
    /// Accelerometer noise density, m/s²/√Hz.
    pub accel_noise: Option<f64>,
    /// Accelerometer bias instability, m/s².
    pub accel_bias_instability: Option<f64>,
    /// Accelerometer bias correlation time, s.
    pub accel_bias_corr_time: Option<f64>,
    /// Acceleration random walk, m/s²/√s.
    pub accel_rate_random_walk: Option<f64>,
    /// Velocity quantization, m/s.
    pub accel_quantization: Option<f64>,
    /// Acceleration ramp, m/s³.
    pub accel_rate_ramp: Option<f64>,
}

/// A bad value: the key (within `[imu.noise]`) and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseKeyError {
    /// The key, e.g. `gyro_noise`.
    pub key: &'static str,
    /// The problem, naming the value and the expected kind.
    pub problem: String,
}

#[derive(Clone, Copy)]
enum Kind {
    GyroDensity,
    AccelDensity,
    Rate,
    Accel,
    Time,
    Angle,
    Velocity,
    /// A rate (gyro: true) per √time.
    PerSqrtTime(bool),
    /// A rate (gyro: true) per time.
    PerTime(bool),
}

impl Kind {
    fn expected(self) -> &'static str {
        match self {
            Kind::GyroDensity => "a gyro noise density or ARW, e.g. \"0.0038 deg/s/rtHz\"",
            Kind::AccelDensity => "an accelerometer noise density or VRW, e.g. \"60 ug/rtHz\"",
            Kind::Rate => "an angular rate, e.g. \"5 deg/h\"",
            Kind::Accel => "an acceleration, e.g. \"0.05 mg\"",
            Kind::Time => "a time, e.g. \"120 s\"",
            Kind::Angle => "an angle, e.g. \"12 urad\"",
            Kind::Velocity => "a velocity, e.g. \"1e-4 m/s\"",
            Kind::PerSqrtTime(true) => "an angular rate per √time, e.g. \"0.6 deg/h/rt-hr\"",
            Kind::PerSqrtTime(false) => "an acceleration per √time, e.g. \"2e-4 m/s2/rt-hr\"",
            Kind::PerTime(true) => "an angular rate per time, e.g. \"0.1 deg/h/h\"",
            Kind::PerTime(false) => "an acceleration per time, e.g. \"1e-6 m/s2/s\"",
        }
    }
}

/// The SI value of `text` as `kind`, or why not.
fn parse(text: &str, kind: Kind) -> Result<f64, String> {
    let wrong = |q: &Quantity| {
        format!(
            "\"{text}\" is {} {}: expected {}",
            article(q.kind_name()),
            q.kind_name(),
            kind.expected()
        )
    };
    match kind {
        Kind::PerSqrtTime(gyro) | Kind::PerTime(gyro) => {
            let cut = text
                .rfind('/')
                .ok_or_else(|| format!("\"{text}\": expected {}", kind.expected()))?;
            let rate = parse(&text[..cut], if gyro { Kind::Rate } else { Kind::Accel })?;
            let per = &text[cut + 1..];
            let (per, sqrt) = match kind {
                Kind::PerSqrtTime(_) => (
                    strip_sqrt(per).ok_or_else(|| {
                        format!(
                            "\"{text}\": the unit must end in /√time: {}",
                            kind.expected()
                        )
                    })?,
                    true,
                ),
                _ => (per, false),
            };
            match parse_quantity(&format!("1{per}")) {
                Ok(Quantity::Time { s }) => Ok(if sqrt { rate / s.sqrt() } else { rate / s }),
                Ok(q) => Err(wrong(&q)),
                Err(e) => Err(format!("\"{text}\": {e}")),
            }
        }
        _ => {
            let q = parse_quantity(text).map_err(|e| format!("\"{text}\": {e}"))?;
            let si = match (kind, q) {
                (Kind::GyroDensity, Quantity::GyroDensity(d)) => d.si(),
                (Kind::AccelDensity, Quantity::AccelDensity(d)) => d.si(),
                (Kind::Rate, Quantity::AngularRate { rad_s }) => rad_s,
                (Kind::Accel, Quantity::Acceleration { m_s2 }) => m_s2,
                (Kind::Time, Quantity::Time { s }) => s,
                (Kind::Angle, Quantity::Angle { rad }) => rad,
                (Kind::Velocity, Quantity::Velocity { m_s }) => m_s,
                (_, q) => return Err(wrong(&q)),
            };
            if si.is_finite() && si >= 0.0 {
                Ok(si)
            } else {
                Err(format!(
                    "\"{text}\" is invalid: expected a finite value ≥ 0"
                ))
            }
        }
    }
}

fn article(word: &str) -> &'static str {
    if word.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    }
}

/// The time unit under a square root: `rt-hr`, `rthr`, `√h`, `sqrt(h)`, `rt-s`, ….
fn strip_sqrt(unit: &str) -> Option<&str> {
    let u = unit.trim();
    for p in ["rt-", "rt", "√", "sqrt"] {
        if let Some(rest) = u.strip_prefix(p) {
            let rest = rest.trim();
            return Some(
                rest.strip_prefix('(')
                    .and_then(|r| r.strip_suffix(')'))
                    .unwrap_or(rest),
            );
        }
    }
    None
}

impl NoiseTableToml {
    /// The table in SI; the first bad key and its problem otherwise.
    pub fn to_si(&self) -> Result<NoiseTable, NoiseKeyError> {
        let get = |key: &'static str, v: &Option<String>, kind: Kind| {
            v.as_deref()
                .map(|t| parse(t, kind))
                .transpose()
                .map_err(|problem| NoiseKeyError { key, problem })
        };
        Ok(NoiseTable {
            gyro_noise: get("gyro_noise", &self.gyro_noise, Kind::GyroDensity)?,
            gyro_bias_instability: get(
                "gyro_bias_instability",
                &self.gyro_bias_instability,
                Kind::Rate,
            )?,
            gyro_bias_corr_time: get("gyro_bias_corr_time", &self.gyro_bias_corr_time, Kind::Time)?,
            gyro_rate_random_walk: get(
                "gyro_rate_random_walk",
                &self.gyro_rate_random_walk,
                Kind::PerSqrtTime(true),
            )?,
            gyro_quantization: get("gyro_quantization", &self.gyro_quantization, Kind::Angle)?,
            gyro_rate_ramp: get("gyro_rate_ramp", &self.gyro_rate_ramp, Kind::PerTime(true))?,
            accel_noise: get("accel_noise", &self.accel_noise, Kind::AccelDensity)?,
            accel_bias_instability: get(
                "accel_bias_instability",
                &self.accel_bias_instability,
                Kind::Accel,
            )?,
            accel_bias_corr_time: get(
                "accel_bias_corr_time",
                &self.accel_bias_corr_time,
                Kind::Time,
            )?,
            accel_rate_random_walk: get(
                "accel_rate_random_walk",
                &self.accel_rate_random_walk,
                Kind::PerSqrtTime(false),
            )?,
            accel_quantization: get(
                "accel_quantization",
                &self.accel_quantization,
                Kind::Velocity,
            )?,
            accel_rate_ramp: get(
                "accel_rate_ramp",
                &self.accel_rate_ramp,
                Kind::PerTime(false),
            )?,
        })
    }
}

/// An `[imu]` table that holds only the `noise` subtable (as `--noise-toml` writes it), for
/// configuration files whose other keys are not IMU keys (`ahrs --config`).
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ImuNoiseSection {
    /// `[imu.noise]`.
    pub noise: Option<NoiseTableToml>,
}
