//! The 1-σ of the attitude a solution reports.
//!
//! With a mounting found at the alignment ([`super::super::InsParams::auto_mounting`]) or
//! estimated ([`super::super::InsParams::estimate_mounting`]), the filter navigates the frame
//! `b` that the found mounting makes of the sensor frame, and reports its attitude as the
//! vehicle's. The true vehicle frame differs from `b` by the mounting error `m`
//! (`C_vb = I − [m×]`, so `C_nv = C_nb (I + [m×]) = (I + [(C_nb m)×]) C_nb`), and with the
//! attitude error ψ of `C_nb = (I + [ψ×]) Ĉ_nb` the error of the vehicle attitude is
//! `ψ_v = ψ + C_nb m` to first order in both small angles. Its covariance is
//! `P_ψψ + P_ψm C_bn + C_nb P_mψ + C_nb P_mm C_bn` with the mounting states, and
//! `P_ψψ + C_nb P_mm C_bn` with the mounting fixed at the alignment (its 1-σ per axis as
//! `P_mm`, its correlation with ψ, strong only right after the alignment, neglected).
//!
//! [`AttitudeCovariance`] holds the blocks this needs, so that the smoother folds its smoothed
//! `P_ψψ`, `P_ψm` and `P_mm` in the same way as the filter folds its own.

use super::super::params::ATT;
use super::GnssIns;
use crate::math::{hypot, sqrt};
use nalgebra::{Matrix3, SMatrix, UnitQuaternion, Vector3};

/// 1-σ of the attitude error with covariance `p_att_ned` (about north, east, down) resolved
/// in the heading frame of `q_nb` (x horizontal along the heading, y horizontal to the right,
/// z down): for small roll and pitch the roll, pitch and yaw 1-σ, the north–east correlation
/// included (`σ_x² = c² P_NN + 2 c s P_NE + s² P_EE`, `σ_y² = s² P_NN − 2 c s P_NE + c² P_EE`
/// with `c, s` the cosine and sine of the yaw, from the first column of `C_nb`).
pub fn heading_frame_sigma(p_att_ned: &Matrix3<f64>, q_nb: &UnitQuaternion<f64>) -> Vector3<f64> {
    let (w, x, y, z) = (q_nb.w, q_nb.i, q_nb.j, q_nb.k);
    let (c11, c21) = (w * w + x * x - y * y - z * z, 2.0 * (x * y + w * z));
    let r = hypot(c11, c21);
    let (c, s) = if r > 0.0 {
        (c11 / r, c21 / r)
    } else {
        (1.0, 0.0)
    };
    let (nn, ne, ee) = (p_att_ned[(0, 0)], p_att_ned[(0, 1)], p_att_ned[(1, 1)]);
    let cross = 2.0 * c * s * ne;
    Vector3::new(
        sqrt((c * c * nn + cross + s * s * ee).max(0.0)),
        sqrt((s * s * nn - cross + c * c * ee).max(0.0)),
        sqrt(p_att_ned[(2, 2)].max(0.0)),
    )
}

/// What the mounting adds to the covariance of the vehicle attitude error (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MountingCovariance {
    /// No mounting found or estimated: the navigated frame is the vehicle's.
    None,
    /// The mounting found at the alignment, fixed: its 1-σ about the body axes, rad.
    Fixed {
        /// 1-σ of the found mounting per body axis, rad.
        sigma_rad: Vector3<f64>,
    },
    /// The mounting states: their covariance with ψ and their own, rad².
    States {
        /// `P_ψm`: rows ψ (north, east, down), columns m (body axes).
        p_att_mount: Matrix3<f64>,
        /// `P_mm`, about the body axes.
        p_mount: Matrix3<f64>,
    },
}

impl MountingCovariance {
    /// `(P_ψm, P_mm)`: the fixed mounting as uncorrelated with ψ, none as zeros.
    pub fn blocks(&self) -> (Matrix3<f64>, Matrix3<f64>) {
        match self {
            Self::None => (Matrix3::zeros(), Matrix3::zeros()),
            Self::Fixed { sigma_rad } => (
                Matrix3::zeros(),
                Matrix3::from_diagonal(&sigma_rad.component_mul(sigma_rad)),
            ),
            Self::States {
                p_att_mount,
                p_mount,
            } => (*p_att_mount, *p_mount),
        }
    }
}

/// The covariance blocks of ψ and of the mounting error that the vehicle attitude's 1-σ is
/// made of: the filter's ([`GnssIns::attitude_covariance`]) or the smoother's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeCovariance {
    /// `P_ψψ` about north, east and down, rad².
    pub p_att_ned: Matrix3<f64>,
    /// What the mounting adds.
    pub mounting: MountingCovariance,
}

impl AttitudeCovariance {
    /// The covariance of ψ_v = ψ + C_nb m about north, east and down (module docs), with
    /// `c_nb` the navigated frame's attitude.
    pub fn vehicle_ned(&self, c_nb: &Matrix3<f64>) -> Matrix3<f64> {
        let p_aa = self.p_att_ned;
        match &self.mounting {
            MountingCovariance::States {
                p_att_mount,
                p_mount,
            } => {
                let cross = p_att_mount * c_nb.transpose();
                p_aa + cross + cross.transpose() + c_nb * p_mount * c_nb.transpose()
            }
            MountingCovariance::Fixed { sigma_rad } => {
                let s2 = sigma_rad.component_mul(sigma_rad);
                p_aa + c_nb * Matrix3::from_diagonal(&s2) * c_nb.transpose()
            }
            MountingCovariance::None => p_aa,
        }
    }

    /// The 1-σ of the vehicle attitude error at the attitude `q_nb`: about north, east and
    /// down, and in the heading frame ([`heading_frame_sigma`]).
    pub fn vehicle_sigmas(&self, q_nb: &UnitQuaternion<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let p_v = self.vehicle_ned(&q_nb.to_rotation_matrix().into_inner());
        let ned = p_v.diagonal().map(|v| sqrt(v.max(0.0)));
        (ned, heading_frame_sigma(&p_v, q_nb))
    }
}

impl<const N: usize> GnssIns<N> {
    /// The attitude and mounting blocks of `p`, the filter's covariance or a smoothed one of
    /// its layout; without mounting states, the mounting found at the alignment (if any) with
    /// its 1-σ.
    pub fn attitude_covariance(&self, p: &SMatrix<f64, N, N>) -> AttitudeCovariance {
        let mounting = match self.layout.mounting {
            Some(k) => MountingCovariance::States {
                p_att_mount: p.fixed_view::<3, 3>(ATT, k).into_owned(),
                p_mount: p.fixed_view::<3, 3>(k, k).into_owned(),
            },
            None if self.mounting_sigma_rad != Vector3::zeros() => MountingCovariance::Fixed {
                sigma_rad: self.mounting_sigma_rad,
            },
            None => MountingCovariance::None,
        };
        AttitudeCovariance {
            p_att_ned: p.fixed_view::<3, 3>(ATT, ATT).into_owned(),
            mounting,
        }
    }

    /// The 1-σ of the filter's vehicle attitude error ψ_v (that of ψ without a mounting to
    /// find or estimate): about north, east and down, and in the heading frame.
    pub(super) fn vehicle_attitude_sigmas(&self) -> (Vector3<f64>, Vector3<f64>) {
        self.attitude_covariance(&self.p)
            .vehicle_sigmas(&self.state.q_nb)
    }
}
