//! The configuration of a GNSS/INS run (`ins.toml`): every [`InsParams`] field under its own
//! name (units in the name, angles in degrees) plus the run's own [`Settings`]; a missing key
//! keeps the default. Unknown keys are errors naming the key, so a typo cannot pass silently.
//! The keys and their defaults are listed in docs/ins.md.

use std::path::Path;

use anyhow::Context;
use serde::Deserialize;
use sextant::fusion::ins::{InsParams, MagnetometerUse};
use sextant::ins::Compensation;
use sextant::sensors::units::G0_M_S2;

use super::datasheet::{self, Datasheet};
use super::profile::Profile;
use crate::allan::{ImuNoiseSection, NoiseTable};
use crate::validate;

/// Where the output position refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum OutputPoint {
    /// The IMU (the filter's own reference point).
    #[default]
    Imu,
    /// The GNSS antenna: IMU + C_nb · lever arm.
    Antenna,
}

/// Where the smoother keeps its nodes between the passes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum SmootherStore {
    /// In memory.
    #[default]
    Memory,
    /// In a temporary file (removed afterwards).
    File,
}

/// What a run does with GNSS while an integrity monitor suspects it: spoofing
/// ([`sextant::fusion::ins::SpoofingMonitor`], `spoofing_policy`) or jamming
/// ([`sextant::fusion::ins::JammingMonitor`], `jamming_policy`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum IntegrityPolicy {
    /// Flag the rows (`gnss_spoofing_suspected`, `gnss_jamming`) and keep using GNSS.
    #[default]
    Flag,
    /// Flag the rows and hand the filter no GNSS until the suspicion clears (spoofing: the
    /// fixes are still tested against the INS prediction, without updating it, and in tight
    /// coupling a constellation inconsistent with the others has its satellites left out;
    /// jamming: the raw epochs still feed the jamming monitor).
    Exclude,
}

impl std::str::FromStr for IntegrityPolicy {
    type Err = anyhow::Error;

    fn from_str(s: &str) -> anyhow::Result<Self> {
        match s {
            "flag" => Ok(Self::Flag),
            "exclude" => Ok(Self::Exclude),
            other => anyhow::bail!("policy \"{other}\": expected flag or exclude"),
        }
    }
}

/// Static time of a gyrocompass alignment unless `align_static_time_s` is configured, s: the
/// Earth rate's averaging time (5 minutes: 0.19° of heading σ for a navigation-grade IMU at
/// 45°, primer section 1.4.2).
pub const GYROCOMPASS_STATIC_TIME_S: f64 = 300.0;

/// The run's own settings (not filter parameters).
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Position reference of the output.
    pub output_point: OutputPoint,
    /// GNSS 1-σ north/east position when the source has none, m.
    pub gnss_sigma_ne_m: Option<f64>,
    /// GNSS 1-σ down position when the source has none, m.
    pub gnss_sigma_d_m: Option<f64>,
    /// GNSS 1-σ velocity per axis when the source has none, m/s.
    pub gnss_sigma_v_m_s: Option<f64>,
    /// Use GNSS velocity when the source has it.
    pub use_gnss_velocity: bool,
    /// Use RTK-float (and worse) fixes, not only fixed ones, when the source reports quality.
    pub use_float_fixes: bool,
    /// Smoother node store.
    pub smoother_store: SmootherStore,
    /// Dual-antenna baseline (primary → secondary antenna) in the body frame, m.
    pub heading_baseline_b_m: nalgebra::Vector3<f64>,
    /// Estimate the IMU–GNSS time offset from the record's turns before the run and apply it
    /// to the GNSS time tags ([`super::time_offset`]).
    pub estimate_time_offset: bool,
    /// Zenith 1-σ of a Doppler range rate of raw GNSS (scaled by 1/sin E), m/s.
    pub range_rate_sigma_m_s: f64,
    /// What to do with GNSS while spoofing is suspected.
    pub spoofing_policy: IntegrityPolicy,
    /// What to do with GNSS while jamming is suspected.
    pub jamming_policy: IntegrityPolicy,
}

