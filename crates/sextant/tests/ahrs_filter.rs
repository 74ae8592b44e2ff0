//! AHRS tests on generated rotations: the truth is integrated with the same piecewise-constant
//! rate the filter sees (q_k = q_{k−1} ⊗ exp(ω_k Δt)), and the sensors are synthesized from
//! it: f_b = C_bn (0, 0, −g) (+ centripetal terms where stated), m_b = C_bn m_n, gyro = ω + bias,
//! with seeded Gaussian noise.

use nalgebra::{UnitQuaternion, Vector3};
use rand::rngs::StdRng;
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};
use sextant::fusion::ahrs::{run_batch, smooth, Ahrs, AhrsSample, Params, VelocityAid};

const G: f64 = 9.80665;
const DT: f64 = 0.01;

/// Berlin-like field in NED, µT (declination 0): 18 north, 0 east, 45 down.
fn m_ned() -> Vector3<f64> {
    Vector3::new(18.0, 0.0, 45.0)
}

struct Noise {
    rng: StdRng,
    gyr: Normal<f64>,
    acc: Normal<f64>,
    mag: Normal<f64>,
}

impl Noise {
    fn new(seed: u64) -> Self {
        Self {
            rng: StdRng::seed_from_u64(seed),
            gyr: Normal::new(0.0, 0.003).unwrap(),
            acc: Normal::new(0.0, 0.03).unwrap(),
            mag: Normal::new(0.0, 0.3).unwrap(),
        }
    }
    fn v(&mut self, which: u8) -> Vector3<f64> {
        let d = match which {
            0 => self.gyr,
            1 => self.acc,
            _ => self.mag,
        };
        Vector3::new(
            d.sample(&mut self.rng),
            d.sample(&mut self.rng),
            d.sample(&mut self.rng),
        )
    }
}

/// Sensors for true attitude `q` (body → NED), true body rate `omega`.
fn sense(
    q: &UnitQuaternion<f64>,
    omega: &Vector3<f64>,
    bias: &Vector3<f64>,
    n: &mut Noise,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let gyr = omega + bias + n.v(0);
    let acc = q.inverse_transform_vector(&Vector3::new(0.0, 0.0, -G)) + n.v(1);
    let mag = q.inverse_transform_vector(&m_ned()) + n.v(2);
    (gyr, acc, mag)
}

fn angle_deg(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    a.angle_to(b).to_degrees()
}

/// Tilt error (angle between the two "down" axes seen in the body), degrees.
fn tilt_deg(est: &UnitQuaternion<f64>, truth: &UnitQuaternion<f64>) -> f64 {
    let d = Vector3::z();
    est.inverse_transform_vector(&d)
        .angle(&truth.inverse_transform_vector(&d))
        .to_degrees()
}

fn heading_deg(est: &UnitQuaternion<f64>, truth: &UnitQuaternion<f64>) -> f64 {
    let d = est * truth.inverse();
    // Rotation of the error about NED down.
    let (_, _, yaw) = d.euler_angles();
    yaw.to_degrees().abs()
}

/// Exciting motion: rates on all axes, zero at the start.
fn omega_at(t: f64) -> Vector3<f64> {
    Vector3::new(
        0.6 * (0.7 * t).sin(),
        0.5 * (0.45 * t).sin(),
        0.4 * (0.3 * t + 1.0).sin(),
    )
}

#[test]
fn static_convergence_and_rest_bias_estimation() {
    let q_true = UnitQuaternion::from_euler_angles(10f64.to_radians(), -5f64.to_radians(), 0.7);
    let bias = Vector3::new(0.01, -0.02, 0.015);
    let mut ahrs = Ahrs::new(Params::default()).unwrap();
    let mut noise = Noise::new(1);
    let mut rest_seen = false;
    for k in 0..2000 {
        let (g, a, m) = sense(&q_true, &Vector3::zeros(), &bias, &mut noise);
        let st = ahrs.update(&g, Some(&a), Some(&m), if k == 0 { 0.0 } else { DT });
        rest_seen |= st.rest;
        if k == 0 {
            assert!(st.initialized);
        }
    }
    assert!(rest_seen, "rest must be detected while static");
    assert!(angle_deg(&ahrs.q_nb(), &q_true) < 0.5);
    let bias_err = (ahrs.gyr_bias_rad_s() - bias).norm();
    assert!(bias_err < 1e-3, "bias error {bias_err} rad/s");
    assert!(ahrs.gyr_bias_sigma_rad_s().max() < 1e-3);
}

