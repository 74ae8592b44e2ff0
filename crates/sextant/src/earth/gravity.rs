//! WGS84 normal gravity and a J2 plumb-bob gravity model.
//!
//! * [`normal_gravity_on_ellipsoid`]: Somigliana's closed formula
//!   `γ(φ) = γ_e (1 + k sin² φ) / √(1 − e² sin² φ)` (NIMA TR8350.2 eq. 4-1), exact on the
//!   ellipsoid for the WGS84 level ellipsoid.
//! * [`normal_gravity`]: above (or below) the ellipsoid with TR8350.2's second-order Taylor
//!   series in height (eq. 4-3),
//!   `γ_h = γ [1 − 2/a (1 + f + m − 2 f sin² φ) h + 3 h² / a²]`. TR8350.2 recommends it for
//!   small heights: it stays within about 1e-6 m/s² of the exact normal field up to a few tens
//!   of kilometres (aircraft, balloons); at orbital heights it is wrong and
//!   [`plumb_bob_gravity_ecef`] should be used instead.
//! * [`gravity_ned`] / [`gravity_ecef`]: that magnitude along the ellipsoid normal, i.e.
//!   `(0, 0, γ(φ, h))` in NED (the deflection of the normal field's direction from the
//!   ellipsoid normal above the surface, about 1e-5 rad at 10 km, is neglected).
//! * [`plumb_bob_gravity_ecef`]: gravitation of a J2 Earth plus the centrifugal term of
//!   Earth rotation, `g = −GM/r³ [r + 1.5 J2 (a/r)² ((1 − 5z²/r²) x, (1 − 5z²/r²) y,
//!   (3 − 5z²/r²) z)] + ω² (x, y, 0)` (Groves 2nd ed. eqs. 2.133 and 2.142). It omits J4 and
//!   higher terms (4e-5 m/s² at the equator, 1.2e-4 m/s² at the poles, in magnitude) but
//!   is valid at any height outside the Earth.

use super::error::EarthError;
use super::frames::{Ecef, Ned};
use super::geodetic::Lla;
use super::local::c_ne;
use super::radii::check_latitude;
use super::wgs84::{
    ECCENTRICITY_SQ, FLATTENING, GAMMA_EQUATOR_M_S2, GM_M3_PER_S2, GRAVITY_RATIO_M, J2,
    OMEGA_IE_RAD_S, SEMI_MAJOR_AXIS_M, SOMIGLIANA_K,
};
use crate::math::{sin, sqrt};

/// Normal gravity on the WGS84 ellipsoid at geodetic latitude `lat_rad`, m/s² (Somigliana,
/// TR8350.2 eq. 4-1).
///
/// # Errors
/// [`EarthError::LatitudeOutOfRange`] when the latitude is not finite or |φ| > π/2.
pub fn normal_gravity_on_ellipsoid(lat_rad: f64) -> Result<f64, EarthError> {
    check_latitude(lat_rad)?;
    Ok(somigliana(lat_rad))
}

/// Normal gravity at geodetic latitude `lat_rad` and height `alt_m` above the ellipsoid,
/// m/s² (TR8350.2 eq. 4-3; good to about 1e-6 m/s² up to a few tens of km).
///
/// # Errors
/// [`EarthError::LatitudeOutOfRange`], or [`EarthError::NonFiniteAltitude`] for a NaN or
/// infinite height.
pub fn normal_gravity(lat_rad: f64, alt_m: f64) -> Result<f64, EarthError> {
    check_latitude(lat_rad)?;
    if !alt_m.is_finite() {
        return Err(EarthError::NonFiniteAltitude { alt_m });
    }
    Ok(normal_gravity_valid(lat_rad, alt_m))
}

/// The normal gravity vector at `at` in its NED frame: `(0, 0, γ(φ, h))`, m/s².
pub fn gravity_ned(at: &Lla) -> Ned {
    Ned::new(0.0, 0.0, normal_gravity_valid(at.lat_rad(), at.alt_m()))
}

/// The normal gravity vector at `at` resolved in ECEF, m/s².
pub fn gravity_ecef(at: &Lla) -> Ecef {
    Ecef(c_ne(at).transpose() * gravity_ned(at).0)
}