impl Default for Settings {
    /// The IMU as output point, σ from the source, GNSS velocity and float fixes used, nodes
    /// in memory, the heading baseline along the body x axis (1 m), spoofing and jamming
    /// flagged only.
    fn default() -> Self {
        Self {
            output_point: OutputPoint::Imu,
            gnss_sigma_ne_m: None,
            gnss_sigma_d_m: None,
            gnss_sigma_v_m_s: None,
            use_gnss_velocity: true,
            use_float_fixes: true,
            smoother_store: SmootherStore::Memory,
            heading_baseline_b_m: nalgebra::Vector3::x(),
            estimate_time_offset: false,
            range_rate_sigma_m_s: super::raw::DEFAULT_RANGE_RATE_SIGMA_M_S,
            spoofing_policy: IntegrityPolicy::Flag,
            jamming_policy: IntegrityPolicy::Flag,
        }
    }
}

/// Everything a configuration file sets; the default is the library's.
#[derive(Debug, Clone, Default)]
pub struct Config {
    /// Filter parameters.
    pub params: InsParams,
    /// Command settings.
    pub settings: Settings,
    /// `[initial_state]`: start from this state instead of self-aligning.
    pub initial_state: Option<InitialState>,
    /// The vehicle profile applied, if any.
    pub profile: Option<Profile>,
}

/// What the command line sets around the file: a profile and an IMU grade under it, datasheet
/// figures and a lever arm over it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    /// Vehicle profile (overrides the file's `profile`).
    pub profile: Option<String>,
    /// Primer Table 3.2 grade (overrides the file's `imu_grade`).
    pub imu_grade: Option<String>,
    /// Datasheet figures (each overrides the file's key of the same name).
    pub datasheet: Datasheet,
    /// GNSS antenna lever arm, body frame, m (overrides `gnss_lever_arm_b_m`).
    pub lever_arm_b_m: Option<[f64; 3]>,
    /// Align the heading by gyrocompassing (sets `gyrocompass`).
    pub gyrocompass: bool,
    /// What to do with GNSS while spoofing is suspected (overrides `spoofing_policy`).
    pub spoofing_policy: Option<IntegrityPolicy>,
    /// What to do with GNSS while jamming is suspected (overrides `jamming_policy`).
    pub jamming_policy: Option<IntegrityPolicy>,
}

/// An initial state given in the configuration (degrees, metres, m/s).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialState {
    /// Latitude, °.
    pub lat_deg: f64,
    /// Longitude, °.
    pub lon_deg: f64,
    /// Ellipsoidal height, m.
    pub alt_m: f64,
    /// NED velocity, m/s.
    #[serde(default)]
    pub v_ned_m_s: [f64; 3],
    /// Roll, pitch, yaw (3-2-1), °.
    pub rpy_deg: [f64; 3],
}

