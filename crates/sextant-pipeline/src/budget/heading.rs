//! Heading error budgets: a GNSS compass from its baseline and relative position error
//! (primer eq. 1.5), gyrocompassing from the gyro bias and noise at a latitude (section
//! 1.4.2), and the worst-case magnetic heading error from a tilt error at an inclination
//! (section 3.5.4). The gyrocompass can also be predicted from an IMU grade (primer Table 3.2)
//! or datasheet exactly as `sextant ins --gyrocompass` predicts it
//! ([`sextant::fusion::ins::gyrocompass_sigma_within_limit_rad`]: the same IMU figures, the same
//! static time and the same refusal).

use crate::ins::config::GYROCOMPASS_STATIC_TIME_S;
use crate::ins::datasheet::{apply_grade, grade, Datasheet};
use anyhow::{bail, Context, Result};
use sextant::budget::heading::{
    gnss_compass_heading_error_rad, gyrocompass_heading_error_rad, magnetic_heading_error_rad,
};
use sextant::fusion::ins::{gyrocompass_sigma_within_limit_rad, InsParams};
use sextant::sensors::noise::{AngleRandomWalk, GyroBias};
use sextant::sensors::units::{deg_to_rad, rad_to_deg};
use sextant::sim::imu_model::ImuGrade;

/// Baseline measurement error unless another is given, 1-σ, m.
pub const DEFAULT_BASELINE_ERR_M: f64 = 0.0;

/// A GNSS compass: two antennas on a known baseline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GnssCompassInput {
    /// Antenna baseline, m.
    pub baseline_m: f64,
    /// Moving-baseline RTK relative position error across the baseline, 1-σ, m.
    pub rel_pos_err_m: f64,
    /// Error of the baseline's measurement in the body frame (perpendicular), 1-σ, m.
    pub baseline_err_m: f64,
}

/// Gyrocompassing: the gyro's bias (and optionally noise averaged over a time) at a latitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GyrocompassInput {
    /// Gyro bias, °/h.
    pub gyro_bias_deg_hr: f64,
    /// Latitude, degrees.
    pub lat_deg: f64,
    /// Angle random walk, °/√h (used with `averaging_s`).
    pub arw_deg_per_sqrt_hr: Option<f64>,
    /// Averaging time, s (used with `arw_deg_per_sqrt_hr`).
    pub averaging_s: Option<f64>,
}

/// Gyrocompassing as the INS filter does it: the gyro figures from an IMU grade and/or
/// datasheet strings, a latitude and a static time.
#[derive(Debug, Clone, PartialEq)]
pub struct GyrocompassImuInput {
    /// Primer Table 3.2 grade (`consumer` … `navigation`), as `sextant ins --imu-grade`.
    pub imu_grade: Option<String>,
    /// Datasheet figures over the grade's, as `sextant ins` (only the gyro's noise and turn-on
    /// bias enter the prediction).
    pub datasheet: Datasheet,
    /// Latitude, degrees.
    pub lat_deg: f64,
    /// Static time, s (the filter's `align_static_time_s`; 300 s unless given).
    pub static_time_s: Option<f64>,
}

/// The filter's prediction for a [`GyrocompassImuInput`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GyrocompassPrediction {
    /// The gyro turn-on bias used, °/h.
    pub gyro_bias_deg_hr: f64,
    /// The gyro angle random walk used, °/√h.
    pub arw_deg_per_sqrt_hr: f64,
    /// The static time, s.
    pub static_time_s: f64,
    /// The predicted heading 1-σ, degrees.
    pub heading_sigma_deg: f64,
    /// The largest σ the filter accepts, degrees (`gyrocompass_max_sigma_deg`).
    pub limit_deg: f64,
}

