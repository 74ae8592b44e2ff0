//! RTS node stores (memory and temporary file) and the smoother's handling of bad input.

use nalgebra::{SMatrix, SVector};
use proptest::prelude::*;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use sextant::estimate::rts::{
    record_bytes, record_len, smooth_into, MemoryStore, RtsBackward, TempFileStore,
};
use sextant::estimate::{KalmanFilter, RtsError, RtsNode, RtsStore, SmoothedNode};

/// A consistent forward run of `count` nodes: random Φ near identity, process noise, and an
/// update of the first three states at every node (a small linear KF).
fn chain<const N: usize>(count: usize, seed: u64) -> Vec<RtsNode<N>> {
    let mut rng = StdRng::seed_from_u64(seed);
    let q = SMatrix::<f64, N, N>::from_diagonal_element(1e-3);
    let h = SMatrix::<f64, 3, N>::from_fn(|i, j| if i == j { 1.0 } else { 0.0 });
    let r = SMatrix::<f64, 3, 3>::identity() * 0.25;
    let mut kf = KalmanFilter::new(SVector::zeros(), SMatrix::identity()).unwrap();
    let mut nodes = Vec::with_capacity(count);
    let mut phi = SMatrix::<f64, N, N>::identity();
    for k in 0..count {
        let p_prior = *kf.p();
        let x_prior = *kf.x();
        let z = SVector::<f64, 3>::from_fn(|_, _| rng.random_range(-1.0..1.0));
        kf.update(&z, &h, &r).unwrap();
        nodes.push(RtsNode {
            t_s: 0.1 * k as f64,
            phi_from_prev: phi,
            p_prior,
            dx_injected: kf.x() - x_prior,
            p_post: *kf.p(),
        });
        phi = SMatrix::identity()
            + SMatrix::<f64, N, N>::from_fn(|_, _| rng.random_range(-0.02..0.02));
        kf.predict(&phi, &q).unwrap();
    }
    nodes
}

fn smoothed<const N: usize, S: RtsStore<N>>(
    store: &mut S,
) -> Result<Vec<SmoothedNode<N>>, RtsError> {
    let mut out = Vec::new();
    smooth_into(store, &mut out).map(|()| out)
}

fn filled<const N: usize, S: RtsStore<N>>(mut store: S, nodes: &[RtsNode<N>]) -> S {
    for node in nodes {
        store.push(node).unwrap();
    }
    store
}

#[test]
fn record_sizes_are_the_documented_ones() {
    assert_eq!(record_len(15), 481);
    assert_eq!(
        [record_bytes(15), record_bytes(21), record_bytes(27)],
        [3848, 7400, 12104]
    );
    let node = chain::<15>(1, 1)[0];
    assert_eq!(node.packed().count(), record_len(15));
    assert_eq!(RtsNode::<15>::from_packed(node.packed()), Some(node));
}

/// `count` valid nodes of 27 states with distinct times: a short chain repeated.
fn tiled(count: usize) -> Vec<RtsNode<27>> {
    let base = chain::<27>(7, 2);
    (0..count)
        .map(|k| RtsNode {
            t_s: 0.1 * k as f64,
            ..base[k % base.len()]
        })
        .collect()
}

/// Reads `store` back and checks it holds exactly `nodes`, visited last to first.
fn assert_holds(store: &mut impl RtsStore<27>, nodes: &[RtsNode<27>]) {
    assert_eq!(store.len(), nodes.len());
    let mut next = nodes.len();
    store
        .for_each_rev(|k, node| {
            assert_eq!(k + 1, next);
            assert_eq!(*node, nodes[k], "node {k}");
            next = k;
            Ok(())
        })
        .unwrap();
    assert_eq!(next, 0);
}

