//! The error-state RTS smoother with feedback resets on a small nonlinear GNSS-aided
//! dead-reckoning problem: a 2-D unicycle (position, speed, heading) driven by a yaw-rate gyro
//! with an unknown constant bias, position fixes at 1 Hz and an 80 s outage ("tunnel").
//!
//! The forward EKF propagates a nominal state at 10 Hz with the bias-corrected gyro, injects
//! every update into the nominal and resets its error state to zero — the structure of a
//! GNSS/INS filter. It stores one smoother node per second (Φ is the product of the ten steps'
//! transitions), and the smoothed track between nodes comes from the linear blend of
//! corrections ([`correction_at`]). Over 30 Monte Carlo runs from a fixed seed the test checks that the smoothed
//! covariance never exceeds the filtered one, that the smoother removes most of the outage
//! drift, and that its covariance is consistent with its actual errors.

use nalgebra::{SMatrix, SVector, Vector2};
use rand::rngs::StdRng;
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};
use sextant::estimate::rts::{correction_at, smooth_into, MemoryStore};
use sextant::estimate::{KalmanFilter, RtsNode, RtsStore, SmoothedNode};
use sextant::math::wrap_pi;

const N: usize = 5; // error state: δpx, δpy, δv, δψ, δb
type Mat = SMatrix<f64, N, N>;
type Vec5 = SVector<f64, N>;

const DT: f64 = 0.1;
const STEPS: usize = 1800; // 180 s
const NODE_EVERY: usize = 10; // 1 Hz nodes, each with a position fix outside the gap
const NODES: usize = STEPS / NODE_EVERY + 1;
const GAP: (f64, f64) = (50.0, 130.0); // no fixes strictly inside
const GAP_MIDDLE_NODE: usize = 90; // t = 90 s
const BETWEEN_NODES_STEP: usize = 905; // t = 90.5 s, halfway between two nodes
const SIGMA_FIX_M: f64 = 1.5;
const ARW_RAD_SQRT_S: f64 = 2e-4;
const SPEED_RW_M_S_SQRT_S: f64 = 0.01;
const BIAS_SIGMA_RAD_S: f64 = 0.01;
const RUNS: usize = 30;

/// x = (px, py, v, ψ, b): one Euler step with yaw rate `omega`.
fn step(x: &Vec5, omega: f64) -> Vec5 {
    let (s, c) = x[3].sin_cos();
    Vec5::new(
        x[0] + x[2] * c * DT,
        x[1] + x[2] * s * DT,
        x[2],
        wrap_pi(x[3] + omega * DT),
        x[4],
    )
}

/// Error-state transition over one step at nominal `x`.
fn phi(x: &Vec5) -> Mat {
    let (s, c) = x[3].sin_cos();
    let mut f = Mat::identity();
    f[(0, 2)] = c * DT;
    f[(0, 3)] = -x[2] * s * DT;
    f[(1, 2)] = s * DT;
    f[(1, 3)] = x[2] * c * DT;
    f[(3, 4)] = -DT;
    f
}

/// The ⊕ of this filter: add, with the heading wrapped.
fn inject(x: &Vec5, dx: &Vec5) -> Vec5 {
    let mut out = x + dx;
    out[3] = wrap_pi(out[3]);
    out
}

/// truth ⊖ estimate.
fn error(truth: &Vec5, estimate: &Vec5) -> Vec5 {
    let mut e = truth - estimate;
    e[3] = wrap_pi(e[3]);
    e
}

fn has_fix(k: usize) -> bool {
    let t = k as f64 * DT;
    !(t > GAP.0 && t < GAP.1)
}

struct Run {
    /// Truth and the filter's nominal at every 10 Hz step.
    truth: Vec<Vec5>,
    filtered: Vec<Vec5>,
    nodes: Vec<RtsNode<N>>,
    smoothed: Vec<SmoothedNode<N>>,
}

