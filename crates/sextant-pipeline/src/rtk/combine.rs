//! Combining a forward and a backward pass epoch by epoch (PPK "combined" mode, as RTKLIB's
//! `soltype=combined`): the two solutions are averaged with inverse-covariance weights
//! (x = (P_f⁻¹ + P_b⁻¹)⁻¹·(P_f⁻¹·x_f + P_b⁻¹·x_b)), and a fix is validated across the
//! directions: the result is fixed only if the fixed solution(s) agree with the other
//! direction's within its covariance (χ² test of the difference with 3 degrees of freedom at
//! 99.9 %, 16.27); otherwise it is float.

use nalgebra::{Matrix3, Vector3};
use sextant::earth::Ecef;
use sextant::gnss::rtk::RtkSolution;

use super::{RtkEpoch, Solution};

/// χ²(3) at 99.9 %.
const CHI2_3DOF_999: f64 = 16.27;

/// Whether two solutions agree: dᵀ·(P₁ + P₂)⁻¹·d below the χ² threshold.
fn agree(a: &RtkSolution, b: &RtkSolution) -> bool {
    let d: Vector3<f64> = a.position.vector() - b.position.vector();
    (a.covariance_ecef_m2 + b.covariance_ecef_m2)
        .try_inverse()
        .is_some_and(|inv| (d.transpose() * inv * d)[(0, 0)] < CHI2_3DOF_999)
}

/// The inverse-covariance weighted mean of two solutions (the first's bookkeeping kept, the
/// larger ratio).
fn weighted(a: &RtkSolution, b: &RtkSolution) -> RtkSolution {
    let inverse = |m: &Matrix3<f64>| m.try_inverse();
    let mut out = a.clone();
    if let (Some(ia), Some(ib)) = (
        inverse(&a.covariance_ecef_m2),
        inverse(&b.covariance_ecef_m2),
    ) {
        if let Some(cov) = (ia + ib).try_inverse() {
            let x = cov * (ia * a.position.vector() + ib * b.position.vector());
            out.position = Ecef::new(x[0], x[1], x[2]);
            out.covariance_ecef_m2 = cov;
        }
    }
    out.ratio = a.ratio.max(b.ratio);
    out.n_sat = a.n_sat.max(b.n_sat);
    out
}

/// The combined epoch of a forward epoch `f` and the backward epoch `b` at the same time.
pub fn combine(f: RtkEpoch, b: RtkEpoch) -> RtkEpoch {
    let solution = match (&f.solution, &b.solution) {
        (Solution::Fixed(x), Solution::Fixed(y)) => match agree(x, y) {
            true => Solution::Fixed(weighted(x, y)),
            false => Solution::Float(weighted(x, y)),
        },
        (Solution::Fixed(x), Solution::Float(y)) | (Solution::Float(y), Solution::Fixed(x)) => {
            match agree(x, y) {
                true => Solution::Fixed(x.clone()),
                false => Solution::Float(weighted(x, y)),
            }
        }
        (Solution::Float(x), Solution::Float(y)) => Solution::Float(weighted(x, y)),
        (Solution::Fixed(_) | Solution::Float(_), _) => f.solution.clone(),
        (_, Solution::Fixed(_) | Solution::Float(_)) => b.solution.clone(),
        _ => f.solution.clone(),
    };
    RtkEpoch { solution, ..f }
}
