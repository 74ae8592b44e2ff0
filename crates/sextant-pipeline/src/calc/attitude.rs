//! One attitude in every representation: 3-2-1 Euler angles (primer section 2.3.2), the DCM
//! C_BN (eq. 2.5, 2.17), the quaternion q_nb in both component orders (eq. 2.11) and the
//! principal axis/angle (section 2.3.3).

use anyhow::Result;
use nalgebra::{Matrix3, UnitQuaternion};
use sextant::attitude::{
    canonical, dcm_from_quat, from_scalar_first_with_tolerance, from_scalar_last_with_tolerance,
    principal_rotation, quat_from_dcm, to_scalar_first, to_scalar_last, Dcm, Euler321,
};

/// Tolerance on |‖q‖ − 1| for a quaternion input: loose enough for quaternions printed to four
/// decimals (the primer's eq. A.4 has ‖q‖ ≈ 0.99999), tight enough to catch typos.
pub const QUAT_NORM_TOLERANCE: f64 = 1e-3;

/// Tolerance on ‖C·Cᵀ − I‖_F for a DCM input, for the same reason (eq. A.2 deviates by ~1e-4).
pub const DCM_ORTHONORMALITY_TOLERANCE: f64 = 1e-3;

/// Below this cos(pitch) the attitude counts as at gimbal lock: yaw and roll are (nearly) not
/// separable.
pub const GIMBAL_LOCK_COS_PITCH: f64 = 1e-6;

/// The attitude to convert, in one of its representations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AttitudeInput {
    /// 3-2-1 Euler angles yaw, pitch, roll in degrees.
    YprDeg([f64; 3]),
    /// Quaternion q_nb (body → NED), Hamilton, scalar first: w, x, y, z. Norms within
    /// [`QUAT_NORM_TOLERANCE`] of 1 are normalized.
    QuatScalarFirst([f64; 4]),
    /// The same quaternion in the primer/VectorNav scalar-last order q1, q2, q3, q4 (= x, y,
    /// z, w).
    QuatScalarLast([f64; 4]),
    /// DCM C_BN (NED → body), row-major; orthonormal within
    /// [`DCM_ORTHONORMALITY_TOLERANCE`] with det +1, then projected onto the nearest rotation.
    DcmRowMajor([f64; 9]),
}

/// One attitude in every representation, the quaternion with the canonical sign w ≥ 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeReport {
    /// Euler 3-2-1 yaw, degrees.
    pub yaw_deg: f64,
    /// Euler 3-2-1 pitch, degrees.
    pub pitch_deg: f64,
    /// Euler 3-2-1 roll, degrees (0 at gimbal lock).
    pub roll_deg: f64,
    /// cos(pitch) is below [`GIMBAL_LOCK_COS_PITCH`].
    pub gimbal_lock: bool,
    /// C_BN, row-major.
    pub dcm_c_bn_row_major: [f64; 9],
    /// q_nb, Hamilton, scalar first (w, x, y, z).
    pub quat_nb_scalar_first_wxyz: [f64; 4],
    /// q_nb in the primer's scalar-last order (q1, q2, q3, q4).
    pub quat_nb_scalar_last_q1q2q3q4: [f64; 4],
    /// Principal rotation axis (unit vector).
    pub principal_axis: [f64; 3],
    /// Principal rotation angle, degrees.
    pub principal_angle_deg: f64,
}

/// Converts one attitude into every representation; an invalid input (NaN angle, quaternion
/// norm or DCM out of tolerance, det −1) is an error naming the problem.
pub fn convert(input: &AttitudeInput) -> Result<AttitudeReport> {
    let (dcm, q_nb) = match *input {
        AttitudeInput::YprDeg([yaw, pitch, roll]) => {
            let euler = Euler321::from_deg(yaw, pitch, roll)?;
            (euler.to_dcm(), euler.to_quat())
        }
        AttitudeInput::QuatScalarFirst(q) => {
            let q_nb = from_scalar_first_with_tolerance(q, QUAT_NORM_TOLERANCE)?;
            (dcm_from_quat(&q_nb), q_nb)
        }
        AttitudeInput::QuatScalarLast(q) => {
            let q_nb = from_scalar_last_with_tolerance(q, QUAT_NORM_TOLERANCE)?;
            (dcm_from_quat(&q_nb), q_nb)
        }
        AttitudeInput::DcmRowMajor(r) => {
            let m = Matrix3::from_row_slice(&r);
            Dcm::try_from_matrix_with_tolerance(m, DCM_ORTHONORMALITY_TOLERANCE)?;
            let dcm = Dcm::orthonormalize(&m)?;
            (dcm, quat_from_dcm(&dcm))
        }
    };
    Ok(report(dcm, q_nb))
}

fn report(dcm: Dcm, q_nb: UnitQuaternion<f64>) -> AttitudeReport {
    let q_nb = canonical(&q_nb);
    let euler = Euler321::from_dcm(&dcm);
    let principal = principal_rotation(&q_nb);
    let [yaw_deg, pitch_deg, roll_deg] = euler.to_deg();
    let c = dcm.matrix();
    let e = principal.axis;
    AttitudeReport {
        yaw_deg,
        pitch_deg,
        roll_deg,
        gimbal_lock: euler.pitch_rad().cos() < GIMBAL_LOCK_COS_PITCH,
        dcm_c_bn_row_major: std::array::from_fn(|k| c[(k / 3, k % 3)]),
        quat_nb_scalar_first_wxyz: to_scalar_first(&q_nb),
        quat_nb_scalar_last_q1q2q3q4: to_scalar_last(&q_nb),
        principal_axis: [e.x, e.y, e.z],
        principal_angle_deg: principal.angle_rad.to_degrees(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_primer_a1(a: &AttitudeReport) {
        let q = a.quat_nb_scalar_last_q1q2q3q4;
        for (got, want) in q.iter().zip([-0.0584, 0.2017, 0.7463, 0.6316]) {
            assert!((got - want).abs() < 1e-4, "{q:?}");
        }
    }

    /// Appendix A.1: (ψ, θ, φ) = (102°, 20°, 14°) from each representation.
    #[test]
    fn all_inputs_give_the_primer_example() {
        assert_primer_a1(&convert(&AttitudeInput::YprDeg([102.0, 20.0, 14.0])).unwrap());
        assert_primer_a1(
            &convert(&AttitudeInput::QuatScalarFirst([
                0.6316, -0.0584, 0.2017, 0.7463,
            ]))
            .unwrap(),
        );
        assert_primer_a1(
            &convert(&AttitudeInput::QuatScalarLast([
                -0.0584, 0.2017, 0.7463, 0.6316,
            ]))
            .unwrap(),
        );
        let a2 = [
            -0.1954, 0.9192, -0.3420, -0.9663, -0.1208, 0.2273, 0.1676, 0.3749, 0.9118,
        ];
        assert_primer_a1(&convert(&AttitudeInput::DcmRowMajor(a2)).unwrap());
    }

    #[test]
    fn canonical_sign_and_gimbal_lock() {
        let a = convert(&AttitudeInput::YprDeg([-30.0, -10.0, -5.0])).unwrap();
        assert!((a.yaw_deg + 30.0).abs() < 1e-9 && (a.roll_deg + 5.0).abs() < 1e-9);
        assert!(a.quat_nb_scalar_first_wxyz[0] > 0.0);
        assert!(!a.gimbal_lock);
        assert!(
            convert(&AttitudeInput::YprDeg([10.0, 90.0, 0.0]))
                .unwrap()
                .gimbal_lock
        );
    }
}