#[test]
fn gyro_bias_recovered_during_motion() {
    let bias = Vector3::new(0.008, -0.006, 0.01);
    let mut q = UnitQuaternion::identity();
    let mut ahrs = Ahrs::new(Params::default()).unwrap();
    let mut noise = Noise::new(2);
    let mut max_err_late: f64 = 0.0;
    for k in 0..8000 {
        let t = k as f64 * DT;
        let w = omega_at(t);
        if k > 0 {
            q *= UnitQuaternion::from_scaled_axis(w * DT);
        }
        let (g, a, m) = sense(&q, &w, &bias, &mut noise);
        let st = ahrs.update(&g, Some(&a), Some(&m), if k == 0 { 0.0 } else { DT });
        assert!(!st.rest || t < 1.0, "no rest while rotating (t = {t})");
        if t > 50.0 {
            max_err_late = max_err_late.max(angle_deg(&ahrs.q_nb(), &q));
        }
    }
    let bias_err = (ahrs.gyr_bias_rad_s() - bias).norm();
    assert!(bias_err < 2e-3, "bias error {bias_err} rad/s");
    assert!(max_err_late < 1.5, "attitude error {max_err_late}°");
}

#[test]
fn magnet_near_sensor_holds_heading_without_tilt() {
    let mut q = UnitQuaternion::from_euler_angles(0.0, 0.0, 1.0);
    let bias = Vector3::zeros();
    let mut ahrs = Ahrs::new(Params::default()).unwrap();
    let mut noise = Noise::new(3);
    let mut disturbed = 0;
    let (mut max_tilt, mut max_heading): (f64, f64) = (0.0, 0.0);
    for k in 0..6000 {
        let t = k as f64 * DT;
        // Slow yaw oscillation so heading matters.
        let w = Vector3::new(0.0, 0.0, 0.3 * (0.5 * t).sin());
        if k > 0 {
            q *= UnitQuaternion::from_scaled_axis(w * DT);
        }
        let (g, a, mut m) = sense(&q, &w, &bias, &mut noise);
        if (20.0..40.0).contains(&t) {
            // A magnet beside the sensor, fixed in the world: a 40 µT field along NED east+up.
            m += q.inverse_transform_vector(&Vector3::new(0.0, 35.0, -20.0));
        }
        let st = ahrs.update(&g, Some(&a), Some(&m), if k == 0 { 0.0 } else { DT });
        if (20.5..40.0).contains(&t) {
            disturbed += st.mag_disturbed as usize;
            max_tilt = max_tilt.max(tilt_deg(&ahrs.q_nb(), &q));
            max_heading = max_heading.max(heading_deg(&ahrs.q_nb(), &q));
        }
    }
    assert!(
        disturbed > 1900,
        "disturbance flagged on {disturbed} of ~1950 samples"
    );
    assert!(
        max_heading < 1.0,
        "heading error {max_heading}° under the magnet"
    );
    assert!(max_tilt < 0.3, "tilt error {max_tilt}° under the magnet");
    assert!(angle_deg(&ahrs.q_nb(), &q) < 1.0);
}