#[test]
fn file_store_reads_back_in_blocks_appends_and_cleans_up() {
    // 200 nodes of 27 states = 2.4 MB: the backward read spans three ~1 MiB blocks.
    let nodes = tiled(260);
    let mut file = filled(TempFileStore::new().unwrap(), &nodes[..200]);
    let path = file.path().to_path_buf();
    assert!(path
        .file_name()
        .unwrap()
        .to_str()
        .unwrap()
        .starts_with("sextant-rts-"));
    assert_holds(&mut file, &nodes[..200]);
    assert_eq!(std::fs::metadata(&path).unwrap().len(), 200 * 12104);

    // Appending after a pass writes at the end; the next pass sees every node.
    for node in &nodes[200..] {
        file.push(node).unwrap();
    }
    assert_holds(&mut file, &nodes);
    assert_eq!(std::fs::metadata(&path).unwrap().len(), 260 * 12104);
    assert_holds(&mut filled(MemoryStore::new(), &nodes), &nodes);
    drop(file);
    assert!(!path.exists(), "{} must be removed on drop", path.display());
}

#[test]
fn file_store_of_27_states_matches_memory_bit_for_bit() {
    let nodes = chain::<27>(12, 3);
    let mut file = filled(TempFileStore::new().unwrap(), &nodes);
    let from_file = smoothed(&mut file).unwrap();
    assert_eq!(std::fs::metadata(file.path()).unwrap().len(), 12 * 12104);
    assert_eq!(
        from_file,
        smoothed(&mut filled(MemoryStore::new(), &nodes)).unwrap()
    );
    assert!(from_file[0].dx_smoothed.norm() > 0.0);
}

#[test]
fn file_store_errors_name_the_file() {
    let dir = std::env::temp_dir()
        .join("sextant-rts-no-such-dir")
        .join("deeper");
    let err = TempFileStore::<4>::in_dir(&dir).unwrap_err();
    let text = err.to_string();
    assert!(
        matches!(
            err,
            RtsError::Io {
                action: "create",
                ..
            }
        ),
        "{err:?}"
    );
    assert!(text.contains("sextant-rts-no-such-dir"), "{text}");
}

#[test]
fn empty_store_smooths_to_nothing() {
    assert!(smoothed::<4, _>(&mut MemoryStore::new())
        .unwrap()
        .is_empty());
    assert!(smoothed::<4, _>(&mut TempFileStore::new().unwrap())
        .unwrap()
        .is_empty());
}

/// The error of smoothing `nodes`, with its message: the memory store's (from a push or from
/// the pass), checked to be the same as the streaming pass's.
fn error_of<const N: usize>(nodes: &[RtsNode<N>]) -> (RtsError, String) {
    let mut pass = RtsBackward::new();
    let streamed = (0..nodes.len())
        .rev()
        .try_for_each(|k| pass.step(k, &nodes[k]).map(|_| ()))
        .unwrap_err();
    let mut store = MemoryStore::new();
    let stored = match nodes.iter().try_for_each(|n| store.push(n)) {
        Err(e) => e,
        Ok(()) => {
            let mut out = vec![];
            let err = smooth_into(&mut store, &mut out).unwrap_err();
            assert!(out.is_empty(), "no partial output on error");
            err
        }
    };
    let text = stored.to_string();
    assert_eq!(text, streamed.to_string());
    (stored, text)
}

#[test]
fn non_finite_fields_are_errors_naming_node_time_and_field() {
    let base = chain::<4>(10, 3);
    let poison: [fn(&mut RtsNode<4>); 5] = [
        |n| n.t_s = f64::NAN,
        |n| n.phi_from_prev[(1, 2)] = f64::INFINITY,
        |n| n.p_prior[(0, 0)] = f64::NAN,
        |n| n.dx_injected[3] = f64::NEG_INFINITY,
        |n| n.p_post[(2, 2)] = f64::NAN,
    ];
    let fields = ["t_s", "phi_from_prev", "p_prior", "dx_injected", "p_post"];
    for (poison, field) in poison.iter().zip(fields) {
        let mut nodes = base.clone();
        poison(&mut nodes[6]);
        let (err, text) = error_of(&nodes);
        match err {
            RtsError::NonFinite {
                index, field: f, ..
            } => assert_eq!((index, f), (6, field)),
            other => panic!("{field}: {other:?}"),
        }
        assert!(text.contains("node 6") && text.contains(field), "{text}");
    }
}

