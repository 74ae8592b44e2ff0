//! The gyro bias seen at the last rest before an in-motion alignment.
//!
//! A consumer gyro's turn-on bias (hundreds of °/h) tilts the solution by degrees within
//! seconds, and once the filter navigates it is observable only slowly, through the GNSS
//! velocity's response to that tilt. At rest the gyros measure bias plus Earth rate (primer
//! section 3.3, equation 3.26 with zero body motion), so the mean rate of the last static span
//! before the platform set off is a direct measurement of the bias (Groves 2013, section
//! 14.2.3, "quasi-stationary calibration"). The Earth rate's vertical component
//! (`ω_ie sin L` along the measured up direction) is removed; its horizontal one
//! (`ω_ie cos L`, azimuth unknown before the heading is) stays in the measurement's variance,
//! with the angle random walk over the span and the Gauss–Markov bias drift since its end. The
//! filter fuses this measurement with its prior turn-on bias (zero mean, σ
//! `gyro_bias_turn_on`), so that an industrial gyro whose prior is tighter than the Earth
//! rate is barely moved.

use super::super::params::BG;
use super::GnssIns;
use crate::math::{exp, sin_cos, sqrt};
use nalgebra::{Matrix3, Vector3};

/// Mean sensor-frame rate and specific force of one static span.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct RestRate {
    /// Mean angular rate, sensor frame, rad/s.
    omega_s_rad_s: Vector3<f64>,
    /// Mean specific force, sensor frame, m/s² (points up at rest).
    f_s_m_s2: Vector3<f64>,
    /// Length of the span, s.
    span_s: f64,
    /// End of the span, s.
    end_t_s: f64,
}

/// What the fusion needs of the filter's noise model.
#[derive(Debug, Clone, Copy, PartialEq)]
struct RestNoise {
    /// Gyro angle random walk, rad/√s.
    arw_rad_per_sqrt_s: f64,
    /// Gauss–Markov bias 1-σ, rad/s, and its correlation time, s.
    instability_rad_s: f64,
    corr_time_s: f64,
    /// Prior (turn-on) 1-σ of the bias, rad/s.
    prior_rad_s: f64,
}

impl RestRate {
    /// The span's means from body-frame means (`c_bs` the sensor-to-body rotation in use).
    pub fn new(
        c_bs: &Matrix3<f64>,
        mean_omega_b: &Vector3<f64>,
        mean_f_b: &Vector3<f64>,
        span_s: f64,
        end_t_s: f64,
    ) -> Self {
        Self {
            omega_s_rad_s: c_bs.transpose() * mean_omega_b,
            f_s_m_s2: c_bs.transpose() * mean_f_b,
            span_s,
            end_t_s,
        }
    }

    /// The bias in the body frame of `c_bs` and its per-axis variance after fusing with the
    /// zero-mean prior, at time `t_s` and latitude `lat_rad`; `None` when the span is empty or
    /// the specific force is not gravity-like.
    fn fused_bias(
        &self,
        c_bs: &Matrix3<f64>,
        lat_rad: f64,
        t_s: f64,
        noise: &RestNoise,
    ) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let g = self.f_s_m_s2.norm();
        if self.span_s <= 0.0 || !(5.0..15.0).contains(&g) {
            return None;
        }
        let up_s = self.f_s_m_s2 / g;
        let (sin_lat, cos_lat) = sin_cos(lat_rad);
        let w = crate::earth::wgs84::OMEGA_IE_RAD_S;
        let bias_s = self.omega_s_rad_s - up_s * (w * sin_lat);
        let drift = noise.instability_rad_s
            * noise.instability_rad_s
            * (1.0 - exp(-2.0 * (t_s - self.end_t_s).max(0.0) / noise.corr_time_s.max(1e-9)));
        let white = noise.arw_rad_per_sqrt_s * noise.arw_rad_per_sqrt_s / self.span_s;
        let horizontal = w * cos_lat * w * cos_lat;
        // A horizontal vector of length h and unknown azimuth has variance h²(1 − u_i²)/2
        // along sensor axis i; the body axes see the sensor axes' variances rotated.
        let var_s = Vector3::from_fn(|i, _| {
            white + drift + 0.5 * horizontal * (1.0 - up_s[i] * up_s[i])
        });
        let var_b = c_bs.abs().component_mul(&c_bs.abs()) * var_s;
        let bias_b = c_bs * bias_s;
        let prior = noise.prior_rad_s * noise.prior_rad_s;
        let gain = var_b.map(|v| prior / (prior + v));
        let fused = bias_b.component_mul(&gain);
        let var = var_b.map(|v| prior * v / (prior + v));
        (fused.iter().all(|x| x.is_finite()) && var.iter().all(|v| *v > 0.0 && sqrt(*v).is_finite()))
            .then_some((fused, var))
    }
}