#[test]
fn free_fall_ignores_accelerometer() {
    let mut q = UnitQuaternion::from_euler_angles(0.2, 0.1, 0.0);
    let bias = Vector3::zeros();
    let mut ahrs = Ahrs::new(Params::default()).unwrap();
    let mut noise = Noise::new(4);
    let mut rejected = 0;
    let mut max_tilt: f64 = 0.0;
    for k in 0..1500 {
        let t = k as f64 * DT;
        let w = if t >= 10.0 {
            Vector3::new(0.5, -0.3, 0.2)
        } else {
            Vector3::zeros()
        };
        if k > 0 {
            q *= UnitQuaternion::from_scaled_axis(w * DT);
        }
        let (g, mut a, m) = sense(&q, &w, &bias, &mut noise);
        let falling = (10.0..12.0).contains(&t);
        if falling {
            a = noise.v(1); // specific force 0 in free fall
        }
        let st = ahrs.update(&g, Some(&a), Some(&m), if k == 0 { 0.0 } else { DT });
        if falling {
            rejected += st.acc_rejected as usize;
        }
        if t >= 10.0 {
            max_tilt = max_tilt.max(tilt_deg(&ahrs.q_nb(), &q));
        }
    }
    assert_eq!(
        rejected, 200,
        "the accelerometer must be rejected during the fall"
    );
    assert!(max_tilt < 0.5, "tilt error {max_tilt}° through the fall");
}

#[test]
fn nan_samples_are_skipped_and_flagged() {
    let q = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
    let mut ahrs = Ahrs::new(Params::default()).unwrap();
    let mut noise = Noise::new(5);
    for k in 0..1000 {
        let (g, a, m) = sense(&q, &Vector3::zeros(), &Vector3::zeros(), &mut noise);
        ahrs.update(&g, Some(&a), Some(&m), if k == 0 { 0.0 } else { DT });
    }
    let before = ahrs.clone();
    let (g, a, m) = sense(&q, &Vector3::zeros(), &Vector3::zeros(), &mut noise);
    let st = ahrs.update(&Vector3::new(f64::NAN, 0.0, 0.0), Some(&a), Some(&m), DT);
    assert!(st.skipped);
    assert_eq!(ahrs, before, "a skipped sample leaves the state untouched");
    let st = ahrs.update(&g, Some(&a), Some(&m), f64::NAN);
    assert!(st.skipped);
    let st = ahrs.update(&g, Some(&Vector3::new(0.0, f64::NAN, 0.0)), Some(&m), DT);
    assert!(!st.skipped && st.acc_rejected && st.mag_used);
    let st = ahrs.update(
        &g,
        Some(&a),
        Some(&Vector3::new(f64::INFINITY, 0.0, 0.0)),
        DT,
    );
    assert!(!st.skipped && !st.acc_rejected && !st.mag_used);
    assert!(angle_deg(&ahrs.q_nb(), &q) < 0.5);
}

#[test]
fn time_jump_reinitializes_from_the_sensors() {
    let q0 = UnitQuaternion::from_euler_angles(0.1, 0.0, 0.0);
    let q1 = UnitQuaternion::from_euler_angles(-0.4, 0.3, 2.0);
    let mut ahrs = Ahrs::new(Params::default()).unwrap();
    let mut noise = Noise::new(6);
    for k in 0..300 {
        let (g, a, m) = sense(&q0, &Vector3::zeros(), &Vector3::zeros(), &mut noise);
        ahrs.update(&g, Some(&a), Some(&m), if k == 0 { 0.0 } else { DT });
    }
    // The logger paused for 5 s while the sensor was turned to q1.
    let (g, a, m) = sense(&q1, &Vector3::zeros(), &Vector3::zeros(), &mut noise);
    let st = ahrs.update(&g, Some(&a), Some(&m), 5.0);
    assert!(st.time_jump && st.initialized);
    let (e, t) = (ahrs.q_nb().euler_angles(), q1.euler_angles());
    assert!(angle_deg(&ahrs.q_nb(), &q1) < 2.0, "{e:?} vs {t:?}");
}

#[test]
fn six_axis_mode_keeps_tilt_and_ignores_the_magnetometer() {
    let q = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.2);
    let mut ahrs = Ahrs::new_6axis(Params::default()).unwrap();
    let mut noise = Noise::new(7);
    for k in 0..500 {
        let (g, a, m) = sense(&q, &Vector3::zeros(), &Vector3::zeros(), &mut noise);
        let st = ahrs.update(&g, Some(&a), Some(&m), if k == 0 { 0.0 } else { DT });
        assert!(!st.mag_used);
    }
    assert!(!ahrs.is_heading_referenced());
    assert!(tilt_deg(&ahrs.q_nb(), &q) < 0.5);
    // Heading starts at 0 in 6-axis mode.
    assert!(ahrs.q_nb().euler_angles().2.abs() < 0.01);
}

