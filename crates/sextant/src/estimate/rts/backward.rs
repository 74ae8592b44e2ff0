//! The backward pass: one node at a time ([`RtsBackward`]) or over a whole store ([`smooth`]),
//! and the linear-in-time correction between smoothed nodes ([`correction_at`]).

#[cfg(feature = "alloc")]
use alloc::vec::Vec;

use nalgebra::{Cholesky, SMatrix, SVector};

use super::{RtsError, RtsNode, RtsStore, SmoothedNode};
use crate::estimate::error::EstimateError;
use crate::estimate::kalman::symmetrize;
use crate::estimate::least_squares::check_symmetric;

/// What the step at node k needs from node k+1: O(N²) numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Later<const N: usize> {
    index: usize,
    t_s: f64,
    phi_from_prev: SMatrix<f64, N, N>,
    p_prior: SMatrix<f64, N, N>,
    /// e = δ⁺ + δs of node k+1.
    e: SVector<f64, N>,
    p_smoothed: SMatrix<f64, N, N>,
}

/// The streaming backward pass: feed it the nodes last to first with [`RtsBackward::step`];
/// it keeps only what the next (earlier) node needs, O(N²) memory and no heap.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RtsBackward<const N: usize> {
    later: Option<Later<N>>,
}

impl<const N: usize> RtsBackward<N> {
    /// A pass that has seen no node yet.
    pub fn new() -> Self {
        Self { later: None }
    }

    /// Smooths node `index` (forward numbering) given the nodes after it. The first call is
    /// the last node K (δs_K = 0, Ps_K = P⁺_K); every following call must be node index − 1.
    /// On error the pass is unchanged.
    pub fn step(&mut self, index: usize, node: &RtsNode<N>) -> Result<SmoothedNode<N>, RtsError> {
        let (p_prior, p_post) = check_node(index, node)?;
        let smoothed = match &self.later {
            None => SmoothedNode {
                t_s: node.t_s,
                dx_smoothed: SVector::zeros(),
                p_smoothed: p_post,
                t_next_s: node.t_s,
                e_next: SVector::zeros(),
            },
            Some(later) => smooth_step(index, node.t_s, &p_post, later)?,
        };
        self.later = Some(Later {
            index,
            t_s: node.t_s,
            phi_from_prev: node.phi_from_prev,
            p_prior,
            e: node.dx_injected + smoothed.dx_smoothed,
            p_smoothed: smoothed.p_smoothed,
        });
        Ok(smoothed)
    }
}

/// One RTS step for node k from node k+1 (`later`).
fn smooth_step<const N: usize>(
    index: usize,
    t_s: f64,
    p_post: &SMatrix<f64, N, N>,
    later: &Later<N>,
) -> Result<SmoothedNode<N>, RtsError> {
    if index.checked_add(1) != Some(later.index) {
        return Err(RtsError::OutOfOrder {
            index,
            expected: later.index.wrapping_sub(1),
        });
    }
    if t_s > later.t_s {
        return Err(RtsError::TimeOrder {
            index,
            t_s,
            t_next_s: later.t_s,
        });
    }
    let chol = Cholesky::new(later.p_prior).ok_or(RtsError::NotPositiveDefinite {
        index: later.index,
        t_s: later.t_s,
    })?;
    // C = P⁺Φᵀ(P⁻)⁻¹ ⇔ Cᵀ = (P⁻)⁻¹ Φ P⁺ (P⁺ and P⁻ symmetric).
    let c = chol.solve(&(later.phi_from_prev * p_post)).transpose();
    let dx_smoothed = c * later.e;
    let p_smoothed = symmetrize(p_post + c * (later.p_smoothed - later.p_prior) * c.transpose());
    let diverged = |field, value| RtsError::Diverged {
        index,
        t_s,
        field,
        value,
    };
    if let Some(&v) = dx_smoothed.iter().find(|v| !v.is_finite()) {
        return Err(diverged("state", v));
    }
    if let Some(&v) = p_smoothed.iter().find(|v| !v.is_finite()) {
        return Err(diverged("covariance", v));
    }
    Ok(SmoothedNode {
        t_s,
        dx_smoothed,
        p_smoothed,
        t_next_s: later.t_s,
        e_next: later.e,
    })
}

