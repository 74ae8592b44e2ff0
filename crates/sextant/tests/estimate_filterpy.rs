//! KF, EKF and UKF reproduced step by step against filterpy.
//!
//! The vectors in `tests/data/estimate/{kf_aircraft,kf_aircraft_scalar,ekf_pendulum,ukf_drag}.json`
//! were produced by `tools/gen_estimate_vectors.py` with filterpy 2.0 (`KalmanFilter`,
//! `ExtendedKalmanFilter`, `UnscentedKalmanFilter` + `MerweScaledSigmaPoints`).
//!
//! filterpy's KF and EKF update the covariance in Joseph form (I−KH)P(I−KH)ᵀ + KRKᵀ, so they are
//! compared with our default [`UpdateForm::Joseph`]; its UKF uses P − KSKᵀ, as ours does, and
//! redraws sigma points from (x⁻, P⁻) after predicting, as ours does. Tolerance: 1e-9 relative,
//! measured against the largest element of each vector/matrix.

mod filterpy_support;

use filterpy_support::{close, m, v, TOL};
use nalgebra::{SMatrix, SVector};
use serde::Deserialize;
use sextant::estimate::{
    ekf::subtract, Innovation, KalmanFilter, MerweSigmaPoints, UnscentedKalmanFilter, UpdateForm,
};
use sextant::math::wrap_pi;

#[derive(Deserialize)]
struct Step {
    z: Vec<f64>,
    x_prior: Vec<f64>,
    p_prior: Vec<Vec<f64>>,
    y: Vec<f64>,
    s: Vec<Vec<f64>>,
    x: Vec<f64>,
    p: Vec<Vec<f64>>,
    nis: Option<f64>,
}

#[derive(Deserialize)]
struct Run {
    q: Vec<Vec<f64>>,
    r: Vec<Vec<f64>>,
    x0: Vec<f64>,
    p0: Vec<Vec<f64>>,
    steps: Vec<Step>,
    phi: Option<Vec<Vec<f64>>>,
    h: Option<Vec<Vec<f64>>>,
    #[serde(default)]
    dt: f64,
    #[serde(default)]
    g_over_l: f64,
    #[serde(default)]
    damping: f64,
    #[serde(default)]
    length: f64,
    #[serde(default)]
    station: Vec<f64>,
    #[serde(default)]
    drag: f64,
    #[serde(default)]
    alpha: f64,
    #[serde(default)]
    beta: f64,
    #[serde(default)]
    kappa: f64,
    #[serde(default)]
    wm: Vec<f64>,
}

fn check_step<const N: usize, const M: usize>(
    k: usize,
    s: &Step,
    prior: (&SVector<f64, N>, &SMatrix<f64, N, N>),
    inn: &Innovation<M>,
    post: (&SVector<f64, N>, &SMatrix<f64, N, N>),
) {
    close("x⁻", &format!("step {k}"), prior.0, &v(&s.x_prior));
    close("P⁻", &format!("step {k}"), prior.1, &m(&s.p_prior));
    close("ν", &format!("step {k}"), &inn.nu, &v(&s.y));
    close("S", &format!("step {k}"), &inn.s, &m(&s.s));
    close("x⁺", &format!("step {k}"), post.0, &v(&s.x));
    close("P⁺", &format!("step {k}"), post.1, &m(&s.p));
    if let Some(nis) = s.nis {
        assert!(
            (inn.nis - nis).abs() < TOL * nis.max(1.0),
            "step {k} NIS {} vs {nis}",
            inn.nis
        );
    }
}

fn load(text: &str) -> Run {
    serde_json::from_str(text).unwrap()
}

