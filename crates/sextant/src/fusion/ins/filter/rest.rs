//! The gyro bias seen at the last rest before an in-motion alignment.
//!
//! A consumer gyro's turn-on bias (hundreds of °/h) tilts the solution by degrees within
//! seconds, and once the filter navigates it is observable only slowly, through the GNSS
//! velocity's response to that tilt. At rest the gyros measure bias plus Earth rate
//! (`ω_ib = ω_ie + ω_eb` with `ω_eb = 0`; Groves 2013, section 5.6, initialization at rest),
//! so the mean rate of the longest static span before the in-motion alignment measures the
//! bias. The Earth rate is removed through the attitude found at the alignment, carried back
//! to the rest by the gyro increments integrated since; the measurement's variance is the
//! angle random walk over the span, the Gauss–Markov drift since the span's middle and the
//! Earth rate times the alignment's attitude 1-σ. When the bias is far outside the zero-mean
//! turn-on prior (χ²(3) beyond the filter's gate) the prior is wrong for this unit and the
//! measurement is taken alone; otherwise it is fused with the prior when its 1-σ is under a
//! quarter of the prior's (a consumer gyro), and the prior is left alone when not (an
//! industrial gyro, whose prior is already about as tight as the Earth rate resolved through
//! an uncertain attitude).

use super::super::params::{ATT, BG};
use super::GnssIns;
use crate::earth::{rates::earth_rate_ned, Lla};
use crate::math::{exp, sqrt};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Mean sensor-frame rate and specific force of one static span, and how the sensor turned
/// since its end.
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
    /// The sensor frame now relative to the sensor frame at the end of the span (its gyro
    /// increments integrated since), so that the Earth rate at rest can be resolved from the
    /// attitude at the alignment.
    turned: UnitQuaternion<f64>,
}

