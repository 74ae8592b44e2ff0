//! Earth rate, transport rate and the geodetic position rate.
//!
//! * Earth rate `ω_ie`: `(0, 0, ω)` in ECEF, `(ω cos φ, 0, −ω sin φ)` in NED.
//! * Transport rate `ω_en^n`, the turn rate of the NED frame as it is carried over the curved
//!   Earth with NED velocity `v = (v_n, v_e, v_d)` at latitude φ and height h:
//!   `(v_e / (R_N + h), −v_n / (R_M + h), −v_e tan φ / (R_N + h))`.
//! * Position rate: `φ̇ = v_n / (R_M + h)`, `λ̇ = v_e / ((R_N + h) cos φ)`, `ḣ = −v_d`.
//!
//! (Groves 2nd ed. eqs. 2.123, 5.44 and 5.56; Titterton & Weston 2nd ed. §3.5.) The transport
//! and position rates have a `1/cos φ` singularity at the poles: within a few metres of a pole
//! they grow without bound, and a wander-azimuth or ECEF mechanization is needed there.

use super::frames::{Ecef, Ned};
use super::geodetic::Lla;
use super::gravity::normal_gravity_from_sin_lat;
use super::radii::Radii;
use super::wgs84::OMEGA_IE_RAD_S;
use crate::math::sin_cos;

/// Earth's rotation rate `ω_ie^e` resolved in ECEF, rad/s.
pub const OMEGA_IE_E: Ecef = Ecef::new(0.0, 0.0, OMEGA_IE_RAD_S);

/// Earth's rotation rate `ω_ie^n` resolved in the NED frame at `at`, rad/s.
pub fn earth_rate_ned(at: &Lla) -> Ned {
    let (s, c) = sin_cos(at.lat_rad());
    earth_rate_from(s, c)
}

/// Transport rate `ω_en^n` (rad/s, NED) for NED velocity `v_ned` (m/s) at `at`.
pub fn transport_rate_ned(at: &Lla, v_ned: &Ned) -> Ned {
    LocalEarth::at(at).transport_rate_ned(v_ned)
}

/// Rates of change of geodetic latitude, longitude and height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionRate {
    /// `φ̇`, rad/s.
    pub lat_rad_s: f64,
    /// `λ̇`, rad/s.
    pub lon_rad_s: f64,
    /// `ḣ`, m/s (positive up).
    pub alt_m_s: f64,
}

/// Geodetic position rate for NED velocity `v_ned` (m/s) at `at`.
pub fn position_rate(at: &Lla, v_ned: &Ned) -> PositionRate {
    LocalEarth::at(at).position_rate(v_ned)
}

fn earth_rate_from(sin_lat: f64, cos_lat: f64) -> Ned {
    Ned::new(OMEGA_IE_RAD_S * cos_lat, 0.0, -OMEGA_IE_RAD_S * sin_lat)
}

/// The Earth terms a strapdown step needs at one geodetic position — the radii of curvature
/// plus height, Earth rate, transport and position rates, normal gravity — from a single
/// `sin_cos` of the latitude (tan φ as sin φ / cos φ), instead of one evaluation per term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalEarth {
    /// sin φ.
    pub sin_lat: f64,
    /// cos φ.
    pub cos_lat: f64,
    /// `R_M + h`, m.
    pub meridian_plus_h_m: f64,
    /// `R_N + h`, m.
    pub transverse_plus_h_m: f64,
    /// Normal gravity `γ(φ, h)`, m/s² (as [`crate::earth::normal_gravity`]).
    pub gravity_m_s2: f64,
}

impl LocalEarth {
    /// The terms at `at`.
    #[inline]
    pub fn at(at: &Lla) -> Self {
        let (s, c) = sin_cos(at.lat_rad());
        let h = at.alt_m();
        let radii = Radii::from_sin_lat(s);
        Self {
            sin_lat: s,
            cos_lat: c,
            meridian_plus_h_m: radii.meridian_m + h,
            transverse_plus_h_m: radii.transverse_m + h,
            gravity_m_s2: normal_gravity_from_sin_lat(s, h),
        }
    }

    /// Earth rate `ω_ie^n`, rad/s.
    #[inline]
    pub fn earth_rate_ned(&self) -> Ned {
        earth_rate_from(self.sin_lat, self.cos_lat)
    }

    /// Transport rate `ω_en^n` for NED velocity `v_ned`, rad/s.
    #[inline]
    pub fn transport_rate_ned(&self, v_ned: &Ned) -> Ned {
        let r_n = self.transverse_plus_h_m;
        Ned::new(
            v_ned.east() / r_n,
            -v_ned.north() / self.meridian_plus_h_m,
            -v_ned.east() * self.sin_lat / (self.cos_lat * r_n),
        )
    }

    /// Geodetic position rate for NED velocity `v_ned`.
    #[inline]
    pub fn position_rate(&self, v_ned: &Ned) -> PositionRate {
        PositionRate {
            lat_rad_s: v_ned.north() / self.meridian_plus_h_m,
            lon_rad_s: v_ned.east() / (self.transverse_plus_h_m * self.cos_lat),
            alt_m_s: -v_ned.down(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::earth::normal_gravity;

    /// The fused terms against each term evaluated on its own from the latitude.
    #[test]
    fn local_earth_matches_the_separate_evaluations() {
        for (lat_deg, alt_m) in [(0.0, 0.0), (32.0, 25.0), (-47.5, 1500.0), (89.9, -30.0)] {
            let at = Lla::from_degrees(lat_deg, 8.0, alt_m).unwrap();
            let e = LocalEarth::at(&at);
            let lat = at.lat_rad();
            let radii = Radii::at(&at);
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * b.abs().max(1e-300);
            assert!(close(e.meridian_plus_h_m, radii.meridian_m + alt_m));
            assert!(close(e.transverse_plus_h_m, radii.transverse_m + alt_m));
            assert!(close(e.gravity_m_s2, normal_gravity(lat, alt_m).unwrap()));
            let v = Ned::new(12.0, -7.0, 0.5);
            let w_en = e.transport_rate_ned(&v);
            let r_n = radii.transverse_m + alt_m;
            assert!(close(w_en.north(), -7.0 / r_n));
            assert!(close(w_en.east(), -12.0 / (radii.meridian_m + alt_m)));
            assert!(close(w_en.down(), 7.0 * lat.tan() / r_n));
            let rate = e.position_rate(&v);
            assert!(close(rate.lon_rad_s, -7.0 / (r_n * lat.cos())));
            let w_ie = e.earth_rate_ned();
            assert!(close(w_ie.north(), OMEGA_IE_RAD_S * lat.cos()));
        }
    }
}
