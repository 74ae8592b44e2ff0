//! The error-state process model: the continuous-time `F` of the navigation errors (NED,
//! true − estimate convention; Shin 2001, UCGE 20156, ch. 3; Groves 2013, section 14.2),
//! accumulated over a covariance interval and discretized as `Φ ≈ I + FT + ½(FT)²`, with the
//! noise from the datasheet parameters (primer sections 2.8.2 and 3.1).
//!
//! Error states (see [`super::params::StateLayout`]): δr (NED, m), δv (NED, m/s), ψ (NED
//! rotation, `C_nb,true = (I + [ψ×]) C_nb,est`), δb_g, δb_a (body), δs_g, δs_a (scale
//! factors), δl (lever arm, body), δm (mounting).
//!
//! With `ω = ω_ib^b`, `f = f^b`, `C = C_nb`, `f^n = C f`, `ω_in = ω_ie + ω_en`:
//! * `δṙ = δv` plus the curvature terms of the geodetic position rate (eq. 2.27);
//! * `δv̇ = −[f^n×] ψ − [(2ω_ie + ω_en)×] δv + [v×](2 δω_ie + δω_en) + δg − C δb_a − C diag(f) δs_a`;
//! * `ψ̇ = −[ω_in×] ψ − δω_in − C δb_g − C diag(ω) δs_g`;
//! * biases and scale factors: first-order Gauss–Markov `−x/τ`; lever arm, mounting: constant;
//!   aiding states: random walks.
//!
//! `C`, `C diag(f)`, `C diag(ω)` and `f^n` are averaged over the interval sample by sample
//! (cheap sums); the rest is evaluated at the interval's end.

use super::params::{SiParams, StateLayout, ATT, BA, BG, POS, VEL};
use crate::earth::wgs84::OMEGA_IE_RAD_S;
use crate::earth::{Lla, LocalEarth, Ned};
use crate::math::sqrt;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// `[v×]`: the cross-product matrix.
#[inline]
pub(crate) fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Sums over the samples of one covariance interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct IntervalSums {
    pub dt_s: f64,
    /// Σ C Δv (nav-frame velocity increments from specific force).
    pub dv_n: Vector3<f64>,
    /// Σ C dt.
    pub c_dt: Matrix3<f64>,
    /// Σ C diag(Δv) (only with scale factors).
    pub c_diag_dv: Matrix3<f64>,
    /// Σ C diag(Δθ) (only with scale factors).
    pub c_diag_dth: Matrix3<f64>,
}

impl IntervalSums {
    pub fn zero() -> Self {
        Self {
            dt_s: 0.0,
            dv_n: Vector3::zeros(),
            c_dt: Matrix3::zeros(),
            c_diag_dv: Matrix3::zeros(),
            c_diag_dth: Matrix3::zeros(),
        }
    }

    /// Adds one sample: `c_nb` at the sample, compensated body increments.
    #[inline]
    pub fn add(
        &mut self,
        c_nb: &Matrix3<f64>,
        dth_b: &Vector3<f64>,
        dv_b: &Vector3<f64>,
        dt_s: f64,
        scale_factors: bool,
    ) {
        self.dt_s += dt_s;
        self.dv_n += c_nb * dv_b;
        self.c_dt += c_nb * dt_s;
        if scale_factors {
            for j in 0..3 {
                for i in 0..3 {
                    self.c_diag_dv[(i, j)] += c_nb[(i, j)] * dv_b[j];
                    self.c_diag_dth[(i, j)] += c_nb[(i, j)] * dth_b[j];
                }
            }
        }
    }
}

/// Writes a 3×3 block into `m` at (r, c).
#[inline]
fn put<const N: usize>(m: &mut SMatrix<f64, N, N>, r: usize, c: usize, b: &Matrix3<f64>) {
    m.fixed_view_mut::<3, 3>(r, c).copy_from(b);
}

