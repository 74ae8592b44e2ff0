//! One strapdown mechanization step in geodetic NED coordinates (primer sections 1.7 and 2.5,
//! eq. 2.23–2.27 in their full Earth-referenced form).
//!
//! # Algorithm
//! A three-stage scheme in the manner of Shin (2001, UCGE report 20156, section 2.3) and Savage
//! (1998, JGCD 21(1)–(2)), as also used by KF-GINS (i2Nav-WHU): velocity first, then position,
//! then attitude, with the navigation-frame quantities taken at the middle of the interval
//! (t_{k−1}, t_k]:
//!
//! 0. **Mid-interval extrapolation.** Latitude, height and velocity at t_{k−½} are
//!    extrapolated from the last two states, `x_{k−½} = x_{k−1} + (x_{k−1} − x_{k−2}) · dt_k /
//!    (2 dt_{k−1})` (the first step after a reset uses `x_{k−1}`), and `ω_ie^n`, `ω_en^n`,
//!    normal gravity `γ` (WGS84) and the radii of curvature are evaluated there once
//!    ([`LocalEarth`], one `sin_cos` of the latitude). `ζ = (ω_ie^n + ω_en^n) dt`.
//! 1. **Velocity** (eq. 2.25–2.26 in full NED form), with the compensated body increment
//!    `Δv_k'` resolved in the body frame at t_{k−1}:
//!    `v_k = v_{k−1} + [I − ½ ζ×] C_nb,k−1 Δv_k' + [γ^n − (2 ω_ie^n + ω_en^n) × v_{k−½}] dt`.
//! 2. **Position** (eq. 2.27) with the trapezoidal velocity `v̄ = (v_{k−1} + v_k)/2` and the
//!    curvature at the mid-interval: `(φ, λ, h)_k = (φ, λ, h)_{k−1} + ṗ(v̄) dt`
//!    ([`LocalEarth::position_rate`]).
//! 3. **Attitude** (eq. 2.23–2.24): `q_nb,k = exp(−ζ) ⊗ q_nb,k−1 ⊗ exp(φ_k)`, the body
//!    rotation vector `φ_k` applied by [`crate::attitude::integrate_delta_theta`], then the
//!    rotation of the navigation frame itself (Earth rate plus transport rate).
//!
//! Every term is second-order accurate in `dt`; the difference between the extrapolated and
//! the true mid-interval values is O(dt²) and enters only the small Earth-related terms. With
//! exact increments at 200 Hz the error is below 1e-4 m and 1e-10 rad over ten minutes of
//! dynamic flight (tests/ins_truth.rs).

use nalgebra::{UnitQuaternion, Vector3};

use super::coning_sculling::{coning_correction, rotation_compensation, sculling_correction};
use super::error::{check_finite3, InsError};
use super::{Compensation, ImuIncrement, InsState};
use crate::attitude::integrate_delta_theta;
use crate::earth::{Lla, LocalEarth, Ned};
use nalgebra::Quaternion;

/// The part of the previous step the next one needs: its increment (for the two-sample
/// corrections) and the state it started from (for the mid-interval extrapolation).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Previous {
    increment: ImuIncrement,
    lat_rad: f64,
    alt_m: f64,
    v_ned_m_s: Vector3<f64>,
}

/// The strapdown integrator: advances an [`InsState`] by one IMU increment at a time and
/// remembers what the two-sample corrections and the extrapolation need from the last step.
///
/// After an outside change of the state (a filter correction), the memory still refers to the
/// uncorrected trajectory; call [`Mechanization::reset`] if the change is large.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mechanization {
    compensation: Compensation,
    previous: Option<Previous>,
}

impl Mechanization {
    /// An integrator with no history, applying `compensation` to every increment.
    pub fn new(compensation: Compensation) -> Self {
        Self {
            compensation,
            previous: None,
        }
    }

    /// The compensation applied to the increments.
    pub fn compensation(&self) -> Compensation {
        self.compensation
    }

    /// Forgets the history: the next step uses no two-sample terms and evaluates the
    /// navigation-frame rates for the velocity update at the start of its interval.
    pub fn reset(&mut self) {
        self.previous = None;
    }

    /// The body rotation vector and velocity increment after coning and sculling
    /// compensation (section 2.5.1).
    fn compensate(&self, inc: &ImuIncrement) -> (Vector3<f64>, Vector3<f64>) {
        let (dth, dv) = (&inc.delta_theta_b_rad, &inc.delta_v_b_m_s);
        match (self.compensation, &self.previous) {
            (Compensation::Precompensated, _) => (*dth, *dv),
            (Compensation::TwoSample, None) => (*dth, dv + rotation_compensation(dth, dv)),
            (Compensation::TwoSample, Some(p)) => {
                let (pth, pdv) = (&p.increment.delta_theta_b_rad, &p.increment.delta_v_b_m_s);
                (
                    dth + coning_correction(pth, dth),
                    dv + rotation_compensation(dth, dv) + sculling_correction(pth, pdv, dth, dv),
                )
            }
        }
    }