/// Checks every field of node `index` is finite and both covariances symmetric; returns
/// (P⁻, P⁺) rebuilt from their upper triangles.
pub(super) fn check_node<const N: usize>(
    index: usize,
    node: &RtsNode<N>,
) -> Result<(SMatrix<f64, N, N>, SMatrix<f64, N, N>), RtsError> {
    let t_s = node.t_s;
    let fields: [(&'static str, &[f64]); 5] = [
        ("t_s", core::slice::from_ref(&node.t_s)),
        ("phi_from_prev", node.phi_from_prev.as_slice()),
        ("p_prior", node.p_prior.as_slice()),
        ("dx_injected", node.dx_injected.as_slice()),
        ("p_post", node.p_post.as_slice()),
    ];
    for (field, values) in fields {
        if let Some(&value) = values.iter().find(|v| !v.is_finite()) {
            return Err(RtsError::NonFinite {
                index,
                t_s,
                field,
                value,
            });
        }
    }
    let symmetric = |field, m: &SMatrix<f64, N, N>| {
        if let Err(EstimateError::NotSymmetric {
            row,
            col,
            asymmetry,
            ..
        }) = check_symmetric(field, m)
        {
            return Err(RtsError::NotSymmetric {
                index,
                t_s,
                field,
                row,
                col,
                asymmetry,
            });
        }
        let mut s = *m;
        s.fill_lower_triangle_with_upper_triangle();
        Ok(s)
    };
    Ok((
        symmetric("p_prior", &node.p_prior)?,
        symmetric("p_post", &node.p_post)?,
    ))
}

/// Runs the backward pass over every node of `store`, calling `f(k, smoothed_k)` for
/// k = K … 0 (reverse order). Stops at the first error; a store with no node is Ok.
pub fn smooth<const N: usize, S, F>(store: &mut S, mut f: F) -> Result<(), RtsError>
where
    S: RtsStore<N>,
    F: FnMut(usize, &SmoothedNode<N>),
{
    let mut pass = RtsBackward::new();
    store.for_each_rev(|k, node| {
        f(k, &pass.step(k, node)?);
        Ok(())
    })
}

/// Runs the backward pass over `store` and fills `out` with the smoothed nodes in forward
/// order (`out[k]` is node k). `out` is cleared first, and left empty on error.
#[cfg(feature = "alloc")]
pub fn smooth_into<const N: usize, S: RtsStore<N>>(
    store: &mut S,
    out: &mut Vec<SmoothedNode<N>>,
) -> Result<(), RtsError> {
    out.clear();
    out.reserve(store.len());
    match smooth(store, |_, s| out.push(*s)) {
        Ok(()) => {
            out.reverse();
            Ok(())
        }
        Err(e) => {
            out.clear();
            Err(e)
        }
    }
}

impl<const N: usize> SmoothedNode<N> {
    /// The smoothed correction at `t_s` in [t_k, t_{k+1}] relative to the filter's nominal at
    /// that time: δs_k + (t − t_k)/(t_{k+1} − t_k) · (e_{k+1} − δs_k). At t_k it is δs_k
    /// (relative to the post-update nominal x⁺_k), at t_{k+1} it is e_{k+1} (relative to the
    /// pre-update nominal x⁻_{k+1}); the caller applies it with its own ⊕.
    pub fn correction_at(&self, t_s: f64) -> Result<SVector<f64, N>, RtsError> {
        if !(t_s >= self.t_s && t_s <= self.t_next_s) {
            return Err(RtsError::OutsideSpan {
                t_s,
                first_s: self.t_s,
                last_s: self.t_next_s,
            });
        }
        let span = self.t_next_s - self.t_s;
        if span <= 0.0 {
            return Ok(self.dx_smoothed);
        }
        let w = (t_s - self.t_s) / span;
        Ok(self.dx_smoothed + (self.e_next - self.dx_smoothed) * w)
    }
}

/// The smoothed correction at `t_s` from smoothed nodes in forward order (as filled by
/// [`smooth_into`]): finds the node k with t_k ≤ t < t_{k+1} by bisection and applies
/// [`SmoothedNode::correction_at`]. At a node's own time it is that node's δs_k (relative to
/// its post-update nominal). Error if `t_s` is outside [t_0, t_K] or NaN.
pub fn correction_at<const N: usize>(
    smoothed: &[SmoothedNode<N>],
    t_s: f64,
) -> Result<SVector<f64, N>, RtsError> {
    let after = smoothed.partition_point(|n| n.t_s <= t_s);
    let outside = || RtsError::OutsideSpan {
        t_s,
        first_s: smoothed.first().map_or(f64::NAN, |n| n.t_s),
        last_s: smoothed.last().map_or(f64::NAN, |n| n.t_s),
    };
    let node = after
        .checked_sub(1)
        .and_then(|k| smoothed.get(k))
        .ok_or_else(outside)?;
    node.correction_at(t_s).map_err(|_| outside())
}
