//! 3-2-1 Euler angles of a whole batch of quaternions, in a second pass after the filter.
//!
//! The per-sample conversion (`Euler321::from_quat`: eq. 2.13, then eq. 2.18 with atan2) costs
//! about as much as the AHRS update itself, nearly all of it in three calls of the platform's
//! `atan2` (each saves and restores the floating-point environment). Here the same formulas
//! run over blocks of samples with an arctangent written as plain arithmetic (range reduction
//! and a series, no branches), so the compiler vectorizes the block loop; samples within 0.1°
//! of ±90° pitch, where eq. 2.18 is ill-conditioned, are redone by `Euler321::from_quat` and
//! its gimbal-lock handling. The two agree to a few units in the last place (degrees).

use nalgebra::{Quaternion, UnitQuaternion};
use sextant::attitude::Euler321;

/// Samples converted per block (the block's temporaries stay in L1).
const BLOCK: usize = 256;

/// Above this |pitch| the sample is redone by `Euler321::from_quat` (its near-gimbal-lock
/// branch starts at cos θ = 1e-3, about 89.94°).
const EXACT_ABOVE_PITCH_DEG: f64 = 89.9;

/// tan(π/8): above it the reduced argument t becomes (t − 1)/(t + 1) (atan t = π/4 + atan u).
const TAN_PI_8: f64 = 0.414_213_562_373_095_03;

/// Coefficients (−1)ᵏ/(2k + 1), k < 21, of the arctangent series atan u = u · Σ (−1)ᵏ u²ᵏ/(2k + 1)
/// for |u| ≤ tan(π/8): the first omitted term is below u · 0.1716²¹/43 ≈ 2e-18 · u, under a
/// tenth of the rounding error.
const SERIES: [f64; 21] = {
    let mut c = [0.0; 21];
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
/// zero (both zero gives ±0 or ±π like `atan2`).
#[inline(always)]
fn atan2(y: f64, x: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let (num, den) = if swap { (ax, ay) } else { (ay, ax) };
    // t = num/den in [0, 1]; above tan(π/8) use u = (num − den)/(num + den) instead.
    let reduce = num > TAN_PI_8 * den;
    let (n, d) = if reduce {
        (num - den, num + den)
    } else {
        (num, den)
    };
    let u = if d > 0.0 { n / d } else { 0.0 };
    let z = u * u;
    let p = SERIES.iter().rev().fold(0.0, |p, &c| p * z + c);
    let mut r = u * p + if reduce { FRAC_PI_4 } else { 0.0 };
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

/// Quaternions q_nb (NED) of a batch as four columns w, x, y, z, filled by the filter loop.
#[derive(Default)]
pub struct QuatColumns {
    w: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
}

impl QuatColumns {
    pub fn with_capacity(n: usize) -> Self {
        QuatColumns {
            w: Vec::with_capacity(n),
            x: Vec::with_capacity(n),
            y: Vec::with_capacity(n),
            z: Vec::with_capacity(n),
        }
    }

    pub fn push(&mut self, q_nb: &UnitQuaternion<f64>) {
        let q = q_nb.quaternion();
        self.w.push(q.w);
        self.x.push(q.i);
        self.y.push(q.j);
        self.z.push(q.k);
    }

    /// The 3-2-1 angles of every quaternion as rows (yaw, pitch, roll), degrees: eq. 2.18 of
    /// the DCM of eq. 2.13, with `Euler321::from_quat` near gimbal lock.
    pub fn ypr_deg(&self) -> Vec<f64> {
        let n = self.w.len();
        let mut out = vec![0.0; 3 * n];
        let (mut yaw, mut pitch, mut roll) = ([0.0; BLOCK], [0.0; BLOCK], [0.0; BLOCK]);
        #[cfg(target_arch = "x86_64")]
        let avx2 = std::arch::is_x86_feature_detected!("avx2");
        let mut start = 0;
        while start < n {
            let end = (start + BLOCK).min(n);
            let len = end - start;
            let q = [&self.w, &self.x, &self.y, &self.z].map(|c| &c[start..end]);
            let (y, p, r) = (&mut yaw[..len], &mut pitch[..len], &mut roll[..len]);
            #[cfg(target_arch = "x86_64")]
            if avx2 {
                // SAFETY: the CPU has AVX2 (checked above).
                unsafe { block_avx2(q, y, p, r) }
            } else {
                block(q, y, p, r)
            }
            #[cfg(not(target_arch = "x86_64"))]
            block(q, y, p, r);
            for (i, row) in out[3 * start..3 * end].chunks_exact_mut(3).enumerate() {
                if pitch[i].abs() > EXACT_ABOVE_PITCH_DEG {
                    let k = start + i;
                    let q = Quaternion::new(self.w[k], self.x[k], self.y[k], self.z[k]);
                    let e = Euler321::from_quat(&UnitQuaternion::new_unchecked(q));
                    row.copy_from_slice(&e.to_deg());
                } else {
                    row.copy_from_slice(&[yaw[i], pitch[i], roll[i]]);
                }
            }
            start = end;
        }
        out
    }
}
