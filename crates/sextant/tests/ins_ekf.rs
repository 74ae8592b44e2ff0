//! GNSS/INS filter scenarios on simulated truth (sextant::sim: exact increments of a car
//! drive) with a noisy mid-grade IMU: self-alignment, outliers, outage, delayed fixes,
//! dual-antenna heading at rest, magnetometer start, bad input.

mod ins_ekf_support;

use ins_ekf_support::*;
use nalgebra::Vector3;
use sextant::fusion::ins::{
    GnssIns15, HeadingMeasurement, HeadingSource, InsFilterError, InsParams, NominalState, Verdict,
};
use sextant::ins::ImuIncrement;
use sextant::sim::rng::SimRng;

const RATE_HZ: f64 = 50.0;
/// GNSS every 10th IMU sample: 5 Hz.
const GNSS_EVERY: usize = 10;

fn horizontal(dr: &Vector3<f64>) -> f64 {
    dr.x.hypot(dr.y)
}

#[test]
fn self_aligns_with_the_magnetometer_and_tracks_a_drive() {
    let truth = truth(start(40.0), &drive_segments(10.0, 120.0), RATE_HZ);
    let mut f = GnssIns15::new(params()).unwrap();
    let (mut sum2, mut n, mut yaw2) = (0.0, 0usize, 0.0);
    let mut static_seen = false;
    run(&mut f, &truth, 1, GNSS_EVERY, &|_| true, &mut |f, s, m| {
        if let Some(m) = m {
            f.gnss(&m);
        }
        let sol = f.solution();
        if sol.flags.aligned && s.t_s > 30.0 {
            let (dr, _, psi) = error(&sol, s);
            sum2 += horizontal(&dr).powi(2);
            yaw2 += psi.z.powi(2);
            n += 1;
        }
        static_seen |= sol.flags.static_detected;
    });
    let sol = f.solution();
    assert_eq!(sol.heading_source, Some(HeadingSource::Magnetometer));
    assert!(
        static_seen,
        "the 10 s parked start must be detected as static"
    );
    let h_rms = (sum2 / n as f64).sqrt();
    let yaw_rms = (yaw2 / n as f64).sqrt().to_degrees();
    println!("horizontal RMS {h_rms:.3} m, yaw RMS {yaw_rms:.3}°");
    assert!(h_rms < 1.0, "{h_rms}");
    assert!(yaw_rms < 0.3, "{yaw_rms}");
    assert!(sol.flags.heading_observable);
}

#[test]
fn ten_percent_of_fixes_displaced_by_50_m_are_all_rejected() {
    let truth = truth(start(10.0), &drive_segments(10.0, 90.0), RATE_HZ);
    let mut f = GnssIns15::new(params()).unwrap();
    let mut rng = SimRng::stream(99, 7);
    let (mut bad, mut bad_flagged, mut good, mut good_used) = (0, 0, 0, 0);
    let mut max_err: f64 = 0.0;
    run(&mut f, &truth, 2, GNSS_EVERY, &|_| true, &mut |f, s, m| {
        if let Some(mut m) = m {
            let aligned = f.is_aligned();
            let outlier = aligned && rng.uniform() < 0.1;
            if outlier {
                let a = rng.uniform() * std::f64::consts::TAU;
                m.lat_rad += 50.0 * a.cos() / 6.37e6;
                m.lon_rad += 50.0 * a.sin() / (6.37e6 * m.lat_rad.cos());
            }
            let o = f.gnss(&m);
            if outlier {
                bad += 1;
                bad_flagged += usize::from(o.main.verdict == Verdict::RejectedGate);
            } else if aligned {
                good += 1;
                good_used += usize::from(o.main.verdict.used());
            }
        }
        let sol = f.solution();
        if sol.flags.aligned && s.t_s > 20.0 {
            max_err = max_err.max(horizontal(&error(&sol, s).0));
        }
    });
    println!("outliers {bad_flagged}/{bad} flagged, good {good_used}/{good} used, max error {max_err:.2} m");
    assert!(bad > 30);
    assert_eq!(bad_flagged, bad, "every displaced fix must be rejected");
    assert!(good_used as f64 > 0.97 * good as f64);
    assert!(max_err < 3.0, "no divergence: {max_err}");
}