/// The continuous-time error dynamics `F` with the interval averages of `sums` and the
/// navigation state (`lla`, `v`) at the interval's end.
pub(crate) fn system_matrix<const N: usize>(
    layout: &StateLayout,
    params_tau: (f64, f64, f64),
    lla: &Lla,
    v: &Vector3<f64>,
    sums: &IntervalSums,
) -> SMatrix<f64, N, N> {
    let mut f = SMatrix::<f64, N, N>::zeros();
    let t = sums.dt_s;
    let inv_t = if t > 0.0 { 1.0 / t } else { 0.0 };
    let c = sums.c_dt * inv_t;
    let f_n = sums.dv_n * inv_t;
    let h = lla.alt_m();
    let earth = LocalEarth::at(lla);
    let rm = earth.meridian_plus_h_m;
    let rn = earth.transverse_plus_h_m;
    let (sl, cl) = (earth.sin_lat, earth.cos_lat);
    let tl = sl / cl;
    let w_ie = earth.earth_rate_ned().0;
    let w_en = earth.transport_rate_ned(&Ned(*v)).0;
    let w_in = w_ie + w_en;
    let (vn, ve, vd) = (v.x, v.y, v.z);

    // δω_en / δv and δω_en / δr, δω_ie / δr.
    let den_dv = Matrix3::new(0.0, 1.0 / rn, 0.0, -1.0 / rm, 0.0, 0.0, 0.0, -tl / rn, 0.0);
    let den_dr = Matrix3::new(
        0.0,
        0.0,
        ve / (rn * rn),
        0.0,
        0.0,
        -vn / (rm * rm),
        -ve / (cl * cl * rn * rm),
        0.0,
        -ve * tl / (rn * rn),
    );
    let die_dr = Matrix3::new(
        -OMEGA_IE_RAD_S * sl / rm,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        -OMEGA_IE_RAD_S * cl / rm,
        0.0,
        0.0,
    );

    // Position rows.
    let frr = Matrix3::new(
        -vd / rm,
        0.0,
        vn / rm,
        ve * tl / rm,
        -(vd / rn + vn * tl / rm),
        ve / rn,
        0.0,
        0.0,
        0.0,
    );
    put(&mut f, POS, POS, &frr);
    put(&mut f, POS, VEL, &Matrix3::identity());

    // Velocity rows.
    let vx = skew(v);
    let g = earth.gravity_m_s2;
    let r_geo = sqrt((rm - h) * (rn - h)) + h;
    let mut fvr = vx * (2.0 * die_dr + den_dr);
    fvr[(2, 2)] += 2.0 * g / r_geo;
    put(&mut f, VEL, POS, &fvr);
    put(
        &mut f,
        VEL,
        VEL,
        &(-skew(&(2.0 * w_ie + w_en)) + vx * den_dv),
    );
    put(&mut f, VEL, ATT, &(-skew(&f_n)));
    put(&mut f, VEL, BA, &(-c));

    // Attitude rows.
    put(&mut f, ATT, POS, &(-(die_dr + den_dr)));
    put(&mut f, ATT, VEL, &(-den_dv));
    put(&mut f, ATT, ATT, &(-skew(&w_in)));
    put(&mut f, ATT, BG, &(-c));

    // Sensor errors.
    let (tau_g, tau_a, tau_s) = params_tau;
    for i in 0..3 {
        f[(BG + i, BG + i)] = -1.0 / tau_g;
        f[(BA + i, BA + i)] = -1.0 / tau_a;
    }
    if let (Some(sg), Some(sa)) = (layout.gyro_scale, layout.accel_scale) {
        put(&mut f, ATT, sg, &(-sums.c_diag_dth * inv_t));
        put(&mut f, VEL, sa, &(-sums.c_diag_dv * inv_t));
        for i in 0..3 {
            f[(sg + i, sg + i)] = -1.0 / tau_s;
            f[(sa + i, sa + i)] = -1.0 / tau_s;
        }
    }
    f
}

