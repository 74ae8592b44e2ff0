//! Heading error budgets: a GNSS compass from its baseline and relative position error
//! (primer eq. 1.5), gyrocompassing from the gyro bias and noise at a latitude (section
//! 1.4.2), and the worst-case magnetic heading error from a tilt error at an inclination
//! (section 3.5.4).

use anyhow::{Context, Result};
use sextant::budget::heading::{
    gnss_compass_heading_error_rad, gyrocompass_heading_error_rad, magnetic_heading_error_rad,
};
use sextant::sensors::noise::{AngleRandomWalk, GyroBias};
use sextant::sensors::units::{deg_to_rad, rad_to_deg};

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
}
