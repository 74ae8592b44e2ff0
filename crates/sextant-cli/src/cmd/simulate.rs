//! `sextant simulate`: trajectories, exact truth and sensor data (issue 4).
//!
//! Writes `imu.csv` (sensor CSV schema: `t_s, gyr_*_rad_s, acc_*_m_s2`, or Δθ/Δv increments),
//! `gnss.csv`, `truth.csv` (`t_s, lat_deg, lon_deg, alt_m, vn_m_s, ve_m_s, vd_m_s, roll_deg,
//! pitch_deg, yaw_deg` at the IMU rate), deterministically from the seed. The scenario file
//! format is documented in docs/simulate.md. TOML is parsed here (serde + toml, the CLI's
//! job: the library takes SI values), with unknown keys rejected and every value error naming
//! the file, line and key.

use anyhow::{anyhow, bail, Context};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::Deserialize;
use sextant::attitude::Euler321;
use sextant::earth::magnetic::MagneticModel;
use sextant::earth::Lla;
use sextant::gnss::ephemeris::EphemerisStore;
use sextant::gnss::{Constellation, GpsTime};
use sextant::sim::aiding::{AidingConfig, AidingSensors};
use sextant::sim::dual_antenna::{DualAntenna, DualAntennaConfig};
use sextant::sim::gnss_pvt::{
    EphemerisSky, GnssConfig, GnssReceiver, MultipathBursts, SkyZone, Spoofing,
};
use sextant::sim::gnss_raw::{ClockConfig, RawConfig, RawGnssSimulator};
use sextant::sim::imu_model::{ImuErrorModel, ImuGrade, ImuSimulator};
use sextant::sim::magnetometer::{Disturbance, MagConfig, Magnetometer};
use sextant::sim::trajectory::motion_def::{parse_motion_def, Mobility, MotionDefProfile};
use sextant::sim::trajectory::recorded::{RecordedProfile, RecordedSample};
use sextant::sim::trajectory::segments::{Limits, Segment, SegmentProfile, SegmentStart, TurnRate};
use sextant::sim::trajectory::MotionProfile;
use sextant::sim::truth::{TruthConfig, TruthGenerator};
use sextant::sim::SimError;
use sextant_io::sensor_csv::{
    AccelUnit, GyroUnit, MagUnit, NumericCsvWriter, SensorCsvReader, SensorCsvWriter, SensorLayout,
    SensorSample,
};
use std::path::{Path, PathBuf};

const EXAMPLES: &str = "Examples:
  sextant simulate examples/car_tunnel.toml -o out/car
  sextant simulate --motion-def motion_def.csv --imu-grade industrial -o out/md
  sextant simulate examples/drone_survey.toml -o out/mc --runs 20 --seed 7";

/// Arguments of `sextant simulate`.
#[derive(clap::Args, Debug)]
#[command(after_help = EXAMPLES)]
pub struct Args {
    /// Scenario file (TOML, see docs/simulate.md).
    pub scenario: Option<PathBuf>,
    /// gnss-ins-sim motion definition to simulate instead of / overriding the scenario's.
    #[arg(long)]
    pub motion_def: Option<PathBuf>,
    /// IMU grade preset (primer Table 3.2): consumer, industrial, tactical, navigation, ideal.
    #[arg(long)]
    pub imu_grade: Option<String>,
    /// IMU output rate, Hz (default 200, or the scenario's).
    #[arg(long)]
    pub imu_rate_hz: Option<f64>,
    /// GNSS fix rate, Hz (default 10, or the scenario's).
    #[arg(long)]
    pub gnss_rate_hz: Option<f64>,
    /// Random seed (run k uses seed + k).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Monte Carlo runs, written to DIR/run_000 … in parallel.
    #[arg(long, default_value_t = 1)]
    pub runs: usize,
    /// Output directory.
    #[arg(short, long)]
    pub output: PathBuf,
}

/// The scenario file (units in the key names).
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct Scenario {
    seed: Option<u64>,
    trajectory: Option<TrajectoryToml>,
    limits: Option<LimitsToml>,
    segment: Option<Vec<SegmentToml>>,
    imu: Option<ImuToml>,
    gnss: Option<GnssToml>,
    magnetometer: Option<MagToml>,
    dual_antenna: Option<DualToml>,
    aiding: Option<AidingToml>,
    gnss_raw: Option<GnssRawToml>,
}

