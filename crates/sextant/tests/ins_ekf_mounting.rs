//! GNSS/INS without a known mounting ([`InsParams::auto_mounting`]): simulated car drives with
//! the IMU turned in yaw, pitched by a few degrees or upside down, a consumer MEMS bias
//! (primer Table 3.2: 100 °/h, 10 mg), GNSS with or without velocity. The filter must find
//! the mounting (velocity matching, then the mounting states through the non-holonomic
//! constraint) and navigate as well as with the mounting given.

mod ins_ekf_support;

use ins_ekf_support::*;
use nalgebra::{Matrix3, Vector3};
use sextant::attitude::Euler321;
use sextant::fusion::ins::{GnssIns, HeadingSource, InsParams, MagnetometerUse};
use sextant::sim::rng::SimRng;
use sextant::sim::trajectory::segments::{Segment, TurnRate};

const RATE_HZ: f64 = 100.0;
/// GNSS at 5 Hz.
const GNSS_EVERY: usize = 20;
const DEG: f64 = std::f64::consts::PI / 180.0;

/// A consumer MEMS IMU: Table 3.2's turn-on biases, a datasheet-like white noise.
fn consumer() -> ImuNoise {
    ImuNoise {
        arw_deg_sqrt_hr: 0.3,
        vrw_m_s_sqrt_hr: 0.1,
        gyro_bias_rad_s: Vector3::new(80.0, -100.0, 60.0) * DEG / 3600.0,
        accel_bias_m_s2: Vector3::new(8e-3, -10e-3, 6e-3) * 9.80665,
    }
}

/// The car profile's keys (NHC, mounting states) with the consumer grade's figures.
fn car_params() -> InsParams {
    InsParams {
        gyro_arw_deg_per_sqrt_hr: 0.3,
        accel_vrw_m_s_per_sqrt_hr: 0.1,
        gyro_bias_instability_deg_per_hr: 10.0,
        gyro_bias_corr_time_s: 300.0,
        accel_bias_instability_mg: 0.5,
        accel_bias_corr_time_s: 300.0,
        gyro_bias_init_deg_per_hr: 100.0,
        accel_bias_init_mg: 10.0,
        compensation: sextant::ins::Compensation::Precompensated,
        magnetometer: MagnetometerUse::Off,
        auto_mounting: true,
        nhc_enabled: true,
        estimate_mounting: true,
        mounting_sigma_deg: 3.0,
        align_min_speed_m_s: 0.2,
        auto_mounting_min_dv_m_s: 0.2,
        align_course_sigma_deg: 3.0,
        ..InsParams::default()
    }
}

struct Outcome {
    aligned_at_s: f64,
    h_rms_m: f64,
    yaw_rms_deg: f64,
    mounting_err_deg: f64,
    mounting_sigma_deg: [f64; 3],
}

/// Runs the car drive with the IMU at `mount_rpy_deg` (roll, pitch, yaw of the sensor from
/// the vehicle), errors after `settle_s` of alignment.
fn drive(mount_rpy_deg: [f64; 3], with_velocity: bool, seed: u64) -> Outcome {
    let fixes = Fixes {
        every: GNSS_EVERY,
        sigma_m: 0.5,
        with_velocity,
    };
    drive_on(&drive_segments(5.0, 150.0), mount_rpy_deg, fixes, seed)
}

/// The GNSS of a run: a fix every `every` IMU samples with position σ `sigma_m` (N, E; twice
/// that down), velocity (σ 0.05 m/s) or not.
#[derive(Clone, Copy)]
struct Fixes {
    every: usize,
    sigma_m: f64,
    with_velocity: bool,
}

fn drive_on(segments: &[Segment], mount_rpy_deg: [f64; 3], fixes: Fixes, seed: u64) -> Outcome {
    let with_velocity = fixes.with_velocity;
    let truth = truth(start(35.0), segments, RATE_HZ);
    let [r, p, y] = mount_rpy_deg;
    let c_sb = *Euler321::from_deg(y, p, r).unwrap().to_dcm().matrix();
    let noise = consumer();
    let mut rng = SimRng::stream(seed, 3);
    let mut f = GnssIns::<18>::new(car_params()).unwrap();
    let (mut aligned_at, mut sum2, mut yaw2, mut n) = (f64::NAN, 0.0, 0.0, 0usize);
    for (k, s) in truth.iter().enumerate().skip(1) {
        let mut inc = s.inc;
        inc.delta_theta_b_rad = c_sb * inc.delta_theta_b_rad;
        inc.delta_v_b_m_s = c_sb * inc.delta_v_b_m_s;
        f.imu(s.t_s, &noise.corrupt(&inc, &mut rng)).unwrap();
        if k % fixes.every == 0 {
            let sig = Vector3::new(fixes.sigma_m, fixes.sigma_m, 2.0 * fixes.sigma_m);
            let mut m = fix(s, &sig, 0.05, &mut rng);
            if !with_velocity {
                m.v_ned_m_s = None;
            }
            f.gnss(&m);
        }
        let sol = f.solution();
        if sol.flags.aligned && aligned_at.is_nan() {
            aligned_at = s.t_s;
        }
        if sol.flags.aligned && s.t_s > aligned_at + 30.0 {
            let (dr, _, psi) = error(&sol, s);
            sum2 += dr.x * dr.x + dr.y * dr.y;
            yaw2 += psi.z * psi.z;
            n += 1;
        }
    }
    assert_eq!(
        f.solution().heading_source,
        Some(HeadingSource::VelocityMatching)
    );
    let m = f.mounting();
    let c_est = *Euler321::from_deg(m.rpy_deg[2], m.rpy_deg[1], m.rpy_deg[0])
        .unwrap()
        .to_dcm()
        .matrix();
    let rel: Matrix3<f64> = c_est * c_sb.transpose();
    let err = ((rel.trace() - 1.0) * 0.5)
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees();
    let out = Outcome {
        aligned_at_s: aligned_at,
        h_rms_m: (sum2 / n as f64).sqrt(),
        yaw_rms_deg: (yaw2 / n as f64).sqrt().to_degrees(),
        mounting_err_deg: err,
        mounting_sigma_deg: m.sigma_deg,
    };
    println!(
        "mount {mount_rpy_deg:?} velocity {with_velocity}: aligned {:.2} s, found {:?} (σ {:?}), error {:.2}°, horizontal RMS {:.3} m, yaw RMS {:.3}°",
        out.aligned_at_s, m.rpy_deg, m.sigma_deg, out.mounting_err_deg, out.h_rms_m, out.yaw_rms_deg
    );
    out
}