/// Coordinated turn: speed v, yaw rate ω, bank φ = atan(vω/g); the accelerometer sees
/// (0, 0, −g/cos φ) so without velocity aiding it reports a level attitude.
fn banked_turn(aided: bool) -> f64 {
    let (v, w) = (20.0, 0.2);
    let phi = (v * w / G).atan();
    let mut q = UnitQuaternion::from_euler_angles(phi, 0.0, 0.0);
    let omega_b = Vector3::new(0.0, w * phi.sin(), w * phi.cos());
    let mut ahrs = Ahrs::new(Params::default()).unwrap();
    let mut noise = Noise::new(8);
    for k in 0..6000 {
        if k > 0 {
            q *= UnitQuaternion::from_scaled_axis(omega_b * DT);
        }
        let (g, mut a, m) = sense(&q, &omega_b, &Vector3::zeros(), &mut noise);
        a += omega_b.cross(&Vector3::new(v, 0.0, 0.0)); // centripetal acceleration
        let aid = aided.then_some(VelocityAid::ForwardSpeed(v));
        ahrs.update_aided(&g, Some(&a), Some(&m), aid, if k == 0 { 0.0 } else { DT });
    }
    tilt_deg(&ahrs.q_nb(), &q)
}

#[test]
fn banked_turn_needs_velocity_aiding() {
    let unaided = banked_turn(false);
    let aided = banked_turn(true);
    assert!(unaided > 10.0, "unaided tilt error {unaided}° (bank ≈ 22°)");
    assert!(aided < 1.0, "aided tilt error {aided}°");
}

/// The gyro bias of [`motion_samples`], rad/s.
const MOTION_BIAS_RAD_S: Vector3<f64> = Vector3::new(0.01, -0.01, 0.02);

fn motion_samples(seed: u64, n: usize) -> (Vec<AhrsSample>, Vec<UnitQuaternion<f64>>) {
    let bias = MOTION_BIAS_RAD_S;
    let mut q = UnitQuaternion::from_euler_angles(0.05, -0.05, 0.5);
    let mut noise = Noise::new(seed);
    let (mut samples, mut truth) = (Vec::new(), Vec::new());
    for k in 0..n {
        let w = omega_at(k as f64 * DT + 5.0);
        if k > 0 {
            q *= UnitQuaternion::from_scaled_axis(w * DT);
        }
        let (g, a, m) = sense(&q, &w, &bias, &mut noise);
        samples.push(AhrsSample {
            gyr_rad_s: g,
            acc_m_s2: Some(a),
            mag_ut: Some(m),
            dt_s: if k == 0 { 0.0 } else { DT },
        });
        truth.push(q);
    }
    (samples, truth)
}

fn rms_deg(est: &[sextant::fusion::ahrs::AhrsEstimate], truth: &[UnitQuaternion<f64>]) -> f64 {
    let s: f64 = est
        .iter()
        .zip(truth)
        .map(|(e, q)| angle_deg(&e.q_nb, q).powi(2))
        .sum();
    (s / est.len() as f64).sqrt()
}

#[test]
fn smoother_beats_the_real_time_filter() {
    let (samples, truth) = motion_samples(9, 4000);
    let forward = run_batch(Params::default(), true, &samples).unwrap();
    let smoothed = smooth(Params::default(), true, &samples).unwrap();
    assert_eq!(smoothed.len(), samples.len());
    let (rf, rs) = (rms_deg(&forward, &truth), rms_deg(&smoothed, &truth));
    assert!(rs < 0.7 * rf, "smoothed RMS {rs}° vs forward {rf}°");
    // The forward pass is the real-time filter, sample by sample.
    let mut ahrs = Ahrs::new(Params::default()).unwrap();
    for (s, e) in samples.iter().zip(&forward) {
        ahrs.update(&s.gyr_rad_s, s.acc_m_s2.as_ref(), s.mag_ut.as_ref(), s.dt_s);
        assert_eq!(ahrs.q_nb_output(), e.q_nb);
    }
}

#[test]
fn smoother_steps_match_the_forward_filter() {
    smoother_steps_match(0.0);
}

