//! `sextant budget heading`: heading error of a GNSS compass (primer eq. 1.5), gyrocompassing
//! (section 1.4.2) and magnetic heading from tilt error (section 3.5.4). `--gyrocompass`
//! predicts the gyrocompass from an IMU grade or datasheet as `sextant ins --gyrocompass` does.

use anyhow::Result;
use sextant_pipeline::budget::heading::{
    heading_budget, GnssCompassInput, GyrocompassImuInput, GyrocompassInput, HeadingConfig,
    MagneticInput, DEFAULT_BASELINE_ERR_M,
};
use sextant_pipeline::ins::Datasheet;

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
    #[arg(long, allow_hyphen_values = true)]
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
    /// Predict the gyrocompass as `sextant ins --gyrocompass` does, from --imu-grade and/or
    /// --gyro-noise / --gyro-turn-on-bias at --lat-deg; refused like the filter when the
    /// predicted 1-σ exceeds 10°.
    #[arg(long, requires = "lat_deg")]
    pub gyrocompass: bool,
    /// IMU grade of primer Table 3.2 for --gyrocompass: consumer, industrial, tactical,
    /// navigation.
    #[arg(long, requires = "gyrocompass")]
    pub imu_grade: Option<String>,
    /// Gyro noise density or ARW for --gyrocompass (0.0038deg/s/rtHz, 0.23deg/rthr).
    #[arg(long, value_name = "DENSITY", requires = "gyrocompass")]
    pub gyro_noise: Option<String>,
    /// Gyro turn-on bias 1-σ for --gyrocompass (10deg/h).
    #[arg(long, value_name = "RATE", requires = "gyrocompass")]
    pub gyro_turn_on_bias: Option<String>,
    /// Static time for --gyrocompass, s (default 300, as `sextant ins --gyrocompass`).
    #[arg(long, requires = "gyrocompass")]
    pub static_time_s: Option<f64>,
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

    fn gyrocompass_imu(&self) -> Option<GyrocompassImuInput> {
        Some(GyrocompassImuInput {
            imu_grade: self.imu_grade.clone(),
            datasheet: Datasheet {
                gyro_noise: self.gyro_noise.clone(),
                gyro_turn_on_bias: self.gyro_turn_on_bias.clone(),
                ..Datasheet::default()
            },
            lat_deg: self.lat_deg.filter(|_| self.gyrocompass)?,
            static_time_s: self.static_time_s,
        })
    }
}

/// Runs `sextant budget heading`.
pub fn run_heading(args: &HeadingArgs) -> Result<()> {
    let v = heading_json(
        &heading_budget(&args.config())?,
        args.gyrocompass_imu().as_ref(),
    )?;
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
    if let Some(g) = v.get("gyrocompass_imu") {
        println!(
            "gyrocompass as `sextant ins --gyrocompass` (section 1.4.2): {} °/h turn-on bias, {} \
             °/√h ARW, {} s static at {}° latitude → heading 1-σ {:.4}° (limit {}°)",
            g["gyro_bias_deg_hr"],
            g["arw_deg_per_sqrt_hr"],
            g["static_time_s"],
            g["lat_deg"],
            g["heading_sigma_deg"].as_f64().unwrap_or(f64::NAN),
            g["limit_deg"]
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
    use sextant_pipeline::budget::heading::HeadingReport;

    #[test]
    fn heading_outputs() {
        let a = HeadingArgs {
            baseline_m: Some(1.0),
            rel_pos_err_m: Some(0.005),
            gyro_bias_deg_hr: Some(0.1),
            lat_deg: Some(45.0),
            ..Default::default()
        };
        let v = heading_json(&heading_budget(&a.config()).unwrap(), None).unwrap();
        let g = v["gnss_compass"]["heading_error_deg"].as_f64().unwrap();
        assert!((g - 0.005f64.atan().to_degrees()).abs() < 1e-12);
        let c = v["gyrocompass"]["heading_error_deg"].as_f64().unwrap();
        assert!((c - 0.5387).abs() < 1e-3);
        let none = HeadingArgs::default();
        assert!(heading_json(&heading_budget(&none.config()).unwrap(), None).is_err());
    }

    #[test]
    fn gyrocompass_from_the_imu_grade() {
        let a = HeadingArgs {
            gyrocompass: true,
            imu_grade: Some("navigation".into()),
            lat_deg: Some(45.0),
            ..Default::default()
        };
        let imu = a.gyrocompass_imu();
        let v = heading_json(&heading_budget(&a.config()).unwrap(), imu.as_ref()).unwrap();
        let s = v["gyrocompass_imu"]["heading_sigma_deg"].as_f64().unwrap();
        // The filter's prediction for this IMU (docs/gnss_ins.md, "Gyrocompassing": 0.194°).
        assert!((s - 0.194).abs() < 5e-4, "{v}");
        assert!(v.get("gyrocompass").is_none());
        let refused = HeadingArgs {
            imu_grade: Some("industrial".into()),
            ..a
        };
        let imu = refused.gyrocompass_imu();
        let e = heading_json(&HeadingReport::default(), imu.as_ref()).unwrap_err();
        assert!(format!("{e:#}").contains("gyrocompassing refused"), "{e:#}");
    }
}
