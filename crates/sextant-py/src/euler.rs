//! 3-2-1 Euler angles of a whole batch of quaternions, a block at a time during the filter loop.
//!
//! The per-sample conversion (`Euler321::from_quat`: eq. 2.13, then eq. 2.18 with atan2) costs
//! about as much as the AHRS update itself, nearly all of it in three calls of the platform's
//! `atan2` (each saves and restores the floating-point environment). Here the same formulas
//! run over blocks of samples with an arctangent written as plain arithmetic (range reduction
//! and a series, no branches), so the compiler vectorizes the block loop. Each block is
//! converted as soon as the filter has filled it, while its quaternions are in the L1 cache,
//! straight into the output rows (no whole-batch quaternion columns, no second pass over
//! memory); samples within 0.1°
//! of ±90° pitch, where eq. 2.18 is ill-conditioned, are redone by `Euler321::from_quat` and
//! its gimbal-lock handling. The two agree to a few units in the last place (degrees).

use nalgebra::{Quaternion, UnitQuaternion};
use sextant::attitude::Euler321;

/// Samples converted per block (the block's temporaries stay in L1).
const BLOCK: usize = 256;

/// Above this |pitch| the sample is redone by `Euler321::from_quat` (its near-gimbal-lock
/// branch starts at cos θ = 1e-3, about 89.94°).
const EXACT_ABOVE_PITCH_DEG: f64 = 89.9;

/// tan(π/16) and tan(3π/16): the bounds of the three intervals of t = num/den ∈ [0, 1] that
/// [`atan2`] reduces by k·π/8, k = 0, 1, 2 (thresholds only: their rounding does not matter).
const TAN_PI_16: f64 = 0.198_912_367_379_658;
const TAN_3PI_16: f64 = 0.668_178_637_919_298_9;

/// tan(π/8) = √2 − 1, the centre of the middle interval.
const TAN_PI_8: f64 = 0.414_213_562_373_095_03;

/// Coefficients (−1)ᵏ/(2k + 1), k < 12, of the arctangent series atan u = u · Σ (−1)ᵏ u²ᵏ/(2k + 1)
/// for |u| ≤ tan(π/16): the first omitted term is below u · 0.1990²⁴/25 ≈ 6e-19 · u, under a
/// hundredth of the rounding error.
const SERIES: [f64; 12] = {
    let mut c = [0.0; 12];
    let mut k = 0;
    while k < c.len() {
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        c[k] = sign / (2 * k + 1) as f64;
        k += 1;
    }
    c
};

/// Four-quadrant arctangent of y/x in (−π, π], branch-free (selects only) so that a loop of
/// it vectorizes. Matches the platform's `atan2` to about 2 ulp for finite arguments not both
/// zero (both zero gives ±0 or ±π like `atan2`). With t = min/max of |x|, |y| and c = tan(kπ/8)
/// for the k whose interval holds t, atan t = kπ/8 + atan u, u = (t − c)/(1 + t·c), |u| ≤ tan(π/16).
#[inline(always)]
fn atan2(y: f64, x: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, FRAC_PI_8, PI};
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let (num, den) = if swap { (ax, ay) } else { (ay, ax) };
    let (c, offset) = if num > TAN_3PI_16 * den {
        (1.0, FRAC_PI_4)
    } else if num > TAN_PI_16 * den {
        (TAN_PI_8, FRAC_PI_8)
    } else {
        (0.0, 0.0)
    };
    let (n, d) = (num - c * den, den + c * num);
    let u = if d > 0.0 { n / d } else { 0.0 };
    let z = u * u;
    let p = SERIES.iter().rev().fold(0.0, |p, &c| p * z + c);
    let mut r = u * p + offset;
    r = if swap { FRAC_PI_2 - r } else { r };
    r = if x.is_sign_negative() { PI - r } else { r };
    r.copysign(y)
}