/// `[gnss_raw]`: raw measurements from a broadcast ephemeris (docs/simulate.md).
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct GnssRawToml {
    enabled: Option<bool>,
    nav: Option<PathBuf>,
    rate_hz: Option<f64>,
    constellations: Option<Vec<String>>,
    bands: Option<Vec<u8>>,
    start_gps_week: Option<i32>,
    start_gps_sow: Option<f64>,
    elevation_mask_deg: Option<f64>,
    clock_bias_s: Option<f64>,
    clock_drift_s_s: Option<f64>,
    clock_h0_s: Option<f64>,
    clock_h_minus2_per_s: Option<f64>,
    ionosphere: Option<bool>,
    troposphere: Option<bool>,
    code_sigma_m: Option<f64>,
    phase_sigma_m: Option<f64>,
    doppler_sigma_hz: Option<f64>,
    multipath_sigma_m: Option<f64>,
    multipath_tau_s: Option<f64>,
    phase_multipath_ratio: Option<f64>,
    cn0_zenith_dbhz: Option<f64>,
    cn0_horizon_dbhz: Option<f64>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct MagToml {
    model: Option<String>,
    decimal_year: Option<f64>,
    rate_hz: Option<f64>,
    hard_iron_ut: Option<[f64; 3]>,
    soft_iron: Option<[[f64; 3]; 3]>,
    noise_ut: Option<f64>,
    passing: Option<Vec<PassingToml>>,
    motor: Option<Vec<MotorToml>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PassingToml {
    t_peak_s: f64,
    width_s: f64,
    peak_ned_ut: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MotorToml {
    start_s: f64,
    end_s: f64,
    field_b_ut: [f64; 3],
    #[serde(default)]
    period_s: f64,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct DualToml {
    baseline_m: Option<[f64; 3]>,
    relative_position_error_m: Option<f64>,
    rate_hz: Option<f64>,
    min_common_satellites: Option<usize>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct AidingToml {
    rate_hz: Option<f64>,
    odometer_scale_factor_ppm: Option<f64>,
    odometer_noise_m_s: Option<f64>,
    odometer_slip: Option<Vec<[f64; 3]>>,
    airspeed_wind_ned_m_s: Option<[f64; 3]>,
    airspeed_gust_sigma_m_s: Option<f64>,
    airspeed_gust_tau_s: Option<f64>,
    airspeed_noise_m_s: Option<f64>,
    dvl_scale_factor_ppm: Option<f64>,
    dvl_noise_m_s: Option<f64>,
    baro_bias_sigma_m: Option<f64>,
    baro_bias_tau_s: Option<f64>,
    baro_noise_m: Option<f64>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct TrajectoryToml {
    start_lat_deg: Option<f64>,
    start_lon_deg: Option<f64>,
    start_alt_m: Option<f64>,
    start_heading_deg: Option<f64>,
    start_speed_m_s: Option<f64>,
    motion_def: Option<PathBuf>,
    recorded: Option<PathBuf>,
    step_rate_hz: Option<f64>,
    max_accel_m_s2: Option<f64>,
    max_angular_accel_deg_s2: Option<f64>,
    max_angular_rate_deg_s: Option<f64>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct LimitsToml {
    max_accel_m_s2: Option<f64>,
    max_jerk_m_s3: Option<f64>,
    max_yaw_rate_deg_s: Option<f64>,
    max_yaw_accel_deg_s2: Option<f64>,
    max_pitch_rate_deg_s: Option<f64>,
    max_pitch_accel_deg_s2: Option<f64>,
    max_roll_rate_deg_s: Option<f64>,
    max_roll_accel_deg_s2: Option<f64>,
    max_lateral_accel_m_s2: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
enum SegmentToml {
    Hold {
        duration_s: f64,
    },
    Accelerate {
        speed_m_s: f64,
        accel_m_s2: Option<f64>,
    },
    Turn {
        by_deg: Option<f64>,
        heading_deg: Option<f64>,
        rate_deg_s: Option<f64>,
        radius_m: Option<f64>,
        #[serde(default)]
        coordinated: bool,
    },
    Climb {
        altitude_change_m: f64,
        vertical_speed_m_s: f64,
    },
    Pitch {
        pitch_deg: f64,
    },
    Bank {
        roll_deg: f64,
    },
    FigureEight {
        radius_m: f64,
        #[serde(default)]
        coordinated: bool,
    },
    Waypoints {
        points_deg: Vec<[f64; 2]>,
        radius_m: f64,
    },
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct ImuToml {
    grade: Option<String>,
    rate_hz: Option<f64>,
    output: Option<String>,
    lever_arm_m: Option<[f64; 3]>,
    mounting_rpy_deg: Option<[f64; 3]>,
    arw_deg_per_sqrt_hr: Option<f64>,
    vrw_m_s_per_sqrt_hr: Option<f64>,
    gyro_bias_deg_hr: Option<[f64; 3]>,
    accel_bias_mg: Option<[f64; 3]>,
    gyro_turn_on_bias_deg_hr: Option<f64>,
    accel_turn_on_bias_mg: Option<f64>,
    gyro_bias_instability_deg_hr: Option<f64>,
    accel_bias_instability_mg: Option<f64>,
    bias_correlation_time_s: Option<f64>,
    gyro_flicker_bias_deg_hr: Option<f64>,
    accel_flicker_bias_mg: Option<f64>,
    flicker_tau_min_s: Option<f64>,
    flicker_tau_max_s: Option<f64>,
    gyro_scale_nonlinearity_ppm_per_deg_s: Option<f64>,
    accel_scale_nonlinearity_ppm_per_g: Option<f64>,
    gyro_temp_scale_ppm_per_k: Option<f64>,
    accel_temp_scale_ppm_per_k: Option<f64>,
    temp_amplitude_k: Option<f64>,
    temp_period_s: Option<f64>,
    gyro_rate_random_walk_deg_hr_per_sqrt_hr: Option<f64>,
    gyro_scale_factor_ppm: Option<[f64; 3]>,
    accel_scale_factor_ppm: Option<[f64; 3]>,
    gyro_misalignment_mrad: Option<f64>,
    accel_misalignment_mrad: Option<f64>,
    gyro_g_sensitivity_deg_hr_per_g: Option<f64>,
    gyro_range_deg_s: Option<f64>,
    accel_range_g: Option<f64>,
    gyro_quantization_deg_s: Option<f64>,
    accel_quantization_mg: Option<f64>,
    bandwidth_hz: Option<f64>,
    gyro_temp_bias_deg_hr_per_k: Option<f64>,
    accel_temp_bias_mg_per_k: Option<f64>,
    temp_start_c: Option<f64>,
    temp_end_c: Option<f64>,
    temp_tau_s: Option<f64>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct GnssToml {
    enabled: Option<bool>,
    rate_hz: Option<f64>,
    latency_s: Option<f64>,
    satellites: Option<usize>,
    elevation_mask_deg: Option<f64>,
    velocity_sigma_m_s: Option<f64>,
    error_scale: Option<f64>,
    outages_s: Option<Vec<[f64; 2]>>,
    jamming_s: Option<Vec<[f64; 2]>>,
    multipath_bursts_per_s: Option<f64>,
    multipath_burst_duration_s: Option<f64>,
    multipath_burst_scale_m: Option<f64>,
    zone: Option<Vec<ZoneToml>>,
    spoofing: Option<Vec<SpoofToml>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ZoneToml {
    lat_deg: f64,
    lon_deg: f64,
    radius_m: f64,
    mask_deg: f64,
    street_azimuth_deg: Option<f64>,
    street_half_width_deg: Option<f64>,
    street_mask_deg: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SpoofToml {
    start_s: f64,
    end_s: f64,
    drift_m_s: f64,
    azimuth_deg: f64,
}

/// Everything a run needs, resolved to SI.
struct Plan {
    profile: Box<dyn MotionProfile + Sync>,
    imu_rate_hz: f64,
    increments: bool,
    imu: ImuErrorModel,
    lever_arm_b: nalgebra::Vector3<f64>,
    gnss: Option<GnssConfig>,
    mag: Option<(MagConfig, f64)>,
    dual: Option<DualAntennaConfig>,
    aiding: Option<(AidingConfig, f64)>,
    gnss_raw: Option<RawPlan>,
    seed: u64,
}

/// The resolved `[gnss_raw]` section.
struct RawPlan {
    eph: EphemerisStore,
    config: RawConfig,
    rate_hz: f64,
    start: GpsTime,
}

/// The 1-based line of `key = …` in the scenario text (first match), for error messages.
fn line_of(text: &str, key: &str) -> Option<usize> {
    text.lines()
        .position(|l| {
            let l = l.trim_start();
            l.strip_prefix(key)
                .is_some_and(|rest| rest.trim_start().starts_with('='))
        })
        .map(|i| i + 1)
}

/// The line of `field` inside the `index`-th (0-based) `[[segment]]` table, else the table's
/// header line.
fn segment_line(text: &str, index: usize, field: &str) -> Option<usize> {
    let lines: Vec<&str> = text.lines().collect();
    let header = lines
        .iter()
        .enumerate()
        .filter(|(_, l)| l.trim() == "[[segment]]")
        .nth(index)?
        .0;
    let body_end = lines[header + 1..]
        .iter()
        .position(|l| l.trim_start().starts_with('['))
        .map_or(lines.len(), |p| header + 1 + p);
    let body = lines[header + 1..body_end].join("\n");
    Some(
        line_of(&body, field)
            .or_else(|| line_of(&body, &format!("{field}_deg")))
            .map_or(header + 1, |l| header + 1 + l),
    )
}

/// The line of `key` within the table `[section]` (before the next table header).
fn line_in_section(text: &str, section: &str, key: &str) -> Option<usize> {
    let lines: Vec<&str> = text.lines().collect();
    let header = format!("[{section}]");
    let start = lines.iter().position(|l| l.trim() == header)?;
    let end = lines[start + 1..]
        .iter()
        .position(|l| l.trim_start().starts_with('['))
        .map_or(lines.len(), |p| start + 1 + p);
    line_of(&lines[start + 1..end].join("\n"), key).map(|l| start + 1 + l)
}

#[derive(Clone, Copy)]
struct Located<'a> {
    path: &'a Path,
    text: &'a str,
    section: Option<&'static str>,
}

impl<'a> Located<'a> {
    fn in_section(&self, section: &'static str) -> Located<'a> {
        Located {
            section: Some(section),
            ..*self
        }
    }

    fn bad(&self, key: &str, problem: impl std::fmt::Display) -> anyhow::Error {
        let line = match self.section {
            Some(sec) => line_in_section(self.text, sec, key),
            None => line_of(self.text, key),
        };
        let key = match self.section {
            Some(sec) => format!("{sec}.{key}"),
            None => key.to_string(),
        };
        match line {
            Some(line) => anyhow!("{}:{line}: `{key}`: {problem}", self.path.display()),
            None => anyhow!("{}: `{key}`: {problem}", self.path.display()),
        }
    }

    fn positive(&self, key: &str, v: Option<f64>, default: f64) -> anyhow::Result<f64> {
        let v = v.unwrap_or(default);
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.bad(key, format!("{v} is invalid: expected a finite value > 0")))
        }
    }

    fn non_negative(&self, key: &str, v: Option<f64>) -> anyhow::Result<f64> {
        let v = v.unwrap_or(0.0);
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.bad(key, format!("{v} is invalid: expected a finite value ≥ 0")))
        }
    }
}

fn segment(i: usize, t: &SegmentToml, at: &Located) -> anyhow::Result<Segment> {
    let d = std::f64::consts::PI / 180.0;
    let bad = |field: &str, problem: &str| {
        let line = segment_line(at.text, i, field).map_or(String::new(), |l| format!("{l}:"));
        anyhow!(
            "{}:{line} segment {}, `{field}`: {problem}",
            at.path.display(),
            i + 1
        )
    };
    let rate = |rate_deg_s: Option<f64>, radius_m: Option<f64>| match (rate_deg_s, radius_m) {
        (Some(r), None) => Ok(TurnRate::Rate(r * d)),
        (None, Some(r)) => Ok(TurnRate::Radius(r)),
        _ => Err(bad(
            "rate_deg_s",
            "give exactly one of rate_deg_s and radius_m",
        )),
    };
    Ok(match t {
        SegmentToml::Hold { duration_s } => Segment::Hold {
            duration_s: *duration_s,
        },
        SegmentToml::Accelerate {
            speed_m_s,
            accel_m_s2,
        } => Segment::Accelerate {
            speed_m_s: *speed_m_s,
            accel_m_s2: *accel_m_s2,
        },
        SegmentToml::Turn {
            by_deg,
            heading_deg,
            rate_deg_s,
            radius_m,
            coordinated,
        } => {
            let rate = rate(*rate_deg_s, *radius_m)?;
            match (by_deg, heading_deg) {
                (Some(by), None) => Segment::Turn {
                    by_rad: by * d,
                    rate,
                    coordinated: *coordinated,
                },
                (None, Some(h)) => Segment::TurnTo {
                    heading_rad: h * d,
                    rate,
                    coordinated: *coordinated,
                },
                _ => return Err(bad("by_deg", "give exactly one of by_deg and heading_deg")),
            }
        }
        SegmentToml::Climb {
            altitude_change_m,
            vertical_speed_m_s,
        } => Segment::Climb {
            altitude_change_m: *altitude_change_m,
            vertical_speed_m_s: *vertical_speed_m_s,
        },
        SegmentToml::Pitch { pitch_deg } => Segment::Pitch {
            pitch_rad: pitch_deg * d,
        },
        SegmentToml::Bank { roll_deg } => Segment::Bank {
            roll_rad: roll_deg * d,
        },
        SegmentToml::FigureEight {
            radius_m,
            coordinated,
        } => Segment::FigureEight {
            radius_m: *radius_m,
            coordinated: *coordinated,
        },
        SegmentToml::Waypoints {
            points_deg,
            radius_m,
        } => Segment::Waypoints {
            points: points_deg.iter().map(|[a, b]| (a * d, b * d)).collect(),
            turn_radius_m: *radius_m,
        },
    })
}

fn segment_profile(
    traj: &TrajectoryToml,
    limits: &LimitsToml,
    segs: &[SegmentToml],
    at: &Located,
) -> anyhow::Result<SegmentProfile> {
    let d = std::f64::consts::PI / 180.0;
    let at_t = at.in_section("trajectory");
    let at_l = at.in_section("limits");
    let need = |key: &str, v: Option<f64>| {
        v.ok_or_else(|| at_t.bad(key, "missing: segment scenarios need the start position"))
    };
    let position = Lla::from_degrees(
        need("start_lat_deg", traj.start_lat_deg)?,
        need("start_lon_deg", traj.start_lon_deg)?,
        traj.start_alt_m.unwrap_or(0.0),
    )
    .map_err(|e| at_t.bad("start_lat_deg", e))?;
    let start = SegmentStart {
        position,
        heading_rad: traj.start_heading_deg.unwrap_or(0.0) * d,
        speed_m_s: traj.start_speed_m_s.unwrap_or(0.0),
    };
    let dl = Limits::default();
    let pick = |key: &str, v: Option<f64>, default: f64, scale: f64| -> anyhow::Result<f64> {
        Ok(match v {
            Some(v) => at_l.positive(key, Some(v), 0.0)? * scale,
            None => default,
        })
    };
    let l = limits;
    let limits = Limits {
        max_accel_m_s2: pick("max_accel_m_s2", l.max_accel_m_s2, dl.max_accel_m_s2, 1.0)?,
        max_jerk_m_s3: pick("max_jerk_m_s3", l.max_jerk_m_s3, dl.max_jerk_m_s3, 1.0)?,
        max_yaw_rate_rad_s: pick(
            "max_yaw_rate_deg_s",
            l.max_yaw_rate_deg_s,
            dl.max_yaw_rate_rad_s,
            d,
        )?,
        max_yaw_accel_rad_s2: pick(
            "max_yaw_accel_deg_s2",
            l.max_yaw_accel_deg_s2,
            dl.max_yaw_accel_rad_s2,
            d,
        )?,
        max_pitch_rate_rad_s: pick(
            "max_pitch_rate_deg_s",
            l.max_pitch_rate_deg_s,
            dl.max_pitch_rate_rad_s,
            d,
        )?,
        max_pitch_accel_rad_s2: pick(
            "max_pitch_accel_deg_s2",
            l.max_pitch_accel_deg_s2,
            dl.max_pitch_accel_rad_s2,
            d,
        )?,
        max_roll_rate_rad_s: pick(
            "max_roll_rate_deg_s",
            l.max_roll_rate_deg_s,
            dl.max_roll_rate_rad_s,
            d,
        )?,
        max_roll_accel_rad_s2: pick(
            "max_roll_accel_deg_s2",
            l.max_roll_accel_deg_s2,
            dl.max_roll_accel_rad_s2,
            d,
        )?,
        max_lateral_accel_m_s2: pick(
            "max_lateral_accel_m_s2",
            l.max_lateral_accel_m_s2,
            dl.max_lateral_accel_m_s2,
            1.0,
        )?,
    };
    let segments = segs
        .iter()
        .enumerate()
        .map(|(i, s)| segment(i, s, at))
        .collect::<anyhow::Result<Vec<_>>>()?;
    SegmentProfile::new(start, &segments, limits).map_err(|e| match &e {
        SimError::InvalidField {
            item,
            field,
            problem,
        } => {
            let index = item
                .strip_prefix("segment ")
                .and_then(|n| n.parse::<usize>().ok());
            let line = index
                .and_then(|n| segment_line(at.text, n - 1, field))
                .or_else(|| line_of(at.text, field))
                .map_or(String::new(), |l| format!("{l}:"));
            anyhow!("{}:{line} {item}, `{field}`: {problem}", at.path.display())
        }
        _ => anyhow!("{}: {e}", at.path.display()),
    })
}

fn imu_model(grade: &str, t: &ImuToml, at: &Located) -> anyhow::Result<ImuErrorModel> {
    use nalgebra::{Matrix3, Vector3};
    use sextant::sensors::units::{G0_M_S2, RAD_PER_DEG, SQRT_S_PER_SQRT_HOUR, S_PER_HOUR};
    use sextant::sim::imu_model::BiasDrift;
    let mut m = if grade.eq_ignore_ascii_case("ideal") {
        ImuErrorModel::ideal()
    } else {
        let g = ImuGrade::from_name(grade).ok_or_else(|| {
            at.bad("grade", format!("unknown grade `{grade}`: expected consumer, industrial, tactical, navigation or ideal"))
        })?;
        ImuErrorModel::preset(g)
    };
    let deg_h = RAD_PER_DEG / S_PER_HOUR;
    let mg = 1e-3 * G0_M_S2;
    if let Some(v) = t.arw_deg_per_sqrt_hr {
        m.gyro.noise_density = Vector3::repeat(
            at.non_negative("arw_deg_per_sqrt_hr", Some(v))? * RAD_PER_DEG / SQRT_S_PER_SQRT_HOUR,
        );
    }
    if let Some(v) = t.vrw_m_s_per_sqrt_hr {
        m.accel.noise_density = Vector3::repeat(
            at.non_negative("vrw_m_s_per_sqrt_hr", Some(v))? / SQRT_S_PER_SQRT_HOUR,
        );
    }
    if let Some(b) = t.gyro_bias_deg_hr {
        m.gyro.bias = Vector3::from(b) * deg_h;
    }
    if let Some(b) = t.accel_bias_mg {
        m.accel.bias = Vector3::from(b) * mg;
    }
    if let Some(v) = t.gyro_turn_on_bias_deg_hr {
        m.gyro.turn_on_bias_sigma =
            Vector3::repeat(at.non_negative("gyro_turn_on_bias_deg_hr", Some(v))? * deg_h);
    }
    if let Some(v) = t.accel_turn_on_bias_mg {
        m.accel.turn_on_bias_sigma =
            Vector3::repeat(at.non_negative("accel_turn_on_bias_mg", Some(v))? * mg);
    }
    let tau = at.positive("bias_correlation_time_s", t.bias_correlation_time_s, 100.0)?;
    if let Some(v) = t.gyro_bias_instability_deg_hr {
        let s = at.non_negative("gyro_bias_instability_deg_hr", Some(v))? * deg_h;
        m.gyro.drift = BiasDrift::GaussMarkov {
            sigma: Vector3::repeat(s),
            tau_s: tau,
        };
    } else if let BiasDrift::GaussMarkov { sigma, .. } = m.gyro.drift {
        m.gyro.drift = BiasDrift::GaussMarkov { sigma, tau_s: tau };
    }
    if let Some(v) = t.accel_bias_instability_mg {
        let s = at.non_negative("accel_bias_instability_mg", Some(v))? * mg;
        m.accel.drift = BiasDrift::GaussMarkov {
            sigma: Vector3::repeat(s),
            tau_s: tau,
        };
    } else if let BiasDrift::GaussMarkov { sigma, .. } = m.accel.drift {
        m.accel.drift = BiasDrift::GaussMarkov { sigma, tau_s: tau };
    }
    let tau_min = at.positive("flicker_tau_min_s", t.flicker_tau_min_s, 1.0)?;
    let tau_max = at.positive("flicker_tau_max_s", t.flicker_tau_max_s, 1000.0)?;
    if tau_max <= tau_min {
        return Err(at.bad(
            "flicker_tau_max_s",
            format!("{tau_max} s: expected > flicker_tau_min_s = {tau_min} s"),
        ));
    }
    if let Some(v) = t.gyro_flicker_bias_deg_hr {
        let s = at.non_negative("gyro_flicker_bias_deg_hr", Some(v))? * deg_h;
        m.gyro.drift = BiasDrift::Flicker {
            sigma: Vector3::repeat(s),
            tau_min_s: tau_min,
            tau_max_s: tau_max,
        };
    }
    if let Some(v) = t.accel_flicker_bias_mg {
        let s = at.non_negative("accel_flicker_bias_mg", Some(v))? * mg;
        m.accel.drift = BiasDrift::Flicker {
            sigma: Vector3::repeat(s),
            tau_min_s: tau_min,
            tau_max_s: tau_max,
        };
    }
    if let Some(v) = t.gyro_scale_nonlinearity_ppm_per_deg_s {
        m.gyro.scale_nonlinearity = Vector3::repeat(v * 1e-6 / RAD_PER_DEG);
    }
    if let Some(v) = t.accel_scale_nonlinearity_ppm_per_g {
        m.accel.scale_nonlinearity = Vector3::repeat(v * 1e-6 / G0_M_S2);
    }
    if let Some(v) = t.gyro_temp_scale_ppm_per_k {
        m.gyro.temp_scale_per_k = Vector3::repeat(v * 1e-6);
    }
    if let Some(v) = t.accel_temp_scale_ppm_per_k {
        m.accel.temp_scale_per_k = Vector3::repeat(v * 1e-6);
    }
    if let Some(v) = t.temp_amplitude_k {
        m.temperature.amplitude_k = v;
    }
    m.temperature.period_s =
        at.positive("temp_period_s", t.temp_period_s, m.temperature.period_s)?;
    if let Some(v) = t.gyro_rate_random_walk_deg_hr_per_sqrt_hr {
        m.gyro.rate_random_walk = Vector3::repeat(
            at.non_negative("gyro_rate_random_walk_deg_hr_per_sqrt_hr", Some(v))? * deg_h
                / SQRT_S_PER_SQRT_HOUR,
        );
    }
    if let Some(s) = t.gyro_scale_factor_ppm {
        m.gyro.scale_factor = Vector3::from(s) * 1e-6;
    }
    if let Some(s) = t.accel_scale_factor_ppm {
        m.accel.scale_factor = Vector3::from(s) * 1e-6;
    }
    // A fixed, asymmetric cross-coupling pattern of the given size (deterministic).
    let pattern = Matrix3::new(0.0, 1.0, -0.5, -0.7, 0.0, 0.9, 0.4, -1.0, 0.0);
    if let Some(v) = t.gyro_misalignment_mrad {
        m.gyro.misalignment = pattern * (v * 1e-3);
    }
    if let Some(v) = t.accel_misalignment_mrad {
        m.accel.misalignment = pattern * (v * 1e-3);
    }
    if let Some(v) = t.gyro_g_sensitivity_deg_hr_per_g {
        m.g_sensitivity = Matrix3::identity() * (v * deg_h / G0_M_S2);
    }
    if let Some(v) = t.gyro_range_deg_s {
        m.gyro.range = at.positive("gyro_range_deg_s", Some(v), 0.0)? * RAD_PER_DEG;
    }
    if let Some(v) = t.accel_range_g {
        m.accel.range = at.positive("accel_range_g", Some(v), 0.0)? * G0_M_S2;
    }
    if let Some(v) = t.gyro_quantization_deg_s {
        m.gyro.quantization = at.non_negative("gyro_quantization_deg_s", Some(v))? * RAD_PER_DEG;
    }
    if let Some(v) = t.accel_quantization_mg {
        m.accel.quantization = at.non_negative("accel_quantization_mg", Some(v))? * mg;
    }
    if let Some(v) = t.bandwidth_hz {
        m.bandwidth_hz = at.positive("bandwidth_hz", Some(v), 0.0)?;
    }
    if let Some(v) = t.gyro_temp_bias_deg_hr_per_k {
        m.gyro.temp_bias_per_k = Vector3::repeat(v * deg_h);
    }
    if let Some(v) = t.accel_temp_bias_mg_per_k {
        m.accel.temp_bias_per_k = Vector3::repeat(v * mg);
    }
    if let Some(v) = t.temp_start_c {
        m.temperature.start_c = v;
    }
    if let Some(v) = t.temp_end_c {
        m.temperature.end_c = v;
    }
    m.temperature.tau_s = at.positive("temp_tau_s", t.temp_tau_s, m.temperature.tau_s)?;
    if let Some([r, p, y]) = t.mounting_rpy_deg {
        let e = Euler321::from_deg(y, p, r).map_err(|e| at.bad("mounting_rpy_deg", e))?;
        // Sensor axes rotated by (r, p, y) from the body: v_s = C_sb v_b = q_bs⁻¹ v_b.
        m.q_sb = e.to_quat().inverse();
    }
    m.validate().map_err(|e| at.bad("imu", e))?;
    Ok(m)
}

fn gnss_config(
    t: &GnssToml,
    at: &Located,
    rate_override: Option<f64>,
) -> anyhow::Result<GnssConfig> {
    let mut c = GnssConfig {
        rate_hz: at.positive("rate_hz", rate_override.or(t.rate_hz), 10.0)?,
        latency_s: at.non_negative("latency_s", t.latency_s)?,
        ..GnssConfig::default()
    };
    if let Some(n) = t.satellites {
        c.satellites = n;
    }
    if let Some(m) = t.elevation_mask_deg {
        c.elevation_mask_rad = m.to_radians();
    }
    if let Some(v) = t.velocity_sigma_m_s {
        c.velocity_sigma_m_s = at.non_negative("velocity_sigma_m_s", Some(v))?;
    }
    if let Some(s) = t.error_scale {
        let s = at.non_negative("error_scale", Some(s))?;
        for term in &mut c.terms {
            term.sigma_m *= s;
        }
    }
    let windows = |key: &str, w: &Option<Vec<[f64; 2]>>| -> anyhow::Result<Vec<(f64, f64)>> {
        w.iter()
            .flatten()
            .map(|&[a, b]| {
                if a.is_finite() && b.is_finite() && b >= a && a >= 0.0 {
                    Ok((a, b))
                } else {
                    Err(at.bad(
                        key,
                        format!("window [{a}, {b}] s is invalid: expected 0 ≤ start ≤ end"),
                    ))
                }
            })
            .collect()
    };
    c.outages = windows("outages_s", &t.outages_s)?;
    c.jamming = windows("jamming_s", &t.jamming_s)?;
    if let Some(rate) = t.multipath_bursts_per_s {
        c.bursts = Some(MultipathBursts {
            rate_per_s: at.non_negative("multipath_bursts_per_s", Some(rate))?,
            duration_s: at.positive(
                "multipath_burst_duration_s",
                t.multipath_burst_duration_s,
                5.0,
            )?,
            scale_m: at.positive("multipath_burst_scale_m", t.multipath_burst_scale_m, 5.0)?,
        });
    }
    for z in t.zone.iter().flatten() {
        let center =
            Lla::from_degrees(z.lat_deg, z.lon_deg, 0.0).map_err(|e| at.bad("lat_deg", e))?;
        let radius_m = at.positive("radius_m", Some(z.radius_m), 0.0)?;
        let street = z.street_azimuth_deg.map(|az| {
            (
                az.to_radians(),
                z.street_half_width_deg.unwrap_or(10.0).to_radians(),
                z.street_mask_deg.unwrap_or(15.0).to_radians(),
            )
        });
        c.zones.push(SkyZone {
            center,
            radius_m,
            mask_rad: z.mask_deg.to_radians(),
            street,
        });
    }
    for s in t.spoofing.iter().flatten() {
        if !s.start_s.is_finite() || !s.end_s.is_finite() || s.end_s < s.start_s {
            return Err(at.bad(
                "end_s",
                format!(
                    "spoofing ends at {} s before it starts at {} s",
                    s.end_s, s.start_s
                ),
            ));
        }
        c.spoofing.push(Spoofing {
            start_s: s.start_s,
            end_s: s.end_s,
            drift_m_s: s.drift_m_s,
            azimuth_rad: s.azimuth_deg.to_radians(),
        });
    }
    Ok(c)
}

/// Reads a recorded truth CSV (`t_s, lat_deg, lon_deg, alt_m, roll_deg, pitch_deg, yaw_deg`,
/// e.g. a `truth.csv` written by this command; other columns are ignored).
fn recorded_profile(path: &Path) -> anyhow::Result<RecordedProfile> {
    let mut reader = SensorCsvReader::open(path)?;
    let names = [
        "lat_deg",
        "lon_deg",
        "alt_m",
        "roll_deg",
        "pitch_deg",
        "yaw_deg",
    ];
    let idx: Vec<usize> = names
        .iter()
        .map(|n| {
            reader.schema().extra_index(n).ok_or_else(|| {
                anyhow!(
                    "{}: missing column `{n}` (expected t_s, {})",
                    path.display(),
                    names.join(", ")
                )
            })
        })
        .collect::<anyhow::Result<_>>()?;
    let mut sample = SensorSample::default();
    let mut samples = Vec::new();
    while reader.read_sample(&mut sample)? {
        let x: Vec<f64> = idx.iter().map(|&i| sample.extras[i]).collect();
        let line = reader.line_number();
        let lla = Lla::from_degrees(x[0], x[1], x[2])
            .map_err(|e| anyhow!("{}:{line}: {e}", path.display()))?;
        let att = Euler321::from_deg(x[5], x[4], x[3])
            .map_err(|e| anyhow!("{}:{line}: {e}", path.display()))?;
        samples.push(RecordedSample {
            t_s: sample.t_s,
            lla,
            q_nb: att.to_quat(),
        });
    }
    RecordedProfile::new(&samples).map_err(|e| anyhow!("{}: {e}", path.display()))
}

fn motion_def_profile(
    md_path: &Path,
    traj: &TrajectoryToml,
    imu_rate_hz: f64,
    at: &Located,
) -> anyhow::Result<MotionDefProfile> {
    let md_text = std::fs::read_to_string(md_path)
        .with_context(|| format!("reading {}", md_path.display()))?;
    let def = parse_motion_def(&md_text).map_err(|e| anyhow!("{}: {e}", md_path.display()))?;
    let deg = |key: &str, v: Option<f64>, default_rad: f64| -> anyhow::Result<f64> {
        Ok(at.positive(key, v, default_rad.to_degrees())?.to_radians())
    };
    let mobility = Mobility {
        max_accel_m_s2: at.positive("max_accel_m_s2", traj.max_accel_m_s2, 1.0)?,
        max_angular_accel_rad_s2: deg(
            "max_angular_accel_deg_s2",
            traj.max_angular_accel_deg_s2,
            0.5,
        )?,
        max_angular_rate_rad_s: deg("max_angular_rate_deg_s", traj.max_angular_rate_deg_s, 2.0)?,
    };
    let step_rate = at.positive("step_rate_hz", traj.step_rate_hz, imu_rate_hz)?;
    MotionDefProfile::new(&def, step_rate, mobility)
        .map_err(|e| anyhow!("{}: {e}", md_path.display()))
}

fn mag_config(t: &MagToml, at: &Located) -> anyhow::Result<(MagConfig, f64)> {
    let model = match t.model.as_deref() {
        None => MagneticModel::Wmm2025,
        Some(name) => MagneticModel::ALL
            .into_iter()
            .find(|m| {
                m.name()
                    .replace('-', "")
                    .eq_ignore_ascii_case(&name.replace('-', ""))
            })
            .ok_or_else(|| {
                at.bad(
                    "model",
                    format!(
                        "unknown model `{name}`: expected WMM2025, WMM2020, WMMHR2025 or IGRF14"
                    ),
                )
            })?,
    };
    let mut c = MagConfig {
        model,
        decimal_year: t.decimal_year.unwrap_or(2026.0),
        noise_ut: at.non_negative("noise_ut", t.noise_ut)?,
        ..MagConfig::default()
    };
    if let Some(h) = t.hard_iron_ut {
        c.hard_iron_ut = nalgebra::Vector3::from(h);
    }
    if let Some(m) = t.soft_iron {
        c.soft_iron = nalgebra::Matrix3::from_fn(|i, j| m[i][j]);
    }
    for p in t.passing.iter().flatten() {
        c.disturbances.push(Disturbance::Passing {
            t_peak_s: p.t_peak_s,
            width_s: at.positive("width_s", Some(p.width_s), 0.0)?,
            peak_ned_ut: nalgebra::Vector3::from(p.peak_ned_ut),
        });
    }
    for m in t.motor.iter().flatten() {
        c.disturbances.push(Disturbance::Motor {
            start_s: m.start_s,
            end_s: m.end_s,
            field_b_ut: nalgebra::Vector3::from(m.field_b_ut),
            period_s: m.period_s,
        });
    }
    Ok((c, at.positive("rate_hz", t.rate_hz, 50.0)?))
}

fn aiding_config(t: &AidingToml, at: &Located) -> anyhow::Result<(AidingConfig, f64)> {
    use sextant::sim::aiding::{
        AirspeedConfig, BaroConfig, DvlConfig, GaussMarkov, OdometerConfig,
    };
    let mut c = AidingConfig::default();
    if t.odometer_noise_m_s.is_some()
        || t.odometer_scale_factor_ppm.is_some()
        || t.odometer_slip.is_some()
    {
        c.odometer = Some(OdometerConfig {
            scale_factor: t.odometer_scale_factor_ppm.unwrap_or(0.0) * 1e-6,
            noise_m_s: at.non_negative("odometer_noise_m_s", t.odometer_noise_m_s)?,
            slip: t
                .odometer_slip
                .iter()
                .flatten()
                .map(|&[a, b, s]| (a, b, s))
                .collect(),
        });
    }
    if t.airspeed_noise_m_s.is_some() || t.airspeed_wind_ned_m_s.is_some() {
        c.airspeed = Some(AirspeedConfig {
            wind_ned_m_s: nalgebra::Vector3::from(t.airspeed_wind_ned_m_s.unwrap_or_default()),
            gust: GaussMarkov {
                sigma: at.non_negative("airspeed_gust_sigma_m_s", t.airspeed_gust_sigma_m_s)?,
                tau_s: at.positive("airspeed_gust_tau_s", t.airspeed_gust_tau_s, 10.0)?,
            },
            scale_factor: 0.0,
            noise_m_s: at.non_negative("airspeed_noise_m_s", t.airspeed_noise_m_s)?,
        });
    }
    if t.dvl_noise_m_s.is_some() || t.dvl_scale_factor_ppm.is_some() {
        c.dvl = Some(DvlConfig {
            scale_factor: t.dvl_scale_factor_ppm.unwrap_or(0.0) * 1e-6,
            noise_m_s: at.non_negative("dvl_noise_m_s", t.dvl_noise_m_s)?,
        });
    }
    if t.baro_noise_m.is_some() || t.baro_bias_sigma_m.is_some() {
        c.baro = Some(BaroConfig {
            bias: GaussMarkov {
                sigma: at.non_negative("baro_bias_sigma_m", t.baro_bias_sigma_m)?,
                tau_s: at.positive("baro_bias_tau_s", t.baro_bias_tau_s, 600.0)?,
            },
            noise_m: at.non_negative("baro_noise_m", t.baro_noise_m)?,
        });
    }
    Ok((c, at.positive("rate_hz", t.rate_hz, 10.0)?))
}

/// The built-in navigation file: GPS broadcast ephemerides of 2005-04-02 (toe from 2005-04-01
/// 23:59:44 to 2005-04-03 00:00 GPST; GSI station 0759, RTKLIB test data, BSD-2;
/// examples/data/07590920.05n).
const DEFAULT_NAV: &str = include_str!("../../../../examples/data/07590920.05n");

fn gnss_raw_plan(t: &GnssRawToml, scenario_dir: &Path, at: &Located) -> anyhow::Result<RawPlan> {
    let nav = match &t.nav {
        Some(p) => {
            let p = scenario_dir.join(p);
            sextant_io::rinex::read_nav(&p)
                .map_err(|e| at.bad("nav", format!("{}: {e}", p.display())))?
        }
        None => sextant_io::rinex::read_nav_from(
            std::io::Cursor::new(DEFAULT_NAV.as_bytes()),
            "built-in 07590920.05n",
        )?,
    };
    let mut eph = EphemerisStore::new();
    nav.ephemerides.iter().for_each(|e| eph.insert(*e));
    let Some((first_toe, _)) = eph.toe_span() else {
        return Err(at.bad("nav", "the file holds no GPS/Galileo ephemeris"));
    };
    let dflt = RawConfig::default();
    let constellations = match &t.constellations {
        None => dflt.constellations.clone(),
        Some(list) => list
            .iter()
            .map(|name| match name.to_ascii_lowercase().as_str() {
                "gps" | "g" => Ok(Constellation::Gps),
                "galileo" | "e" => Ok(Constellation::Galileo),
                _ => Err(at.bad(
                    "constellations",
                    format!("`{name}`: expected \"GPS\" or \"Galileo\""),
                )),
            })
            .collect::<anyhow::Result<Vec<_>>>()?,
    };
    let ionosphere = t.ionosphere.unwrap_or(true);
    let klobuchar = match (ionosphere, nav.klobuchar) {
        (false, _) => None,
        (true, Some(k)) if k.is_set() => Some(k),
        (true, _) => {
            return Err(at.bad(
                "ionosphere",
                "the navigation file has no Klobuchar coefficients (ION ALPHA/BETA); \
                 set ionosphere = false or use a file with them",
            ))
        }
    };
    let nn = |key: &str, v: Option<f64>, d: f64| at.non_negative(key, Some(v.unwrap_or(d)));
    // Allan power-law coefficients → random-walk intensities (Brown & Hwang §9.3):
    // q₁ = h₀/2, q₂ = 2π²·h₋₂.
    let h0 = nn("clock_h0_s", t.clock_h0_s, 2.0 * dflt.clock.q_bias_s2_per_s)?;
    let hm2 = nn(
        "clock_h_minus2_per_s",
        t.clock_h_minus2_per_s,
        dflt.clock.q_drift_s2_per_s3 / (2.0 * std::f64::consts::PI * std::f64::consts::PI),
    )?;
    let finite = |key: &str, v: Option<f64>, d: f64| {
        let v = v.unwrap_or(d);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(at.bad(key, format!("{v}: expected a finite value")))
        }
    };
    let config = RawConfig {
        constellations,
        bands: t.bands.clone().unwrap_or(dflt.bands.clone()),
        elevation_mask_rad: nn(
            "elevation_mask_deg",
            t.elevation_mask_deg,
            dflt.elevation_mask_rad.to_degrees(),
        )?
        .to_radians(),
        clock: ClockConfig {
            bias_s: finite("clock_bias_s", t.clock_bias_s, dflt.clock.bias_s)?,
            drift_s_s: finite("clock_drift_s_s", t.clock_drift_s_s, dflt.clock.drift_s_s)?,
            q_bias_s2_per_s: h0 / 2.0,
            q_drift_s2_per_s3: 2.0 * std::f64::consts::PI * std::f64::consts::PI * hm2,
        },
        klobuchar,
        troposphere: t.troposphere.unwrap_or(true),
        code_sigma_m: nn("code_sigma_m", t.code_sigma_m, dflt.code_sigma_m)?,
        phase_sigma_m: nn("phase_sigma_m", t.phase_sigma_m, dflt.phase_sigma_m)?,
        doppler_sigma_hz: nn(
            "doppler_sigma_hz",
            t.doppler_sigma_hz,
            dflt.doppler_sigma_hz,
        )?,
        multipath_sigma_m: nn(
            "multipath_sigma_m",
            t.multipath_sigma_m,
            dflt.multipath_sigma_m,
        )?,
        multipath_tau_s: nn("multipath_tau_s", t.multipath_tau_s, dflt.multipath_tau_s)?,
        phase_multipath_ratio: nn(
            "phase_multipath_ratio",
            t.phase_multipath_ratio,
            dflt.phase_multipath_ratio,
        )?,
        cn0_zenith_dbhz: finite("cn0_zenith_dbhz", t.cn0_zenith_dbhz, dflt.cn0_zenith_dbhz)?,
        cn0_horizon_dbhz: finite(
            "cn0_horizon_dbhz",
            t.cn0_horizon_dbhz,
            dflt.cn0_horizon_dbhz,
        )?,
    };
    let start =
        match (t.start_gps_week, t.start_gps_sow) {
            (None, None) => first_toe,
            (Some(w), Some(s)) => {
                GpsTime::new(w, s).map_err(|e| at.bad("start_gps_sow", e.to_string()))?
            }
            _ => return Err(at.bad(
                "start_gps_week",
                "give both start_gps_week and start_gps_sow, or neither (start at the first toe)",
            )),
        };
    // Validate the parameters now rather than in every run.
    RawGnssSimulator::new(&eph, config.clone(), 0).map_err(|e| match &e {
        sextant::sim::SimError::InvalidField { field, .. } if *field == "bands" => {
            at.bad("bands", e)
        }
        _ => at.bad("nav", e),
    })?;
    Ok(RawPlan {
        eph,
        config,
        rate_hz: at.positive("rate_hz", t.rate_hz, 1.0)?,
        start,
    })
}

fn plan(args: &Args) -> anyhow::Result<Plan> {
    let (scenario, text, path) = match &args.scenario {
        Some(p) => {
            let text =
                std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            let s: Scenario = toml::from_str(&text).map_err(|e| anyhow!("{}: {e}", p.display()))?;
            (s, text, p.clone())
        }
        None => (
            Scenario::default(),
            String::new(),
            PathBuf::from("<command line>"),
        ),
    };
    let at = Located {
        path: &path,
        text: &text,
        section: None,
    };
    let at_imu = at.in_section("imu");
    let traj = scenario.trajectory.unwrap_or_default();
    let imu_t = scenario.imu.unwrap_or_default();
    let imu_rate_hz = at_imu.positive("rate_hz", args.imu_rate_hz.or(imu_t.rate_hz), 200.0)?;
    let md_path = match (&args.motion_def, &traj.motion_def) {
        (Some(p), _) => Some(p.clone()),
        (None, Some(p)) => Some(path.parent().unwrap_or(Path::new(".")).join(p)),
        (None, None) => None,
    };
    let recorded = traj
        .recorded
        .as_ref()
        .map(|p| path.parent().unwrap_or(Path::new(".")).join(p));
    let profile: Box<dyn MotionProfile + Sync> = match (md_path, &scenario.segment) {
        (Some(md), _) => Box::new(motion_def_profile(&md, &traj, imu_rate_hz, &at.in_section("trajectory"))?),
        (None, _) if recorded.is_some() => Box::new(recorded_profile(recorded.as_deref().unwrap_or(Path::new("")))?),
        (None, Some(segs)) => Box::new(segment_profile(
            &traj,
            &scenario.limits.unwrap_or_default(),
            segs,
            &at,
        )?),
        (None, None) => bail!(
            "no trajectory: give --motion-def FILE, [trajectory] motion_def = \"FILE\", or [[segment]] tables"
        ),
    };
    let grade = args
        .imu_grade
        .clone()
        .or(imu_t.grade.clone())
        .unwrap_or_else(|| "industrial".into());
    let imu = imu_model(&grade, &imu_t, &at_imu)?;
    let increments = match imu_t.output.as_deref() {
        None | Some("rates") => false,
        Some("increments") => true,
        Some(o) => {
            return Err(at_imu.bad(
                "output",
                format!("`{o}`: expected \"rates\" or \"increments\""),
            ))
        }
    };
    let gnss_t = scenario.gnss.unwrap_or_default();
    let gnss = if gnss_t.enabled.unwrap_or(true) {
        Some(gnss_config(
            &gnss_t,
            &at.in_section("gnss"),
            args.gnss_rate_hz,
        )?)
    } else {
        None
    };
    let mag = scenario
        .magnetometer
        .as_ref()
        .map(|m| mag_config(m, &at.in_section("magnetometer")))
        .transpose()?;
    let dual = match &scenario.dual_antenna {
        None => None,
        Some(d) => {
            let at = at.in_section("dual_antenna");
            let dflt = DualAntennaConfig::default();
            Some(DualAntennaConfig {
                baseline_b_m: d
                    .baseline_m
                    .map(nalgebra::Vector3::from)
                    .unwrap_or(dflt.baseline_b_m),
                relative_position_error_m: d
                    .relative_position_error_m
                    .map_or(Ok(dflt.relative_position_error_m), |v| {
                        at.non_negative("relative_position_error_m", Some(v))
                    })?,
                rate_hz: at.positive("rate_hz", d.rate_hz, dflt.rate_hz)?,
                min_common_satellites: d
                    .min_common_satellites
                    .unwrap_or(dflt.min_common_satellites),
            })
        }
    };
    let aiding = scenario
        .aiding
        .as_ref()
        .map(|a| aiding_config(a, &at.in_section("aiding")))
        .transpose()?;
    let gnss_raw = match &scenario.gnss_raw {
        Some(t) if t.enabled.unwrap_or(true) => Some(gnss_raw_plan(
            t,
            path.parent().unwrap_or(Path::new(".")),
            &at.in_section("gnss_raw"),
        )?),
        _ => None,
    };
    Ok(Plan {
        gnss_raw,
        profile,
        mag,
        dual,
        aiding,
        imu_rate_hz,
        increments,
        imu,
        lever_arm_b: imu_t
            .lever_arm_m
            .map(nalgebra::Vector3::from)
            .unwrap_or_default(),
        gnss,
        seed: args.seed.or(scenario.seed).unwrap_or(1),
    })
}

fn truth_row(s: &sextant::sim::truth::TruthState) -> [f64; 10] {
    let e = Euler321::from_quat(&s.q_nb);
    [
        s.t_s,
        s.lla.lat_deg(),
        s.lla.lon_deg(),
        s.lla.alt_m(),
        s.v_ned.x,
        s.v_ned.y,
        s.v_ned.z,
        e.roll_rad().to_degrees(),
        e.pitch_rad().to_degrees(),
        e.yaw_rad().to_degrees(),
    ]
}

const GNSS_COLUMNS: [&str; 19] = [
    "t_s",
    "t_report_s",
    "fix",
    "lat_deg",
    "lon_deg",
    "alt_m",
    "vn_m_s",
    "ve_m_s",
    "vd_m_s",
    "sigma_n_m",
    "sigma_e_m",
    "sigma_d_m",
    "sigma_vn_m_s",
    "sigma_ve_m_s",
    "sigma_vd_m_s",
    "num_sats",
    "hdop",
    "vdop",
    "truth_spoofed",
];
/// `gnss_raw.csv` columns (docs/simulate.md); `sat` (index 3) is text.
const RAW_COLUMNS: [&str; 25] = [
    "t_gps_week",
    "t_gps_s",
    "t_s",
    "sat",
    "band",
    "frequency_hz",
    "pseudorange_m",
    "carrier_cycles",
    "doppler_hz",
    "cn0_dbhz",
    "elevation_deg",
    "azimuth_deg",
    "loss_of_lock",
    "truth_t_gps_s",
    "truth_range_m",
    "truth_range_rate_m_s",
    "truth_clock_bias_s",
    "truth_clock_drift_s_s",
    "truth_sat_clock_s",
    "truth_sat_clock_drift_s_s",
    "truth_group_delay_m",
    "truth_iono_m",
    "truth_tropo_m",
    "truth_multipath_m",
    "truth_ambiguity_cycles",
];

/// The raw-measurement generator of a run and its CSV writer.
struct RawOutput<'a> {
    sim: RawGnssSimulator<'a>,
    period: u64,
    start: GpsTime,
    csv: NumericCsvWriter<std::io::BufWriter<std::fs::File>>,
}

impl<'a> RawOutput<'a> {
    fn new(plan: &'a Plan, seed: u64, dir: &Path) -> anyhow::Result<Option<Self>> {
        let Some(r) = &plan.gnss_raw else {
            return Ok(None);
        };
        Ok(Some(Self {
            sim: RawGnssSimulator::new(&r.eph, r.config.clone(), seed)?,
            period: period(plan.imu_rate_hz, r.rate_hz),
            start: r.start,
            csv: NumericCsvWriter::create(dir.join("gnss_raw.csv"), &RAW_COLUMNS)?,
        }))
    }

    fn write(&mut self, k: u64, s: &sextant::sim::truth::TruthState) -> anyhow::Result<()> {
        if k % self.period != 0 {
            return Ok(());
        }
        let t = self.start.add_seconds(s.t_s);
        let v_ecef = sextant::earth::c_ne(&s.lla).transpose() * s.v_ned;
        let e = self
            .sim
            .epoch(&t, &s.lla.to_ecef(), &v_ecef)
            .with_context(|| format!("[gnss_raw] at scenario time {} s", s.t_s))?;
        for o in &e.observations {
            let name = o.sat.to_string();
            self.csv.write_row_with_text(
                &[
                    f64::from(e.t_rx.week()),
                    e.t_rx.sow(),
                    s.t_s,
                    f64::from(o.band),
                    o.frequency_hz,
                    o.pseudorange_m,
                    o.carrier_cycles,
                    o.doppler_hz,
                    o.cn0_dbhz,
                    o.elevation_rad.to_degrees(),
                    o.azimuth_rad.to_degrees(),
                    f64::from(u8::from(o.loss_of_lock)),
                    t.sow(),
                    o.truth_range_m,
                    o.truth_range_rate_m_s,
                    e.truth_clock_bias_s,
                    e.truth_clock_drift_s_s,
                    o.truth_sat_clock_s,
                    o.truth_sat_clock_drift_s_s,
                    o.truth_group_delay_m,
                    o.truth_iono_m,
                    o.truth_tropo_m,
                    o.truth_multipath_m,
                    o.truth_ambiguity_cycles,
                ],
                &[(3, &name)],
            )?;
        }
        Ok(())
    }
}

const INCREMENT_COLUMNS: [&str; 7] = [
    "t_s",
    "dtheta_x_rad",
    "dtheta_y_rad",
    "dtheta_z_rad",
    "dv_x_m_s",
    "dv_y_m_s",
    "dv_z_m_s",
];

fn period(imu_rate_hz: f64, rate_hz: f64) -> u64 {
    (imu_rate_hz / rate_hz).round().max(1.0) as u64
}

/// The optional sensors of a run and their CSV writers.
struct Extras {
    mag: Option<(
        Magnetometer,
        u64,
        SensorCsvWriter<std::io::BufWriter<std::fs::File>>,
        SensorSample,
    )>,
    dual: Option<(
        DualAntenna,
        u64,
        NumericCsvWriter<std::io::BufWriter<std::fs::File>>,
    )>,
    aiding: Option<(
        AidingSensors,
        u64,
        NumericCsvWriter<std::io::BufWriter<std::fs::File>>,
    )>,
}

impl Extras {
    fn new(plan: &Plan, seed: u64, dir: &Path) -> anyhow::Result<Self> {
        let mag = match &plan.mag {
            None => None,
            Some((c, rate)) => {
                let layout = SensorLayout {
                    mag: Some(MagUnit::MicroTesla),
                    extras: vec!["truth_disturbed".into()],
                    ..SensorLayout::default()
                };
                let sample = SensorSample {
                    extras: vec![0.0],
                    ..SensorSample::default()
                };
                Some((
                    Magnetometer::new(c.clone(), seed)?,
                    period(plan.imu_rate_hz, *rate),
                    SensorCsvWriter::create(dir.join("mag.csv"), layout)?,
                    sample,
                ))
            }
        };
        let dual = match &plan.dual {
            None => None,
            Some(c) => Some((
                DualAntenna::new(*c, seed)?,
                period(plan.imu_rate_hz, c.rate_hz),
                NumericCsvWriter::create(
                    dir.join("dual_antenna.csv"),
                    &[
                        "t_s",
                        "valid",
                        "heading_deg",
                        "pitch_deg",
                        "sigma_heading_deg",
                        "sigma_pitch_deg",
                    ],
                )?,
            )),
        };
        let aiding = match &plan.aiding {
            None => None,
            Some((c, rate)) => Some((
                AidingSensors::new(c.clone(), seed)?,
                period(plan.imu_rate_hz, *rate),
                NumericCsvWriter::create(
                    dir.join("aiding.csv"),
                    &[
                        "t_s",
                        "odometer_m_s",
                        "airspeed_m_s",
                        "dvl_x_m_s",
                        "dvl_y_m_s",
                        "dvl_z_m_s",
                        "baro_alt_m",
                    ],
                )?,
            )),
        };
        Ok(Self { mag, dual, aiding })
    }

    fn write(
        &mut self,
        k: u64,
        s: &sextant::sim::truth::TruthState,
        gnss: Option<&GnssReceiver>,
    ) -> anyhow::Result<()> {
        if let Some((m, p, w, sample)) = self.mag.as_mut() {
            if k % *p == 0 {
                let r = m.measure(s.t_s, &s.lla, &s.q_nb)?;
                sample.t_s = s.t_s;
                sample.mag_ut = Some(r.m_b_ut);
                sample.extras[0] = f64::from(u8::from(r.disturbed));
                w.write_sample(sample)?;
            }
        }
        if let Some((d, p, w)) = self.dual.as_mut() {
            if k % *p == 0 {
                let common = gnss.map_or(usize::MAX, |g| g.visible(&s.lla, s.t_s).len());
                let f = d.measure(&s.q_nb, common);
                w.write_row(&[
                    s.t_s,
                    f64::from(u8::from(f.valid)),
                    f.heading_rad.to_degrees(),
                    f.pitch_rad.to_degrees(),
                    f.sigma_heading_rad.to_degrees(),
                    f.sigma_pitch_rad.to_degrees(),
                ])?;
            }
        }
        if let Some((a, p, w)) = self.aiding.as_mut() {
            if k % *p == 0 {
                let m = a.measure(s.t_s, &s.v_ned, &s.q_nb, s.lla.alt_m());
                w.write_row(&[
                    s.t_s,
                    m.odometer_m_s,
                    m.airspeed_m_s,
                    m.dvl_b_m_s.x,
                    m.dvl_b_m_s.y,
                    m.dvl_b_m_s.z,
                    m.baro_alt_m,
                ])?;
            }
        }
        Ok(())
    }

    fn flush(&mut self) -> anyhow::Result<()> {
        if let Some((_, _, w, _)) = self.mag.as_mut() {
            w.flush()?;
        }
        if let Some((_, _, w)) = self.dual.as_mut() {
            w.flush()?;
        }
        if let Some((_, _, w)) = self.aiding.as_mut() {
            w.flush()?;
        }
        Ok(())
    }
}

/// Output intervals between progress-bar updates.
const PROGRESS_CHUNK: u64 = 1000;

/// Runs one simulation into `dir`; `tick` is called every output interval.
fn run_one(plan: &Plan, seed: u64, dir: &Path, tick: &(dyn Fn(u64) + Sync)) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let config = TruthConfig {
        lever_arm_b: plan.lever_arm_b,
        ..TruthConfig::at_rate(plan.imu_rate_hz)
    };
    let mut truth = TruthGenerator::new(plan.profile.as_ref(), config)?;
    let mut imu = ImuSimulator::new(plan.imu, plan.imu_rate_hz, seed)?;
    // With [gnss_raw], the PVT receiver sees the same real satellites.
    let mut gnss = plan
        .gnss
        .clone()
        .map(|c| GnssReceiver::new(c, seed))
        .transpose()?
        .map(|g| match &plan.gnss_raw {
            Some(r) => g.with_sky(EphemerisSky {
                eph: r.eph.clone(),
                start: r.start,
                constellations: r.config.constellations.clone(),
            }),
            None => g,
        });
    // The truth file has the navigation schema of `sextant ins` (its first ten columns).
    let mut truth_csv = NumericCsvWriter::create(
        dir.join("truth.csv"),
        &crate::cmd::ins::output::COLUMNS[..10],
    )?;
    let mut imu_rates = if plan.increments {
        None
    } else {
        let layout = SensorLayout {
            gyr: Some(GyroUnit::RadPerS),
            acc: Some(AccelUnit::MPerS2),
            mag: None,
            extras: vec!["temp_c".into()],
        };
        Some(SensorCsvWriter::create(dir.join("imu.csv"), layout)?)
    };
    let mut imu_incr = if plan.increments {
        Some(NumericCsvWriter::create(
            dir.join("imu.csv"),
            &INCREMENT_COLUMNS,
        )?)
    } else {
        None
    };
    let mut gnss_csv = match gnss {
        Some(_) => Some(NumericCsvWriter::create(
            dir.join("gnss.csv"),
            &GNSS_COLUMNS,
        )?),
        None => None,
    };
    let gnss_period = gnss
        .as_ref()
        .map(|g| (plan.imu_rate_hz / g.config().rate_hz).round().max(1.0) as u64);
    let mut write_gnss = |k: u64,
                          s: &sextant::sim::truth::TruthState,
                          gnss: &mut Option<GnssReceiver>|
     -> anyhow::Result<()> {
        if let (Some(g), Some(w), Some(p)) = (gnss.as_mut(), gnss_csv.as_mut(), gnss_period) {
            if k % p == 0 {
                let f = g.fix(s.t_s, &s.lla, &s.v_ned);
                w.write_row(&[
                    f.t_s,
                    f.t_report_s,
                    f64::from(u8::from(f.valid)),
                    f.lat_rad.to_degrees(),
                    f.lon_rad.to_degrees(),
                    f.alt_m,
                    f.v_ned.x,
                    f.v_ned.y,
                    f.v_ned.z,
                    f.sigma_ned_m.x,
                    f.sigma_ned_m.y,
                    f.sigma_ned_m.z,
                    f.sigma_v_m_s.x,
                    f.sigma_v_m_s.y,
                    f.sigma_v_m_s.z,
                    f.satellites as f64,
                    f.hdop,
                    f.vdop,
                    f64::from(u8::from(f.spoofed)),
                ])?;
            }
        }
        Ok(())
    };
    let mut extras = Extras::new(plan, seed, dir)?;
    let mut raw = RawOutput::new(plan, seed, dir)?;
    if let Some(r) = raw.as_mut() {
        r.write(0, truth.current())?;
    }
    truth_csv.write_row(&truth_row(truth.current()))?;
    write_gnss(0, truth.current(), &mut gnss)?;
    extras.write(0, truth.current(), gnss.as_ref())?;
    let mut sample = SensorSample {
        extras: vec![0.0],
        ..Default::default()
    };
    let mut k = 0u64;
    while let Some(step) = truth.step()? {
        k += 1;
        let m = imu.measure(step.state.t_s, &step.delta_theta_b, &step.delta_v_b);
        if let Some(w) = imu_rates.as_mut() {
            sample.t_s = step.state.t_s;
            sample.gyr_rad_s = Some(m.gyro_rad_s);
            sample.acc_m_s2 = Some(m.accel_m_s2);
            sample.extras[0] = m.temperature_c;
            w.write_sample(&sample)?;
        }
        if let Some(w) = imu_incr.as_mut() {
            let (a, b) = (m.gyro_rad_s * step.dt_s, m.accel_m_s2 * step.dt_s);
            w.write_row(&[step.state.t_s, a.x, a.y, a.z, b.x, b.y, b.z])?;
        }
        truth_csv.write_row(&truth_row(&step.state))?;
        write_gnss(k, &step.state, &mut gnss)?;
        extras.write(k, &step.state, gnss.as_ref())?;
        if let Some(r) = raw.as_mut() {
            r.write(k, &step.state)?;
        }
        if k % PROGRESS_CHUNK == 0 {
            tick(PROGRESS_CHUNK);
        }
    }
    tick(k % PROGRESS_CHUNK);
    extras.flush()?;
    if let Some(mut r) = raw {
        r.csv.flush()?;
    }
    truth_csv.flush()?;
    if let Some(mut w) = imu_rates {
        w.flush()?;
    }
    if let Some(mut w) = imu_incr {
        w.flush()?;
    }
    if let Some(mut w) = gnss_csv {
        w.flush()?;
    }
    Ok(())
}

/// Runs `sextant simulate`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    if args.runs == 0 {
        bail!("--runs 0: expected at least 1 run");
    }
    let plan = plan(args)?;
    let steps = (plan.profile.duration_s() * plan.imu_rate_hz) as u64 * args.runs as u64;
    let bar = ProgressBar::new(steps);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {percent:>3}% {elapsed_precise} ETA {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let tick = |n: u64| bar.inc(n);
    if args.runs == 1 {
        run_one(&plan, plan.seed, &args.output, &tick)?;
    } else {
        (0..args.runs).into_par_iter().try_for_each(|k| {
            run_one(
                &plan,
                plan.seed.wrapping_add(k as u64),
                &args.output.join(format!("run_{k:03}")),
                &tick,
            )
        })?;
    }
    bar.finish_and_clear();
    eprintln!(
        "simulated {:.1} s × {} run(s): IMU {} Hz{} → {}",
        plan.profile.duration_s(),
        args.runs,
        plan.imu_rate_hz,
        plan.gnss
            .as_ref()
            .map(|g| format!(", GNSS {} Hz", g.rate_hz))
            .unwrap_or_default(),
        args.output.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_text(name: &str, toml_text: &str, out: &Path) -> anyhow::Result<()> {
        let dir = std::env::temp_dir().join(format!("sextant-sim-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir)?;
        let path = dir.join(name);
        std::fs::write(&path, toml_text)?;
        run(&Args {
            scenario: Some(path),
            motion_def: None,
            imu_grade: None,
            imu_rate_hz: Some(50.0),
            gnss_rate_hz: None,
            seed: None,
            runs: 1,
            output: out.to_path_buf(),
        })
    }

    const HEAD: &str = "[trajectory]\nstart_lat_deg = 47.0\nstart_lon_deg = 8.0\n\n";

    #[test]
    fn bad_input_names_line_and_field() {
        let out = std::env::temp_dir().join("sextant-sim-bad");
        let turn = format!("{HEAD}[[segment]]\ntype = \"accelerate\"\nspeed_m_s = 30.0\n\n[[segment]]\ntype = \"turn\"\nby_deg = 90.0\nradius_m = 20.0\n");
        let e = run_text("turn.toml", &turn, &out).unwrap_err().to_string();
        assert!(
            e.contains("turn.toml:12:") && e.contains("segment 2") && e.contains("radius_m"),
            "{e}"
        );
        let neg = format!("{HEAD}[[segment]]\ntype = \"hold\"\nduration_s = -5\n");
        let e = run_text("neg.toml", &neg, &out).unwrap_err().to_string();
        assert!(
            e.contains("neg.toml:7:") && e.contains("duration_s") && e.contains("negative"),
            "{e}"
        );
        let unknown = format!("{HEAD}[[segment]]\ntype = \"hold\"\nduraton_s = 5\n");
        let e = run_text("unknown.toml", &unknown, &out)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 5") && e.contains("unknown field `duraton_s`"),
            "{e}"
        );
        let both = format!("{HEAD}[[segment]]\ntype = \"accelerate\"\nspeed_m_s = 5.0\n[[segment]]\ntype = \"turn\"\nby_deg = 9.0\n");
        let e = run_text("both.toml", &both, &out).unwrap_err().to_string();
        assert!(
            e.contains("both.toml:8:") && e.contains("rate_deg_s"),
            "{e}"
        );
    }

    #[test]
    fn monte_carlo_run_k_uses_seed_plus_k() {
        let text = format!("seed = 10\n{HEAD}[gnss]\nrate_hz = 5.0\n\n[[segment]]\ntype = \"hold\"\nduration_s = 2.0\n");
        let dir = std::env::temp_dir().join(format!("sextant-sim-mc-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("mc.toml");
        std::fs::write(&path, text).unwrap();
        let args = |runs, seed, out: PathBuf| Args {
            scenario: Some(path.clone()),
            motion_def: None,
            imu_grade: None,
            imu_rate_hz: Some(50.0),
            gnss_rate_hz: None,
            seed,
            runs,
            output: out,
        };
        run(&args(3, None, dir.join("mc"))).unwrap();
        run(&args(1, Some(11), dir.join("single"))).unwrap();
        let read = |p: PathBuf| std::fs::read(p).unwrap();
        assert_eq!(
            read(dir.join("mc/run_001/imu.csv")),
            read(dir.join("single/imu.csv"))
        );
        assert_ne!(
            read(dir.join("mc/run_000/imu.csv")),
            read(dir.join("mc/run_001/imu.csv"))
        );
        assert_eq!(
            read(dir.join("mc/run_002/truth.csv")),
            read(dir.join("single/truth.csv"))
        );
    }

    #[test]
    fn output_is_deterministic_from_the_seed() {
        let text = format!("seed = 5\n{HEAD}[gnss]\nrate_hz = 5.0\n\n[[segment]]\ntype = \"accelerate\"\nspeed_m_s = 5.0\n\n[[segment]]\ntype = \"turn\"\nby_deg = 45.0\nrate_deg_s = 10.0\n");
        let base = std::env::temp_dir().join(format!("sextant-sim-det-{}", std::process::id()));
        let (a, b) = (base.join("a"), base.join("b"));
        run_text("det.toml", &text, &a).unwrap();
        run_text("det.toml", &text, &b).unwrap();
        for f in ["imu.csv", "gnss.csv", "truth.csv"] {
            let (x, y) = (
                std::fs::read(a.join(f)).unwrap(),
                std::fs::read(b.join(f)).unwrap(),
            );
            assert!(!x.is_empty());
            assert_eq!(x, y, "{f} differs between identical runs");
        }
        let header = std::fs::read_to_string(a.join("truth.csv")).unwrap();
        assert!(header.starts_with(
            "t_s,lat_deg,lon_deg,alt_m,vn_m_s,ve_m_s,vd_m_s,roll_deg,pitch_deg,yaw_deg\n"
        ));
    }

    /// Raw measurements from the built-in (real, 2005) GPS ephemeris with every error off but
    /// the receiver clock, the atmosphere on: SPP with the same models on the rows of
    /// `gnss_raw.csv` gives back the truth position of `truth.csv`.
    #[test]
    fn gnss_raw_csv_round_trips_through_spp() {
        use sextant::gnss::spp::{solve, IonoModel, Measurement, SignalKind, SppOptions};
        use sextant::gnss::SatId;
        let head = "[trajectory]\nstart_lat_deg = 35.1656\nstart_lon_deg = 139.6134\nstart_alt_m = 70.0\n\n[gnss]\nenabled = false\n\n";
        let raw = "[gnss_raw]\nstart_gps_week = 1316\nstart_gps_sow = 519000.0\nelevation_mask_deg = 5.0\nclock_h0_s = 0.0\nclock_h_minus2_per_s = 0.0\ncode_sigma_m = 0.0\nphase_sigma_m = 0.0\ndoppler_sigma_hz = 0.0\nmultipath_sigma_m = 0.0\n";
        let text = format!("{head}{raw}\n[[segment]]\ntype = \"hold\"\nduration_s = 1.0\n");
        let out = std::env::temp_dir().join(format!("sextant-sim-raw-{}", std::process::id()));
        run_text("raw.toml", &text, &out).unwrap();
        let csv = std::fs::read_to_string(out.join("gnss_raw.csv")).unwrap();
        let mut lines = csv.lines();
        let cols: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |name: &str| cols.iter().position(|c| *c == name).unwrap();
        let rows: Vec<Vec<&str>> = lines
            .map(|l| l.split(',').collect::<Vec<_>>())
            .filter(|r| r[col("t_s")] == "0.0")
            .collect();
        assert!(rows.len() >= 6, "{} satellites", rows.len());
        let num = |r: &Vec<&str>, name: &str| r[col(name)].parse::<f64>().unwrap();
        let meas: Vec<Measurement> = rows
            .iter()
            .map(|r| Measurement {
                sat: r[col("sat")].parse::<SatId>().unwrap(),
                pseudorange_m: num(r, "pseudorange_m"),
                signal: SignalKind::Single { band: 1 },
                frequency_hz: num(r, "frequency_hz"),
                doppler_hz: Some(num(r, "doppler_hz")),
                phase_cycles: None,
                loss_of_lock: false,
            })
            .collect();
        let t_rx = GpsTime::new(1316, num(&rows[0], "t_gps_s")).unwrap();
        let nav = sextant_io::rinex::read_nav_from(
            std::io::Cursor::new(DEFAULT_NAV.as_bytes()),
            "built-in",
        )
        .unwrap();
        let mut eph = EphemerisStore::new();
        nav.ephemerides.iter().for_each(|e| eph.insert(*e));
        let options = SppOptions {
            elevation_mask_rad: 0.0,
            iono: IonoModel::Klobuchar(nav.klobuchar.unwrap()),
            troposphere: true,
            raim: None,
            ..SppOptions::default()
        };
        let sol = solve(&t_rx, &meas, &eph, &options, None).unwrap();
        let truth = Lla::from_degrees(35.1656, 139.6134, 70.0)
            .unwrap()
            .to_ecef();
        let err = (sol.position.vector() - truth.vector()).norm();
        assert!(err < 1e-3, "position error {err} m");
        let clock = num(&rows[0], "truth_clock_bias_s") * sextant::gnss::SPEED_OF_LIGHT_M_S;
        assert!((sol.clock_bias_m - clock).abs() < 1e-3);

        // Outside the ephemeris validity: a clear error.
        let late = raw.replace("1316", "1317").replace("519000.0", "100000.0");
        let text = format!("{head}{late}\n[[segment]]\ntype = \"hold\"\nduration_s = 1.0\n");
        let e = format!("{:#}", run_text("late.toml", &text, &out).unwrap_err());
        assert!(e.contains("outside the validity"), "{e}");
    }
}