#[test]
fn outage_of_120_s_stays_within_3_sigma_and_recovers_without_a_jump() {
    let truth = truth(start(0.0), &drive_segments(10.0, 240.0), RATE_HZ);
    let mut f = GnssIns15::new(params()).unwrap();
    let (t0, t1) = (100.0, 220.0);
    let mut worst_ratio: f64 = 0.0;
    let mut drift: f64 = 0.0;
    let mut before_jump = None;
    let mut jump_checked = false;
    run(
        &mut f,
        &truth,
        3,
        GNSS_EVERY,
        &|t| !(t0..t1).contains(&t),
        &mut |f, s, m| {
            let before = f.solution();
            if let Some(m) = m {
                let o = f.gnss(&m);
                if s.t_s >= t1 && !jump_checked {
                    jump_checked = true;
                    assert!(
                        o.main.verdict.used(),
                        "first fix after the outage: {:?}",
                        o.main
                    );
                    let after = f.solution();
                    let jump = horizontal(&(error(&before, s).0 - error(&after, s).0));
                    let e_after = horizontal(&error(&after, s).0);
                    before_jump = Some((horizontal(&error(&before, s).0), jump, e_after));
                }
            }
            let sol = f.solution();
            if (t0..t1).contains(&s.t_s) {
                let (dr, _, _) = error(&sol, s);
                let sig = sol.sigma_pos_ned_m;
                worst_ratio = worst_ratio
                    .max((dr.x / sig.x).abs())
                    .max((dr.y / sig.y).abs());
                drift = drift.max(horizontal(&dr));
                if s.t_s > t0 + 5.0 {
                    assert!(sol.flags.gnss_outage);
                }
            }
        },
    );
    let (e_before, jump, e_after) = before_jump.unwrap();
    println!("outage: max drift {drift:.2} m, worst |error|/σ {worst_ratio:.2}; recovery: error {e_before:.2} m → {e_after:.2} m by a jump of {jump:.2} m");
    assert!(worst_ratio < 3.0, "{worst_ratio}");
    assert!(e_after < e_before, "the first fix must reduce the error");
    // The jump is what the innovation warrants: it removes the error, with no overshoot
    // beyond the remaining error (triangle inequality) and leaves under 10 % of it.
    assert!(
        jump <= e_before + e_after + 0.5,
        "jump {jump} vs error {e_before} → {e_after}"
    );
    assert!(e_after < 0.1 * e_before, "{e_after} vs {e_before}");
    let sol = f.solution();
    let e_end = horizontal(&error(&sol, truth.last().unwrap()).0);
    assert!(e_end < 1.5, "recovered: {e_end}");
}

#[test]
fn delayed_fixes_give_the_same_solution_as_undelayed_ones() {
    let truth = truth(start(30.0), &drive_segments(10.0, 60.0), RATE_HZ);
    let latency = 0.2;
    let mut p = params();
    p.gnss_latency_s = 0.0;
    let mut direct = GnssIns15::new(p).unwrap();
    let mut delayed = GnssIns15::new(p).unwrap();
    let mut e_direct = vec![];
    run(
        &mut direct,
        &truth,
        4,
        GNSS_EVERY,
        &|_| true,
        &mut |f, s, m| {
            if let Some(m) = m {
                f.gnss(&m);
            }
            e_direct.push(error(&f.solution(), s).0);
        },
    );
    let mut queue: Vec<sextant::fusion::ins::GnssMeasurement> = vec![];
    let mut e_delayed = vec![];
    let mut used = 0;
    run(
        &mut delayed,
        &truth,
        4,
        GNSS_EVERY,
        &|_| true,
        &mut |f, s, m| {
            if let Some(m) = m {
                queue.push(m);
            }
            while queue
                .first()
                .is_some_and(|q| q.t_s + latency <= s.t_s + 1e-9)
            {
                let q = queue.remove(0);
                used += usize::from(f.gnss(&q).main.verdict.used());
            }
            e_delayed.push(error(&f.solution(), s).0);
        },
    );
    let n = e_direct.len();
    let from = n / 2;
    let mut max_diff: f64 = 0.0;
    for k in from..n {
        max_diff = max_diff.max((e_direct[k] - e_delayed[k]).norm());
    }
    let rms = |v: &[Vector3<f64>]| {
        (v[from..].iter().map(|e| e.norm_squared()).sum::<f64>() / (n - from) as f64).sqrt()
    };
    println!("delayed vs direct: max position difference {max_diff:.3} m, RMS {:.3} vs {:.3} m, {used} used", rms(&e_delayed), rms(&e_direct));
    assert!(used > 300);
    assert!(max_diff < 0.3, "{max_diff}");
    assert!((rms(&e_delayed) - rms(&e_direct)).abs() < 0.1);
}

