//! Doppler velocity log (bottom track): the velocity over the ground of the transducer in the
//! DVL axes, scaled by `1 + s` (sound-speed error): `z = (1 + s) C_db (C_bn v + ω_ib × l)`
//! (Groves 2013, section 16.3.2).

use super::super::aiding::DVL_SCALE;
use super::super::gating::Linearized;
use super::super::history::Snapshot;
use super::super::params::{StateLayout, ATT, BG, VEL};
use super::super::process::skew;
use nalgebra::{Matrix3, SVector, Vector3};

/// Innovations `z − ẑ` per DVL axis and rows `(1 + s)[C_db C_bn, C_db C_bn [v×], C_db [l×]
/// (gyro bias), C_db [l×] diag(ω) (gyro scale factors)]`, plus `C_db w` on the scale factor,
/// with `w = C_bn v + ω × l`.
pub(crate) fn dvl<const N: usize>(
    layout: &StateLayout,
    s: &Snapshot,
    c_db: &Matrix3<f64>,
    scale: f64,
    lever_arm_b_m: &Vector3<f64>,
    v_d_m_s: &Vector3<f64>,
    sigma_m_s: f64,
) -> Linearized<N, 3> {
    let c_bn = s.q_nb.to_rotation_matrix().into_inner().transpose();
    let w_d = c_db * (c_bn * s.v + s.omega_ib_b.cross(lever_arm_b_m));
    let g = 1.0 + scale;
    let dv = c_db * c_bn * g;
    let dpsi = dv * skew(&s.v);
    let dbg = c_db * skew(lever_arm_b_m) * g;
    let dsg = dbg * Matrix3::from_diagonal(&s.omega_ib_b);
    let mut h = [SVector::<f64, N>::zeros(); 3];
    for (i, row) in h.iter_mut().enumerate() {
        for j in 0..3 {
            row[VEL + j] = dv[(i, j)];
            row[ATT + j] = dpsi[(i, j)];
            row[BG + j] = dbg[(i, j)];
            if let Some(sg) = layout.gyro_scale {
                row[sg + j] = dsg[(i, j)];
            }
        }
        if let Some(k) = layout.aiding {
            row[k + DVL_SCALE] = w_d[i];
        }
    }
    Linearized {
        y: v_d_m_s - w_d * g,
        h,
        r: Vector3::repeat(sigma_m_s * sigma_m_s),
    }
}
