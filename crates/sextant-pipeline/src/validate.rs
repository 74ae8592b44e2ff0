//! Physical ranges of the numbers a run takes from outside, checked in one place per kind of
//! quantity: positions, σ, lever arms and mountings, noise densities, rates, durations, DOP.
//!
//! Each kind is a [`Range`]: bounds, unit and why; [`Range::check`] refuses NaN, infinities
//! and values outside the bounds with an error that names the key (and, through
//! [`Located`], the file and line). The bounds are wide: they pass every real sensor and
//! platform and stop values that can only be typing errors or corruption (a lever arm of
//! 1e308 m, a latitude of 999°), which would otherwise run to an infinite or silently wrong
//! result. docs/ranges.md lists them; a test keeps that table and these constants together.

use std::path::Path;

use anyhow::bail;
use nalgebra::Vector3;
use sextant::fusion::ins::InsParams;
use sextant_io::nav_input::GnssRecord;

/// An accepted interval for one kind of quantity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Smallest accepted value.
    pub min: f64,
    /// Largest accepted value.
    pub max: f64,
    /// Whether `min` itself is accepted (`false`: strictly above it, as a σ must be).
    pub min_inclusive: bool,
    /// Whether `max` itself is accepted (`false`: strictly below it, as a probability of a
    /// gate must be).
    pub max_inclusive: bool,
    /// Unit as written in the key names.
    pub unit: &'static str,
}

impl Range {
    const fn closed(min: f64, max: f64, unit: &'static str) -> Self {
        Self {
            min,
            max,
            min_inclusive: true,
            max_inclusive: true,
            unit,
        }
    }

    const fn positive(max: f64, unit: &'static str) -> Self {
        Self {
            min: 0.0,
            max,
            min_inclusive: false,
            max_inclusive: true,
            unit,
        }
    }

    /// A size limit, GB (up to 1 PB).
    pub const fn positive_gb() -> Self {
        Self::positive(1e6, "GB")
    }

    /// A dimensionless factor > 0 (up to 10⁶).
    pub const fn positive_factor() -> Self {
        Self::positive(1e6, "")
    }

    /// Whether `v` is inside (never for NaN).
    pub fn contains(&self, v: f64) -> bool {
        let above = if self.min_inclusive {
            v >= self.min
        } else {
            v > self.min
        };
        let below = if self.max_inclusive {
            v <= self.max
        } else {
            v < self.max
        };
        above && below
    }

    /// The interval as text, e.g. `0 < value ≤ 100 m`.
    pub fn describe(&self) -> String {
        let op = |inclusive| if inclusive { "≤" } else { "<" };
        format!(
            "{} {} value {} {} {}",
            show(self.min),
            op(self.min_inclusive),
            op(self.max_inclusive),
            show(self.max),
            self.unit
        )
        .trim_end()
        .to_string()
    }

    /// What is wrong with `v` (`None` if it is inside), e.g.
    /// `1e308: expected 0 < value ≤ 100000 Hz (docs/ranges.md)`.
    pub fn violation(&self, v: f64) -> Option<String> {
        (!self.contains(v))
            .then(|| format!("{}: expected {} (docs/ranges.md)", show(v), self.describe()))
    }

    /// `Ok` if `v` is inside; otherwise an error naming `key`.
    pub fn check(&self, key: &str, v: f64) -> anyhow::Result<()> {
        match self.violation(v) {
            None => Ok(()),
            Some(problem) => bail!("`{key}` = {problem}"),
        }
    }

    /// Each component of `v` (keys `key[0]`, `key[1]`, …).
    pub fn check_each(&self, key: &str, v: &[f64]) -> anyhow::Result<()> {
        for (i, x) in v.iter().enumerate() {
            self.check(&format!("{key}[{i}]"), *x)?;
        }
        Ok(())
    }
}

