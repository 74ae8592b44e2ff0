//! Confidence intervals of Allan-family deviations from equivalent degrees of freedom.
//!
//! EDF: the simple approximate formulas of NIST SP 1065 (Riley 2008), Table 5 (after Howe,
//! Allan & Barnes 1981), per power-law noise type. They are derived for the overlapping Allan
//! variance; for the modified Allan and Hadamard deviations they are used here as an
//! approximation (the same choice as allantools' `edf_simple`). The interval is the χ² one:
//! `σ·√(edf/χ²_{(1+c)/2}) ≤ σ_true ≤ σ·√(edf/χ²_{(1−c)/2})`.

use super::DeviationKind;
use crate::math::{abs, ceil, exp, floor, ln, powi, sqrt};
/// The χ² quantile used for the confidence intervals (see [`crate::stats`]).
pub use crate::stats::chi_square_quantile as chi_squared_quantile;

/// Power-law noise type of the rate (frequency) data, `S(f) ∝ f^α` (NIST SP 1065 §5.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoiseExponent {
    /// α = +2: white phase noise (for gyros: angle quantization).
    WhitePhase,
    /// α = +1: flicker phase noise.
    FlickerPhase,
    /// α = 0: white rate noise (angle / velocity random walk).
    WhiteRate,
    /// α = −1: flicker rate noise (bias instability).
    FlickerRate,
    /// α = −2: random-walk rate noise (rate random walk); also used for steeper slopes.
    RandomWalkRate,
}

impl NoiseExponent {
    /// The exponent α.
    pub fn alpha(self) -> i32 {
        match self {
            NoiseExponent::WhitePhase => 2,
            NoiseExponent::FlickerPhase => 1,
            NoiseExponent::WhiteRate => 0,
            NoiseExponent::FlickerRate => -1,
            NoiseExponent::RandomWalkRate => -2,
        }
    }

    /// The noise type whose theoretical log-log slope for `kind` is nearest to `slope`
    /// (ties go to the whiter type, so slope −1 of the Allan deviation is white phase).
    pub fn from_slope(kind: DeviationKind, slope: f64) -> Self {
        let all = [
            NoiseExponent::WhitePhase,
            NoiseExponent::FlickerPhase,
            NoiseExponent::WhiteRate,
            NoiseExponent::FlickerRate,
            NoiseExponent::RandomWalkRate,
        ];
        let mut best = NoiseExponent::WhiteRate;
        let mut best_err = f64::INFINITY;
        for n in all {
            let err = abs(kind.slope_of(n.alpha()) - slope);
            if err < best_err - 1e-12 {
                best = n;
                best_err = err;
            }
        }
        best
    }
}

/// Equivalent degrees of freedom of the overlapping Allan variance at averaging factor `m` for
/// `n_phase` phase points (`N + 1` for `N` rate samples), NIST SP 1065 Table 5. A formula
/// outside its domain (non-finite or non-positive result, e.g. too few points) gives 1.
pub fn edf_simple(n_phase: usize, m: usize, noise: NoiseExponent) -> f64 {
    let n = n_phase as f64;
    let m = m as f64;
    let edf = match noise {
        NoiseExponent::WhitePhase => (n + 1.0) * (n - 2.0 * m) / (2.0 * (n - m)),
        NoiseExponent::FlickerPhase => {
            let a = (n - 1.0) / (2.0 * m);
            let b = (2.0 * m + 1.0) * (n - 1.0) / 4.0;
            exp(sqrt(ln(a) * ln(b)))
        }
        NoiseExponent::WhiteRate => {
            (3.0 * (n - 1.0) / (2.0 * m) - 2.0 * (n - 2.0) / n)
                * (4.0 * m * m / (4.0 * m * m + 5.0))
        }
        NoiseExponent::FlickerRate => {
            if m < 1.5 {
                2.0 * (n - 2.0) / (2.3 * n - 4.9)
            } else {
                5.0 * n * n / (4.0 * m * (n + 3.0 * m))
            }
        }
        NoiseExponent::RandomWalkRate => {
            (n - 2.0) / (m * (n - 3.0) * (n - 3.0))
                * ((n - 1.0) * (n - 1.0) - 3.0 * m * (n - 1.0) + 4.0 * m * m)
        }
    };
    if edf.is_finite() && edf > 0.0 {
        edf
    } else {
        1.0
    }
}

/// `(lo, hi)` of the two-sided interval of confidence `c` for a deviation `dev` with `edf`.
pub(super) fn interval(dev: f64, edf: f64, c: f64) -> (f64, f64) {
    let upper_q = chi_squared_quantile(0.5 * (1.0 + c), edf);
    let lower_q = chi_squared_quantile(0.5 * (1.0 - c), edf);
    match (upper_q, lower_q) {
        (Some(u), Some(l)) if u > 0.0 && l > 0.0 => (dev * sqrt(edf / u), dev * sqrt(edf / l)),
        _ => (f64::NAN, f64::NAN),
    }
}