/// The gyrocompass heading 1-σ `sextant ins --gyrocompass` would predict with this IMU at
/// this latitude: the filter's parameters from the grade and datasheet (a datasheet alone
/// starts from the consumer grade, as in `sextant ins`), then
/// [`gyrocompass_sigma_within_limit_rad`].
///
/// # Errors
/// Neither a grade nor a datasheet figure, an unknown grade, a figure that does not parse, a
/// latitude at a pole, and the filter's refusal (predicted σ beyond its limit) with the σ,
/// the latitude and the limit.
pub fn gyrocompass_from_imu(input: &GyrocompassImuInput) -> Result<GyrocompassPrediction> {
    let mut params = InsParams::default();
    match input.imu_grade.as_deref() {
        Some(g) => apply_grade(grade(g)?, &mut params),
        None if !input.datasheet.is_empty() => apply_grade(ImuGrade::Consumer, &mut params),
        None => bail!(
            "gyrocompass from the IMU: give --imu-grade or datasheet figures (--gyro-noise, \
             --gyro-turn-on-bias)"
        ),
    }
    input.datasheet.apply(&mut params)?;
    let static_time_s = input.static_time_s.unwrap_or(GYROCOMPASS_STATIC_TIME_S);
    let sigma_rad =
        gyrocompass_sigma_within_limit_rad(&params, deg_to_rad(input.lat_deg), static_time_s)?;
    Ok(GyrocompassPrediction {
        gyro_bias_deg_hr: params.gyro_bias_init_deg_per_hr,
        arw_deg_per_sqrt_hr: params.gyro_arw_deg_per_sqrt_hr,
        static_time_s,
        heading_sigma_deg: rad_to_deg(sigma_rad),
        limit_deg: params.gyrocompass_max_sigma_deg,
    })
}

/// Magnetic heading: a tilt error at a magnetic inclination.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagneticInput {
    /// Tilt (pitch/roll) error, degrees.
    pub tilt_err_deg: f64,
    /// Magnetic inclination (dip), degrees.
    pub inclination_deg: f64,
}

/// Which heading budgets to evaluate (any of the three).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HeadingConfig {
    /// GNSS compass.
    pub gnss_compass: Option<GnssCompassInput>,
    /// Gyrocompass.
    pub gyrocompass: Option<GyrocompassInput>,
    /// Magnetic heading.
    pub magnetic: Option<MagneticInput>,
}

/// One evaluated heading budget: its input and the heading error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingError<I> {
    /// The input.
    pub input: I,
    /// The heading error, degrees.
    pub heading_error_deg: f64,
}

/// Each evaluated budget.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HeadingReport {
    /// GNSS compass heading error 1-σ.
    pub gnss_compass: Option<HeadingError<GnssCompassInput>>,
    /// Gyrocompass heading error.
    pub gyrocompass: Option<HeadingError<GyrocompassInput>>,
    /// Worst-case magnetic heading error.
    pub magnetic: Option<HeadingError<MagneticInput>>,
}

fn result<I>(input: I, heading_error_rad: f64) -> Option<HeadingError<I>> {
    Some(HeadingError {
        input,
        heading_error_deg: rad_to_deg(heading_error_rad),
    })
}

impl HeadingReport {
    /// No budget was asked for.
    pub fn is_empty(&self) -> bool {
        self.gnss_compass.is_none() && self.gyrocompass.is_none() && self.magnetic.is_none()
    }
}