/// Diagonal of the continuous process-noise spectral density `Q_c` (per unit time).
pub(crate) fn process_noise_diag<const N: usize>(
    layout: &StateLayout,
    si: &SiParams,
    params_tau: (f64, f64, f64),
) -> SVector<f64, N> {
    let mut q = SVector::<f64, N>::zeros();
    let (tau_g, tau_a, tau_s) = params_tau;
    let vrw2 = si.vrw_m_s_per_sqrt_s * si.vrw_m_s_per_sqrt_s;
    let arw2 = si.arw_rad_per_sqrt_s * si.arw_rad_per_sqrt_s;
    for i in 0..3 {
        q[VEL + i] = vrw2;
        q[ATT + i] = arw2;
        q[BG + i] = 2.0 * si.gyro_bias_sigma_rad_s * si.gyro_bias_sigma_rad_s / tau_g;
        q[BA + i] = 2.0 * si.accel_bias_sigma_m_s2 * si.accel_bias_sigma_m_s2 / tau_a;
    }
    if let (Some(sg), Some(sa)) = (layout.gyro_scale, layout.accel_scale) {
        for i in 0..3 {
            q[sg + i] = 2.0 * si.gyro_sf_sigma * si.gyro_sf_sigma / tau_s;
            q[sa + i] = 2.0 * si.accel_sf_sigma * si.accel_sf_sigma / tau_s;
        }
    }
    if let Some(k) = layout.aiding {
        q.as_mut_slice()[k..k + si.aiding.q.len()].copy_from_slice(&si.aiding.q);
    }
    q
}

/// Rows of the navigation errors δr, δv, ψ. They are the only rows of `F`, and so of `Φ`,
/// with off-diagonal entries: every other state (biases and scale factors, first-order
/// Gauss–Markov; lever arm and mounting, constant) has a diagonal row.
const NAV_ROWS: usize = 9;

/// `A B` for an `A` shaped like `F` or `Φ` (rows from [`NAV_ROWS`] on diagonal): the
/// navigation rows as dense 9-row column sums, the rest as a diagonal scaling. No branch on
/// the data, so the work is the same for every interval.
fn mul_nav_structured<const N: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, N>,
) -> SMatrix<f64, N, N> {
    debug_assert!((NAV_ROWS..N).all(|i| (0..N).all(|k| k == i || a[(i, k)] == 0.0)));
    let mut out = SMatrix::<f64, N, N>::zeros();
    // Column-major: entry (i, k) of an N×N matrix is element k·N + i of its slice.
    let a_s = a.as_slice();
    for (out_col, b_col) in out
        .as_mut_slice()
        .chunks_exact_mut(N)
        .zip(b.as_slice().chunks_exact(N))
    {
        let mut nav = [0.0; NAV_ROWS];
        for (a_col, &b_kj) in a_s.chunks_exact(N).zip(b_col) {
            for (acc, &a_ik) in nav.iter_mut().zip(&a_col[..NAV_ROWS]) {
                *acc += a_ik * b_kj;
            }
        }
        out_col[..NAV_ROWS].copy_from_slice(&nav);
        for i in NAV_ROWS..N {
            out_col[i] = a_s[i * N + i] * b_col[i];
        }
    }
    out
}

/// `A²` for an `A` shaped like `F` ([`mul_nav_structured`] with both factors structured):
/// column `j` of `A` has entries only in the navigation rows and on the diagonal, so each
/// output column is a sum over those rows alone, and the rows from [`NAV_ROWS`] on keep
/// only the diagonal `A_jj²`. The terms skipped are exact zeros; the others are summed in
/// the same order as in the general product, so the result is the same to the bit.
fn square_nav_structured<const N: usize>(a: &SMatrix<f64, N, N>) -> SMatrix<f64, N, N> {
    let mut out = SMatrix::<f64, N, N>::zeros();
    let a_s = a.as_slice();
    for (j, (out_col, a_col_j)) in out
        .as_mut_slice()
        .chunks_exact_mut(N)
        .zip(a_s.chunks_exact(N))
        .enumerate()
    {
        let mut nav = [0.0; NAV_ROWS];
        for (a_col, &a_kj) in a_s.chunks_exact(N).zip(&a_col_j[..NAV_ROWS]) {
            for (acc, &a_ik) in nav.iter_mut().zip(&a_col[..NAV_ROWS]) {
                *acc += a_ik * a_kj;
            }
        }
        if j >= NAV_ROWS {
            let a_jj = a_col_j[j];
            for (acc, &a_ij) in nav.iter_mut().zip(&a_col_j[..NAV_ROWS]) {
                *acc += a_ij * a_jj;
            }
            out_col[j] = a_jj * a_jj;
        }
        out_col[..NAV_ROWS].copy_from_slice(&nav);
    }
    out
}

