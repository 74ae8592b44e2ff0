//! From Allan deviation to filter tuning: an IMU noise configuration and its TOML text.

use alloc::string::String;
use core::fmt::Write;

use super::identify::{AccelDatasheet, GyroDatasheet, NoiseTerms};
use crate::sensors::units::{G0_M_S2, SQRT_S_PER_SQRT_HOUR};

/// IMU noise configuration for the filters, in datasheet units (keys of `[imu.noise]`).
///
/// Built from per-axis identifications by taking, for every term, the worst (largest) axis; the
/// correlation time is that of the axis with the largest bias instability.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ImuNoiseConfig {
    /// Gyro terms, if gyro curves were given.
    pub gyro: Option<GyroDatasheet>,
    /// Accelerometer terms, if accelerometer curves were given.
    pub accel: Option<AccelDatasheet>,
}

/// A sensor's per-axis datasheet record that can be combined across axes.
pub trait SensorNoise: Sized + Copy {
    /// The worst-axis combination of `axes` (`None` for an empty slice).
    fn worst_axis(axes: &[Self]) -> Option<Self>;
}

fn max_opt(values: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    values.flatten().filter(|v| v.is_finite()).reduce(f64::max)
}

/// Index of the axis with the largest `key`.
fn argmax<T>(axes: &[T], key: impl Fn(&T) -> Option<f64>) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, a) in axes.iter().enumerate() {
        if let Some(v) = key(a) {
            if best.is_none_or(|(_, b)| v > b) {
                best = Some((i, v));
            }
        }
    }
    best.map(|(i, _)| i)
}

impl SensorNoise for GyroDatasheet {
    fn worst_axis(axes: &[Self]) -> Option<Self> {
        if axes.is_empty() {
            return None;
        }
        let corr =
            argmax(axes, |a| a.bias_instability_deg_per_hr).and_then(|i| axes[i].bias_corr_time_s);
        Some(GyroDatasheet {
            quantization_urad: max_opt(axes.iter().map(|a| a.quantization_urad)),
            arw_deg_per_sqrt_hr: max_opt(axes.iter().map(|a| a.arw_deg_per_sqrt_hr)),
            bias_instability_deg_per_hr: max_opt(
                axes.iter().map(|a| a.bias_instability_deg_per_hr),
            ),
            bias_corr_time_s: corr,
            rrw_deg_per_hr_per_sqrt_hr: max_opt(axes.iter().map(|a| a.rrw_deg_per_hr_per_sqrt_hr)),
            rate_ramp_deg_per_hr2: max_opt(axes.iter().map(|a| a.rate_ramp_deg_per_hr2)),
        })
    }
}

impl SensorNoise for AccelDatasheet {
    fn worst_axis(axes: &[Self]) -> Option<Self> {
        if axes.is_empty() {
            return None;
        }
        let corr = argmax(axes, |a| a.bias_instability_mg).and_then(|i| axes[i].bias_corr_time_s);
        Some(AccelDatasheet {
            quantization_m_s: max_opt(axes.iter().map(|a| a.quantization_m_s)),
            vrw_m_s_per_sqrt_hr: max_opt(axes.iter().map(|a| a.vrw_m_s_per_sqrt_hr)),
            bias_instability_mg: max_opt(axes.iter().map(|a| a.bias_instability_mg)),
            bias_corr_time_s: corr,
            rrw_m_s2_per_sqrt_hr: max_opt(axes.iter().map(|a| a.rrw_m_s2_per_sqrt_hr)),
            rate_ramp_m_s3: max_opt(axes.iter().map(|a| a.rate_ramp_m_s3)),
        })
    }
}

impl ImuNoiseConfig {
    /// Combines per-axis identifications of gyro curves (rad/s) and accelerometer curves (m/s²);
    /// either slice may be empty.
    pub fn from_axes(gyro: &[NoiseTerms], accel: &[NoiseTerms]) -> Self {
        let g: alloc::vec::Vec<GyroDatasheet> = gyro.iter().map(|t| t.gyro_datasheet()).collect();
        let a: alloc::vec::Vec<AccelDatasheet> =
            accel.iter().map(|t| t.accel_datasheet()).collect();
        ImuNoiseConfig {
            gyro: GyroDatasheet::worst_axis(&g),
            accel: AccelDatasheet::worst_axis(&a),
        }
    }

    /// The `[imu.noise]` TOML table (format: docs/calibration.md): every value a string of a
    /// number and its unit, as the datasheet parser ([`crate::sensors::quantity`]) reads it;
    /// a term that was not identified is written as a comment saying so.
    pub fn to_toml(&self) -> String {
        let mut out = String::from(
            "[imu.noise]\n# From overlapping Allan deviation (IEEE 952 terms); worst axis.\n",
        );
        if let Some(g) = &self.gyro {
            let fields = [
                // ARW in °/√h is the density in °/s/√Hz times 60 (√h = 60 √s).
                (
                    "gyro_noise",
                    g.arw_deg_per_sqrt_hr.map(|v| v / SQRT_S_PER_SQRT_HOUR),
                    "deg/s/rtHz",
                ),
                (
                    "gyro_bias_instability",
                    g.bias_instability_deg_per_hr,
                    "deg/h",
                ),
                ("gyro_bias_corr_time", g.bias_corr_time_s, "s"),
                (
                    "gyro_rate_random_walk",
                    g.rrw_deg_per_hr_per_sqrt_hr,
                    "deg/h/rt-hr",
                ),
                ("gyro_quantization", g.quantization_urad, "urad"),
                ("gyro_rate_ramp", g.rate_ramp_deg_per_hr2, "deg/h/h"),
            ];
            write_fields(&mut out, &fields);
        }
        if let Some(a) = &self.accel {
            let ug = G0_M_S2 * 1e-6;
            let fields = [
                (
                    "accel_noise",
                    a.vrw_m_s_per_sqrt_hr.map(|v| v / SQRT_S_PER_SQRT_HOUR / ug),
                    "ug/rtHz",
                ),
                ("accel_bias_instability", a.bias_instability_mg, "mg"),
                ("accel_bias_corr_time", a.bias_corr_time_s, "s"),
                (
                    "accel_rate_random_walk",
                    a.rrw_m_s2_per_sqrt_hr,
                    "m/s2/rt-hr",
                ),
                ("accel_quantization", a.quantization_m_s, "m/s"),
                ("accel_rate_ramp", a.rate_ramp_m_s3, "m/s2/s"),
            ];
            write_fields(&mut out, &fields);
        }
        out
    }
}

fn write_fields(out: &mut String, fields: &[(&str, Option<f64>, &str)]) {
    for (key, value, unit) in fields {
        // Writing to a String cannot fail.
        let _ = match value {
            Some(v) if v.is_finite() => writeln!(out, "{key} = \"{v:.6e} {unit}\""),
            _ => writeln!(out, "# {key}: not identified on this record"),
        };
    }
}