/// Evaluates the budgets given, in the order GNSS compass, gyrocompass, magnetic.
pub fn heading_budget(config: &HeadingConfig) -> Result<HeadingReport> {
    let mut report = HeadingReport::default();
    if let Some(c) = config.gnss_compass {
        let th = gnss_compass_heading_error_rad(c.baseline_m, c.rel_pos_err_m, c.baseline_err_m)
            .context("GNSS compass")?;
        report.gnss_compass = result(c, th);
    }
    if let Some(g) = config.gyrocompass {
        let bias = GyroBias::from_deg_hr(g.gyro_bias_deg_hr).context("--gyro-bias-deg-hr")?;
        let noise = match (g.arw_deg_per_sqrt_hr, g.averaging_s) {
            (Some(a), Some(t)) => Some((
                AngleRandomWalk::from_deg_per_sqrt_hr(a).context("--arw-deg-per-sqrt-hr")?,
                t,
            )),
            _ => None,
        };
        let psi = gyrocompass_heading_error_rad(bias, deg_to_rad(g.lat_deg), noise)
            .context("gyrocompass")?;
        report.gyrocompass = result(g, psi);
    }
    if let Some(m) = config.magnetic {
        let psi =
            magnetic_heading_error_rad(deg_to_rad(m.tilt_err_deg), deg_to_rad(m.inclination_deg))
                .context("magnetic heading")?;
        report.magnetic = result(m, psi);
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compass_and_gyrocompass() {
        let r = heading_budget(&HeadingConfig {
            gnss_compass: Some(GnssCompassInput {
                baseline_m: 1.0,
                rel_pos_err_m: 0.005,
                baseline_err_m: 0.0,
            }),
            gyrocompass: Some(GyrocompassInput {
                gyro_bias_deg_hr: 0.1,
                lat_deg: 45.0,
                arw_deg_per_sqrt_hr: None,
                averaging_s: None,
            }),
            magnetic: None,
        })
        .unwrap();
        let g = r.gnss_compass.unwrap().heading_error_deg;
        assert!((g - 0.005f64.atan().to_degrees()).abs() < 1e-12);
        assert!((r.gyrocompass.unwrap().heading_error_deg - 0.5387).abs() < 1e-3);
        assert!(heading_budget(&HeadingConfig::default())
            .unwrap()
            .is_empty());
    }

    fn imu(grade: &str, lat_deg: f64) -> GyrocompassImuInput {
        GyrocompassImuInput {
            imu_grade: Some(grade.into()),
            datasheet: Datasheet::default(),
            lat_deg,
            static_time_s: None,
        }
    }

    #[test]
    fn gyrocompass_from_the_grade_is_the_primer_formula_or_refused() {
        // Navigation grade (Table 3.2: 0.01 °/h, 0.01 °/√h), 300 s at 45°: the primer's
        // δψ = atan(√(b² + ARW²/T) / (Ω cos φ)) (section 1.4.2), worked here by hand.
        let p = gyrocompass_from_imu(&imu("navigation", 45.0)).unwrap();
        let omega_deg_hr = 7.292_115e-5_f64.to_degrees() * 3600.0;
        let delta_deg_hr = (0.01f64.powi(2) + 0.01f64.powi(2) / (300.0 / 3600.0)).sqrt();
        let expected = (delta_deg_hr / (omega_deg_hr * 45f64.to_radians().cos()))
            .atan()
            .to_degrees();
        assert!((p.heading_sigma_deg - expected).abs() < 1e-6, "{p:?}");
        assert!((p.heading_sigma_deg - 0.194).abs() < 5e-4, "{p:?}");
        // An industrial IMU (10 °/h) is refused, naming the σ, the latitude and the limit.
        let e = format!(
            "{:#}",
            gyrocompass_from_imu(&imu("industrial", 45.0)).unwrap_err()
        );
        assert!(
            e.contains("refused") && e.contains("45.00°") && e.contains("= 10°"),
            "{e}"
        );
        // A tactical IMU gyrocompasses at 30° but not at 80°.
        assert!(gyrocompass_from_imu(&imu("tactical", 30.0)).is_ok());
        assert!(gyrocompass_from_imu(&imu("tactical", 80.0)).is_err());
        // A datasheet figure overrides the grade's.
        let mut d = imu("navigation", 45.0);
        d.datasheet.gyro_turn_on_bias = Some("0.1deg/h".into());
        let p = gyrocompass_from_imu(&d).unwrap();
        assert!((p.gyro_bias_deg_hr - 0.1).abs() < 1e-12);
        let none = GyrocompassImuInput {
            imu_grade: None,
            ..imu("navigation", 45.0)
        };
        assert!(gyrocompass_from_imu(&none).is_err());
    }
}