fn run(rng: &mut StdRng) -> Run {
    let unit = Normal::new(0.0, 1.0).unwrap();
    let q = Mat::from_diagonal(&Vec5::new(
        0.0,
        0.0,
        SPEED_RW_M_S_SQRT_S.powi(2) * DT,
        ARW_RAD_SQRT_S.powi(2) * DT,
        0.0,
    ));
    let p0 = Mat::from_diagonal(&Vec5::new(
        4.0,
        4.0,
        1.0,
        0.1f64.powi(2),
        BIAS_SIGMA_RAD_S.powi(2),
    ));
    let h = SMatrix::<f64, 2, N>::from_fn(|i, j| if i == j { 1.0 } else { 0.0 });
    let r = SMatrix::<f64, 2, 2>::identity() * SIGMA_FIX_M.powi(2);

    let bias = BIAS_SIGMA_RAD_S * unit.sample(rng);
    let mut truth = Vec5::new(0.0, 0.0, 15.0, 0.3, bias);
    let initial_error = Vec5::from_fn(|i, _| p0[(i, i)].sqrt() * unit.sample(rng));
    let mut nominal = inject(&truth, &-initial_error);
    let mut kf = KalmanFilter::new(Vec5::zeros(), p0).unwrap();
    let mut store = MemoryStore::with_capacity(STEPS + 1);
    let mut out = Run {
        truth: Vec::new(),
        filtered: Vec::new(),
        nodes: Vec::new(),
        smoothed: Vec::new(),
    };
    let mut phi_from_prev = Mat::identity();
    for k in 0..=STEPS {
        let t = k as f64 * DT;
        if k % NODE_EVERY == 0 {
            let p_prior = *kf.p();
            let mut dx_injected = Vec5::zeros();
            if has_fix(k) {
                let noise = Vector2::from_fn(|_, _| SIGMA_FIX_M * unit.sample(rng));
                let z = Vector2::new(truth[0], truth[1]) + noise;
                // The error state is zero before the update, so its measurement is the residual.
                let residual = z - Vector2::new(nominal[0], nominal[1]);
                kf.update(&residual, &h, &r).unwrap();
                dx_injected = *kf.x();
                nominal = inject(&nominal, &dx_injected);
                kf.set_state(Vec5::zeros(), *kf.p()).unwrap();
            }
            let node = RtsNode {
                t_s: t,
                phi_from_prev,
                p_prior,
                dx_injected,
                p_post: *kf.p(),
            };
            store.push(&node).unwrap();
            out.nodes.push(node);
            phi_from_prev = Mat::identity();
        }
        out.truth.push(truth);
        out.filtered.push(nominal);

        // Propagate truth (speed random walk, weaving yaw rate) and the nominal (biased gyro).
        let omega = 0.1 * (2.0 * std::f64::consts::PI * t / 60.0).sin();
        let omega_gyro = omega + truth[4] + ARW_RAD_SQRT_S / DT.sqrt() * unit.sample(rng);
        let phi_step = phi(&nominal);
        phi_from_prev = phi_step * phi_from_prev;
        kf.predict(&phi_step, &q).unwrap();
        nominal = step(&nominal, omega_gyro - nominal[4]);
        truth = step(&truth, omega);
        truth[2] += SPEED_RW_M_S_SQRT_S * DT.sqrt() * unit.sample(rng);
    }
    smooth_into(&mut store, &mut out.smoothed).unwrap();
    out
}

fn horizontal(e: &Vec5) -> f64 {
    e[0].hypot(e[1])
}