/// Smallest geocentric radius (m) accepted by the J2 models: about 50 km below the polar
/// surface. Deeper inside, the exterior-potential expansion has no meaning.
pub const J2_MODEL_MIN_RADIUS_M: f64 = 6_300_000.0;

/// Gravitation (mass attraction only) of the WGS84 Earth truncated after the J2 zonal harmonic,
/// at the ECEF position `p`, resolved in ECEF, m/s² (Groves, *Principles of GNSS, Inertial, and
/// Multisensor Integrated Navigation Systems*, 2nd ed., eq. 2.142):
///
/// γ = −(GM/r³) [x (1 + k (1 − 5z²/r²)), y (1 + k (1 − 5z²/r²)), z (1 + k (3 − 5z²/r²))],
/// k = (3/2) J2 (a/r)².
///
/// Where it applies: this is the exterior field to order J2, the model for high altitude and
/// orbit, where normal gravity's second-order height correction (valid for h ≪ a) breaks down.
/// The neglected J4, J6, … terms fall off as (a/r)⁶; on the ellipsoid the J2 gravity differs
/// from WGS84 normal gravity by up to 1.2e-4 m/s² (at the poles), so near the surface prefer
/// [`normal_gravity`].
///
/// # Errors
/// [`EarthError::NonFinitePosition`] for a NaN or infinite component;
/// [`EarthError::InsideEarth`] below [`J2_MODEL_MIN_RADIUS_M`].
pub fn gravitation_j2_ecef(p: &Ecef) -> Result<Ecef, EarthError> {
    if !p.is_finite() {
        return Err(EarthError::NonFinitePosition {
            x_m: p.x(),
            y_m: p.y(),
            z_m: p.z(),
        });
    }
    let r2 = p.0.norm_squared();
    let r = sqrt(r2);
    if r < J2_MODEL_MIN_RADIUS_M {
        return Err(EarthError::InsideEarth { radius_m: r });
    }
    let z2_r2 = p.z() * p.z() / r2;
    let k = 1.5 * J2 * SEMI_MAJOR_AXIS_M * SEMI_MAJOR_AXIS_M / r2;
    let scale = -GM_M3_PER_S2 / (r2 * r);
    let horizontal = scale * (1.0 + k * (1.0 - 5.0 * z2_r2));
    Ok(Ecef::new(
        horizontal * p.x(),
        horizontal * p.y(),
        scale * (1.0 + k * (3.0 - 5.0 * z2_r2)) * p.z(),
    ))
}

/// Plumb-bob gravity at the ECEF position `p`, resolved in ECEF, m/s²: the J2 gravitation of
/// [`gravitation_j2_ecef`] plus the centrifugal acceleration of the rotating Earth,
/// g = γ − ω_ie × (ω_ie × r) (Groves eq. 2.143).
///
/// # Errors
/// As [`gravitation_j2_ecef`].
pub fn plumb_bob_gravity_ecef(p: &Ecef) -> Result<Ecef, EarthError> {
    let w2 = OMEGA_IE_RAD_S * OMEGA_IE_RAD_S;
    Ok(gravitation_j2_ecef(p)? + Ecef::new(w2 * p.x(), w2 * p.y(), 0.0))
}

fn somigliana(lat_rad: f64) -> f64 {
    somigliana_from_sin_sq(sin(lat_rad) * sin(lat_rad))
}

fn somigliana_from_sin_sq(s2: f64) -> f64 {
    GAMMA_EQUATOR_M_S2 * (1.0 + SOMIGLIANA_K * s2) / sqrt(1.0 - ECCENTRICITY_SQ * s2)
}

fn normal_gravity_valid(lat_rad: f64, alt_m: f64) -> f64 {
    normal_gravity_from_sin_lat(sin(lat_rad), alt_m)
}

/// [`normal_gravity`] from the sine of a valid latitude and a finite height.
#[inline]
pub(crate) fn normal_gravity_from_sin_lat(s: f64, alt_m: f64) -> f64 {
    let s2 = s * s;
    let a = SEMI_MAJOR_AXIS_M;
    let linear = 2.0 / a * (1.0 + FLATTENING + GRAVITY_RATIO_M - 2.0 * FLATTENING * s2);
    somigliana_from_sin_sq(s2) * (1.0 - linear * alt_m + 3.0 * alt_m * alt_m / (a * a))
}