#[test]
fn smoother_steps_match_the_forward_filter_with_online_hard_iron() {
    smoother_steps_match(150.0);
}

/// With hard-iron states of initial σ `mag_bias_sigma_init_ut` (0: none).
fn smoother_steps_match(mag_bias_sigma_init_ut: f64) {
    // The smoother's forward pass is the filter with the offline densities; with those set
    // to the real-time ones (and no outlier pass), `run_batch` is that very pass, so each
    // smoothed sample can be held against its filtered one. A Kalman step every 3rd sample
    // (as on BROAD), so the samples between steps are checked too.
    let d = Params::default();
    let p = Params {
        offline_acc_noise_rad_sqrt_s: d.acc_noise_rad_sqrt_s,
        offline_mag_noise_rad_sqrt_s: d.mag_noise_rad_sqrt_s,
        offline_mag_outlier_rad: 0.0,
        update_period_s: 3.0 * DT,
        mag_bias_sigma_init_ut,
        ..d
    };
    let (mut samples, truth) = motion_samples(3, 6000);
    // After 40 s the gyro alone: the samples there have no later information.
    for s in &mut samples[4000..] {
        s.acc_m_s2 = None;
        s.mag_ut = None;
    }
    let forward = run_batch(p, true, &samples).unwrap();
    let smoothed = smooth(p, true, &samples).unwrap();
    // The backward pass starts from the last filtered state ...
    assert_eq!(smoothed[5999].q_nb, forward[5999].q_nb);
    // ... and where no measurement follows, every step leaves the filtered state unchanged
    // (the smoothed-minus-predicted error is zero, so is the correction).
    for k in 4000..6000 {
        let dq = angle_deg(&smoothed[k].q_nb, &forward[k].q_nb);
        let db = (smoothed[k].gyr_bias_rad_s - forward[k].gyr_bias_rad_s).norm();
        let dm = (smoothed[k].mag_bias_ut - forward[k].mag_bias_ut).norm();
        assert!(
            dq < 1e-9 && db < 1e-15 && dm < 1e-12,
            "sample {k}: {dq}°, {db} rad/s, {dm} µT"
        );
    }
    // Where measurements follow, the steps carry them back: a smaller attitude error, and
    // from the first sample on the bias learned later (the filter starts from zero).
    let rms = |e: &[sextant::fusion::ahrs::AhrsEstimate]| rms_deg(&e[..4000], &truth[..4000]);
    let (rf, rs) = (rms(&forward), rms(&smoothed));
    assert!(rs < 0.7 * rf, "smoothed RMS {rs}° vs forward {rf}°");
    let bias_err =
        |e: &sextant::fusion::ahrs::AhrsEstimate| (e.gyr_bias_rad_s - MOTION_BIAS_RAD_S).norm();
    let (bf, bs) = (bias_err(&forward[0]), bias_err(&smoothed[0]));
    assert!(
        bs < 0.3 * bf,
        "bias error at the start: smoothed {bs} vs forward {bf} rad/s"
    );
}

#[test]
fn output_is_carried_forward_by_the_sensor_latency() {
    let (samples, _) = motion_samples(4, 600);
    let tau = 0.004;
    let mut with = Ahrs::new(Params {
        sensor_latency_s: tau,
        ..Params::default()
    })
    .unwrap();
    let mut without = Ahrs::new(Params {
        sensor_latency_s: 0.0,
        ..Params::default()
    })
    .unwrap();
    for s in &samples {
        with.update(&s.gyr_rad_s, s.acc_m_s2.as_ref(), s.mag_ut.as_ref(), s.dt_s);
        without.update(&s.gyr_rad_s, s.acc_m_s2.as_ref(), s.mag_ut.as_ref(), s.dt_s);
    }
    // The state is the same; only the output leads by the rotation |ω − b| τ.
    assert_eq!(with.q_nb(), without.q_nb());
    assert_eq!(without.q_nb_output(), without.q_nb());
    let rate = (samples[599].gyr_rad_s - with.gyr_bias_rad_s()).norm();
    let lead = with.q_nb().angle_to(&with.q_nb_output());
    // (ω uses the bias before this sample's correction, hence the small tolerance.)
    assert!(
        (lead - rate * tau).abs() < 1e-3 * rate * tau,
        "lead {lead} rad, expected {}",
        rate * tau
    );
    assert!(lead > 1e-4);
}

