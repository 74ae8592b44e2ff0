//! Two hours of GNSS/INS: the covariance stays symmetric positive definite and the solution
//! stays bounded. The fast version runs the 15-state filter with NHC at low rates (IMU 2 Hz,
//! GNSS 0.25 Hz, covariance every 2 s) to stay quick in debug builds; the ignored one runs every optional state
//! (27 error states: scale factors, lever arm, mounting) at IMU 10 Hz, GNSS 1 Hz
//! (`cargo test --release -p sextant --test ins_ekf_long -- --ignored`, about 2 s).

mod ins_ekf_support;

use ins_ekf_support::*;
use nalgebra::{SMatrix, Vector3};
use sextant::fusion::ins::GnssIns;
use sextant::sim::rng::SimRng;

fn two_hours<const N: usize>(
    rate_hz: f64,
    gnss_every: usize,
    covariance_interval_s: f64,
    all_states: bool,
) {
    let truth = truth(start(60.0), &drive_segments(30.0, 9000.0), rate_hz);
    assert!(truth.last().unwrap().t_s > 7200.0);
    let mut p = params();
    p.estimate_scale_factors = all_states;
    p.estimate_lever_arm = all_states;
    p.estimate_mounting = all_states;
    p.nhc_enabled = true;
    p.covariance_interval_s = covariance_interval_s;
    p.static_window_s = 1.0;
    let mut f = GnssIns::<N>::new(p).unwrap();
    let noise = ImuNoise::mid_grade();
    let mut rng = SimRng::stream(77, 1);
    let (mut checks, mut max_h, mut min_eig) = (0, 0.0f64, f64::INFINITY);
    let check_every = (600.0 * rate_hz) as usize;
    for (k, s) in truth.iter().enumerate().skip(1) {
        f.imu(s.t_s, &noise.corrupt(&s.inc, &mut rng)).unwrap();
        f.magnetometer(s.t_s, &mag(s, &mut rng));
        if k % gnss_every != 0 {
            continue;
        }
        f.gnss(&fix(s, &Vector3::new(2.0, 2.0, 3.0), 0.05, &mut rng));
        if !f.is_aligned() {
            continue;
        }
        let c: &SMatrix<f64, N, N> = f.covariance();
        assert_eq!(*c, c.transpose(), "symmetric at {} s", s.t_s);
        assert!(
            (0..N).all(|i| c[(i, i)] > 0.0),
            "positive diagonal at {} s",
            s.t_s
        );
        if k % check_every == 0 {
            // Every 10 minutes: the smallest eigenvalue of the correlation matrix.
            let d = SMatrix::<f64, N, N>::from_diagonal(&c.diagonal().map(|x| 1.0 / x.sqrt()));
            let r = d * c * d;
            let e = nalgebra::DMatrix::from_column_slice(N, N, r.as_slice())
                .symmetric_eigenvalues()
                .min();
            min_eig = min_eig.min(e);
            assert!(e > 0.0, "not positive definite at {} s: {e}", s.t_s);
            checks += 1;
        }
        let (dr, _, _) = error(&f.solution(), s);
        if s.t_s > 60.0 {
            max_h = max_h.max(dr.x.hypot(dr.y));
        }
    }
    println!("N = {N}: {checks} PD checks, smallest correlation eigenvalue {min_eig:.2e}, max horizontal error {max_h:.2} m");
    assert!(checks >= 11);
    assert!(max_h < 5.0, "{max_h}");
}

#[test]
fn two_hours_keep_the_covariance_positive_definite() {
    two_hours::<15>(2.0, 8, 2.0, false);
}

#[test]
#[ignore = "about 70 s in debug builds; run with --release"]
fn two_hours_with_27_states_keep_the_covariance_positive_definite() {
    two_hours::<27>(10.0, 10, 0.5, true);
}
