//! Non-holonomic constraint (land vehicles; Sukkarieh 2000, Shin 2001 section 5.2): the
//! velocity in the vehicle frame `v_v = C_vb C_bn v`, `C_vb = I − [m×]`, has no lateral (y) and
//! no vertical (z) component.

use super::super::gating::Linearized;
use super::super::history::Snapshot;
use super::super::params::{StateLayout, ATT, VEL};
use super::super::process::skew;
use nalgebra::{SVector, Vector2, Vector3};

/// Innovations `0 − v_v,y`, `0 − v_v,z` and rows `[C_vb C_bn, C_vb C_bn [v×], …, [w×] (mounting)]`
/// with `w = C_bn v`.
pub(crate) fn nhc<const N: usize>(
    layout: &StateLayout,
    s: &Snapshot,
    mounting_rad: &Vector3<f64>,
    sigma_m_s: f64,
) -> Linearized<N, 2> {
    let c_bn = s.q_nb.to_rotation_matrix().into_inner().transpose();
    let c_vb = nalgebra::Matrix3::identity() - skew(mounting_rad);
    let w = c_bn * s.v;
    let v_v = c_vb * w;
    let dv = c_vb * c_bn;
    let dpsi = dv * skew(&s.v);
    let dm = skew(&w);
    let mut h = [SVector::<f64, N>::zeros(); 2];
    for (k, row) in [1usize, 2].iter().enumerate() {
        for j in 0..3 {
            h[k][VEL + j] = dv[(*row, j)];
            h[k][ATT + j] = dpsi[(*row, j)];
            if let Some(m) = layout.mounting {
                h[k][m + j] = dm[(*row, j)];
            }
        }
    }
    Linearized {
        y: Vector2::new(-v_v.y, -v_v.z),
        h,
        r: Vector2::new(sigma_m_s * sigma_m_s, sigma_m_s * sigma_m_s),
    }
}