/// Equivalent degrees of freedom of the overlapping Allan variance at averaging factor `m` for
/// `n_phase` phase points, by the algorithm of Greenhall & Riley, "Uncertainty of stability
/// variances based on finite differences" (PTTI 2003; the variance of a filtered phase
/// difference of order d = 2, filter factor F = m, stride S = m): the basic sum of the
/// generalized autocovariance `s_z` (their eqs. 7–10) where it has at most 100 terms, their
/// Table 2 / Table 3 asymptotes beyond. White phase noise with fewer than three
/// non-overlapping spans (outside the paper's closed form) and parameters outside the
/// algorithm's domain fall back to [`edf_simple`].
pub fn edf_greenhall(n_phase: usize, m: usize, noise: NoiseExponent) -> f64 {
    const D: f64 = 2.0;
    const J_MAX: f64 = 100.0;
    let alpha = noise.alpha();
    let (mf, n) = (m as f64, n_phase as f64);
    let stride = mf;
    // Filter length L = m/F + m·d = 1 + 2m; M = 1 + ⌊S(N − L)/m⌋ summands.
    let big_m = 1.0 + floor(stride * (n - 1.0 - D * mf) / mf);
    if m == 0 || big_m < 2.0 {
        return edf_simple(n_phase, m, noise);
    }
    let j = big_m.min((D + 1.0) * stride);
    let r = big_m / stride;
    let inv = match alpha {
        a if a <= 0 => {
            if j <= J_MAX {
                let f = if mf * (D + 1.0) <= J_MAX {
                    Filter::Factor(mf)
                } else {
                    Filter::Infinite
                };
                basic_sum(j, big_m, stride, f, alpha) / (sq(s_z(0.0, f, alpha)) * big_m)
            } else if r > D + 1.0 {
                let (a0, a1) = table2(alpha);
                (a0 - a1 / r) / r
            } else {
                basic_sum(J_MAX, J_MAX, J_MAX / r, Filter::Infinite, alpha)
                    / (sq(s_z(0.0, Filter::Infinite, alpha)) * J_MAX)
            }
        }
        1 => {
            // Table 3 for d = 2: b0 + b1·ln m.
            let b = 15.23 + 12.0 * ln(mf);
            if j <= J_MAX {
                let f = Filter::Factor(mf);
                basic_sum(j, big_m, stride, f, 1) / (sq(s_z(0.0, f, 1)) * big_m)
            } else if r > D + 1.0 {
                let (a0, a1) = table2(1);
                (a0 - a1 / r) / (sq(b) * r)
            } else {
                let mp = J_MAX / r;
                basic_sum(J_MAX, J_MAX, mp, Filter::Factor(mp), 1) / (sq(b) * J_MAX)
            }
        }
        _ => {
            if ceil(r) <= D {
                return edf_simple(n_phase, m, noise);
            }
            // a0 = C(4d, 2d)/C(2d, d)² = 70/36, a1 = d/2.
            (70.0 / 36.0 - 1.0 / r) / big_m
        }
    };
    let edf = 1.0 / inv;
    if edf.is_finite() && edf > 0.0 {
        edf
    } else {
        edf_simple(n_phase, m, noise)
    }
}

/// The filter factor of Greenhall & Riley's `s_x`: a finite F, or F → ∞.
#[derive(Clone, Copy)]
enum Filter {
    Factor(f64),
    Infinite,
}

fn sq(x: f64) -> f64 {
    x * x
}

/// Table 2 of Greenhall & Riley, column d = 2: (a0, a1) by α.
fn table2(alpha: i32) -> (f64, f64) {
    match alpha {
        2 => (35.0 / 18.0, 1.0),
        1 => (790.0, 410.0),
        0 => (2.0 / 3.0, 1.0 / 3.0),
        -1 => (0.852, 0.375),
        _ => (1.079, 0.368),
    }
}

/// `s_z(0)² + (1 − J/M) s_z(J/S)² + 2 Σ_{j=1}^{J−1} (1 − j/M) s_z(j/S)²`.
fn basic_sum(j: f64, big_m: f64, stride: f64, f: Filter, alpha: i32) -> f64 {
    let mut sum = sq(s_z(0.0, f, alpha)) + (1.0 - j / big_m) * sq(s_z(j / stride, f, alpha));
    let mut k = 1.0;
    while k < floor(j) {
        sum += 2.0 * (1.0 - k / big_m) * sq(s_z(k / stride, f, alpha));
        k += 1.0;
    }
    sum
}

/// The second difference (d = 2) of `s_x`: `6 s_x(t) − 4 s_x(t∓1) + s_x(t∓2)`.
fn s_z(t: f64, f: Filter, alpha: i32) -> f64 {
    6.0 * s_x(t, f, alpha) - 4.0 * (s_x(t - 1.0, f, alpha) + s_x(t + 1.0, f, alpha))
        + s_x(t - 2.0, f, alpha)
        + s_x(t + 2.0, f, alpha)
}

fn s_x(t: f64, f: Filter, alpha: i32) -> f64 {
    match f {
        Filter::Infinite => s_w(t, alpha + 2),
        Filter::Factor(f) => {
            sq(f) * (2.0 * s_w(t, alpha) - s_w(t - 1.0 / f, alpha) - s_w(t + 1.0 / f, alpha))
        }
    }
}

/// Greenhall & Riley eq. 7: the generalized autocovariance of the power-law noise α.
fn s_w(t: f64, alpha: i32) -> f64 {
    let a = abs(t);
    let log_term = |p: i32| if a == 0.0 { 0.0 } else { powi(t, p) * ln(a) };
    match alpha {
        2 => -a,
        1 => log_term(2),
        0 => a * a * a,
        -1 => log_term(4),
        -2 => powi(a, 5),
        -3 => log_term(6),
        _ => powi(a, 7),
    }
}