/// `Φ = I + FT + ½(FT)²`.
pub(crate) fn transition<const N: usize>(f: &SMatrix<f64, N, N>, t: f64) -> SMatrix<f64, N, N> {
    let ft = f * t;
    let mut phi = square_nav_structured(&ft) * 0.5 + ft;
    for i in 0..N {
        phi[(i, i)] += 1.0;
    }
    phi
}

/// `P ← Φ (P + ½ Q_c T) Φᵀ + ½ Q_c T` (trapezoidal discrete noise), symmetrized. With `P`
/// symmetric, `P Φᵀ = (Φ P)ᵀ`, so `Φ P Φᵀ = Φ (Φ P)ᵀ`: two products with `Φ` on the left,
/// where its structure is known ([`mul_nav_structured`]).
pub(crate) fn propagate_covariance<const N: usize>(
    p: &mut SMatrix<f64, N, N>,
    phi: &SMatrix<f64, N, N>,
    q_diag: &SVector<f64, N>,
    t: f64,
) {
    for i in 0..N {
        p[(i, i)] += 0.5 * q_diag[i] * t;
    }
    let phi_p = mul_nav_structured(phi, p);
    let mut np = mul_nav_structured(phi, &phi_p.transpose());
    for i in 0..N {
        np[(i, i)] += 0.5 * q_diag[i] * t;
    }
    for j in 0..N {
        for i in 0..j {
            let v = 0.5 * (np[(i, j)] + np[(j, i)]);
            np[(i, j)] = v;
            np[(j, i)] = v;
        }
    }
    *p = np;
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::SMatrix;

    /// A matrix shaped like `F` (dense navigation rows, diagonal below) and a symmetric
    /// positive-definite `P`, from a fixed pseudo-random sequence.
    fn structured_and_covariance<const N: usize>() -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut f = SMatrix::<f64, N, N>::zeros();
        for i in 0..N {
            for k in 0..N {
                if i < NAV_ROWS || i == k {
                    f[(i, k)] = next();
                }
            }
        }
        let mut l = SMatrix::<f64, N, N>::zeros();
        for v in l.iter_mut() {
            *v = next();
        }
        (f, l * l.transpose() + SMatrix::<f64, N, N>::identity())
    }

    fn check_against_dense<const N: usize>() {
        let (f, p0) = structured_and_covariance::<N>();
        let t = 0.1;
        let ft = f * t;
        let phi_dense = SMatrix::<f64, N, N>::identity() + ft + ft * ft * 0.5;
        let phi = transition(&f, t);
        assert!((phi - phi_dense).abs().max() < 1e-15, "Φ, N = {N}");

        let q = SVector::<f64, N>::from_fn(|i, _| 0.01 * (i + 1) as f64);
        let half_q = SMatrix::<f64, N, N>::from_diagonal(&(q * (0.5 * t)));
        let expected = phi * (p0 + half_q) * phi.transpose() + half_q;
        let mut p = p0;
        propagate_covariance(&mut p, &phi, &q, t);
        let scale = expected.abs().max();
        assert!((p - expected).abs().max() < 1e-13 * scale, "P, N = {N}");
        assert_eq!(p, p.transpose(), "symmetric, N = {N}");
    }

    fn check_square<const N: usize>() {
        let (f, _) = structured_and_covariance::<N>();
        // The same to the bit as the general structured product (signed zeros aside).
        assert_eq!(
            square_nav_structured(&f),
            mul_nav_structured(&f, &f),
            "N = {N}"
        );
    }

    #[test]
    fn the_structured_square_is_the_structured_product_to_the_bit() {
        check_square::<15>();
        check_square::<18>();
        check_square::<21>();
        check_square::<24>();
        check_square::<27>();
    }

    #[test]
    fn structured_products_equal_the_dense_ones_for_every_layout() {
        check_against_dense::<15>();
        check_against_dense::<18>();
        check_against_dense::<21>();
        check_against_dense::<24>();
        check_against_dense::<27>();
    }
}
