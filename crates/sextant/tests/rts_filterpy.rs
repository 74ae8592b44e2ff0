//! The RTS smoother on a plain linear Kalman filter (no feedback) reproduces the classic
//! Rauch–Tung–Striebel smoother of filterpy.
//!
//! `tests/data/rts/filterpy_cv4.json` was produced by `tools/rts_reference.py` with filterpy
//! 2.0 (`KalmanFilter.batch_filter`, Joseph-form update, then `KalmanFilter.rts_smoother`): a
//! 4-state 2-D constant-velocity model, 200 steps, no measurement at steps 90..=129. We run our
//! own [`KalmanFilter`] on the same measurements, hand the smoother δ⁺_k = x⁺_k − x⁻_k, and
//! compare x⁺_k + δs_k with filterpy's x_s and Ps_k with its P_s. Tolerance: 1e-9 relative to
//! the largest element of each vector/matrix (filterpy inverts P⁻ explicitly, we solve with
//! Cholesky).

mod filterpy_support;

use filterpy_support::{close, m, v};
use nalgebra::{SMatrix, SVector};
use serde::Deserialize;
use sextant::estimate::rts::{
    correction_at, smooth, smooth_into, MemoryStore, RtsBackward, TempFileStore,
};
use sextant::estimate::{KalmanFilter, RtsNode, RtsStore, SmoothedNode};

type M4 = SMatrix<f64, 4, 4>;
type V4 = SVector<f64, 4>;

#[derive(Deserialize)]
struct Reference {
    dt: f64,
    f: Vec<Vec<f64>>,
    q: Vec<Vec<f64>>,
    h: Vec<Vec<f64>>,
    r: Vec<Vec<f64>>,
    x0: Vec<f64>,
    p0: Vec<Vec<f64>>,
    z: Vec<Option<Vec<f64>>>,
    x_prior: Vec<Vec<f64>>,
    p_prior: Vec<Vec<Vec<f64>>>,
    x_filtered: Vec<Vec<f64>>,
    p_filtered: Vec<Vec<Vec<f64>>>,
    x_smoothed: Vec<Vec<f64>>,
    p_smoothed: Vec<Vec<Vec<f64>>>,
}

/// The forward run: nodes for the smoother and the filter's x⁻, x⁺ per node.
struct Forward {
    nodes: Vec<RtsNode<4>>,
    x_prior: Vec<V4>,
    x_post: Vec<V4>,
}

fn forward(reference: &Reference) -> Forward {
    let (f, q): (M4, M4) = (m(&reference.f), m(&reference.q));
    let (h, r): (SMatrix<f64, 2, 4>, SMatrix<f64, 2, 2>) = (m(&reference.h), m(&reference.r));
    let mut kf = KalmanFilter::new(v(&reference.x0), m(&reference.p0)).unwrap();
    let mut out = Forward {
        nodes: Vec::new(),
        x_prior: Vec::new(),
        x_post: Vec::new(),
    };
    for (k, z) in reference.z.iter().enumerate() {
        kf.predict(&f, &q).unwrap();
        let (x_prior, p_prior) = (*kf.x(), *kf.p());
        close(
            "x⁻",
            &format!("node {k}"),
            &x_prior,
            &v(&reference.x_prior[k]),
        );
        close(
            "P⁻",
            &format!("node {k}"),
            &p_prior,
            &m(&reference.p_prior[k]),
        );
        if let Some(z) = z {
            kf.update(&v::<2>(z), &h, &r).unwrap();
        }
        close(
            "x⁺",
            &format!("node {k}"),
            kf.x(),
            &v(&reference.x_filtered[k]),
        );
        close(
            "P⁺",
            &format!("node {k}"),
            kf.p(),
            &m(&reference.p_filtered[k]),
        );
        out.nodes.push(RtsNode {
            t_s: reference.dt * (k + 1) as f64,
            phi_from_prev: f,
            p_prior,
            dx_injected: kf.x() - x_prior,
            p_post: *kf.p(),
        });
        out.x_prior.push(x_prior);
        out.x_post.push(*kf.x());
    }
    out
}

fn load() -> (Reference, Forward) {
    let reference: Reference =
        serde_json::from_str(include_str!("data/rts/filterpy_cv4.json")).unwrap();
    assert_eq!(reference.z.len(), 200);
    assert_eq!(reference.z.iter().filter(|z| z.is_none()).count(), 40);
    let run = forward(&reference);
    (reference, run)
}

