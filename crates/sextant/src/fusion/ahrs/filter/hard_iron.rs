//! Online hard iron: the full-vector magnetometer update over the hard-iron states, the
//! consistency decision around it and the reset of those states.

use nalgebra::{Matrix3, SMatrix, Vector3};

use super::super::detectors::MagVerdict;
use super::{Filter, Status};
use crate::math::{asin, hypot, sin_cos};

/// χ² bound of a 3-vector innovation at 0.1 % (3 degrees of freedom): while the hard iron is
/// not converged, an innovation beyond it (judged against its covariance S) is rejected.
const CHI2_3DOF_0_1_PERCENT: f64 = 16.27;

/// The skew-symmetric matrix [v×] (v × w = [v×] w).
fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

impl<const N: usize> Filter<N> {
    /// Full-vector magnetometer update of the filter with hard-iron states
    /// ([`HARD_IRON_STATES`](super::HARD_IRON_STATES); called only there), in place of the
    /// heading-only update. `mag` is the calibrated field less the current estimate,
    /// m_c = S (m_raw − h) − b̂_m.
    ///
    /// Model (sensor frame, primer eq. 3.18 with the offset as a state): m = C_bn m_ref + b_m +
    /// w, with m_ref = |B| (cos I cos D, cos I sin D, sin I) from the learned norm |B|, dip I
    /// and the declination D. With q_true = exp(δθ) ⊗ q and v = C_nb m_c the NED residual is
    /// y = m_ref − v ≈ −[v×] δθ − C_nb δb_m, H = [−[v×], 0, −C_nb]. The noise is isotropic,
    /// R = σ_m² |m_ref|² / Δt, so that its east component weighs heading as the heading-only
    /// update does. The tilt rows of the gain are zeroed and P follows the Joseph form, so the
    /// magnetometer never tilts the solution.
    ///
    /// A carried magnet is constant in the sensor frame: b_m absorbs it as the sensor rotates.
    /// An external disturbance is constant in NED and is still rejected: while the hard iron
    /// is converged (every σ below half the detector's norm tolerance,
    /// ½ · `mag_norm_threshold` · |B|) the disturbance detector judges the corrected field's
    /// norm and dip exactly as without online hard iron. A field that stays inconsistent for
    /// `mag_bias_reset_time_s` resets the hard-iron states ([`Status::mag_bias_reset`]) and is
    /// used; until the states have converged again the detector is bypassed (its reference is
    /// kept, neither learned nor replaced: the Earth field did not change) and innovations
    /// beyond the 0.1 % χ² bound of S are rejected instead.
    pub(super) fn hard_iron_update(
        &mut self,
        mag: &Vector3<f64>,
        rate: f64,
        dt_s: f64,
        dt_f: f64,
        status: &mut Status,
    ) {
        let norm = mag.norm();
        let c_nb = self.q_nb.to_rotation_matrix().into_inner();
        let v = c_nb * mag;
        let converged = self.mag.reference().is_none_or(|(ref_norm, _)| {
            let limit = 0.5 * self.params.mag_norm_threshold * ref_norm;
            (6..9).all(|i| self.p[(i, i)] <= limit * limit)
        });
        if converged {
            let dip = asin((v.z / norm).clamp(-1.0, 1.0));
            match self
                .mag
                .update(&self.params, norm, dip, rate, dt_f, self.elapsed_s)
            {
                MagVerdict::Accepted => self.mag_inconsistent_s = 0.0,
                MagVerdict::NewReference => {
                    status.mag_new_reference = true;
                    self.mag_inconsistent_s = 0.0;
                }
                MagVerdict::Disturbed => {
                    self.mag_inconsistent_s += dt_s;
                    if self.mag_inconsistent_s < self.params.mag_bias_reset_time_s {
                        status.mag_disturbed = true;
                        return;
                    }
                    self.reset_hard_iron();
                    status.mag_bias_reset = true;
                }
            }
        }
        let Some((ref_norm, ref_dip)) = self.mag.reference() else {
            return;
        };
        if hypot(v.x, v.y) < 0.05 * norm {
            return;
        }
        if !self.heading_referenced {
            let innovation = self.heading_innovation(v.x, v.y);
            self.adopt_heading(innovation, status);
            return;
        }
        let (sin_dip, cos_dip) = sin_cos(ref_dip);
        let (sin_dec, cos_dec) = sin_cos(self.params.declination_rad);
        let m_ref = Vector3::new(cos_dip * cos_dec, cos_dip * sin_dec, sin_dip) * ref_norm;
        let h_theta = -skew(&v);
        let h_mag = -c_nb;
        // PHᵀ = P[:, θ] H_θᵀ + P[:, b_m] H_mᵀ (the gyro-bias columns of H are zero).
        let pht: SMatrix<f64, N, 3> = self.p.fixed_view::<N, 3>(0, 0) * h_theta.transpose()
            + self.p.fixed_view::<N, 3>(0, 6) * h_mag.transpose();
        let noise = if self.offline {
            self.params.offline_mag_noise_rad_sqrt_s
        } else {
            self.params.mag_noise_rad_sqrt_s
        };
        let r = noise * noise * ref_norm * ref_norm / dt_s.max(1e-6);
        let s = h_theta * pht.fixed_view::<3, 3>(0, 0)
            + h_mag * pht.fixed_view::<3, 3>(6, 0)
            + Matrix3::identity() * r;
        let Some(s_inv) = s.try_inverse() else {
            return;
        };
        let dx_theta = self.dx.fixed_view::<3, 1>(0, 0).into_owned();
        let dx_mag = self.dx.fixed_view::<3, 1>(6, 0).into_owned();
        let y = m_ref - v - h_theta * dx_theta - h_mag * dx_mag;
        if !converged && y.dot(&(s_inv * y)) > CHI2_3DOF_0_1_PERCENT {
            status.mag_disturbed = true;
            return;
        }
        let mut k = pht * s_inv;
        k.row_mut(0).fill(0.0);
        k.row_mut(1).fill(0.0);
        // Joseph form for the modified gain: P − K (PHᵀ)ᵀ − PHᵀ Kᵀ + K S Kᵀ.
        let kp = k * pht.transpose();
        self.p = self.p - kp - kp.transpose() + k * s * k.transpose();
        self.dx += k * y;
        status.mag_used = true;
    }

    /// Re-inflates the hard-iron states: σ back to `mag_bias_sigma_init_ut`, correlations with
    /// the attitude and gyro bias dropped, the estimate kept (a new magnet adds to it).
    fn reset_hard_iron(&mut self) {
        let sigma2 = self.params.mag_bias_sigma_init_ut * self.params.mag_bias_sigma_init_ut;
        for i in 6..9 {
            for j in 0..N {
                self.p[(i, j)] = 0.0;
                self.p[(j, i)] = 0.0;
            }
            self.p[(i, i)] = sigma2;
            self.dx[i] = 0.0;
        }
        self.mag_inconsistent_s = 0.0;
    }
}
