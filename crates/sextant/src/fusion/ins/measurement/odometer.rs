//! Wheel odometer: the forward speed of the wheel contact point in the vehicle frame,
//! scaled by `1 + k` (Groves 2013, section 16.2; Shin 2001, section 5.2 for the vehicle
//! frame): `z = (1 + k) e_xᵀ C_vb (C_bn v + ω_ib × l)`, `C_vb = I − [m×]`.

use super::super::aiding::ODOMETER_SCALE;
use super::super::gating::Linearized;
use super::super::history::Snapshot;
use super::super::params::{StateLayout, ATT, BG, VEL};
use super::super::process::skew;
use nalgebra::{Matrix3, SVector, Vector1, Vector3};

/// Innovation `z − ẑ` and the row `(1 + k)[C_vb C_bn, C_vb C_bn [v×], C_vb [l×] (gyro bias),
/// C_vb [l×] diag(ω) (gyro scale factors), [w×] (mounting)]`, plus `e_xᵀ C_vb w` on the scale
/// factor, with `w = C_bn v + ω × l`.
pub(crate) fn odometer<const N: usize>(
    layout: &StateLayout,
    s: &Snapshot,
    mounting_rad: &Vector3<f64>,
    scale: f64,
    lever_arm_b_m: &Vector3<f64>,
    speed_m_s: f64,
    sigma_m_s: f64,
) -> Linearized<N, 1> {
    let c_bn = s.q_nb.to_rotation_matrix().into_inner().transpose();
    let c_vb = Matrix3::identity() - skew(mounting_rad);
    let w = c_bn * s.v + s.omega_ib_b.cross(lever_arm_b_m);
    let forward = (c_vb * w).x;
    let g = 1.0 + scale;
    let dv = c_vb * c_bn * g;
    let dpsi = dv * skew(&s.v);
    let dm = skew(&w) * g;
    let dbg = c_vb * skew(lever_arm_b_m) * g;
    let dsg = dbg * Matrix3::from_diagonal(&s.omega_ib_b);
    let mut h = SVector::<f64, N>::zeros();
    for j in 0..3 {
        h[VEL + j] = dv[(0, j)];
        h[ATT + j] = dpsi[(0, j)];
        h[BG + j] = dbg[(0, j)];
        if let Some(sg) = layout.gyro_scale {
            h[sg + j] = dsg[(0, j)];
        }
        if let Some(m) = layout.mounting {
            h[m + j] = dm[(0, j)];
        }
    }
    if let Some(k) = layout.aiding {
        h[k + ODOMETER_SCALE] = forward;
    }
    Linearized {
        y: Vector1::new(speed_m_s - g * forward),
        h: [h],
        r: Vector1::new(sigma_m_s * sigma_m_s),
    }
}