fn smoothed_from<S: RtsStore<4>>(mut store: S, nodes: &[RtsNode<4>]) -> Vec<SmoothedNode<4>> {
    for node in nodes {
        store.push(node).unwrap();
    }
    assert_eq!(store.len(), nodes.len());
    let mut out = Vec::new();
    smooth_into(&mut store, &mut out).unwrap();
    out
}

#[test]
fn linear_kf_smoothing_matches_filterpy_rts_smoother() {
    let (reference, run) = load();
    let smoothed = smoothed_from(MemoryStore::new(), &run.nodes);
    assert_eq!(smoothed.len(), 200);
    for (k, s) in smoothed.iter().enumerate() {
        assert_eq!(s.t_s, run.nodes[k].t_s);
        close(
            "x_s",
            &format!("node {k}"),
            &(run.x_post[k] + s.dx_smoothed),
            &v(&reference.x_smoothed[k]),
        );
        close(
            "P_s",
            &format!("node {k}"),
            &s.p_smoothed,
            &m(&reference.p_smoothed[k]),
        );
    }
    // The last node is not changed by smoothing; inside the gap the smoother moved the
    // filter's estimate by much more than the tolerance (the comparison is not vacuous).
    assert_eq!(smoothed[199].dx_smoothed, V4::zeros());
    assert!(smoothed[110].dx_smoothed.norm() > 0.5);
}

#[test]
fn memory_file_and_streaming_forms_are_bit_identical() {
    let (_, run) = load();
    let from_memory = smoothed_from(MemoryStore::with_capacity(200), &run.nodes);
    let from_file = smoothed_from(TempFileStore::new().unwrap(), &run.nodes);
    assert_eq!(from_memory, from_file);

    let mut pass = RtsBackward::new();
    let mut streamed: Vec<_> = (0..run.nodes.len())
        .rev()
        .map(|k| pass.step(k, &run.nodes[k]).unwrap())
        .collect();
    streamed.reverse();
    assert_eq!(from_memory, streamed);

    // The callback form visits the nodes last to first with the same results.
    let mut store = MemoryStore::new();
    for node in &run.nodes {
        store.push(node).unwrap();
    }
    let mut visited = Vec::new();
    smooth(&mut store, |k, s| {
        assert_eq!(*s, from_memory[k]);
        visited.push(k);
    })
    .unwrap();
    assert_eq!(visited, (0..200).rev().collect::<Vec<_>>());
}

#[test]
fn corrections_between_nodes_blend_linearly_to_the_next_pre_update_nominal() {
    let (_, run) = load();
    let smoothed = smoothed_from(MemoryStore::new(), &run.nodes);
    for k in 0..smoothed.len() - 1 {
        let (s, next) = (&smoothed[k], &smoothed[k + 1]);
        // e_{k+1} is the smoothed state at node k+1 seen from the pre-update nominal x⁻_{k+1}.
        let from_prior = run.x_prior[k + 1] + s.e_next;
        let from_post = run.x_post[k + 1] + next.dx_smoothed;
        assert!(
            (from_prior - from_post).amax() < 1e-12 * from_post.amax(),
            "node {k}: {from_prior} vs {from_post}"
        );
        assert_eq!(s.t_next_s, next.t_s);
        assert_eq!(s.correction_at(s.t_s).unwrap(), s.dx_smoothed);
        assert_eq!(s.correction_at(s.t_next_s).unwrap(), s.e_next);
        let quarter = s.t_s + 0.25 * (s.t_next_s - s.t_s);
        let expected = s.dx_smoothed * 0.75 + s.e_next * 0.25;
        let got = correction_at(&smoothed, quarter).unwrap();
        assert!((got - expected).amax() <= 1e-12 * expected.amax().max(1e-300));
        assert_eq!(correction_at(&smoothed, s.t_s).unwrap(), s.dx_smoothed);
    }
    let last = smoothed[199];
    assert_eq!(correction_at(&smoothed, last.t_s).unwrap(), V4::zeros());
    assert!(correction_at(&smoothed, last.t_s + 1e-3).is_err());
    assert!(correction_at(&smoothed, smoothed[0].t_s - 1e-3).is_err());
    assert!(correction_at(&smoothed, f64::NAN).is_err());
    assert!(correction_at::<4>(&[], 1.0).is_err());
    assert!(smoothed[3].correction_at(smoothed[5].t_s).is_err());
}
