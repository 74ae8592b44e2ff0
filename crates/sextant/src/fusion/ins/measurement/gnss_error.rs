//! Time-correlated GNSS position error: three first-order Gauss–Markov states (NED, m) that
//! the position fix carries on top of its white noise: coloured measurement noise by state
//! augmentation (Gelb 1974, *Applied Optimal Estimation*; Bryson & Henrikson 1968 give the
//! alternative of measurement differencing). A receiver's position error is dominated by
//! slowly varying terms (ionosphere, troposphere, orbit, multipath; primer Table 3.3); treated
//! as white, successive fixes are averaged as if independent and the filter's position σ falls
//! far below its actual error.
//!
//! Model, per NED axis `i`, with `τ` = `gnss_error_corr_time_s` and `f` = `gnss_error_share`:
//!
//! * dynamics `ḃ = −b/τ + w`, `E[w²] = 2 f σ_i² / τ` (stationary variance `f σ_i²`, σ_i the
//!   latest fix's reported 1-σ): `F_bb = −1/τ`, the transition `Φ_bb ≈ e^{−T/τ}`;
//! * the fix `z = r_ant + b + ν`, `E[ν²] = (1 − f) σ_i²`: `H_b = I`, the innovation
//!   `y = z − r̂_ant − b̂`;
//! * the estimate `b̂` decays between fixes with the same `Φ_bb` (so the error `b − b̂`
//!   follows the linear model in the feedback form);
//! * at alignment the position comes from a fix, so `δr = −(b + ν)`: `P_bb = f P_rr` and
//!   `P_rb = −f P_rr` per axis.

use super::super::gating::Linearized;
use super::super::params::{StateLayout, POS};
use super::gnss::GnssMeasurement;
use nalgebra::{SMatrix, SVector, Vector3};

/// The correlated part of the GNSS position error and its estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GnssErrorModel {
    /// First index of the block (none: white GNSS errors).
    index: Option<usize>,
    /// Correlation time τ, s.
    corr_time_s: f64,
    /// Share `f` of the reported variance that is correlated.
    share: f64,
    /// Estimated correlated error `b̂`, NED, m.
    estimate_ned_m: Vector3<f64>,
}

impl GnssErrorModel {
    /// The model of `layout` (τ and `f` from the parameters, checked by the caller).
    pub(crate) fn new(layout: &StateLayout, corr_time_s: f64, share: f64) -> Self {
        Self {
            index: layout.gnss_error,
            corr_time_s,
            share,
            estimate_ned_m: Vector3::zeros(),
        }
    }

    /// At alignment: `b̂ = 0`, `P_bb = f P_rr`, `P_rb = −f P_rr` (the position was a fix).
    pub(crate) fn start<const N: usize>(&mut self, p: &mut SMatrix<f64, N, N>) {
        self.estimate_ned_m = Vector3::zeros();
        if let Some(k) = self.index {
            for i in 0..3 {
                let v = self.share * p[(POS + i, POS + i)];
                p[(k + i, k + i)] = v;
                p[(k + i, POS + i)] = -v;
                p[(POS + i, k + i)] = -v;
            }
        }
    }

    /// `F_bb = −1/τ` on the diagonal of the system matrix.
    pub(crate) fn dynamics<const N: usize>(&self, f: &mut SMatrix<f64, N, N>) {
        if let Some(k) = self.index {
            for i in 0..3 {
                f[(k + i, k + i)] = -1.0 / self.corr_time_s;
            }
        }
    }

    /// `b̂ ← Φ_bb b̂` over an interval whose transition is `phi`.
    pub(crate) fn decay<const N: usize>(&mut self, phi: &SMatrix<f64, N, N>) {
        if let Some(k) = self.index {
            self.estimate_ned_m *= phi[(k, k)];
        }
    }

    /// `b̂ += δb` from an injected correction.
    pub(crate) fn inject<const N: usize>(&mut self, dx: &SVector<f64, N>) {
        if let Some(k) = self.index {
            self.estimate_ned_m += dx.fixed_rows::<3>(k);
        }
    }

    /// A position fix's rows with the correlated part: `H_b = I`, `y −= b̂`, `R = (1 − f) σ²`;
    /// and the block's driving noise `2 f σ² / τ` in `q_diag` from this fix's σ.
    pub(crate) fn position<const N: usize>(
        &self,
        mut lin: Linearized<N, 3>,
        m: &GnssMeasurement,
        q_diag: &mut SVector<f64, N>,
    ) -> Linearized<N, 3> {
        let Some(k) = self.index else {
            return lin;
        };
        lin.y -= self.estimate_ned_m;
        for i in 0..3 {
            lin.h[i][k + i] = 1.0;
            let var = m.sigma_ned_m[i] * m.sigma_ned_m[i];
            lin.r[i] = (1.0 - self.share) * var;
            q_diag[k + i] = 2.0 * self.share * var / self.corr_time_s;
        }
        lin
    }
}
