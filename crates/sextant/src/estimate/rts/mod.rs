//! Error-state Rauch–Tung–Striebel (RTS) fixed-interval smoother over N states, for
//! post-processing a forward (error-state or plain linear) Kalman filter run.
//!
//! Rauch, Tung & Striebel, "Maximum likelihood estimates of linear dynamic systems", AIAA J.
//! 3(8), 1965; the error-state form with feedback follows from it by writing every node's
//! estimate relative to the filter's own nominal state (first order in the error state).
//!
//! # What the forward filter hands over
//! At every node k (k = 0 is the start) the filter stores an [`RtsNode`]: Φ from node k−1 to k,
//! the predicted covariance P⁻_k, the correction δ⁺_k its updates at node k injected into the
//! nominal state (x⁺_k = x⁻_k ⊕ δ⁺_k; zero without an update) and the posterior P⁺_k.
//! Updates happen only at nodes; between nodes the nominal is just propagated.
//!
//! # The backward pass ([`RtsBackward`], [`smooth`])
//! δs_K = 0, Ps_K = P⁺_K; for k = K−1 … 0:
//!
//! - e_{k+1} = δ⁺_{k+1} + δs_{k+1} (the smoothed error at k+1 relative to the pre-update
//!   nominal x⁻_{k+1}, whose prior error mean is zero),
//! - C_k = P⁺_k Φ_{k+1}ᵀ (P⁻_{k+1})⁻¹, formed as Cᵀ = (P⁻_{k+1})⁻¹ (Φ_{k+1} P⁺_k) by a Cholesky
//!   solve (never an explicit inverse),
//! - δs_k = C_k e_{k+1},
//! - Ps_k = P⁺_k + C_k (Ps_{k+1} − P⁻_{k+1}) C_kᵀ, symmetrized.
//!
//! The smoothed state at node k is x⁺_k ⊕ δs_k (the caller's ⊕). For a plain linear Kalman
//! filter without feedback, δ⁺_k = x⁺_k − x⁻_k and x⁺_k + δs_k is exactly the classic RTS
//! smoother's x_s. Between nodes, [`SmoothedNode::correction_at`] / [`correction_at`] blend δs_k
//! (at t_k, relative to the post-update nominal) linearly in time to e_{k+1} (at t_{k+1}⁻,
//! relative to the nominal just before node k+1's update).
//!
//! Only the upper triangles of P⁻ and P⁺ are read (each is checked symmetric to 1e-9 of its
//! largest element), so a node gives bit-identical results from every store.
//!
//! # Storage ([`RtsStore`])
//! Both stores keep a node as one packed record of 1 + 2N² + 2N little-endian f64 (t, Φ in full,
//! P⁻ and P⁺ as upper triangles, δ⁺), [`record_bytes`] bytes:
//!
//! | N  | bytes/node | 1 h at 1 Hz | 1 h at 10 Hz |
//! |----|-----------:|------------:|-------------:|
//! | 15 |      3 848 |     13.9 MB |     138.5 MB |
//! | 21 |      7 400 |     26.6 MB |     266.4 MB |
//! | 27 |     12 104 |     43.6 MB |     435.7 MB |
//!
//! [`MemoryStore`] (feature `alloc`) keeps the records in one `Vec<f64>`; [`TempFileStore`]
//! (feature `std`) writes them to a temporary file, reads it back to front in blocks of about
//! 1 MiB and removes it when dropped. The backward pass itself needs O(N²) memory (one
//! [`RtsBackward`]) beyond the store, and no heap.

mod backward;
mod error;
#[cfg(feature = "std")]
mod file;
mod record;
mod store;

use nalgebra::{SMatrix, SVector};

#[cfg(feature = "alloc")]
pub use backward::smooth_into;
pub use backward::{correction_at, smooth, RtsBackward};
pub use error::RtsError;
#[cfg(feature = "std")]
pub use file::TempFileStore;
pub use record::{record_bytes, record_len};
#[cfg(feature = "alloc")]
pub use store::MemoryStore;
pub use store::RtsStore;

/// What the forward error-state filter hands the smoother at every node k (k = 0 is the start).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RtsNode<const N: usize> {
    /// Time of the node, s (non-decreasing from node to node).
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

/// The smoother's result at one node k.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmoothedNode<const N: usize> {
    /// Time of node k, s.
    pub t_s: f64,
    /// δs_k: smoothed error state relative to the filter's post-update nominal x⁺_k; the
    /// smoothed state is x⁺_k ⊕ δs_k.
    pub dx_smoothed: SVector<f64, N>,
    /// Ps_k: covariance of the smoothed estimate (symmetric, ≤ P⁺_k).
    pub p_smoothed: SMatrix<f64, N, N>,
    /// Time of node k+1, s (equal to `t_s` at the last node).
    pub t_next_s: f64,
    /// e_{k+1} = δ⁺_{k+1} + δs_{k+1}: the smoothed error at t_{k+1}⁻ relative to the nominal
    /// just before node k+1's update (equal to `dx_smoothed`, i.e. zero, at the last node).
    pub e_next: SVector<f64, N>,
}