    /// Advances `state` over the interval of `inc`.
    ///
    /// # Errors
    /// [`InsError::NonPositiveDt`], [`InsError::NonFinite`] for a NaN or infinite increment or
    /// state component, [`InsError::Earth`] if the position leaves the valid range. On error
    /// neither `state` nor the integrator's memory changes.
    pub fn step(&mut self, state: &mut InsState, inc: &ImuIncrement) -> Result<(), InsError> {
        inc.validate()?;
        state.validate()?;
        let dt = inc.dt_s;
        let (phi, dv_b) = self.compensate(inc);
        let (lat0, lon0, h0) = (state.lla.lat_rad(), state.lla.lon_rad(), state.lla.alt_m());
        let v0 = state.v_ned_m_s;

        // 1. Velocity, with the rates extrapolated to the mid-interval.
        let (lat_x, h_x, v_x) = match &self.previous {
            Some(p) => {
                let a = 0.5 * dt / p.increment.dt_s;
                (
                    lat0 + a * (lat0 - p.lat_rad),
                    h0 + a * (h0 - p.alt_m),
                    v0 + a * (v0 - p.v_ned_m_s),
                )
            }
            None => (lat0, h0, v0),
        };
        let earth = LocalEarth::at(&Lla::new(lat_x, lon0, h_x)?);
        let w_ie = earth.earth_rate_ned().0;
        let w_en = earth.transport_rate_ned(&Ned(v_x)).0;
        let gamma = earth.gravity_m_s2;
        let zeta = (w_ie + w_en) * dt;
        let dv_f = state.q_nb * dv_b;
        let dv_f = dv_f - 0.5 * zeta.cross(&dv_f);
        let dv_g_cor = (Vector3::new(0.0, 0.0, gamma) - (2.0 * w_ie + w_en).cross(&v_x)) * dt;
        let v1 = v0 + dv_f + dv_g_cor;
        check_finite3("propagated velocity v_ned_m_s", &v1)?;

        // 2. Position (eq. 2.27): trapezoidal velocity, curvature at the mid-interval.
        let v_bar = 0.5 * (v0 + v1);
        let rate = earth.position_rate(&Ned(v_bar));
        let lla1 = Lla::new(
            lat0 + rate.lat_rad_s * dt,
            lon0 + rate.lon_rad_s * dt,
            h0 + rate.alt_m_s * dt,
        )?;

        // 3. Attitude (eq. 2.23–2.24): body rotation, then the navigation frame's rotation ζ.
        let q_body = integrate_delta_theta(&state.q_nb, &phi)?;
        let q1 = UnitQuaternion::new_unchecked(nav_frame_rotation(&zeta) * q_body.quaternion());

        self.previous = Some(Previous {
            increment: *inc,
            lat_rad: lat0,
            alt_m: h0,
            v_ned_m_s: v0,
        });
        *state = InsState {
            lla: lla1,
            v_ned_m_s: v1,
            q_nb: q1,
        };
        Ok(())
    }
}

/// `exp(−ζ)`: the rotation of the navigation frame over the interval, `ζ = ω_in^n dt`, as a
/// quaternion by the series `(1 − |ζ|²/8, −ζ/2 · (1 − |ζ|²/24))`. Its truncation error is
/// `|ζ|⁴/384` (3e-15 even for |ζ| = 1e-3 rad, a 1 s interval at Mach 20) and its norm differs
/// from 1 by O(|ζ|⁴), so the product with a unit quaternion needs no renormalization.
fn nav_frame_rotation(zeta: &Vector3<f64>) -> Quaternion<f64> {
    let a = zeta.norm_squared();
    Quaternion::from_parts(1.0 - a / 8.0, zeta * (-0.5 * (1.0 - a / 24.0)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nav_frame_rotation_matches_the_exact_exponential() {
        for zeta in [
            Vector3::new(3e-7, -1e-8, -2.5e-7),
            Vector3::new(1e-4, 2e-4, -3e-4),
            Vector3::new(0.0, 0.0, 0.0),
        ] {
            let exact = UnitQuaternion::from_scaled_axis(-zeta);
            let series = nav_frame_rotation(&zeta);
            let d = (series - *exact.quaternion()).norm();
            assert!(d < 3e-16, "{zeta}: {d}");
            assert!((series.norm() - 1.0).abs() < 1e-15);
        }
    }
}