#[test]
fn dual_antenna_heading_converges_at_rest() {
    let truth = truth(
        start(123.0),
        &[sextant::sim::trajectory::segments::Segment::Hold { duration_s: 60.0 }],
        RATE_HZ,
    );
    let mut p = params();
    p.magnetometer = sextant::fusion::ins::MagnetometerUse::Off;
    let s0 = truth[0];
    // Start 8° off in yaw with an honest 10° σ; no motion, no magnetometer.
    let q0 =
        nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 8f64.to_radians()) * s0.q_nb;
    p.initial_state = Some(NominalState::new(
        0.0,
        s0.lla,
        s0.v,
        q0,
        sextant::fusion::ins::StateLayout::from_params(&p),
    ));
    p.initial_yaw_sigma_deg = 10.0;
    let mut f = GnssIns15::new(p).unwrap();
    let baseline = Vector3::new(0.3, 1.2, 0.0);
    let mut rng = SimRng::stream(5, 3);
    let sigma = sextant::fusion::ins::heading_sigma_rad(0.01, baseline.norm());
    let mut last_outcome = None;
    run(&mut f, &truth, 5, GNSS_EVERY, &|_| true, &mut |f, s, m| {
        if let Some(m) = m {
            f.gnss(&m);
            let u = s.q_nb * baseline;
            let h = HeadingMeasurement {
                t_s: s.t_s,
                heading_rad: u.y.atan2(u.x) + sigma * rng.normal(),
                sigma_heading_rad: sigma,
                pitch_rad: Some((-u.z).atan2(u.x.hypot(u.y)) + sigma * rng.normal()),
                sigma_pitch_rad: sigma,
                baseline_b_m: baseline,
            };
            last_outcome = Some(f.heading(&h));
        }
    });
    let sol = f.solution();
    let (_, _, psi) = error(&sol, truth.last().unwrap());
    println!(
        "yaw error {:.4}°, σ {:.4}°",
        psi.z.to_degrees(),
        sol.sigma_att_ned_rad.z.to_degrees()
    );
    assert!(psi.z.abs() < 0.1f64.to_radians());
    assert!(sol.sigma_att_ned_rad.z < 0.1f64.to_radians());
    assert!(last_outcome.unwrap().main.verdict.used());
    assert!(sol.flags.static_detected && sol.flags.heading_observable);
}

#[test]
fn static_start_takes_its_heading_from_the_magnetometer() {
    let truth = truth(
        start(-75.0),
        &[sextant::sim::trajectory::segments::Segment::Hold { duration_s: 30.0 }],
        RATE_HZ,
    );
    let mut f = GnssIns15::new(params()).unwrap();
    let mut aligned_at = None;
    let mut zupts = 0;
    let noise = ImuNoise::mid_grade();
    let mut rng = SimRng::stream(6, 1);
    for (k, s) in truth.iter().enumerate().skip(1) {
        let st = f.imu(s.t_s, &noise.corrupt(&s.inc, &mut rng)).unwrap();
        if st.just_aligned {
            aligned_at = Some(s.t_s);
        }
        zupts += usize::from(st.zupt.is_some_and(|z| z.main.verdict.used()));
        f.magnetometer(s.t_s, &mag(s, &mut rng));
        if k % GNSS_EVERY == 0 {
            let mut m = fix(s, &Vector3::new(2.0, 2.0, 3.0), 0.05, &mut rng);
            m.v_ned_m_s = None;
            f.gnss(&m);
        }
    }
    let sol = f.solution();
    let (_, v, psi) = error(&sol, truth.last().unwrap());
    println!(
        "aligned at {aligned_at:?} s, yaw error {:.3}°, {zupts} ZUPTs",
        psi.z.to_degrees()
    );
    assert_eq!(sol.heading_source, Some(HeadingSource::Magnetometer));
    assert!(aligned_at.unwrap() <= 3.0);
    assert!(psi.z.abs() < 0.5f64.to_radians());
    assert!(psi.x.abs().max(psi.y.abs()) < 0.05f64.to_radians());
    assert!(v.norm() < 0.01);
    assert!(zupts > 40);
}