macro_rules! overlay {
    ($(#[$m:meta])* struct $name:ident { $($field:ident : $ty:ty),* $(,)? } extra { $($xfield:ident : $xty:ty),* $(,)? }) => {
        $(#[$m])*
        struct $name {
            $($field: Option<$ty>,)*
            $($xfield: Option<$xty>,)*
        }
        impl $name {
            fn apply(&self, p: &mut InsParams) {
                $(if let Some(v) = self.$field { p.$field = v.into(); })*
            }
        }
    };
}

overlay! {
    #[derive(Debug, Default, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct File {
        gyro_arw_deg_per_sqrt_hr: f64,
        accel_vrw_m_s_per_sqrt_hr: f64,
        gyro_bias_instability_deg_per_hr: f64,
        gyro_bias_corr_time_s: f64,
        accel_bias_instability_mg: f64,
        accel_bias_corr_time_s: f64,
        gyro_bias_init_deg_per_hr: f64,
        accel_bias_init_mg: f64,
        estimate_scale_factors: bool,
        gyro_scale_factor_ppm: f64,
        accel_scale_factor_ppm: f64,
        scale_factor_corr_time_s: f64,
        estimate_lever_arm: bool,
        gnss_lever_arm_b_m: [f64; 3],
        lever_arm_sigma_m: f64,
        estimate_mounting: bool,
        mounting_sigma_deg: f64,
        imu_mounting_rpy_deg: [f64; 3],
        covariance_interval_s: f64,
        max_delay_s: f64,
        gnss_latency_s: f64,
        gate_probability: f64,
        downweight_probability: f64,
        max_consecutive_rejections: u32,
        align_static_time_s: f64,
        align_min_speed_m_s: f64,
        align_course_sigma_deg: f64,
        mag_heading_sigma_deg: f64,
        magnetic_decimal_year: f64,
        static_window_s: f64,
        static_accel_std_m_s2: f64,
        static_gyro_max_deg_s: f64,
        static_max_speed_m_s: f64,
        zupt_sigma_m_s: f64,
        zaru_sigma_deg_per_hr: f64,
        nhc_enabled: bool,
        nhc_sigma_m_s: f64,
        heading_observable_accel_m_s2: f64,
        heading_observable_window_s: f64,
        mag_min_interval_s: f64,
        initial_pos_sigma_m: f64,
        initial_vel_sigma_m_s: f64,
        initial_tilt_sigma_deg: f64,
        initial_yaw_sigma_deg: f64,
        gnss_error_corr_time_s: f64,
        gnss_error_share: f64,
        clock_h0_s: f64,
        clock_h_minus2_per_s: f64,
        gyrocompass: bool,
        gyrocompass_max_sigma_deg: f64,
    }
    extra {
        magnetometer: String,
        compensation: String,
        magnetic_declination_deg: f64,
        initial_state: InitialState,
        output_point: OutputPoint,
        gnss_sigma_ne_m: f64,
        gnss_sigma_d_m: f64,
        gnss_sigma_v_m_s: f64,
        use_gnss_velocity: bool,
        use_float_fixes: bool,
        smoother_store: SmootherStore,
        heading_baseline_b_m: [f64; 3],
        estimate_time_offset: bool,
        spoofing_policy: IntegrityPolicy,
        jamming_policy: IntegrityPolicy,
        profile: String,
        imu_grade: String,
        auto_mounting: bool,
        auto_mounting_min_dv_m_s: f64,
        fix_velocity_window_s: f64,
        gyro_noise: String,
        accel_noise: String,
        gyro_bias_instability: String,
        accel_bias_instability: String,
        gyro_turn_on_bias: String,
        accel_turn_on_bias: String,
        imu: ImuNoiseSection,
        range_rate_sigma_m_s: f64,
        aiding: super::aiding::AidingSection,
    }
}

/// The `[imu.noise]` table of `sextant allan --noise-toml` (docs/calibration.md) on the
/// filter's parameters: the white noise, and the bias instability with its correlation time
/// (rate random walk, quantization and rate ramp are accepted and not modelled).
fn apply_noise_table(t: &NoiseTable, p: &mut InsParams) {
    let set = |dst: &mut f64, v: Option<f64>, si_to_key: f64| {
        if let Some(v) = v {
            *dst = v * si_to_key;
        }
    };
    // rad/√s → °/√h, rad/s → °/h, m/s/√s → m/s/√h, m/s² → mg.
    let deg = 1f64.to_degrees();
    set(&mut p.gyro_arw_deg_per_sqrt_hr, t.gyro_noise, deg * 60.0);
    set(
        &mut p.gyro_bias_instability_deg_per_hr,
        t.gyro_bias_instability,
        deg * 3600.0,
    );
    set(&mut p.gyro_bias_corr_time_s, t.gyro_bias_corr_time, 1.0);
    set(&mut p.accel_vrw_m_s_per_sqrt_hr, t.accel_noise, 60.0);
    set(
        &mut p.accel_bias_instability_mg,
        t.accel_bias_instability,
        1e3 / G0_M_S2,
    );
    set(&mut p.accel_bias_corr_time_s, t.accel_bias_corr_time, 1.0);
}

/// Reads the configuration file `path` (the defaults when `None`).
pub fn load(path: Option<&Path>) -> anyhow::Result<Config> {
    load_with(path, &Overrides::default())
}

/// Reads the configuration file `path` under the command line's `o`. Precedence, lowest
/// first: the library defaults, the profile, the IMU grade (`consumer` when datasheet
/// noise is given without one), the file's keys, its datasheet strings, the command line's
/// datasheet figures and lever arm.
pub fn load_with(path: Option<&Path>, o: &Overrides) -> anyhow::Result<Config> {
    let text = match path {
        Some(p) => sextant_io::whole_file::read_text(
            p,
            sextant_io::whole_file::MAX_CONFIG_BYTES,
            "configuration",
        )
        .with_context(|| format!("reading {}", p.display()))?,
        None => String::new(),
    };
    let file: File = match path {
        Some(p) => toml::from_str(&text).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?,
        None => File::default(),
    };
    let located = |key: &str| validate::in_config(path, &text, key);
    let at = |e: anyhow::Error| match path {
        Some(p) => e.context(p.display().to_string()),
        None => e,
    };
    let mut params = InsParams::default();
    let profile = match o.profile.as_deref().or(file.profile.as_deref()) {
        Some(name) => Some(Profile::from_name(name).ok_or_else(|| {
            at(anyhow::anyhow!(
                "profile \"{name}\": expected car, pedestrian, uav, boat or static"
            ))
        })?),
        None => None,
    };
    if let Some(p) = profile {
        p.apply(&mut params);
    }
    let sheet = Datasheet {
        gyro_noise: file.gyro_noise.clone(),
        accel_noise: file.accel_noise.clone(),
        gyro_bias_instability: file.gyro_bias_instability.clone(),
        accel_bias_instability: file.accel_bias_instability.clone(),
        gyro_turn_on_bias: file.gyro_turn_on_bias.clone(),
        accel_turn_on_bias: file.accel_turn_on_bias.clone(),
    }
    .overridden_by(&o.datasheet);
    let grade = o.imu_grade.as_deref().or(file.imu_grade.as_deref());
    let allan = file
        .imu
        .as_ref()
        .and_then(|i| i.noise.as_ref())
        .map(|n| n.to_si())
        .transpose()
        .map_err(|e| at(anyhow::anyhow!("[imu.noise] `{}`: {}", e.key, e.problem)))?;
    match grade {
        Some(g) => datasheet::apply_grade(datasheet::grade(g).map_err(at)?, &mut params),
        None if !sheet.is_empty() || allan.is_some() => {
            datasheet::apply_grade(sextant::sim::imu_model::ImuGrade::Consumer, &mut params)
        }
        None => {}
    }
    if let Some(t) = &allan {
        apply_noise_table(t, &mut params);
    }
    file.apply(&mut params);
    if let Some(a) = &file.aiding {
        a.apply(&mut params.aiding);
    }
    if file.imu_mounting_rpy_deg.is_some() {
        params.auto_mounting = false;
    }
    if let Some(a) = file.auto_mounting {
        params.auto_mounting = a;
    }
    if let Some(v) = file.auto_mounting_min_dv_m_s {
        params.auto_mounting_min_dv_m_s = v;
    }
    if let Some(v) = file.fix_velocity_window_s {
        params.fix_velocity_window_s = v;
    }
    sheet.apply(&mut params).map_err(at)?;
    if let Some(l) = o.lever_arm_b_m {
        params.gnss_lever_arm_b_m = nalgebra::Vector3::from(l);
    }
    params.gyrocompass |= o.gyrocompass;
    if params.gyrocompass && file.align_static_time_s.is_none() {
        params.align_static_time_s = GYROCOMPASS_STATIC_TIME_S;
    }
    if let Some(m) = &file.magnetometer {
        params.magnetometer = match m.as_str() {
            "off" => MagnetometerUse::Off,
            "alignment_and_static" => MagnetometerUse::AlignmentAndStatic,
            "always" => MagnetometerUse::Always,
            other => {
                return Err(at(anyhow::anyhow!(
                    "`magnetometer` = \"{other}\": expected \"off\", \"alignment_and_static\" or \"always\""
                )))
            }
        };
    }
    if let Some(c) = &file.compensation {
        params.compensation = match c.as_str() {
            "two_sample" => Compensation::TwoSample,
            "precompensated" => Compensation::Precompensated,
            other => {
                return Err(at(anyhow::anyhow!(
                    "`compensation` = \"{other}\": expected \"two_sample\" or \"precompensated\""
                )))
            }
        };
    }
    if file.magnetic_declination_deg.is_some() {
        params.magnetic_declination_deg = file.magnetic_declination_deg;
    }
    validate::ins_params(&params, &located)?;
    let sigma =
        |key: &str, range: validate::Range, v: Option<f64>| -> anyhow::Result<Option<f64>> {
            if let Some(x) = v {
                range.check(key, x).map_err(|e| located(key).wrap(e))?;
            }
            Ok(v)
        };
    if let Some(b) = &file.heading_baseline_b_m {
        let key = "heading_baseline_b_m";
        validate::LEVER_ARM_M
            .check_each(key, b)
            .map_err(|e| located(key).wrap(e))?;
    }
    if let Some(i) = &file.initial_state {
        for (key, range, values) in [
            ("lat_deg", validate::LATITUDE_DEG, &[i.lat_deg][..]),
            ("lon_deg", validate::LONGITUDE_DEG, &[i.lon_deg][..]),
            ("alt_m", validate::ALTITUDE_M, &[i.alt_m][..]),
            ("v_ned_m_s", validate::SPEED_M_S, &i.v_ned_m_s[..]),
        ] {
            for v in values {
                range
                    .check(&format!("[initial_state] {key}"), *v)
                    .map_err(|e| located(key).wrap(e))?;
            }
        }
    }
    let defaults = Settings::default();
    let settings = Settings {
        output_point: file.output_point.unwrap_or(defaults.output_point),
        gnss_sigma_ne_m: sigma(
            "gnss_sigma_ne_m",
            validate::SIGMA_POSITION_M,
            file.gnss_sigma_ne_m,
        )?,
        gnss_sigma_d_m: sigma(
            "gnss_sigma_d_m",
            validate::SIGMA_POSITION_M,
            file.gnss_sigma_d_m,
        )?,
        gnss_sigma_v_m_s: sigma(
            "gnss_sigma_v_m_s",
            validate::SIGMA_VELOCITY_M_S,
            file.gnss_sigma_v_m_s,
        )?,
        use_gnss_velocity: file.use_gnss_velocity.unwrap_or(defaults.use_gnss_velocity),
        use_float_fixes: file.use_float_fixes.unwrap_or(defaults.use_float_fixes),
        smoother_store: file.smoother_store.unwrap_or(defaults.smoother_store),
        heading_baseline_b_m: file
            .heading_baseline_b_m
            .map_or(defaults.heading_baseline_b_m, nalgebra::Vector3::from),
        estimate_time_offset: file
            .estimate_time_offset
            .unwrap_or(defaults.estimate_time_offset),
        range_rate_sigma_m_s: sigma(
            "range_rate_sigma_m_s",
            validate::SIGMA_VELOCITY_M_S,
            file.range_rate_sigma_m_s,
        )?
        .unwrap_or(defaults.range_rate_sigma_m_s),
        spoofing_policy: o
            .spoofing_policy
            .or(file.spoofing_policy)
            .unwrap_or(defaults.spoofing_policy),
        jamming_policy: o
            .jamming_policy
            .or(file.jamming_policy)
            .unwrap_or(defaults.jamming_policy),
    };
    Ok(Config {
        params,
        settings,
        initial_state: file.initial_state,
        profile,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load_text(text: &str) -> anyhow::Result<Config> {
        let dir = std::env::temp_dir().join(format!("sextant-ins-config-{}", std::process::id()));
        std::fs::create_dir_all(&dir)?;
        let p = dir.join(format!(
            "{:x}.toml",
            text.len() * 31 + text.as_bytes()[0] as usize
        ));
        std::fs::write(&p, text)?;
        let r = load(Some(&p));
        std::fs::remove_file(&p)?;
        r
    }

    #[test]
    fn no_file_is_the_default_configuration() {
        let c = load(None).unwrap();
        assert_eq!(c.params, InsParams::default());
        assert_eq!(c.settings, Settings::default());
        assert!(c.initial_state.is_none());
    }

    #[test]
    fn keys_override_defaults_and_typos_are_named() {
        let c = load_text("gyro_arw_deg_per_sqrt_hr = 0.7\nimu_mounting_rpy_deg = [180.0, 0.0, -90.0]\nmagnetometer = \"off\"\noutput_point = \"antenna\"\ncompensation = \"precompensated\"\n").unwrap();
        assert_eq!(c.params.compensation, Compensation::Precompensated);
        assert_eq!(c.params.gyro_arw_deg_per_sqrt_hr, 0.7);
        assert_eq!(c.params.imu_mounting_rpy_deg, [180.0, 0.0, -90.0]);
        assert_eq!(c.params.magnetometer, MagnetometerUse::Off);
        assert_eq!(c.settings.output_point, OutputPoint::Antenna);
        assert_eq!(
            c.params.accel_vrw_m_s_per_sqrt_hr,
            InsParams::default().accel_vrw_m_s_per_sqrt_hr
        );
        let e = load_text("gyro_arw_deg_per_sqrt_h = 0.7\n").unwrap_err();
        assert!(
            format!("{e:#}").contains("gyro_arw_deg_per_sqrt_h"),
            "{e:#}"
        );
        let e = load_text("gnss_sigma_ne_m = -1.0\n").unwrap_err();
        assert!(format!("{e:#}").contains("gnss_sigma_ne_m"), "{e:#}");
        let e = load_text("magnetometer = \"sometimes\"\n").unwrap_err();
        assert!(format!("{e:#}").contains("sometimes"), "{e:#}");
    }

    #[test]
    fn profile_then_grade_then_file_then_command_line() {
        let o = Overrides {
            profile: Some("car".into()),
            datasheet: Datasheet {
                gyro_noise: Some("0.0038deg/s/rtHz".into()),
                ..Datasheet::default()
            },
            lever_arm_b_m: Some([0.0, -0.05, 0.0]),
            ..Overrides::default()
        };
        let c = load_with(None, &o).unwrap();
        assert_eq!(c.profile, Some(Profile::Car));
        assert!(c.params.nhc_enabled && c.params.auto_mounting && c.params.estimate_mounting);
        assert!((c.params.gyro_arw_deg_per_sqrt_hr - 0.228).abs() < 1e-9);
        // Not given: the consumer grade's accelerometer noise (Table 3.2).
        assert_eq!(c.params.accel_vrw_m_s_per_sqrt_hr, 1.0);
        assert_eq!(
            c.params.gnss_lever_arm_b_m,
            nalgebra::Vector3::new(0.0, -0.05, 0.0)
        );
        // The file overrides the profile; a configured mounting switches the search off;
        // unit strings in the file; the command line's figure beats the file's.
        let dir = std::env::temp_dir().join(format!("sextant-ins-profile-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("p.toml");
        std::fs::write(
            &p,
            "nhc_enabled = false\nimu_mounting_rpy_deg = [180.0, 0.0, 90.0]\ngyro_noise = \"1deg/rthr\"\naccel_noise = \"0.1m/s/rthr\"\n",
        )
        .unwrap();
        let c = load_with(Some(&p), &o).unwrap();
        std::fs::remove_file(&p).unwrap();
        assert!(!c.params.nhc_enabled && !c.params.auto_mounting);
        assert!((c.params.gyro_arw_deg_per_sqrt_hr - 0.228).abs() < 1e-9);
        assert!((c.params.accel_vrw_m_s_per_sqrt_hr - 0.1).abs() < 1e-9);
        // `sextant allan --noise-toml` output as it is.
        let text = sextant::sensors::allan::ImuNoiseConfig {
            gyro: Some(sextant::sensors::allan::GyroDatasheet {
                arw_deg_per_sqrt_hr: Some(0.3),
                bias_instability_deg_per_hr: Some(7.0),
                bias_corr_time_s: Some(50.0),
                rrw_deg_per_hr_per_sqrt_hr: None,
                quantization_urad: None,
                rate_ramp_deg_per_hr2: None,
            }),
            accel: None,
        }
        .to_toml();
        let c = load_text(&text).unwrap();
        assert_eq!(c.params.gyro_arw_deg_per_sqrt_hr, 0.3);
        assert_eq!(c.params.gyro_bias_instability_deg_per_hr, 7.0);
        assert_eq!(c.params.gyro_bias_corr_time_s, 50.0);
        assert_eq!(
            c.params.accel_bias_init_mg, 10.0,
            "consumer grade for the rest"
        );
        let bad = Overrides {
            profile: Some("tractor".into()),
            ..Overrides::default()
        };
        assert!(format!("{:#}", load_with(None, &bad).unwrap_err()).contains("tractor"));
    }
}