#[test]
fn smoother_removes_most_outage_drift_and_is_consistent() {
    let mut rng = StdRng::seed_from_u64(6);
    // Squared horizontal errors summed over the runs, per node; and at one step between nodes.
    let mut filt_sq = [0.0; NODES];
    let mut smooth_sq = [0.0; NODES];
    let (mut filt_between_sq, mut smooth_between_sq) = (0.0, 0.0);
    let mut nees_middle = 0.0;
    for _ in 0..RUNS {
        let run = run(&mut rng);
        assert_eq!(run.smoothed.len(), NODES);
        for (k, (s, node)) in run.smoothed.iter().zip(&run.nodes).enumerate() {
            // Smoothing never increases the variance: P⁺ − Ps is positive semi-definite.
            let min_eig = (node.p_post - s.p_smoothed).symmetric_eigenvalues().min();
            assert!(
                min_eig >= -1e-12 * node.p_post.amax(),
                "node {k}: P⁺ − Ps has eigenvalue {min_eig:e}"
            );
            for i in 0..N {
                assert!(s.p_smoothed[(i, i)] <= node.p_post[(i, i)] * (1.0 + 1e-12));
            }
            let (truth, filtered) = (&run.truth[k * NODE_EVERY], &run.filtered[k * NODE_EVERY]);
            filt_sq[k] += horizontal(&error(truth, filtered)).powi(2);
            let e = error(truth, &inject(filtered, &s.dx_smoothed));
            smooth_sq[k] += horizontal(&e).powi(2);
            if k == GAP_MIDDLE_NODE {
                let p = s.p_smoothed.fixed_view::<2, 2>(0, 0).into_owned();
                let e2 = Vector2::new(e[0], e[1]);
                nees_middle += (e2.transpose() * p.try_inverse().unwrap() * e2)[0];
            }
        }
        let j = BETWEEN_NODES_STEP;
        let (truth, filtered) = (&run.truth[j], &run.filtered[j]);
        let correction = correction_at(&run.smoothed, j as f64 * DT).unwrap();
        filt_between_sq += horizontal(&error(truth, filtered)).powi(2);
        smooth_between_sq += horizontal(&error(truth, &inject(filtered, &correction))).powi(2);
    }
    let rms = |sq: &[f64]| (sq.iter().sum::<f64>() / (RUNS * sq.len()) as f64).sqrt();
    let mid = GAP_MIDDLE_NODE;
    let (filt_mid, smooth_mid) = (rms(&filt_sq[mid..=mid]), rms(&smooth_sq[mid..=mid]));
    let (filt_between, smooth_between) = (rms(&[filt_between_sq]), rms(&[smooth_between_sq]));
    let gap = 51..130;
    let (filt_gap, smooth_gap) = (rms(&filt_sq[gap.clone()]), rms(&smooth_sq[gap]));
    let fixes = 20..50;
    let (filt_fixes, smooth_fixes) = (rms(&filt_sq[fixes.clone()]), rms(&smooth_sq[fixes]));
    let nees = nees_middle / RUNS as f64;
    eprintln!(
        "horizontal RMS over {RUNS} runs: gap middle filter {filt_mid:.2} m, smoother \
         {smooth_mid:.2} m; between nodes at 90.5 s filter {filt_between:.2} m, smoother \
         {smooth_between:.2} m; whole gap filter {filt_gap:.2} m, smoother {smooth_gap:.2} m; \
         20–50 s with fixes filter {filt_fixes:.2} m, smoother {smooth_fixes:.2} m; mean NEES \
         at gap middle {nees:.2}"
    );
    // The outage must produce real drift (over twice the 1.5 m fix noise) for the ratios to
    // mean anything.
    assert!(
        filt_mid > 3.0,
        "the outage must produce real drift: {filt_mid} m"
    );
    assert!(
        smooth_mid < 0.3 * filt_mid,
        "gap middle: {smooth_mid} vs {filt_mid} m"
    );
    assert!(
        smooth_between < 0.3 * filt_between,
        "between nodes: {smooth_between} vs {filt_between} m"
    );
    assert!(
        smooth_gap < 0.3 * filt_gap,
        "over the gap: {smooth_gap} vs {filt_gap} m"
    );
    assert!(
        smooth_fixes < filt_fixes,
        "with fixes: {smooth_fixes} vs {filt_fixes} m"
    );
    // Mean NEES of the 2-D position over 30 runs: the 95 % χ²(60)/30 bounds are [1.35, 2.78].
    assert!(
        (1.35..=2.78).contains(&nees),
        "mean NEES at gap middle {nees}"
    );
}
