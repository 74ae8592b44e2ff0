//! Consistency against time-correlated GNSS errors: 30 Monte Carlo runs of a simulated car
//! whose GNSS position error is a first-order Gauss–Markov process (τ = 60 s, 1.5 m per axis)
//! plus 0.5 m of white noise, the receiver reporting the total σ (1.58 m). With the
//! Gauss–Markov states (`gnss_error_corr_time_s` = 60 s, `gnss_error_share` = 0.9, the true
//! split) the average NEES of position, velocity and attitude stays inside its two-sided 95 %
//! χ² bounds (Bar-Shalom, Li & Kirubarajan 2001, section 5.4); treated as white, the same fixes
//! give a position NEES far above them. The reference is the χ² distribution itself: a
//! consistent filter's NEES over R runs is χ²(3R)/R.

mod ins_ekf_support;

use ins_ekf_support::*;
use nalgebra::{Matrix3, SMatrix, UnitQuaternion, Vector3};
use sextant::earth::Radii;
use sextant::fusion::ins::{
    GnssIns, GnssMeasurement, InsParams, MagnetometerUse, NominalState, StateLayout, ATT, POS, VEL,
};
use sextant::sim::rng::SimRng;
use sextant::stats::chi_square_quantile;

const RUNS: usize = 30;
const RATE_HZ: f64 = 25.0;
const GNSS_EVERY: usize = 5;
const TAU_S: f64 = 60.0;
const SIGMA_CORR_M: f64 = 1.5;
const SIGMA_WHITE_M: f64 = 0.5;

fn block_nees<const N: usize>(p: &SMatrix<f64, N, N>, i: usize, e: &Vector3<f64>) -> f64 {
    let b: Matrix3<f64> = p.fixed_view::<3, 3>(i, i).into_owned();
    e.dot(&b.cholesky().unwrap().solve(e))
}

/// A fix at `s` displaced by the NED error `e` (m), reporting the total σ.
fn fix_with_error(s: &Sample, e: &Vector3<f64>, rng: &mut SimRng) -> GnssMeasurement {
    let r = Radii::at(&s.lla);
    let h = s.lla.alt_m();
    let sigma = (SIGMA_CORR_M * SIGMA_CORR_M + SIGMA_WHITE_M * SIGMA_WHITE_M).sqrt();
    GnssMeasurement {
        t_s: s.t_s,
        lat_rad: s.lla.lat_rad() + e.x / (r.meridian_m + h),
        lon_rad: s.lla.lon_rad() + e.y / ((r.transverse_m + h) * s.lla.lat_rad().cos()),
        alt_m: h - e.z,
        sigma_ned_m: Vector3::repeat(sigma),
        v_ned_m_s: Some(s.v + rng.normal3(&Vector3::repeat(0.05))),
        sigma_v_ned_m_s: Vector3::repeat(0.05),
    }
}

