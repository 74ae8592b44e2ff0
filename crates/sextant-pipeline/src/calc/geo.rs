//! Geodetic calculators on WGS84: LLA ↔ ECEF (exact inverse, Vermeille 2011), local NED/ENU
//! coordinates about a reference point (exact, not flat-Earth), the meridian and transverse
//! radii of curvature, and normal gravity (Somigliana with the TR8350.2 height correction).
//! Degrees and metres at this interface, radians inside the core.

use anyhow::{Context, Result};
use sextant::earth::{normal_gravity, Ecef, Lla, LocalTangentPlane, Radii};

/// Height of a position given without one: on the ellipsoid, m.
pub const DEFAULT_ALT_M: f64 = 0.0;

/// A geodetic position: latitude and longitude in degrees, height above the WGS84 ellipsoid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeodeticDeg {
    /// Geodetic latitude, degrees [−90, 90].
    pub lat_deg: f64,
    /// Longitude, degrees.
    pub lon_deg: f64,
    /// Height above the WGS84 ellipsoid, m.
    pub alt_m: f64,
}

impl GeodeticDeg {
    fn lla(&self) -> Result<Lla> {
        Ok(Lla::from_degrees(self.lat_deg, self.lon_deg, self.alt_m)?)
    }
}

/// An ECEF position, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EcefM {
    /// x, m.
    pub x_m: f64,
    /// y, m.
    pub y_m: f64,
    /// z, m.
    pub z_m: f64,
}

/// A point's coordinates in the local tangent plane of a reference point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalCoordinates {
    /// North, m.
    pub north_m: f64,
    /// East, m.
    pub east_m: f64,
    /// Down, m.
    pub down_m: f64,
    /// The same point as ENU (east, north, up), m.
    pub enu_m: [f64; 3],
    /// Straight-line distance from the reference, m.
    pub range_m: f64,
}

/// Radii of curvature at a latitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadiiM {
    /// Meridian radius R_M, m.
    pub meridian_m: f64,
    /// Transverse (prime vertical) radius R_N, m.
    pub transverse_m: f64,
}

/// Geodetic position → ECEF.
pub fn lla_to_ecef(p: &GeodeticDeg) -> Result<EcefM> {
    let e = p.lla().context("invalid position")?.to_ecef();
    Ok(EcefM {
        x_m: e.x(),
        y_m: e.y(),
        z_m: e.z(),
    })
}

/// ECEF → geodetic position (exact).
pub fn ecef_to_lla(e: &EcefM) -> Result<GeodeticDeg> {
    let p = Ecef::new(e.x_m, e.y_m, e.z_m)
        .to_lla()
        .context("invalid ECEF position")?;
    Ok(GeodeticDeg {
        lat_deg: p.lat_deg(),
        lon_deg: p.lon_deg(),
        alt_m: p.alt_m(),
    })
}

/// NED and ENU coordinates of `point` about `reference`.
pub fn local_coordinates(point: &GeodeticDeg, reference: &GeodeticDeg) -> Result<LocalCoordinates> {
    let origin = reference.lla().context("invalid reference position")?;
    let ned = LocalTangentPlane::new(origin).lla_to_ned(&point.lla().context("invalid position")?);
    let enu = ned.to_enu();
    Ok(LocalCoordinates {
        north_m: ned.north(),
        east_m: ned.east(),
        down_m: ned.down(),
        enu_m: [enu.east(), enu.north(), enu.up()],
        range_m: ned.norm(),
    })
}

/// Meridian and transverse radii of curvature at `lat_deg`.
pub fn radii(lat_deg: f64) -> Result<RadiiM> {
    let r = Radii::at_latitude(lat_deg.to_radians()).context("invalid latitude")?;
    Ok(RadiiM {
        meridian_m: r.meridian_m,
        transverse_m: r.transverse_m,
    })
}

/// WGS84 normal gravity at a latitude and height, m/s².
pub fn gravity_m_s2(lat_deg: f64, alt_m: f64) -> Result<f64> {
    normal_gravity(lat_deg.to_radians(), alt_m).context("invalid input")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_bad_inputs() {
        let p = GeodeticDeg {
            lat_deg: -33.9,
            lon_deg: -151.2,
            alt_m: -20.0,
        };
        let back = ecef_to_lla(&lla_to_ecef(&p).unwrap()).unwrap();
        assert!((back.lat_deg - p.lat_deg).abs() < 1e-9 && (back.alt_m - p.alt_m).abs() < 1e-6);
        assert!(format!("{:#}", gravity_m_s2(95.0, 0.0).unwrap_err()).contains("95 deg"));
        assert!(radii(f64::NAN).is_err());
        let inf = EcefM {
            x_m: f64::INFINITY,
            y_m: 0.0,
            z_m: 0.0,
        };
        assert!(ecef_to_lla(&inf).is_err());
        let north = GeodeticDeg {
            lat_deg: 45.001,
            lon_deg: 7.0,
            alt_m: 0.0,
        };
        let origin = GeodeticDeg {
            lat_deg: 45.0,
            ..north
        };
        let l = local_coordinates(&north, &origin).unwrap();
        assert!(l.north_m > 100.0 && l.east_m.abs() < 1e-6 && l.enu_m[2] == -l.down_m);
    }
}