#[test]
fn a_predicted_covariance_that_is_not_positive_definite_is_an_error() {
    let mut nodes = chain::<4>(10, 4);
    nodes[5].p_prior[(3, 3)] = -1.0;
    let (err, text) = error_of(&nodes);
    assert!(
        matches!(err, RtsError::NotPositiveDefinite { index: 5, t_s } if t_s == nodes[5].t_s),
        "{err:?}"
    );
    assert!(
        text.contains("node 5") && text.contains("t = 0.5 s"),
        "{text}"
    );

    nodes[5].p_prior = SMatrix::zeros();
    assert!(matches!(
        error_of(&nodes).0,
        RtsError::NotPositiveDefinite { index: 5, .. }
    ));
}

#[test]
fn asymmetric_covariances_and_backward_times_are_errors() {
    let mut nodes = chain::<4>(10, 5);
    nodes[2].p_post[(0, 3)] += 0.5;
    assert!(matches!(
        error_of(&nodes).0,
        RtsError::NotSymmetric {
            index: 2,
            field: "p_post",
            row: 0,
            col: 3,
            ..
        }
    ));

    let mut nodes = chain::<4>(10, 5);
    nodes[4].t_s = 9.0;
    assert!(matches!(
        error_of(&nodes).0,
        RtsError::TimeOrder { index: 4, t_next_s, .. } if t_next_s == nodes[5].t_s
    ));
}

#[test]
fn overflowing_results_are_errors_not_infinities() {
    let mut nodes = chain::<4>(3, 6);
    nodes[1].p_prior = SMatrix::identity() * 1e-300;
    nodes[0].p_post = SMatrix::identity() * 1e300;
    assert!(matches!(
        error_of(&nodes).0,
        RtsError::Diverged { index: 0, .. }
    ));
}

#[test]
fn streaming_pass_checks_order_and_survives_errors() {
    let nodes = chain::<4>(5, 7);
    let mut pass = RtsBackward::new();
    pass.step(4, &nodes[4]).unwrap();
    assert!(matches!(
        pass.step(2, &nodes[2]),
        Err(RtsError::OutOfOrder {
            index: 2,
            expected: 3
        })
    ));
    let mut bad = nodes[3];
    bad.p_post[(1, 1)] = f64::NAN;
    assert!(pass.step(3, &bad).is_err());
    // The failed calls left the pass as it was: it continues exactly like a fresh one.
    let mut fresh = RtsBackward::new();
    fresh.step(4, &nodes[4]).unwrap();
    for k in (0..4).rev() {
        assert_eq!(
            pass.step(k, &nodes[k]).unwrap(),
            fresh.step(k, &nodes[k]).unwrap()
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    /// Arbitrary numbers (NaN, infinities, huge, tiny, non-PD) never panic the pass; when it
    /// succeeds, every output is finite.
    #[test]
    fn garbage_never_panics(
        values in proptest::collection::vec(
            prop_oneof![
                -1e3f64..1e3,
                Just(f64::NAN),
                Just(f64::INFINITY),
                Just(1e300),
                Just(-1e-300),
                Just(0.0)
            ],
            4 * record_len(3),
        ),
        symmetric in any::<bool>(),
    ) {
        let mut it = values.into_iter();
        let mut nodes: Vec<RtsNode<3>> = (0..4)
            .map(|_| RtsNode::from_packed(&mut it).unwrap())
            .collect();
        if !symmetric {
            nodes[1].p_post[(0, 2)] += 1.0;
        }
        let mut pass = RtsBackward::new();
        for k in (0..4).rev() {
            if let Ok(s) = pass.step(k, &nodes[k]) {
                prop_assert!(s.dx_smoothed.iter().chain(s.p_smoothed.iter()).all(|v| v.is_finite()));
            }
        }
        let mut store = MemoryStore::new();
        if nodes.iter().try_for_each(|n| store.push(n)).is_err() {
            return Ok(());
        }
        if let Ok(out) = smoothed(&mut store) {
            for s in &out {
                prop_assert!(s.dx_smoothed.iter().chain(s.p_smoothed.iter()).all(|v| v.is_finite()));
            }
        }
    }
}
