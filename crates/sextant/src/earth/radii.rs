//! Principal radii of curvature of the WGS84 ellipsoid.
//!
//! Meridian `R_M = a (1 − e²) / (1 − e² sin² φ)^{3/2}` and transverse (prime vertical)
//! `R_N = a / (1 − e² sin² φ)^{1/2}` (e.g. Groves 2nd ed. eqs. 2.105–2.106; NIMA TR8350.2
//! §4 uses the same `N`).

use super::error::EarthError;
use super::geodetic::Lla;
use super::wgs84::{ECCENTRICITY_SQ, SEMI_MAJOR_AXIS_M};
use crate::math::{abs, sin, sqrt};
use core::f64::consts::FRAC_PI_2;

/// The two principal radii of curvature at a geodetic latitude, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Radii {
    /// Meridian radius of curvature `R_M` (north–south), m.
    pub meridian_m: f64,
    /// Transverse (prime-vertical) radius of curvature `R_N` (east–west), m.
    pub transverse_m: f64,
}

impl Radii {
    /// Radii at the latitude of `at`.
    #[inline]
    pub fn at(at: &Lla) -> Self {
        Self::at_valid_latitude(at.lat_rad())
    }

    /// Radii at geodetic latitude `lat_rad`.
    ///
    /// # Errors
    /// [`EarthError::LatitudeOutOfRange`] when the latitude is not finite or |φ| > π/2.
    pub fn at_latitude(lat_rad: f64) -> Result<Self, EarthError> {
        check_latitude(lat_rad)?;
        Ok(Self::at_valid_latitude(lat_rad))
    }

    /// Radii at a latitude already known to be valid.
    #[inline]
    pub(crate) fn at_valid_latitude(lat_rad: f64) -> Self {
        Self::from_sin_lat(sin(lat_rad))
    }

    /// Radii from the sine of the geodetic latitude.
    #[inline]
    pub(crate) fn from_sin_lat(s: f64) -> Self {
        let w2 = 1.0 - ECCENTRICITY_SQ * s * s;
        let transverse_m = SEMI_MAJOR_AXIS_M / sqrt(w2);
        Self {
            meridian_m: transverse_m * (1.0 - ECCENTRICITY_SQ) / w2,
            transverse_m,
        }
    }
}

/// `Ok` for a finite latitude in [−π/2, π/2].
pub(crate) fn check_latitude(lat_rad: f64) -> Result<(), EarthError> {
    if lat_rad.is_finite() && abs(lat_rad) <= FRAC_PI_2 {
        Ok(())
    } else {
        Err(EarthError::LatitudeOutOfRange { lat_rad })
    }
}