/// The drive starts moving at 5 s (after the hold) and reaches 1 m/s at 5.67 s (1.5 m/s²):
/// alignment by `max_aligned_s`. Bounds: about three times the values measured when the test
/// was written (printed by `--nocapture`: mounting 0.32° / 0.18° / 0.13° off — mostly the roll
/// about the direction of travel, which the NHC cannot see —, horizontal RMS 0.095 / 0.093 /
/// 0.19 m, yaw RMS 0.018° / 0.033° / 0.041°, aligned 5.8 / 6.0 / 9.0 s).
fn check(o: &Outcome, max_aligned_s: f64, max_mount_deg: f64, max_h_m: f64) {
    assert!(
        o.aligned_at_s < max_aligned_s,
        "aligned at {}",
        o.aligned_at_s
    );
    assert!(
        o.mounting_err_deg < max_mount_deg,
        "mounting error {}",
        o.mounting_err_deg
    );
    // The reported σ covers the error (3σ of the largest axis).
    let s = o.mounting_sigma_deg.iter().cloned().fold(0.0, f64::max);
    assert!(
        o.mounting_err_deg < 3.0 * s.max(0.05),
        "{} vs σ {s}",
        o.mounting_err_deg
    );
    assert!(o.h_rms_m < max_h_m, "horizontal RMS {}", o.h_rms_m);
    assert!(o.yaw_rms_deg < 0.15, "yaw RMS {}", o.yaw_rms_deg);
}

#[test]
fn yaw_mount_of_90_degrees_with_a_pitch_of_3() {
    let o = drive([0.0, 3.0, 90.0], true, 1);
    check(&o, 7.0, 0.5, 0.3);
}

#[test]
fn upside_down_and_turned_180_degrees() {
    let o = drive([180.0, -2.0, 180.0], true, 2);
    check(&o, 7.0, 0.5, 0.3);
}

#[test]
fn positions_only_with_a_yaw_mount_of_minus_90() {
    // Velocity from 2 s of 5 Hz fixes (σ 0.5 m): σ_v ≈ 0.27 m/s, so the velocity match waits
    // for Δv ≥ 2 σ_v / 0.15 rad ≈ 3.6 m/s (2.4 s at 1.5 m/s²) and the slope lags by 1 s.
    let o = drive([0.0, 0.0, -90.0], false, 3);
    check(&o, 9.5, 1.0, 0.6);
}

/// A slow wheeled rover (0.3 m/s, turns at 5 °/s) with a 200 Hz-class IMU turned 90° in yaw
/// and positions only at 20 Hz (σ 2 cm): the car profile's keys must align it (σ_v of the
/// fix slope ≈ 4 mm/s, so Δv = 0.2 m/s is enough for the velocity match).
fn slow_rover() -> Outcome {
    let mut segs = vec![Segment::Hold { duration_s: 5.0 }];
    for k in 0..4 {
        segs.push(Segment::Accelerate {
            speed_m_s: 0.3,
            accel_m_s2: Some(0.2),
        });
        segs.push(Segment::Hold { duration_s: 20.0 });
        segs.push(Segment::Turn {
            by_rad: if k % 2 == 0 { 90f64 } else { -90f64 }.to_radians(),
            rate: TurnRate::Rate(5f64.to_radians()),
            coordinated: false,
        });
    }
    let fixes = Fixes {
        every: 5,
        sigma_m: 0.02,
        with_velocity: false,
    };
    drive_on(&segs, [0.0, 0.0, 90.0], fixes, 4)
}

/// The rover aligns 1.85 s after it starts moving (0.2 m/s at 6 s) and navigates: measured
/// horizontal RMS 0.007 m, vehicle yaw RMS 0.27°.
#[test]
fn slow_rover_with_positions_only_and_a_90_degree_yaw_mount() {
    let o = slow_rover();
    assert!(o.aligned_at_s < 7.5, "aligned at {}", o.aligned_at_s);
    assert!(o.h_rms_m < 0.05, "horizontal RMS {}", o.h_rms_m);
    assert!(o.yaw_rms_deg < 0.8, "yaw RMS {}", o.yaw_rms_deg);
}

/// Open problem: at 0.3 m/s the sensor's own yaw is hardly observable, the found mounting stays
/// 7° off in yaw (83° for 90°) while the filter reports a 1-σ of 1°: the mounting σ is
/// over-confident when the accelerations are this small.
#[test]
#[ignore = "open: the mounting σ of a 0.3 m/s rover is over-confident (7° error, 1° σ)"]
fn slow_rover_mounting_is_inside_its_sigma() {
    check(&slow_rover(), 7.5, 2.0, 0.05);
}
