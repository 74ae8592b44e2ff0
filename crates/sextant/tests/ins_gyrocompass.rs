//! Gyrocompassing in the GNSS/INS filter: a simulated navigation-grade IMU (primer Table 3.2
//! through `sim::imu_model`'s preset) at rest for 5 minutes at 45° latitude. The reference
//! numbers are the filter's own prediction from the grade (budget section 1.4.2) against the
//! spread of the headings a Monte Carlo of seeded runs actually gets.

use nalgebra::Vector3;
use sextant::attitude::Euler321;
use sextant::earth::wgs84::OMEGA_IE_RAD_S;
use sextant::earth::{normal_gravity, Lla};
use sextant::fusion::ins::{
    gyrocompass_sigma_rad, GnssIns15, GnssMeasurement, HeadingSource, InsFilterError, InsParams,
    MagnetometerUse,
};
use sextant::ins::ImuIncrement;
use sextant::sim::imu_model::{ImuErrorModel, ImuGrade, ImuSimulator};

const LAT_DEG: f64 = 45.0;
const STATIC_S: f64 = 300.0;
const YAW_DEG: f64 = 30.0;

/// The filter's parameters for a navigation-grade IMU (the Table 3.2 row) with gyrocompassing.
fn params(grade: ImuGrade) -> InsParams {
    let (acc_bias_mg, vrw, gyro_bias_deg_h, arw) = grade.table_3_2();
    InsParams {
        gyro_arw_deg_per_sqrt_hr: arw,
        accel_vrw_m_s_per_sqrt_hr: vrw,
        gyro_bias_instability_deg_per_hr: gyro_bias_deg_h,
        gyro_bias_init_deg_per_hr: gyro_bias_deg_h,
        accel_bias_instability_mg: acc_bias_mg,
        accel_bias_init_mg: acc_bias_mg,
        magnetometer: MagnetometerUse::Off,
        align_static_time_s: STATIC_S,
        gyrocompass: true,
        ..InsParams::default()
    }
}

/// One static run at `rate_hz` with IMU seed `seed`: the yaw error (rad) and the yaw 1-σ
/// (rad) at alignment, or the filter's error.
fn run(grade: ImuGrade, rate_hz: f64, seed: u64) -> Result<(f64, f64), InsFilterError> {
    let lat = LAT_DEG.to_radians();
    let lla = Lla::new(lat, 0.2, 100.0).unwrap();
    let q_nb = Euler321::new(YAW_DEG.to_radians(), 0.01, -0.02)
        .unwrap()
        .to_quat();
    let w_n = Vector3::new(OMEGA_IE_RAD_S * lat.cos(), 0.0, -OMEGA_IE_RAD_S * lat.sin());
    let g = normal_gravity(lat, 100.0).unwrap();
    let (w_b, f_b) = (
        q_nb.inverse() * w_n,
        q_nb.inverse() * Vector3::new(0.0, 0.0, -g),
    );
    let dt = 1.0 / rate_hz;
    let mut imu = ImuSimulator::new(ImuErrorModel::preset(grade), rate_hz, seed).unwrap();
    let mut ekf = GnssIns15::new(params(grade)).unwrap();
    let n = (STATIC_S * rate_hz) as usize + 2 * rate_hz as usize;
    for k in 1..=n {
        let t = k as f64 * dt;
        let m = imu.measure(t, &(w_b * dt), &(f_b * dt));
        ekf.imu(
            t,
            &ImuIncrement::from_rates(&m.gyro_rad_s, &m.accel_m_s2, dt),
        )?;
        if k % rate_hz as usize == 0 {
            ekf.gnss(&GnssMeasurement {
                t_s: t,
                lat_rad: lla.lat_rad(),
                lon_rad: lla.lon_rad(),
                alt_m: lla.alt_m(),
                sigma_ned_m: Vector3::repeat(1.0),
                v_ned_m_s: Some(Vector3::zeros()),
                sigma_v_ned_m_s: Vector3::repeat(0.05),
            });
        }
        if ekf.is_aligned() {
            let sol = ekf.solution();
            assert_eq!(sol.heading_source, Some(HeadingSource::Gyrocompass));
            let err = sextant::math::wrap_pi(sol.euler().yaw_rad() - YAW_DEG.to_radians());
            return Ok((err, sol.sigma_att_ned_rad.z));
        }
    }
    panic!("never aligned in {n} samples");
}

#[test]
fn five_minutes_static_navigation_grade_is_within_twice_the_predicted_sigma() {
    let (err, sigma) = run(ImuGrade::Navigation, 100.0, 7).unwrap();
    let predicted =
        gyrocompass_sigma_rad(&params(ImuGrade::Navigation), 45f64.to_radians(), 300.0).unwrap();
    // 0.01 °/h bias and 0.01 °/√h over 300 s against 15.04 °/h · cos 45°: 0.194°.
    assert!(
        (predicted.to_degrees() - 0.194).abs() < 0.002,
        "{}",
        predicted.to_degrees()
    );
    assert!(
        (sigma - predicted).abs() < 0.02 * predicted,
        "{sigma} vs {predicted}"
    );
    eprintln!(
        "yaw error {:.4}°, predicted σ {:.4}°",
        err.to_degrees(),
        sigma.to_degrees()
    );
    assert!(
        err.abs() < 2.0 * sigma,
        "yaw error {}° vs σ {}°",
        err.to_degrees(),
        sigma.to_degrees()
    );
}

#[test]
fn the_predicted_sigma_matches_a_monte_carlo_of_100_runs() {
    // The error's spread does not depend on the sample rate (the ARW averages as ARW/√T), so
    // the 100 runs go at 10 Hz; bench/integrity/gyrocompass_mc.sh runs them through
    // `sextant simulate` and `sextant ins` at 100 Hz.
    let runs: Vec<(f64, f64)> = (0..100)
        .map(|seed| run(ImuGrade::Navigation, 10.0, 1000 + seed).unwrap())
        .collect();
    let rms = (runs.iter().map(|(e, _)| e * e).sum::<f64>() / runs.len() as f64).sqrt();
    let sigma = runs[0].1;
    let ratio = sigma / rms;
    eprintln!(
        "predicted σ {:.4}°, Monte Carlo RMS {:.4}° (100 runs), ratio {ratio:.3}",
        sigma.to_degrees(),
        rms.to_degrees()
    );
    assert!(
        (0.8..=1.2).contains(&ratio),
        "predicted {sigma} vs Monte Carlo RMS {rms}"
    );
}

#[test]
fn an_industrial_grade_imu_is_refused() {
    let e = run(ImuGrade::Industrial, 10.0, 1).unwrap_err();
    assert!(
        matches!(e, InsFilterError::GyrocompassRefused { sigma_deg, .. } if sigma_deg > 10.0),
        "{e}"
    );
    assert!(e.to_string().contains("gyrocompassing refused"), "{e}");
}
