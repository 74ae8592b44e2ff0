//! Gyrocompassing (primer sections 1.4.2 and 1.9.4): static alignment of the yaw from the
//! Earth rate, after leveling from gravity.
//!
//! At rest the gyros measure the Earth rate, `ω_b = C_bn ω_ie^n` with
//! `ω_ie^n = (Ω cos φ, 0, −Ω sin φ)`: its horizontal part points north. With roll and pitch
//! from the mean specific force, the yaw is the one that turns the mean gyro rate's
//! horizontal projection onto north.
//!
//! The heading error comes from the rate error across north: the gyro turn-on bias and the
//! angle random walk averaged over the static time, `δψ = atan(√(b² + ARW²/T) / (Ω cos φ))`
//! ([`crate::budget::heading::gyrocompass_heading_error_rad`], per axis: only the component
//! across north turns the sensed north). The leveling error couples the vertical Earth rate in
//! as well (`δθ tan φ`, about `b_a / g · tan φ`: 10⁻⁵ rad for a navigation-grade accelerometer
//! at 45°), which is neglected.

use super::alignment::yaw_for_azimuth;
use super::error::InsFilterError;
use super::params::InsParams;
use crate::budget::heading::gyrocompass_heading_error_rad;
use crate::sensors::noise::{AngleRandomWalk, GyroBias};
use nalgebra::Vector3;

/// The yaw (rad) at which the mean body rate `mean_omega_b_rad_s` of a static IMU points its
/// horizontal part north, at the given roll and pitch (rad).
pub fn gyrocompass_yaw_rad(
    roll_rad: f64,
    pitch_rad: f64,
    mean_omega_b_rad_s: &Vector3<f64>,
) -> f64 {
    yaw_for_azimuth(roll_rad, pitch_rad, mean_omega_b_rad_s, 0.0)
}

/// The predicted 1-σ heading error (rad) of gyrocompassing with the IMU of `params` (its gyro
/// turn-on bias `gyro_bias_init_deg_per_hr` and ARW `gyro_arw_deg_per_sqrt_hr`) at latitude
/// `lat_rad` after `averaging_s` of static data.
///
/// # Errors
/// [`InsFilterError::Param`] for a latitude at a pole, a non-positive averaging time or
/// invalid noise figures.
pub fn gyrocompass_sigma_rad(
    params: &InsParams,
    lat_rad: f64,
    averaging_s: f64,
) -> Result<f64, InsFilterError> {
    let param = |name, value, expected| InsFilterError::Param {
        name,
        value,
        expected,
    };
    let bias = GyroBias::from_deg_hr(params.gyro_bias_init_deg_per_hr).map_err(|_| {
        param(
            "gyro_bias_init_deg_per_hr",
            params.gyro_bias_init_deg_per_hr,
            "a finite value ≥ 0",
        )
    })?;
    let arw =
        AngleRandomWalk::from_deg_per_sqrt_hr(params.gyro_arw_deg_per_sqrt_hr).map_err(|_| {
            param(
                "gyro_arw_deg_per_sqrt_hr",
                params.gyro_arw_deg_per_sqrt_hr,
                "a finite value ≥ 0",
            )
        })?;
    gyrocompass_heading_error_rad(bias, lat_rad, Some((arw, averaging_s))).map_err(|_| {
        param(
            "latitude for gyrocompassing (rad)",
            lat_rad,
            "strictly between −π/2 and π/2, with a positive static time",
        )
    })
}

/// The predicted 1-σ heading error (rad) of [`gyrocompass_sigma_rad`], or the refusal
/// [`InsFilterError::GyrocompassRefused`] when it exceeds `gyrocompass_max_sigma_deg` (gyros
/// too poor, or the latitude too high): the test the filter's alignment applies, and the
/// prediction `sextant budget heading --gyrocompass` prints.
///
/// # Errors
/// The refusal, or the errors of [`gyrocompass_sigma_rad`].
pub fn gyrocompass_sigma_within_limit_rad(
    params: &InsParams,
    lat_rad: f64,
    averaging_s: f64,
) -> Result<f64, InsFilterError> {
    let sigma_rad = gyrocompass_sigma_rad(params, lat_rad, averaging_s)?;
    let limit_rad = params.gyrocompass_max_sigma_deg.to_radians();
    if sigma_rad > limit_rad {
        return Err(InsFilterError::GyrocompassRefused {
            sigma_deg: sigma_rad.to_degrees(),
            limit_deg: params.gyrocompass_max_sigma_deg,
            lat_deg: lat_rad.to_degrees(),
        });
    }
    Ok(sigma_rad)
}

/// The gyrocompass yaw and its predicted 1-σ, or the refusal of
/// [`gyrocompass_sigma_within_limit_rad`].
pub(crate) fn align(
    params: &InsParams,
    roll_rad: f64,
    pitch_rad: f64,
    mean_omega_b_rad_s: &Vector3<f64>,
    lat_rad: f64,
    averaging_s: f64,
) -> Result<(f64, f64), InsFilterError> {
    let sigma_rad = gyrocompass_sigma_within_limit_rad(params, lat_rad, averaging_s)?;
    Ok((
        gyrocompass_yaw_rad(roll_rad, pitch_rad, mean_omega_b_rad_s),
        sigma_rad,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attitude::Euler321;
    use crate::earth::wgs84::OMEGA_IE_RAD_S;

    #[test]
    fn the_earth_rate_gives_back_the_yaw() {
        let lat = 0.8_f64;
        let w_n = Vector3::new(OMEGA_IE_RAD_S * lat.cos(), 0.0, -OMEGA_IE_RAD_S * lat.sin());
        for yaw in [-3.0_f64, -1.2, 0.0, 0.4, 2.9] {
            let q = Euler321::new(yaw, 0.05, -0.1).unwrap().to_quat();
            let w_b = q.inverse() * w_n;
            let got = gyrocompass_yaw_rad(-0.1, 0.05, &w_b);
            assert!(
                crate::math::wrap_pi(got - yaw).abs() < 1e-12,
                "{got} vs {yaw}"
            );
        }
    }

    #[test]
    fn consumer_gyros_and_the_pole_are_refused() {
        let mut p = InsParams {
            gyro_bias_init_deg_per_hr: 0.01,
            gyro_arw_deg_per_sqrt_hr: 0.01,
            ..InsParams::default()
        };
        let w = Vector3::new(5e-5, 0.0, -5e-5);
        assert!(align(&p, 0.0, 0.0, &w, 0.785, 300.0).is_ok());
        let e = align(&p, 0.0, 0.0, &w, 1.5706, 300.0).unwrap_err();
        assert!(
            matches!(e, InsFilterError::GyrocompassRefused { .. }),
            "{e}"
        );
        p.gyro_bias_init_deg_per_hr = 100.0;
        let e = align(&p, 0.0, 0.0, &w, 0.785, 300.0).unwrap_err();
        assert!(e.to_string().contains("gyrocompass"), "{e}");
    }
}