/// Yaw, pitch and roll (degrees) of one block of NED quaternions given as columns, written to
/// the same-length output columns.
#[inline(always)]
fn block(q: [&[f64]; 4], yaw: &mut [f64], pitch: &mut [f64], roll: &mut [f64]) {
    let [w, x, y, z] = q;
    let n = [w, x, y, z]
        .map(<[f64]>::len)
        .into_iter()
        .min()
        .unwrap_or(0);
    let n = n.min(yaw.len()).min(pitch.len()).min(roll.len());
    let (w, x, y, z) = (&w[..n], &x[..n], &y[..n], &z[..n]);
    let (yaw, pitch, roll) = (&mut yaw[..n], &mut pitch[..n], &mut roll[..n]);
    for i in 0..n {
        // C_BN of q_nb (eq. 2.13, in the order of `dcm_from_quat`), the five elements eq. 2.18 uses.
        let (q1, q2, q3, q4) = (x[i], y[i], z[i], w[i]);
        let (q1s, q2s, q3s, q4s) = (q1 * q1, q2 * q2, q3 * q3, q4 * q4);
        let c11 = q4s + q1s - q2s - q3s;
        let c12 = 2.0 * (q1 * q2 + q3 * q4);
        let c13 = 2.0 * (q1 * q3 - q2 * q4);
        let c23 = 2.0 * (q2 * q3 + q1 * q4);
        let c33 = q4s - q1s - q2s + q3s;
        // |C11|, |C12| ≤ 1: the plain root cannot overflow, so no hypot is needed.
        let cos_pitch = (c11 * c11 + c12 * c12).sqrt();
        yaw[i] = atan2(c12, c11).to_degrees();
        pitch[i] = atan2(-c13, cos_pitch).to_degrees();
        roll[i] = atan2(c23, c33).to_degrees();
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn block_avx2(q: [&[f64]; 4], yaw: &mut [f64], pitch: &mut [f64], roll: &mut [f64]) {
    block(q, yaw, pitch, roll)
}

/// The 3-2-1 angles of a batch's NED quaternions q_nb as rows (yaw, pitch, roll), degrees:
/// eq. 2.18 of the DCM of eq. 2.13, with `Euler321::from_quat` near gimbal lock. The filter
/// loop pushes each quaternion; every [`BLOCK`] of them is converted at once.
pub struct EulerRows {
    /// The block being filled, as columns w, x, y, z.
    q: [[f64; BLOCK]; 4],
    len: usize,
    rows: Vec<f64>,
    avx2: bool,
}

impl EulerRows {
    pub fn with_capacity(n: usize) -> Self {
        EulerRows {
            q: [[0.0; BLOCK]; 4],
            len: 0,
            rows: Vec::with_capacity(3 * n),
            #[cfg(target_arch = "x86_64")]
            avx2: std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(not(target_arch = "x86_64"))]
            avx2: false,
        }
    }

    pub fn push(&mut self, q_nb: &UnitQuaternion<f64>) {
        let q = q_nb.quaternion();
        for (column, v) in self.q.iter_mut().zip([q.w, q.i, q.j, q.k]) {
            column[self.len] = v;
        }
        self.len += 1;
        if self.len == BLOCK {
            self.flush();
        }
    }

    /// The rows of every quaternion pushed, flat row-major (N, 3).
    pub fn finish(mut self) -> Vec<f64> {
        self.flush();
        self.rows
    }

    /// Converts the block filled so far and appends its rows.
    fn flush(&mut self) {
        let len = std::mem::take(&mut self.len);
        let (mut yaw, mut pitch, mut roll) = ([0.0; BLOCK], [0.0; BLOCK], [0.0; BLOCK]);
        let q = self.q.each_ref().map(|c| &c[..len]);
        let (y, p, r) = (&mut yaw[..len], &mut pitch[..len], &mut roll[..len]);
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: the CPU has AVX2 (checked in `with_capacity`).
            unsafe { block_avx2(q, y, p, r) }
        } else {
            block(q, y, p, r)
        }
        #[cfg(not(target_arch = "x86_64"))]
        block(q, y, p, r);
        for i in 0..len {
            if pitch[i].abs() > EXACT_ABOVE_PITCH_DEG {
                let [w, x, y, z] = q.map(|c| c[i]);
                let e = Euler321::from_quat(&UnitQuaternion::new_unchecked(Quaternion::new(
                    w, x, y, z,
                )));
                self.rows.extend_from_slice(&e.to_deg());
            } else {
                self.rows.extend_from_slice(&[yaw[i], pitch[i], roll[i]]);
            }
        }
    }
}
