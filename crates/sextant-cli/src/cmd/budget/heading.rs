//! `sextant budget heading`: heading error of a GNSS compass (primer eq. 1.5), gyrocompassing
//! (section 1.4.2) and magnetic heading from tilt error (section 3.5.4).

use anyhow::Result;
use sextant_pipeline::budget::heading::{
    heading_budget, GnssCompassInput, GyrocompassInput, HeadingConfig, MagneticInput,
    DEFAULT_BASELINE_ERR_M,
};

use sextant_pipeline::budget::json::heading_json;

use super::print_json;

/// Arguments of `sextant budget heading`.
#[derive(clap::Args, Debug, Default)]
pub struct HeadingArgs {
    /// GNSS-compass antenna baseline, m.
    #[arg(long, requires = "rel_pos_err_m")]
    pub baseline_m: Option<f64>,
    /// Moving-baseline RTK relative position error across the baseline, 1-σ, m.
    #[arg(long, requires = "baseline_m")]
    pub rel_pos_err_m: Option<f64>,
    /// Error of the baseline's measurement in the body frame (perpendicular), 1-σ, m.
    #[arg(long, default_value_t = DEFAULT_BASELINE_ERR_M)]
    pub baseline_err_m: f64,
    /// Gyro bias for gyrocompassing, °/h.
    #[arg(long, requires = "lat_deg")]
    pub gyro_bias_deg_hr: Option<f64>,
    /// Latitude for gyrocompassing, degrees.
    #[arg(long, requires = "gyro_bias_deg_hr", allow_hyphen_values = true)]
    pub lat_deg: Option<f64>,
    /// Gyro angle random walk, °/√h (with --averaging-s).
    #[arg(long, requires = "averaging_s")]
    pub arw_deg_per_sqrt_hr: Option<f64>,
    /// Gyrocompass averaging time, s.
    #[arg(long, requires = "arw_deg_per_sqrt_hr")]
    pub averaging_s: Option<f64>,
    /// Tilt (pitch/roll) error for the magnetic heading error, degrees.
    #[arg(long, requires = "inclination_deg")]
    pub tilt_err_deg: Option<f64>,
    /// Magnetic inclination (dip), degrees.
    #[arg(long, requires = "tilt_err_deg", allow_hyphen_values = true)]
    pub inclination_deg: Option<f64>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

impl HeadingArgs {
    fn config(&self) -> HeadingConfig {
        HeadingConfig {
            gnss_compass: match (self.baseline_m, self.rel_pos_err_m) {
                (Some(baseline_m), Some(rel_pos_err_m)) => Some(GnssCompassInput {
                    baseline_m,
                    rel_pos_err_m,
                    baseline_err_m: self.baseline_err_m,
                }),
                _ => None,
            },
            gyrocompass: match (self.gyro_bias_deg_hr, self.lat_deg) {
                (Some(gyro_bias_deg_hr), Some(lat_deg)) => Some(GyrocompassInput {
                    gyro_bias_deg_hr,
                    lat_deg,
                    arw_deg_per_sqrt_hr: self.arw_deg_per_sqrt_hr,
                    averaging_s: self.averaging_s,
                }),
                _ => None,
            },
            magnetic: match (self.tilt_err_deg, self.inclination_deg) {
                (Some(tilt_err_deg), Some(inclination_deg)) => Some(MagneticInput {
                    tilt_err_deg,
                    inclination_deg,
                }),
                _ => None,
            },
        }
    }
}

/// Runs `sextant budget heading`.
pub fn run_heading(args: &HeadingArgs) -> Result<()> {
    let v = heading_json(&heading_budget(&args.config())?)?;
    if args.json {
        return print_json(&v);
    }
    let h = |k: &str| v[k]["heading_error_deg"].as_f64().unwrap_or(f64::NAN);
    if v.get("gnss_compass").is_some() {
        println!(
            "GNSS compass (eq. 1.5): {} m baseline, {} m relative position error, {} m baseline \
             error → heading error 1-σ {:.4}°",
            v["gnss_compass"]["baseline_m"],
            v["gnss_compass"]["rel_pos_err_m"],
            v["gnss_compass"]["baseline_err_m"],
            h("gnss_compass")
        );
    }
    if v.get("gyrocompass").is_some() {
        println!(
            "gyrocompass (section 1.4.2): {} °/h at {}° latitude → heading error {:.4}°",
            v["gyrocompass"]["gyro_bias_deg_hr"],
            v["gyrocompass"]["lat_deg"],
            h("gyrocompass")
        );
    }
    if v.get("magnetic").is_some() {
        println!(
            "magnetic (section 3.5.4): {}° tilt error at {}° inclination → worst-case heading \
             error {:.4}°",
            v["magnetic"]["tilt_err_deg"],
            v["magnetic"]["inclination_deg"],
            h("magnetic")
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heading_outputs() {
        let a = HeadingArgs {
            baseline_m: Some(1.0),
            rel_pos_err_m: Some(0.005),
            gyro_bias_deg_hr: Some(0.1),
            lat_deg: Some(45.0),
            ..Default::default()
        };
        let v = heading_json(&heading_budget(&a.config()).unwrap()).unwrap();
        let g = v["gnss_compass"]["heading_error_deg"].as_f64().unwrap();
        assert!((g - 0.005f64.atan().to_degrees()).abs() < 1e-12);
        let c = v["gyrocompass"]["heading_error_deg"].as_f64().unwrap();
        assert!((c - 0.5387).abs() < 1e-3);
        let none = HeadingArgs::default();
        assert!(heading_json(&heading_budget(&none.config()).unwrap()).is_err());
    }
}