#[test]
fn invalid_parameters_are_reported_by_name() {
    let p = Params {
        acc_noise_rad_sqrt_s: f64::NAN,
        ..Params::default()
    };
    let err = Ahrs::new(p).unwrap_err().to_string();
    assert!(
        err.contains("acc_noise_rad_sqrt_s") && err.contains("NaN"),
        "{err}"
    );
    let p = Params {
        soft_iron: nalgebra::Matrix3::zeros(),
        ..Params::default()
    };
    assert!(Ahrs::new(p).is_err());
}

#[test]
fn hard_and_soft_iron_calibration_is_applied() {
    let hard = Vector3::new(12.0, -8.0, 5.0);
    let params = Params {
        hard_iron_ut: hard,
        ..Params::default()
    };
    let q = UnitQuaternion::from_euler_angles(0.2, 0.1, -1.0);
    let mut ahrs = Ahrs::new(params).unwrap();
    let mut noise = Noise::new(10);
    for k in 0..500 {
        let (g, a, m) = sense(&q, &Vector3::zeros(), &Vector3::zeros(), &mut noise);
        ahrs.update(
            &g,
            Some(&a),
            Some(&(m + hard)),
            if k == 0 { 0.0 } else { DT },
        );
    }
    assert!(angle_deg(&ahrs.q_nb(), &q) < 0.5);
}

#[test]
fn decimated_kalman_steps_match_per_sample_steps() {
    // At 300 Hz the default `update_period_s` (0.01 s) runs a Kalman step every 3rd sample;
    // `update_period_s = 0` runs one per sample. Both must recover the bias and agree.
    let dt = 1.0 / 300.0;
    let bias = Vector3::new(0.008, -0.006, 0.01);
    let per_sample = Params {
        update_period_s: 0.0,
        ..Params::default()
    };
    let mut decimated = Ahrs::new(Params::default()).unwrap();
    let mut full = Ahrs::new(per_sample).unwrap();
    let mut q = UnitQuaternion::identity();
    let mut noise = Noise::new(9);
    let (mut max_err, mut max_diff): (f64, f64) = (0.0, 0.0);
    for k in 0..24_000 {
        let t = k as f64 * dt;
        let w = omega_at(t);
        if k > 0 {
            q *= UnitQuaternion::from_scaled_axis(w * dt);
        }
        let (g, a, m) = sense(&q, &w, &bias, &mut noise);
        let step = if k == 0 { 0.0 } else { dt };
        decimated.update(&g, Some(&a), Some(&m), step);
        full.update(&g, Some(&a), Some(&m), step);
        if t > 50.0 {
            max_err = max_err.max(angle_deg(&decimated.q_nb(), &q));
            max_diff = max_diff.max(angle_deg(&decimated.q_nb(), &full.q_nb()));
        }
    }
    let bias_err = (decimated.gyr_bias_rad_s() - bias).norm();
    assert!(bias_err < 2e-3, "bias error {bias_err} rad/s");
    assert!(max_err < 1.5, "attitude error {max_err}°");
    assert!(
        max_diff < 0.2,
        "decimated vs per-sample steps differ by {max_diff}°"
    );
}