fn run_linear<const M: usize>(run: &Run) {
    let phi: SMatrix<f64, 2, 2> = m(run.phi.as_ref().unwrap());
    let h: SMatrix<f64, M, 2> = m(run.h.as_ref().unwrap());
    let (q, r): (SMatrix<f64, 2, 2>, SMatrix<f64, M, M>) = (m(&run.q), m(&run.r));
    let mut kf = KalmanFilter::new(v(&run.x0), m(&run.p0)).unwrap();
    assert_eq!(kf.form(), UpdateForm::Joseph);
    for (k, s) in run.steps.iter().enumerate() {
        kf.predict(&phi, &q).unwrap();
        let (xp, pp) = (*kf.x(), *kf.p());
        let z = v::<M>(&s.z);
        let gate = kf.innovation(&z, &h, &r).unwrap();
        let inn = kf.update(&z, &h, &r).unwrap();
        assert_eq!(gate, inn, "innovation before and at the update agree");
        check_step(k, s, (&xp, &pp), &inn, (kf.x(), kf.p()));
    }
}

#[test]
fn kf_aircraft_matches_filterpy() {
    let run = load(include_str!("data/estimate/kf_aircraft.json"));
    assert_eq!(run.steps.len(), 40);
    run_linear::<2>(&run);
}

#[test]
fn kf_aircraft_scalar_measurement_matches_filterpy() {
    run_linear::<1>(&load(include_str!("data/estimate/kf_aircraft_scalar.json")));
}

#[test]
fn standard_form_agrees_with_joseph_for_optimal_gain() {
    // With the optimal gain both forms are the same matrix; only rounding differs.
    let run = load(include_str!("data/estimate/kf_aircraft.json"));
    let phi: SMatrix<f64, 2, 2> = m(run.phi.as_ref().unwrap());
    let h: SMatrix<f64, 2, 2> = m(run.h.as_ref().unwrap());
    let (q, r): (SMatrix<f64, 2, 2>, SMatrix<f64, 2, 2>) = (m(&run.q), m(&run.r));
    let mut kf = KalmanFilter::new(v(&run.x0), m(&run.p0))
        .unwrap()
        .with_form(UpdateForm::Standard);
    for (k, s) in run.steps.iter().enumerate() {
        kf.predict(&phi, &q).unwrap();
        kf.update(&v::<2>(&s.z), &h, &r).unwrap();
        let err = (kf.p() - m::<2, 2>(&s.p)).amax() / kf.p().amax();
        assert!(err < 1e-12, "step {k}: {err:e}");
        assert_eq!(kf.p(), &kf.p().transpose());
    }
}

#[test]
fn ekf_pendulum_range_bearing_matches_filterpy() {
    let run = load(include_str!("data/estimate/ekf_pendulum.json"));
    let (g_l, c, len, dt) = (run.g_over_l, run.damping, run.length, run.dt);
    let station = v::<2>(&run.station);
    let f = |x: &SVector<f64, 2>| {
        SVector::<f64, 2>::new(x[0] + x[1] * dt, x[1] + (-g_l * x[0].sin() - c * x[1]) * dt)
    };
    let f_jac = |x: &SVector<f64, 2>| {
        SMatrix::<f64, 2, 2>::new(1.0, dt, -g_l * x[0].cos() * dt, 1.0 - c * dt)
    };
    let rel = |x: &SVector<f64, 2>| {
        SVector::<f64, 2>::new(
            len * x[0].sin() - station[0],
            -len * x[0].cos() - station[1],
        )
    };
    let h = |x: &SVector<f64, 2>| {
        let b = rel(x);
        SVector::<f64, 2>::new(b.norm(), b[1].atan2(b[0]))
    };
    let h_jac = |x: &SVector<f64, 2>| {
        let b = rel(x);
        let (dbx, dby) = (len * x[0].cos(), len * x[0].sin());
        let r2 = b.norm_squared();
        SMatrix::<f64, 2, 2>::new(
            (b[0] * dbx + b[1] * dby) / r2.sqrt(),
            0.0,
            (b[0] * dby - b[1] * dbx) / r2,
            0.0,
        )
    };
    let residual = |z: &SVector<f64, 2>, hx: &SVector<f64, 2>| {
        let d = z - hx;
        SVector::<f64, 2>::new(d[0], wrap_pi(d[1]))
    };
    let (q, r): (SMatrix<f64, 2, 2>, SMatrix<f64, 2, 2>) = (m(&run.q), m(&run.r));
    let mut ekf = KalmanFilter::new(v(&run.x0), m(&run.p0)).unwrap();
    let mut wrapped = 0;
    for (k, s) in run.steps.iter().enumerate() {
        ekf.predict_nonlinear(f, f_jac, &q).unwrap();
        let (xp, pp) = (*ekf.x(), *ekf.p());
        let z = v::<2>(&s.z);
        if (z[1] - h(&xp)[1]).abs() > std::f64::consts::PI {
            wrapped += 1;
        }
        let gate = ekf
            .innovation_nonlinear(&z, h, h_jac, &r, residual)
            .unwrap();
        let inn = ekf.update_nonlinear(&z, h, h_jac, &r, residual).unwrap();
        assert_eq!(gate, inn);
        check_step(k, s, (&xp, &pp), &inn, (ekf.x(), ekf.p()));
    }
    assert!(wrapped > 0, "the run must exercise the bearing wrap");
}

