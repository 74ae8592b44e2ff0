//! IMU datasheets as TOML for the INS budget: bias, random walks and optionally the
//! turn-on repeatabilities and scale factors, each key with its unit.

use anyhow::{Context, Result};
use serde::Deserialize;
use sextant::budget::ins::ImuSpec;
use sextant::sensors::noise::{AccelBiasInstability, GyroBiasInstability, ScaleFactor};

/// The IMU TOML file: datasheet values with units in the key names.
#[derive(Deserialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
struct ImuToml {
    accel_bias_mg: f64,
    vrw_m_s_per_sqrt_hr: f64,
    gyro_bias_deg_hr: f64,
    arw_deg_per_sqrt_hr: f64,
    accel_bias_repeatability_mg: Option<f64>,
    gyro_bias_repeatability_deg_hr: Option<f64>,
    accel_scale_factor_ppm: Option<f64>,
    gyro_scale_factor_ppm: Option<f64>,
}

/// A file whose IMU values sit in an `[imu]` table.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct NestedImuToml {
    imu: ImuToml,
}

/// Parses an IMU datasheet: `accel_bias_mg`, `vrw_m_s_per_sqrt_hr`, `gyro_bias_deg_hr`,
/// `arw_deg_per_sqrt_hr`, optionally `accel_bias_repeatability_mg`,
/// `gyro_bias_repeatability_deg_hr`, `accel_scale_factor_ppm`, `gyro_scale_factor_ppm`, at the
/// top level or in an `[imu]` table. Unknown keys and negative values are errors.
pub fn parse_imu_toml(text: &str) -> Result<ImuSpec> {
    let table: toml::Table = toml::from_str(text)?;
    let t = if table.contains_key("imu") {
        toml::from_str::<NestedImuToml>(text)?.imu
    } else {
        toml::from_str::<ImuToml>(text)?
    };
    let mut spec = ImuSpec::from_datasheet(
        t.accel_bias_mg,
        t.vrw_m_s_per_sqrt_hr,
        t.gyro_bias_deg_hr,
        t.arw_deg_per_sqrt_hr,
    )?;
    spec.accel_bias_repeatability = t
        .accel_bias_repeatability_mg
        .map(AccelBiasInstability::from_mg)
        .transpose()
        .context("accel_bias_repeatability_mg")?;
    spec.gyro_bias_repeatability = t
        .gyro_bias_repeatability_deg_hr
        .map(GyroBiasInstability::from_deg_hr)
        .transpose()
        .context("gyro_bias_repeatability_deg_hr")?;
    spec.accel_scale_factor = t
        .accel_scale_factor_ppm
        .map(ScaleFactor::from_ppm)
        .transpose()
        .context("accel_scale_factor_ppm")?;
    spec.gyro_scale_factor = t
        .gyro_scale_factor_ppm
        .map(ScaleFactor::from_ppm)
        .transpose()
        .context("gyro_scale_factor_ppm")?;
    Ok(spec)
}

#[cfg(test)]
mod tests {
    use super::*;
    use sextant::budget::ins::Grade;

    #[test]
    fn imu_toml() {
        let spec = parse_imu_toml(
            "[imu]\naccel_bias_mg = 0.1\nvrw_m_s_per_sqrt_hr = 0.03\ngyro_bias_deg_hr = 1\n\
             arw_deg_per_sqrt_hr = 0.05\ngyro_bias_repeatability_deg_hr = 10\n\
             accel_bias_repeatability_mg = 1\ngyro_scale_factor_ppm = 300\n",
        )
        .unwrap();
        assert_eq!(spec.gyro_bias, Grade::Tactical.spec().gyro_bias);
        assert!((spec.gyro_scale_factor.unwrap().ppm() - 300.0).abs() < 1e-9);
        let flat = parse_imu_toml(
            "accel_bias_mg = 0.1\nvrw_m_s_per_sqrt_hr = 0.03\ngyro_bias_deg_hr = 1\n\
             arw_deg_per_sqrt_hr = 0.05\n",
        )
        .unwrap();
        assert_eq!(flat, Grade::Tactical.spec());
        let err = format!(
            "{:#}",
            parse_imu_toml("[imu]\naccel_bias_mg = 0.1\nvrw = 1\n").unwrap_err()
        );
        assert!(err.contains("vrw"), "{err}");
        let err = format!(
            "{:#}",
            parse_imu_toml(
                "accel_bias_mg = -0.1\nvrw_m_s_per_sqrt_hr = 0.03\ngyro_bias_deg_hr = 1\n\
                 arw_deg_per_sqrt_hr = 0.05\n"
            )
            .unwrap_err()
        );
        assert!(err.contains("≥ 0") && err.contains("-0.1"), "{err}");
    }
}
