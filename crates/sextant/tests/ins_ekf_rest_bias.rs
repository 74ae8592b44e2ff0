//! The gyro bias from the rest before an in-motion alignment: a simulated car stands for 5 s,
//! then drives off; its consumer gyro has a turn-on bias of hundreds of °/h (the size the
//! smoother finds on the rtklibexplorer walk's IMU: about 700, −230, −480 °/h). Right after
//! the velocity-matching alignment the filter's gyro bias must be the true one to within the
//! horizontal Earth rate and the averaging noise (the measurement the rest gives), and inside
//! three of its own 1-σ, whatever the mounting.

mod ins_ekf_support;

use ins_ekf_support::*;
use nalgebra::Vector3;
use sextant::attitude::Euler321;
use sextant::fusion::ins::{GnssIns, HeadingSource, InsParams, MagnetometerUse};
use sextant::sim::rng::SimRng;

const RATE_HZ: f64 = 100.0;
const DEG: f64 = std::f64::consts::PI / 180.0;

/// The support's filter with a consumer gyro's noise, a 500 °/h turn-on σ and the mounting
/// found by velocity matching at walking-speed thresholds.
fn consumer_params() -> InsParams {
    InsParams {
        gyro_arw_deg_per_sqrt_hr: 0.3,
        accel_vrw_m_s_per_sqrt_hr: 0.1,
        gyro_bias_instability_deg_per_hr: 10.0,
        gyro_bias_init_deg_per_hr: 500.0,
        accel_bias_init_mg: 10.0,
        magnetometer: MagnetometerUse::Off,
        auto_mounting: true,
        align_min_speed_m_s: 0.5,
        auto_mounting_min_dv_m_s: 0.8,
        ..params()
    }
}

/// Gyro bias error (vehicle frame, °/h) and the filter's 1-σ right after the alignment.
fn bias_after_alignment(mount_rpy_deg: [f64; 3], seed: u64) -> (Vector3<f64>, Vector3<f64>) {
    let truth = truth(start(35.0), &drive_segments(5.0, 40.0), RATE_HZ);
    let [r, p, y] = mount_rpy_deg;
    let c_sb = *Euler321::from_deg(y, p, r).unwrap().to_dcm().matrix();
    let bias_s = Vector3::new(700.0, -230.0, -480.0) * DEG / 3600.0;
    let noise = ImuNoise {
        arw_deg_sqrt_hr: 0.3,
        vrw_m_s_sqrt_hr: 0.1,
        gyro_bias_rad_s: bias_s,
        accel_bias_m_s2: Vector3::new(3e-3, -2e-3, 4e-3) * 9.80665,
    };
    let mut rng = SimRng::stream(seed, 5);
    let mut f = GnssIns::<15>::new(consumer_params()).unwrap();
    for (k, s) in truth.iter().enumerate().skip(1) {
        let mut inc = s.inc;
        inc.delta_theta_b_rad = c_sb * inc.delta_theta_b_rad;
        inc.delta_v_b_m_s = c_sb * inc.delta_v_b_m_s;
        f.imu(s.t_s, &noise.corrupt(&inc, &mut rng)).unwrap();
        if k % 20 == 0 {
            let sig = Vector3::new(0.3, 0.3, 0.6);
            f.gnss(&fix(s, &sig, 0.05, &mut rng));
        }
        let sol = f.solution();
        if sol.flags.aligned {
            assert_eq!(sol.heading_source, Some(HeadingSource::VelocityMatching));
            // The filter's body frame is the one of the mounting it found (a few degrees from
            // the true one): the sensor bias resolved there is what it must estimate.
            let m = f.mounting();
            let c_found = *Euler321::from_deg(m.rpy_deg[2], m.rpy_deg[1], m.rpy_deg[0])
                .unwrap()
                .to_dcm()
                .matrix();
            let err = sol.state.gyro_bias_rad_s - c_found.transpose() * bias_s;
            return (err / DEG * 3600.0, sol.sigma_gyro_bias_rad_s / DEG * 3600.0);
        }
    }
    panic!("never aligned");
}

#[test]
fn a_turn_on_bias_of_700_deg_per_hour_is_known_at_the_alignment() {
    for (mount, seed) in [
        ([0.0, 0.0, 0.0], 1),
        ([0.0, 3.0, 90.0], 2),
        ([180.0, 0.0, 180.0], 3),
    ] {
        let (err, sigma) = bias_after_alignment(mount, seed);
        println!(
            "mount {mount:?}: bias error {:.1?} °/h, 1-σ {:.1?} °/h",
            err.as_slice(),
            sigma.as_slice()
        );
        for i in 0..3 {
            // Horizontal Earth rate at 35° N: 12.3 °/h (its azimuth is unknown at rest), the
            // averaging noise of 5 s at 0.3 °/√h: 8 °/h. Without the rest the error would be
            // the whole bias (700 °/h on x) and σ the prior 500 °/h.
            assert!(err[i].abs() < 40.0, "axis {i}: {err}");
            assert!(
                err[i].abs() < 3.0 * sigma[i] + 20.0,
                "axis {i}: {err} vs σ {sigma}"
            );
            assert!(sigma[i] < 30.0, "axis {i}: σ {sigma}");
        }
    }
}