#[test]
fn ekf_with_linear_models_equals_kf() {
    let run = load(include_str!("data/estimate/kf_aircraft.json"));
    let phi: SMatrix<f64, 2, 2> = m(run.phi.as_ref().unwrap());
    let h: SMatrix<f64, 2, 2> = m(run.h.as_ref().unwrap());
    let (q, r): (SMatrix<f64, 2, 2>, SMatrix<f64, 2, 2>) = (m(&run.q), m(&run.r));
    let mut kf = KalmanFilter::new(v(&run.x0), m(&run.p0)).unwrap();
    let mut ekf = kf;
    for s in &run.steps {
        let z = v::<2>(&s.z);
        kf.predict(&phi, &q).unwrap();
        kf.update(&z, &h, &r).unwrap();
        ekf.predict_nonlinear(|x| phi * x, |_| phi, &q).unwrap();
        ekf.update_nonlinear(&z, |x| h * x, |_| h, &r, subtract)
            .unwrap();
        assert_eq!(kf, ekf);
    }
}

#[test]
fn ukf_drag_range_bearing_matches_filterpy() {
    let run = load(include_str!("data/estimate/ukf_drag.json"));
    let (dt, drag) = (run.dt, run.drag);
    let f = |x: &SVector<f64, 4>| {
        let speed = x[2].hypot(x[3]);
        SVector::<f64, 4>::new(
            x[0] + x[2] * dt,
            x[1] + x[3] * dt,
            x[2] - drag * speed * x[2] * dt,
            x[3] - drag * speed * x[3] * dt,
        )
    };
    let h = |x: &SVector<f64, 4>| SVector::<f64, 2>::new(x[0].hypot(x[1]), x[1].atan2(x[0]));
    let points = MerweSigmaPoints {
        alpha: run.alpha,
        beta: run.beta,
        kappa: run.kappa,
    };
    let (q, r): (SMatrix<f64, 4, 4>, SMatrix<f64, 2, 2>) = (m(&run.q), m(&run.r));
    let mut ukf = UnscentedKalmanFilter::new(v(&run.x0), m(&run.p0), points).unwrap();
    assert!((ukf.wm0() - run.wm[0]).abs() < 1e-12);
    for (k, s) in run.steps.iter().enumerate() {
        ukf.predict(f, &q).unwrap();
        let (xp, pp) = (*ukf.x(), *ukf.p());
        let z = v::<2>(&s.z);
        let gate = ukf.innovation(&z, h, &r).unwrap();
        let inn = ukf.update(&z, h, &r).unwrap();
        assert_eq!(gate, inn);
        check_step(k, s, (&xp, &pp), &inn, (ukf.x(), ukf.p()));
    }
}