/// `v` as the errors and docs/ranges.md write it: plainly below 10¹⁵, else in exponent form
/// (`1e308`).
pub fn show(v: f64) -> String {
    if v.is_finite() && v.abs() >= 1e15 {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Geodetic latitude, °.
pub const LATITUDE_DEG: Range = Range::closed(-90.0, 90.0, "°");
/// Longitude, ° (either convention: −180…180 or 0…360).
pub const LONGITUDE_DEG: Range = Range::closed(-180.0, 360.0, "°");
/// Ellipsoidal height, m: the Dead Sea shore less the geoid's worst case, up to beyond GEO.
pub const ALTITUDE_M: Range = Range::closed(-11_000.0, 1e8, "m");
/// A position σ, m.
pub const SIGMA_POSITION_M: Range = Range::positive(1e6, "m");
/// A velocity σ, m/s.
pub const SIGMA_VELOCITY_M_S: Range = Range::positive(1e4, "m/s");
/// A speed or velocity component, m/s (beyond escape velocity is not a vehicle).
pub const SPEED_M_S: Range = Range::closed(-2e4, 2e4, "m/s");
/// A lever-arm component, m (no vehicle carries an antenna 1 km from its IMU).
pub const LEVER_ARM_M: Range = Range::closed(-1000.0, 1000.0, "m");
/// A mounting angle, °.
pub const ANGLE_DEG: Range = Range::closed(-360.0, 360.0, "°");
/// An angle σ, °.
pub const SIGMA_ANGLE_DEG: Range = Range::positive(360.0, "°");
/// Gyro angle random walk, °/√h (a poor MEMS gyro is about 1).
pub const GYRO_ARW_DEG_PER_SQRT_HR: Range = Range::positive(1000.0, "°/√h");
/// Accelerometer velocity random walk, m/s/√h (a poor MEMS accelerometer is about 1).
pub const ACCEL_VRW_M_S_PER_SQRT_HR: Range = Range::positive(1000.0, "m/s/√h");
/// Gyro bias (instability or initial σ), °/h (10⁶ °/h ≈ 280 °/s, past any gyro's range).
pub const GYRO_BIAS_DEG_PER_HR: Range = Range::closed(0.0, 1e6, "°/h");
/// Accelerometer bias (instability or initial σ), mg (16 g, a common full scale).
pub const ACCEL_BIAS_MG: Range = Range::closed(0.0, 16_000.0, "mg");
/// A scale-factor σ, ppm (10 %).
pub const SCALE_FACTOR_PPM: Range = Range::closed(0.0, 1e5, "ppm");
/// A correlation time or time constant, s (about 30 years).
pub const CORRELATION_TIME_S: Range = Range::positive(1e9, "s");
/// A window, interval or duration of a run's logic, s (about 11.6 days).
pub const DURATION_S: Range = Range::closed(0.0, 1e6, "s");
/// A receiver latency (time of validity to arrival), s.
pub const LATENCY_S: Range = Range::closed(0.0, 10.0, "s");
/// A sample or output rate, Hz.
pub const RATE_HZ: Range = Range::positive(100_000.0, "Hz");
/// A probability of a gate.
pub const PROBABILITY: Range = Range {
    min: 0.0,
    max: 1.0,
    min_inclusive: false,
    max_inclusive: false,
    unit: "",
};
/// A dilution of precision limit.
pub const DOP: Range = Range::positive(1e4, "");
/// A specific force or acceleration threshold, m/s².
pub const ACCEL_M_S2: Range = Range::closed(0.0, 1e3, "m/s²");
/// An angular-rate threshold, °/s.
pub const RATE_DEG_S: Range = Range::closed(0.0, 1e5, "°/s");
/// A decimal year of a magnetic model.
pub const DECIMAL_YEAR: Range = Range::closed(1900.0, 2100.0, "year");

/// Every key of the GNSS/INS filter parameters with its range, in the order of
/// docs/gnss_ins.md.
pub fn ins_param_ranges(p: &InsParams) -> Vec<(&'static str, Range, f64)> {
    vec![
        (
            "gyro_arw_deg_per_sqrt_hr",
            GYRO_ARW_DEG_PER_SQRT_HR,
            p.gyro_arw_deg_per_sqrt_hr,
        ),
        (
            "accel_vrw_m_s_per_sqrt_hr",
            ACCEL_VRW_M_S_PER_SQRT_HR,
            p.accel_vrw_m_s_per_sqrt_hr,
        ),
        (
            "gyro_bias_instability_deg_per_hr",
            GYRO_BIAS_DEG_PER_HR,
            p.gyro_bias_instability_deg_per_hr,
        ),
        (
            "gyro_bias_corr_time_s",
            CORRELATION_TIME_S,
            p.gyro_bias_corr_time_s,
        ),
        (
            "accel_bias_instability_mg",
            ACCEL_BIAS_MG,
            p.accel_bias_instability_mg,
        ),
        (
            "accel_bias_corr_time_s",
            CORRELATION_TIME_S,
            p.accel_bias_corr_time_s,
        ),
        (
            "gyro_bias_init_deg_per_hr",
            GYRO_BIAS_DEG_PER_HR,
            p.gyro_bias_init_deg_per_hr,
        ),
        ("accel_bias_init_mg", ACCEL_BIAS_MG, p.accel_bias_init_mg),
        (
            "gyro_scale_factor_ppm",
            SCALE_FACTOR_PPM,
            p.gyro_scale_factor_ppm,
        ),
        (
            "accel_scale_factor_ppm",
            SCALE_FACTOR_PPM,
            p.accel_scale_factor_ppm,
        ),
        (
            "scale_factor_corr_time_s",
            CORRELATION_TIME_S,
            p.scale_factor_corr_time_s,
        ),
        (
            "lever_arm_sigma_m",
            Range::positive(1000.0, "m"),
            p.lever_arm_sigma_m,
        ),
        ("mounting_sigma_deg", SIGMA_ANGLE_DEG, p.mounting_sigma_deg),
        (
            "auto_mounting_min_dv_m_s",
            Range::positive(1e4, "m/s"),
            p.auto_mounting_min_dv_m_s,
        ),
        ("fix_velocity_window_s", DURATION_S, p.fix_velocity_window_s),
        (
            "gnss_error_corr_time_s",
            Range::closed(0.0, 1e9, "s"),
            p.gnss_error_corr_time_s,
        ),
        (
            "gnss_error_share",
            Range::closed(0.0, 0.99, ""),
            p.gnss_error_share,
        ),
        ("covariance_interval_s", DURATION_S, p.covariance_interval_s),
        ("max_delay_s", DURATION_S, p.max_delay_s),
        ("gnss_latency_s", LATENCY_S, p.gnss_latency_s),
        ("gate_probability", PROBABILITY, p.gate_probability),
        (
            "downweight_probability",
            PROBABILITY,
            p.downweight_probability,
        ),
        ("align_static_time_s", DURATION_S, p.align_static_time_s),
        (
            "align_min_speed_m_s",
            Range::closed(0.0, 2e4, "m/s"),
            p.align_min_speed_m_s,
        ),
        (
            "align_course_sigma_deg",
            SIGMA_ANGLE_DEG,
            p.align_course_sigma_deg,
        ),
        (
            "mag_heading_sigma_deg",
            SIGMA_ANGLE_DEG,
            p.mag_heading_sigma_deg,
        ),
        (
            "magnetic_decimal_year",
            DECIMAL_YEAR,
            p.magnetic_decimal_year,
        ),
        ("static_window_s", DURATION_S, p.static_window_s),
        ("static_accel_std_m_s2", ACCEL_M_S2, p.static_accel_std_m_s2),
        ("static_gyro_max_deg_s", RATE_DEG_S, p.static_gyro_max_deg_s),
        (
            "static_max_speed_m_s",
            Range::closed(0.0, 2e4, "m/s"),
            p.static_max_speed_m_s,
        ),
        ("zupt_sigma_m_s", SIGMA_VELOCITY_M_S, p.zupt_sigma_m_s),
        (
            "zaru_sigma_deg_per_hr",
            Range::positive(1e6, "°/h"),
            p.zaru_sigma_deg_per_hr,
        ),
        ("nhc_sigma_m_s", SIGMA_VELOCITY_M_S, p.nhc_sigma_m_s),
        (
            "heading_observable_accel_m_s2",
            ACCEL_M_S2,
            p.heading_observable_accel_m_s2,
        ),
        (
            "heading_observable_window_s",
            DURATION_S,
            p.heading_observable_window_s,
        ),
        ("mag_min_interval_s", DURATION_S, p.mag_min_interval_s),
        (
            "initial_pos_sigma_m",
            SIGMA_POSITION_M,
            p.initial_pos_sigma_m,
        ),
        (
            "initial_vel_sigma_m_s",
            SIGMA_VELOCITY_M_S,
            p.initial_vel_sigma_m_s,
        ),
        (
            "initial_tilt_sigma_deg",
            SIGMA_ANGLE_DEG,
            p.initial_tilt_sigma_deg,
        ),
        (
            "initial_yaw_sigma_deg",
            SIGMA_ANGLE_DEG,
            p.initial_yaw_sigma_deg,
        ),
        (
            "gyrocompass_max_sigma_deg",
            SIGMA_ANGLE_DEG,
            p.gyrocompass_max_sigma_deg,
        ),
    ]
}

/// Checks the filter parameters against their ranges; `at` names where a key came from (a
/// file and line) for the error.
pub fn ins_params(p: &InsParams, at: &dyn Fn(&str) -> Located) -> anyhow::Result<()> {
    for (key, range, v) in ins_param_ranges(p) {
        range.check(key, v).map_err(|e| at(key).wrap(e))?;
    }
    let lever = "gnss_lever_arm_b_m";
    LEVER_ARM_M
        .check_each(lever, p.gnss_lever_arm_b_m.as_slice())
        .map_err(|e| at(lever).wrap(e))?;
    let mount = "imu_mounting_rpy_deg";
    ANGLE_DEG
        .check_each(mount, &p.imu_mounting_rpy_deg)
        .map_err(|e| at(mount).wrap(e))?;
    if let Some(d) = p.magnetic_declination_deg {
        let key = "magnetic_declination_deg";
        Range::closed(-180.0, 180.0, "°")
            .check(key, d)
            .map_err(|e| at(key).wrap(e))?;
    }
    Ok(())
}

/// Where a value came from: a file and a 1-based line, when known.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Located {
    /// The file, as named on the command line.
    pub file: Option<String>,
    /// The line in it.
    pub line: Option<u64>,
}

impl Located {
    /// `file` at `line`.
    pub fn at(file: impl Into<String>, line: Option<u64>) -> Self {
        Self {
            file: Some(file.into()),
            line,
        }
    }

    /// `e` prefixed with the file and line.
    pub fn wrap(&self, e: anyhow::Error) -> anyhow::Error {
        match (&self.file, self.line) {
            (Some(f), Some(l)) => anyhow::anyhow!("{f} line {l}: {e}"),
            (Some(f), None) => anyhow::anyhow!("{f}: {e}"),
            _ => e,
        }
    }
}

/// The 1-based line of a TOML `text` that sets `key` (`key = …` at the start of a line, in
/// any table), if any.
pub fn toml_key_line(text: &str, key: &str) -> Option<u64> {
    text.lines()
        .position(|l| {
            let l = l.trim_start();
            l.strip_prefix(key)
                .is_some_and(|rest| rest.trim_start().starts_with('='))
        })
        .map(|i| i as u64 + 1)
}

/// Where `key` of the configuration file `path` (with `text`) is set; the file alone when the
/// key comes from elsewhere (a default, a profile, the command line).
pub fn in_config(path: Option<&Path>, text: &str, key: &str) -> Located {
    match path {
        Some(p) => Located::at(p.display().to_string(), toml_key_line(text, key)),
        None => Located::default(),
    }
}

/// Checks one GNSS record of `file`: position in range, velocity and every σ finite and in
/// range (σ > 0). The error names the file, the line and the field.
pub fn gnss_record(g: &GnssRecord, file: &str) -> anyhow::Result<()> {
    let at = Located::at(file, Some(g.line));
    let check = |key: &str, r: Range, v: f64| r.check(key, v).map_err(|e| at.wrap(e));
    check("lat_deg", LATITUDE_DEG, g.lat_deg)?;
    check("lon_deg", LONGITUDE_DEG, g.lon_deg)?;
    check("alt_m", ALTITUDE_M, g.alt_m)?;
    let each = |names: [&str; 3], r: Range, v: &Option<Vector3<f64>>| -> anyhow::Result<()> {
        if let Some(v) = v {
            for (n, x) in names.iter().zip(v.iter()) {
                check(n, r, *x)?;
            }
        }
        Ok(())
    };
    each(["vn_m_s", "ve_m_s", "vd_m_s"], SPEED_M_S, &g.v_ned_m_s)?;
    each(
        ["sigma_n_m", "sigma_e_m", "sigma_d_m"],
        SIGMA_POSITION_M,
        &g.sigma_ned_m,
    )?;
    each(
        ["sigma_vn_m_s", "sigma_ve_m_s", "sigma_vd_m_s"],
        SIGMA_VELOCITY_M_S,
        &g.sigma_v_ned_m_s,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nan_and_infinities_never_pass() {
        for r in [LATITUDE_DEG, SIGMA_POSITION_M, DOP, RATE_HZ, LATENCY_S] {
            for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e308, -1e308] {
                assert!(!r.contains(v), "{v} in {r:?}");
            }
        }
        assert!(!SIGMA_POSITION_M.contains(0.0) && SIGMA_POSITION_M.contains(1e-3));
        assert!(LATENCY_S.contains(0.0) && !LATENCY_S.contains(-5.0));
        assert!(RATE_HZ.contains(100_000.0) && !RATE_HZ.contains(100_001.0));
    }

    #[test]
    fn errors_name_the_key_the_file_and_the_line() {
        let text = "profile = \"car\"\n[x]\n  gnss_latency_s = -5\n";
        assert_eq!(toml_key_line(text, "gnss_latency_s"), Some(3));
        assert_eq!(toml_key_line(text, "gnss_latency"), None);
        let p = InsParams {
            gnss_latency_s: -5.0,
            ..InsParams::default()
        };
        let e = ins_params(&p, &|k| in_config(Some(Path::new("ins.toml")), text, k))
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("ins.toml line 3: `gnss_latency_s` = -5"),
            "{e}"
        );
        let p = InsParams {
            gnss_lever_arm_b_m: Vector3::new(0.0, 1e308, 0.0),
            ..InsParams::default()
        };
        let e = ins_params(&p, &|_| Located::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("`gnss_lever_arm_b_m[1]` = 1e308"), "{e}");
        assert!(ins_params(&InsParams::default(), &|_| Located::default()).is_ok());
    }

    #[test]
    fn the_ranges_are_documented() {
        let doc = include_str!("../../../docs/ranges.md");
        for (key, range, _) in ins_param_ranges(&InsParams::default()) {
            let row = doc
                .lines()
                .find(|l| l.contains(&format!("`{key}`")))
                .unwrap_or_else(|| panic!("docs/ranges.md has no row for `{key}`"));
            assert!(
                row.contains(&show(range.max)),
                "docs/ranges.md row of `{key}` lacks its bound {}: {row}",
                range.max
            );
        }
    }
}