impl<const N: usize> GnssIns<N> {
    /// Keeps the static span that just closed when it is at least as long as the one kept
    /// (the longest rest averages the noise best; a short pause while moving does not
    /// replace the rest before setting off).
    pub(super) fn keep_rest(&mut self, t_s: f64) {
        let (Some(w), Some(f)) = (self.align.mean_omega_b(), self.align.mean_f_b()) else {
            return;
        };
        let span_s = self.align.static_time_s;
        if self.rest.is_none_or(|r| span_s >= r.span_s) {
            self.rest = Some(RestRate::new(&self.c_bs, &w, &f, span_s, t_s));
        }
    }

    /// After an in-motion alignment at `t_s`: the gyro bias state and its variance from the
    /// kept rest, fused with the turn-on prior (see the module documentation).
    pub(super) fn seed_gyro_bias_from_rest(&mut self, t_s: f64) {
        let Some(rest) = self.rest else {
            return;
        };
        let noise = RestNoise {
            arw_rad_per_sqrt_s: self.si.arw_rad_per_sqrt_s,
            instability_rad_s: self.si.gyro_bias_sigma_rad_s,
            corr_time_s: self.tau.0,
            prior_rad_s: self.si.gyro_bias_init_rad_s,
        };
        let Some((bias, var)) =
            rest.fused_bias(&self.c_bs, self.state.lla.lat_rad(), t_s, &noise)
        else {
            return;
        };
        self.state.gyro_bias_rad_s = bias;
        for i in 0..3 {
            self.p[(BG + i, BG + i)] = var[i];
        }
        if let Some((node, state)) = self.node_pending.as_mut() {
            node.p_prior = self.p;
            node.p_post = self.p;
            state.gyro_bias_rad_s = bias;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const NOISE: RestNoise = RestNoise {
        arw_rad_per_sqrt_s: 1e-5,
        instability_rad_s: 1e-5,
        corr_time_s: 300.0,
        prior_rad_s: 1e-2,
    };

    #[test]
    fn a_large_turn_on_bias_is_found_and_the_earth_rate_removed() {
        // Sensor z down in the body, up along sensor −z at rest; bias 700 °/h on x.
        let c_bs = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0));
        let lat = 0.7_f64;
        let w = crate::earth::wgs84::OMEGA_IE_RAD_S;
        let bias_s = Vector3::new(700.0_f64.to_radians() / 3600.0, 0.0, 0.0);
        let omega_s = bias_s + Vector3::new(0.0, 0.0, -w * lat.sin());
        let f_s = Vector3::new(0.0, 0.0, -9.8);
        let rest = RestRate::new(&c_bs, &(c_bs * omega_s), &(c_bs * f_s), 5.0, 10.0);
        let (b, var) = rest.fused_bias(&c_bs, lat, 12.0, &NOISE).unwrap();
        let expected = c_bs * bias_s;
        // The prior (1e-2 rad/s) is far looser than the measurement (~Earth rate): the bias is
        // found to within 1 %, and its σ is about the horizontal Earth rate.
        assert!((b - expected).norm() < 0.01 * expected.norm(), "{b} vs {expected}");
        let h = w * lat.cos();
        assert!(var[2] < 0.05 * h * h, "vertical axis: no horizontal Earth rate: {var}");
        assert!(var[0] > 0.4 * h * h && var[0] < 0.6 * h * h, "{var}");
    }

    #[test]
    fn a_tight_prior_is_barely_moved_and_a_non_gravity_span_is_refused() {
        let c_bs = Matrix3::identity();
        let tight = RestNoise {
            prior_rad_s: 1e-7,
            ..NOISE
        };
        let omega = Vector3::new(1e-3, 0.0, 0.0);
        let rest = RestRate::new(&c_bs, &omega, &Vector3::new(0.0, 0.0, -9.8), 5.0, 10.0);
        let (b, _) = rest.fused_bias(&c_bs, 0.7, 12.0, &tight).unwrap();
        assert!(b.norm() < 1e-3 * omega.norm(), "{b}");
        let falling = RestRate::new(&c_bs, &omega, &Vector3::new(0.0, 0.0, -1.0), 5.0, 10.0);
        assert!(falling.fused_bias(&c_bs, 0.7, 12.0, &NOISE).is_none());
    }
}
