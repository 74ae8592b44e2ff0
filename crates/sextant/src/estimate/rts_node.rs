//! The record a forward error-state filter hands a Rauch–Tung–Striebel smoother at each node
//! (shared contract of issue #6; the smoother itself lives in its own module).

use nalgebra::{SMatrix, SVector};

/// What the forward error-state filter hands the smoother at every node k (k = 0 is the start).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RtsNode<const N: usize> {
    /// Time of the node, s.
    pub t_s: f64,
    /// Φ from node k−1 to node k (identity at k = 0).
    pub phi_from_prev: SMatrix<f64, N, N>,
    /// P⁻_k: covariance predicted to node k, before its measurement updates (P0 at k = 0).
    pub p_prior: SMatrix<f64, N, N>,
    /// δ⁺_k: the total error-state correction the updates at node k injected into the nominal
    /// state (zero when node k had no update). x⁺_k = x⁻_k ⊕ δ⁺_k.
    pub dx_injected: SVector<f64, N>,
    /// P⁺_k: covariance after the updates (and after any reset Jacobian) at node k.
    pub p_post: SMatrix<f64, N, N>,
}