#[test]
fn in_motion_alignment_from_the_gnss_course() {
    let mut segs = vec![sextant::sim::trajectory::segments::Segment::Accelerate {
        speed_m_s: 12.0,
        accel_m_s2: Some(2.0),
    }];
    segs.extend(drive_segments(0.0, 90.0));
    let truth = truth(start(-120.0), &segs, RATE_HZ);
    let mut p = params();
    p.magnetometer = sextant::fusion::ins::MagnetometerUse::Off;
    let mut f = GnssIns15::new(p).unwrap();
    let mut e_end = (0.0, 0.0);
    run(&mut f, &truth, 8, GNSS_EVERY, &|_| true, &mut |f, s, m| {
        if let Some(m) = m {
            f.gnss(&m);
        }
        let (dr, _, psi) = error(&f.solution(), s);
        e_end = (horizontal(&dr), psi.z.abs());
    });
    let sol = f.solution();
    println!(
        "course alignment: final horizontal {:.2} m, yaw {:.3}°",
        e_end.0,
        e_end.1.to_degrees()
    );
    assert_eq!(sol.heading_source, Some(HeadingSource::Course));
    assert!(e_end.0 < 1.5 && e_end.1 < 0.5f64.to_radians());
}

#[test]
fn bad_input_is_an_error_or_a_flagged_skip() {
    let truth = truth(
        start(0.0),
        &[sextant::sim::trajectory::segments::Segment::Hold { duration_s: 6.0 }],
        RATE_HZ,
    );
    let mut f = GnssIns15::new(params()).unwrap();
    run(&mut f, &truth, 9, GNSS_EVERY, &|_| true, &mut |f, _, m| {
        if let Some(m) = m {
            f.gnss(&m);
        }
    });
    assert!(f.is_aligned());
    let before = f.solution();
    let t = before.t_s;
    let good = truth[1].inc;
    let mut nan = good;
    nan.delta_v_b_m_s.y = f64::NAN;
    assert!(matches!(
        f.imu(t + 0.02, &nan),
        Err(InsFilterError::Mechanization(_))
    ));
    assert!(matches!(
        f.imu(t - 0.02, &good),
        Err(InsFilterError::TimeNotIncreasing { .. })
    ));
    assert!(matches!(
        f.imu(f64::INFINITY, &good),
        Err(InsFilterError::NonFinite { .. })
    ));
    let zero_dt = ImuIncrement { dt_s: 0.0, ..good };
    assert!(f.imu(t + 0.02, &zero_dt).is_err());
    assert_eq!(
        f.solution(),
        before,
        "a failed call leaves the filter unchanged"
    );
    let mut m = fix(
        truth.last().unwrap(),
        &Vector3::repeat(2.0),
        0.05,
        &mut SimRng::stream(1, 1),
    );
    m.alt_m = f64::NAN;
    assert_eq!(f.gnss(&m).main.verdict, Verdict::RejectedInvalid);
    let mut m = fix(
        truth.last().unwrap(),
        &Vector3::repeat(2.0),
        0.05,
        &mut SimRng::stream(1, 1),
    );
    m.v_ned_m_s = Some(Vector3::new(0.0, f64::NAN, 0.0));
    let o = f.gnss(&m);
    assert!(o.main.verdict.used() && o.second.unwrap().verdict == Verdict::RejectedInvalid);
    m.t_s = t - 5.0;
    assert_eq!(f.gnss(&m).main.verdict, Verdict::RejectedTooOld);
    m.t_s = t + 1.0;
    assert_eq!(f.gnss(&m).main.verdict, Verdict::RejectedAhead);
    m.sigma_ned_m.x = 0.0;
    assert_eq!(f.gnss(&m).main.verdict, Verdict::RejectedInvalid);
    assert_eq!(
        f.magnetometer(t, &Vector3::new(f64::NAN, 0.0, 0.0))
            .main
            .verdict,
        Verdict::RejectedInvalid
    );
    assert_eq!(
        f.baro(t, 400.0, -1.0).main.verdict,
        Verdict::RejectedInvalid
    );
    // Wrong state dimension and invalid parameters are errors.
    assert!(matches!(
        sextant::fusion::ins::GnssIns::<21>::new(params()),
        Err(InsFilterError::StateDimension { n: 21, needed: 15 })
    ));
    let bad = InsParams {
        gyro_arw_deg_per_sqrt_hr: f64::NAN,
        ..params()
    };
    assert!(matches!(
        GnssIns15::new(bad),
        Err(InsFilterError::Param {
            name: "gyro_arw_deg_per_sqrt_hr",
            ..
        })
    ));
}