#[test]
fn smoother_leaves_out_a_heading_disturbance_the_detector_accepts() {
    // A field turned by 40° about the vertical from 30 s to 40 s: norm and dip unchanged, so
    // the disturbance detector accepts it; the smoother's second pass must leave it out.
    let (mut samples, truth) = motion_samples(5, 7000);
    let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 40f64.to_radians());
    for (s, q) in samples.iter_mut().zip(&truth).skip(3000).take(1000) {
        s.mag_ut = Some(q.inverse_transform_vector(&(turn * m_ned())));
    }
    let one_pass = Params {
        offline_mag_outlier_rad: 0.0,
        ..Params::default()
    };
    let heading_rms = |est: &[sextant::fusion::ahrs::AhrsEstimate]| {
        let s: f64 = (2500..4500)
            .map(|k| heading_deg(&est[k].q_nb, &truth[k]).powi(2))
            .sum();
        (s / 2000.0).sqrt()
    };
    let plain = smooth(one_pass, true, &samples).unwrap();
    let robust = smooth(Params::default(), true, &samples).unwrap();
    let (hp, hr) = (heading_rms(&plain), heading_rms(&robust));
    assert!(
        hp > 5.0,
        "one-pass heading RMS {hp}° (the disturbance must show)"
    );
    assert!(
        hr < 0.3 * hp,
        "two-pass heading RMS {hr}° vs one pass {hp}°"
    );
    let flagged = robust[3000..4000]
        .iter()
        .filter(|e| e.status.mag_disturbed)
        .count();
    assert!(flagged > 800, "{flagged} of 1000 disturbed samples flagged");
    let outside = robust[..2500]
        .iter()
        .filter(|e| e.status.mag_disturbed)
        .count();
    assert!(outside < 50, "{outside} undisturbed samples flagged");
}

/// [`motion_samples`] with a magnet carried with the sensor from sample `from` on: the
/// hard-iron offset `hard_iron_ut` (sensor frame) added to every magnetometer sample.
fn with_carried_magnet(samples: &mut [AhrsSample], from: usize, hard_iron_ut: Vector3<f64>) {
    for s in &mut samples[from..] {
        s.mag_ut = s.mag_ut.map(|m| m + hard_iron_ut);
    }
}

fn heading_rms_deg(
    est: &[sextant::fusion::ahrs::AhrsEstimate],
    truth: &[UnitQuaternion<f64>],
) -> f64 {
    let s: f64 = est
        .iter()
        .zip(truth)
        .map(|(e, q)| heading_deg(&e.q_nb, q).powi(2))
        .sum();
    (s / est.len() as f64).sqrt()
}

#[test]
fn online_hard_iron_absorbs_a_magnet_attached_mid_run() {
    // 160 s of rotation; a 50 µT magnet (sensor frame) from 40 s on. The reference numbers
    // are the same run without the magnet and the offset put in.
    let p = Params {
        mag_bias_sigma_init_ut: 150.0,
        ..Params::default()
    };
    let hard_iron_ut = Vector3::new(30.0, -25.0, 30.0);
    let (clean, truth) = motion_samples(21, 16000);
    let mut samples = clean.clone();
    with_carried_magnet(&mut samples, 4000, hard_iron_ut);
    let without = run_batch(p, true, &clean).unwrap();
    let with = run_batch(p, true, &samples).unwrap();
    // The change is detected as a lasting inconsistency (a reset after 5 s), not before.
    let reset: Vec<usize> = (0..with.len())
        .filter(|&k| with[k].status.mag_bias_reset)
        .collect();
    assert!(
        !reset.is_empty() && reset[0] > 4000 && reset[0] < 5000,
        "resets at {reset:?}"
    );
    // Converged: the estimate within 2 µT, its σ below 2 µT, the heading as good as
    // without the magnet (within 1.5×, or 0.3° for a very small reference error).
    let last = with.last().unwrap();
    let err = (last.mag_bias_ut - hard_iron_ut).norm();
    assert!(
        err < 2.0,
        "hard iron {:?} vs {hard_iron_ut:?}",
        last.mag_bias_ut
    );
    assert!(
        last.mag_bias_sigma_ut.max() < 2.0,
        "σ {:?}",
        last.mag_bias_sigma_ut
    );
    let (h_with, h_without) = (
        heading_rms_deg(&with[10000..], &truth[10000..]),
        heading_rms_deg(&without[10000..], &truth[10000..]),
    );
    assert!(
        h_with <= (1.5 * h_without).max(0.3),
        "heading RMS {h_with}° with the magnet vs {h_without}° without"
    );
    // The smoother uses the same states and converges to the same offset.
    let smoothed = smooth(p, true, &samples).unwrap();
    let err_s = (smoothed[12000].mag_bias_ut - hard_iron_ut).norm();
    assert!(
        err_s < 2.0,
        "smoothed hard iron {:?}",
        smoothed[12000].mag_bias_ut
    );
}