/// What the fusion needs of the filter's noise model and alignment.
#[derive(Debug, Clone, Copy, PartialEq)]
struct RestNoise {
    /// Gyro angle random walk, rad/√s.
    arw_rad_per_sqrt_s: f64,
    /// Gauss–Markov bias 1-σ, rad/s, and its correlation time, s.
    instability_rad_s: f64,
    corr_time_s: f64,
    /// Prior (turn-on) 1-σ of the bias, rad/s.
    prior_rad_s: f64,
    /// Largest 1-σ of the attitude at the alignment, rad.
    attitude_rad: f64,
    /// The χ²(3) gate of the filter's updates.
    gate_nis_3: f64,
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
            turned: UnitQuaternion::identity(),
        }
    }

    /// One gyro increment after the span, sensor frame, rad.
    fn turn(&mut self, dtheta_s_rad: &Vector3<f64>) {
        self.turned *= UnitQuaternion::from_scaled_axis(*dtheta_s_rad);
    }

    /// The bias in the body frame of `c_bs` and its per-axis variance after fusing with the
    /// zero-mean prior, at time `t_s`, position `at` and body attitude `c_nb`; `None`
    /// when the span is empty or its specific force is not gravity-like.
    fn fused_bias(
        &self,
        c_bs: &Matrix3<f64>,
        c_nb: &Matrix3<f64>,
        at: &Lla,
        t_s: f64,
        noise: &RestNoise,
    ) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let g = self.f_s_m_s2.norm();
        if self.span_s <= 0.0 || !(5.0..15.0).contains(&g) {
            return None;
        }
        let w = crate::earth::wgs84::OMEGA_IE_RAD_S;
        // Earth rate at rest, resolved in the sensor frame of then: C_s0,s C_sn ω_ie^n.
        let c_ns = c_nb * c_bs;
        let earth_s = self.turned * (c_ns.transpose() * earth_rate_ned(at).0);
        let bias_s = self.omega_s_rad_s - earth_s;
        // The mean over the span is the bias at its middle; it drifts from there.
        let mid_t_s = self.end_t_s - 0.5 * self.span_s;
        let drift = noise.instability_rad_s
            * noise.instability_rad_s
            * (1.0 - exp(-2.0 * (t_s - mid_t_s).max(0.0) / noise.corr_time_s.max(1e-9)));
        let white = noise.arw_rad_per_sqrt_s * noise.arw_rad_per_sqrt_s / self.span_s;
        // The Earth rate resolved through an attitude known to σ is off by about |ω_ie| σ.
        let earth = (w * noise.attitude_rad) * (w * noise.attitude_rad);
        let var = white + drift + earth;
        let bias_b = c_bs * bias_s;
        let prior = noise.prior_rad_s * noise.prior_rad_s;
        // A turn-on bias far outside the prior (a datasheet or grade figure below what this
        // unit has; the χ²(3) gate of the updates, `gate_probability`) discredits the prior:
        // the rest's measurement is then taken alone. Otherwise it is fused only where it
        // determines the bias to better than a quarter of the prior σ: its error is correlated
        // with the attitude error at the alignment (through the Earth rate), which the
        // covariance does not carry, and a measurement about as tight as the prior adds little
        // beyond that correlation.
        let (fused, var) = if bias_b.norm_squared() / (prior + var) > noise.gate_nis_3 {
            (bias_b, var)
        } else if var * 16.0 <= prior {
            (
                bias_b * (prior / (prior + var)),
                prior * var / (prior + var),
            )
        } else {
            return None;
        };
        (fused.iter().all(|x| x.is_finite()) && var > 0.0 && sqrt(var).is_finite())
            .then_some((fused, Vector3::repeat(var)))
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

    /// Tracks the turn of the sensor since the kept rest (`dtheta_b` a body-frame increment
    /// before the alignment).
    pub(super) fn turn_since_rest(&mut self, dtheta_b_rad: &Vector3<f64>) {
        let c_sb = self.c_bs.transpose();
        if let Some(r) = self.rest.as_mut() {
            r.turn(&(c_sb * dtheta_b_rad));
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
            gate_nis_3: self.si.gate_nis[2],
            attitude_rad: (0..3)
                .map(|i| sqrt(self.p[(ATT + i, ATT + i)]))
                .fold(0.0, f64::max),
        };
        let c_nb = self.state.q_nb.to_rotation_matrix().into_inner();
        let Some((bias, var)) = rest.fused_bias(&self.c_bs, &c_nb, &self.state.lla, t_s, &noise)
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

    fn at(lat_rad: f64) -> Lla {
        Lla::new(lat_rad, 0.0, 0.0).unwrap()
    }

    const NOISE: RestNoise = RestNoise {
        arw_rad_per_sqrt_s: 1e-5,
        instability_rad_s: 1e-5,
        corr_time_s: 300.0,
        prior_rad_s: 1e-2,
        attitude_rad: 0.01,
        gate_nis_3: 17.73,
    };

    #[test]
    fn a_large_turn_on_bias_is_found_and_the_earth_rate_removed() {
        // At rest heading 30°, then turned by 90° before the alignment; bias 700 °/h on x.
        let lat = 0.7_f64;
        let w = crate::earth::wgs84::OMEGA_IE_RAD_S;
        let yaw = |deg: f64| {
            *nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), deg.to_radians()).matrix()
        };
        let c_nb_rest = yaw(30.0);
        let earth_n = Vector3::new(w * lat.cos(), 0.0, -w * lat.sin());
        let bias_b = Vector3::new(700.0_f64.to_radians() / 3600.0, 0.0, 0.0);
        let omega_b = bias_b + c_nb_rest.transpose() * earth_n;
        let f_b = c_nb_rest.transpose() * Vector3::new(0.0, 0.0, -9.8);
        let c_bs = Matrix3::identity();
        let mut rest = RestRate::new(&c_bs, &omega_b, &f_b, 5.0, 10.0);
        for _ in 0..90 {
            rest.turn(&Vector3::new(0.0, 0.0, 1f64.to_radians()));
        }
        let (b, var) = rest
            .fused_bias(&c_bs, &yaw(120.0), &at(lat), 12.0, &NOISE)
            .unwrap();
        // The prior (1e-2 rad/s) is far looser than the measurement: the bias is found to
        // 0.1 % and the whole Earth rate removed (left in, it would be 1.5 % of it).
        assert!(
            (b - bias_b).norm() < 1e-3 * bias_b.norm(),
            "{b} vs {bias_b}"
        );
        // ARW² / span, |ω_ie|² σ_att², and the Gauss–Markov drift over the 4.5 s since the
        // middle of the rest.
        let (white, earth) = (1e-10 / 5.0, (w * 0.01) * (w * 0.01));
        let drift = 1e-10 * (1.0 - (-9.0_f64 / 300.0).exp());
        let expected = white + earth + drift;
        for v in var.iter() {
            assert!((v - expected).abs() < 0.01 * expected, "{var}");
        }
        // Without the turn the horizontal Earth rate would be resolved 90° off.
        let unturned = RestRate::new(&c_bs, &omega_b, &f_b, 5.0, 10.0);
        let (b0, _) = unturned
            .fused_bias(&c_bs, &yaw(120.0), &at(lat), 12.0, &NOISE)
            .unwrap();
        assert!((b0 - bias_b).norm() > 0.5 * w * lat.cos(), "{b0}");
    }

    #[test]
    fn a_tight_prior_is_left_alone_unless_the_rest_contradicts_it() {
        let c_bs = Matrix3::identity();
        let level = Matrix3::identity();
        let w = crate::earth::wgs84::OMEGA_IE_RAD_S;
        let earth_b = Vector3::new(w * 0.7_f64.cos(), 0.0, -w * 0.7_f64.sin());
        let f_b = Vector3::new(0.0, 0.0, -9.8);
        // Prior 3 °/h (an industrial gyro), the rest's σ about 2 °/h (attitude 0.1 rad): not
        // four times tighter, so a 2 °/h bias consistent with the prior is left alone …
        let industrial = RestNoise {
            prior_rad_s: 3.0_f64.to_radians() / 3600.0,
            attitude_rad: 0.1,
            ..NOISE
        };
        let small = Vector3::new(2.0_f64.to_radians() / 3600.0, 0.0, 0.0);
        let rest = RestRate::new(&c_bs, &(small + earth_b), &f_b, 5.0, 10.0);
        assert!(rest
            .fused_bias(&c_bs, &level, &at(0.7), 12.0, &industrial)
            .is_none());
        // … but a 300 °/h one, 100 σ of the prior, is taken as measured, with its own σ.
        let large = small * 150.0;
        let rest = RestRate::new(&c_bs, &(large + earth_b), &f_b, 5.0, 10.0);
        let (b, var) = rest
            .fused_bias(&c_bs, &level, &at(0.7), 12.0, &industrial)
            .unwrap();
        assert!((b - large).norm() < 1e-9, "{b}");
        assert!(var[0] > (w * 0.1) * (w * 0.1), "{var}");
        // A span whose specific force is not gravity is no rest.
        let falling = RestRate::new(&c_bs, &large, &Vector3::new(0.0, 0.0, -1.0), 5.0, 10.0);
        assert!(falling
            .fused_bias(&c_bs, &level, &at(0.7), 12.0, &NOISE)
            .is_none());
    }
}