/// Mean over the epochs (from 10 s on) of the run-averaged NEES of position, velocity and
/// attitude, and the share of epochs whose run average lies inside the 95 % bounds.
fn monte_carlo<const N: usize>(p: InsParams, truth: &[Sample]) -> [(f64, f64); 3] {
    let layout = StateLayout::from_params(&p);
    let s0 = truth[0];
    let sigma = (SIGMA_CORR_M * SIGMA_CORR_M + SIGMA_WHITE_M * SIGMA_WHITE_M).sqrt();
    let dt_fix = GNSS_EVERY as f64 / RATE_HZ;
    let phi = (-dt_fix / TAU_S).exp();
    let mut sums: Vec<[f64; 3]> = vec![];
    for run in 0..RUNS {
        let mut rng = SimRng::stream(7000 + run as u64, 3);
        let mut b = rng.normal3(&Vector3::repeat(SIGMA_CORR_M));
        // The filter starts at a fix (truth + b + ν): its position error is −(b + ν).
        let e0 = b + rng.normal3(&Vector3::repeat(SIGMA_WHITE_M));
        let dv = rng.normal3(&Vector3::repeat(p.initial_vel_sigma_m_s));
        let t = p.initial_tilt_sigma_deg.to_radians();
        let psi = rng.normal3(&Vector3::new(t, t, p.initial_yaw_sigma_deg.to_radians()));
        let init = NominalState::new(
            0.0,
            s0.lla,
            s0.v - dv,
            UnitQuaternion::from_scaled_axis(-psi) * s0.q_nb,
            layout,
        );
        let mut d = nalgebra::SVector::<f64, N>::zeros();
        d.fixed_rows_mut::<3>(POS).copy_from(&e0);
        let mut pr = p;
        pr.initial_state = Some(init.inject(&d));
        pr.initial_pos_sigma_m = sigma;
        let mut f = GnssIns::<N>::new(pr).unwrap();
        let mut noise = ImuNoise::mid_grade();
        noise.gyro_bias_rad_s = rng.normal3(&Vector3::repeat(
            p.gyro_bias_init_deg_per_hr.to_radians() / 3600.0,
        ));
        noise.accel_bias_m_s2 = rng.normal3(&Vector3::repeat(p.accel_bias_init_mg * 9.80665e-3));
        let mut k_sample = 0;
        for (k, s) in truth.iter().enumerate() {
            f.imu(s.t_s.max(1e-3), &noise.corrupt(&s.inc, &mut rng))
                .unwrap();
            if k % GNSS_EVERY != 0 || k == 0 {
                continue;
            }
            b = b * phi + rng.normal3(&Vector3::repeat(SIGMA_CORR_M * (1.0 - phi * phi).sqrt()));
            let e = b + rng.normal3(&Vector3::repeat(SIGMA_WHITE_M));
            f.gnss(&fix_with_error(s, &e, &mut rng));
            if s.t_s < 10.0 {
                continue;
            }
            let (er, ev, ea) = error(&f.solution(), s);
            let cov = f.covariance();
            let n = [
                block_nees(cov, POS, &er),
                block_nees(cov, VEL, &ev),
                block_nees(cov, ATT, &ea),
            ];
            if run == 0 {
                sums.push(n);
            } else {
                for (acc, x) in sums[k_sample].iter_mut().zip(n) {
                    *acc += x;
                }
            }
            k_sample += 1;
        }
    }
    let (lo, hi) = bounds();
    let mut out = [(0.0, 0.0); 3];
    for (b, o) in out.iter_mut().enumerate() {
        let avg: Vec<f64> = sums.iter().map(|s| s[b] / RUNS as f64).collect();
        let inside = avg.iter().filter(|a| (lo..=hi).contains(*a)).count();
        *o = (
            avg.iter().sum::<f64>() / avg.len() as f64,
            inside as f64 / avg.len() as f64,
        );
    }
    out
}

/// The two-sided 95 % bounds of the average NEES of a 3-vector over [`RUNS`] runs.
fn bounds() -> (f64, f64) {
    let dof = 3.0 * RUNS as f64;
    (
        chi_square_quantile(0.025, dof).unwrap() / RUNS as f64,
        chi_square_quantile(0.975, dof).unwrap() / RUNS as f64,
    )
}

fn params() -> InsParams {
    let mut p = ins_ekf_support::params();
    p.magnetometer = MagnetometerUse::Off;
    p.initial_vel_sigma_m_s = 0.1;
    p.initial_tilt_sigma_deg = 0.2;
    p.initial_yaw_sigma_deg = 1.0;
    p.covariance_interval_s = 0.2;
    p
}

#[test]
fn gauss_markov_states_keep_nees_inside_the_bounds_and_white_errors_do_not() {
    let truth = truth(start(20.0), &drive_segments(0.0, 60.0)[1..], RATE_HZ);
    let (lo, hi) = bounds();
    let mut p = params();
    p.gnss_error_corr_time_s = TAU_S;
    p.gnss_error_share = SIGMA_CORR_M.powi(2) / (SIGMA_CORR_M.powi(2) + SIGMA_WHITE_M.powi(2));
    let correlated = monte_carlo::<18>(p, &truth);
    let white = monte_carlo::<15>(params(), &truth);
    for (b, name) in ["position", "velocity", "attitude"].iter().enumerate() {
        let (mean, inside) = correlated[b];
        println!(
            "{name}: Gauss–Markov mean NEES {mean:.2}, {:.0} % of epochs inside [{lo:.2}, {hi:.2}]; \
             white mean NEES {:.2}",
            inside * 100.0,
            white[b].0
        );
        assert!((lo..=hi).contains(&mean), "{name}: mean {mean}");
        assert!(inside >= 0.8, "{name}: only {inside} inside");
    }
    assert!(
        white[0].0 > 2.0 * hi,
        "white GNSS errors: position NEES {} should be far above {hi}",
        white[0].0
    );
}
