//! WGS84, reference frames, radii of curvature, Earth and transport rate, normal gravity
//! (primer §2.1–2.2 and the position integration of §2.5.3).
//!
//! * [`wgs84`]: the ellipsoid and gravity constants of NIMA TR8350.2.
//! * [`frames`]: frame-typed vectors [`Ecef`], [`Ned`], [`Enu`] (no mixing without an
//!   explicit conversion).
//! * [`geodetic`]: [`Lla`] and the exact geodetic ↔ ECEF conversions.
//! * [`local`]: `C_ne`, vector rotations, local tangent-plane coordinates.
//! * [`radii`]: meridian and transverse radii of curvature.
//! * [`rates`]: Earth rate, transport rate, geodetic position rate.
//! * [`gravity`]: normal gravity (Somigliana + height correction) and the J2 gravitation and
//!   plumb-bob gravity models for high altitude.
//! * [`magnetic`]: World Magnetic Model 2025/2020, WMMHR2025 and IGRF-14.
//! * [`geoid`]: EGM96 geoid undulation and mean-sea-level height.
//!
//! All angles are radians and lengths metres; degrees only through
//! [`Lla::from_degrees`] / [`Lla::lat_deg`].
//!
//! ```
//! use sextant::earth::{Lla, LocalTangentPlane};
//! let origin = Lla::from_degrees(45.0, 7.0, 300.0)?;
//! let p = Lla::from_degrees(45.001, 7.0, 300.0)?;
//! let ned = LocalTangentPlane::new(origin).lla_to_ned(&p);
//! assert!((ned.north() - 111.13).abs() < 0.01); // ~111 m per 0.001° of latitude
//! let back = p.to_ecef().to_lla()?;
//! assert!((back.lat_rad() - p.lat_rad()).abs() < 1e-14);
//! # Ok::<(), sextant::earth::EarthError>(())
//! ```

pub mod error;
pub mod frames;
pub mod geodetic;
pub mod geoid;
pub mod gravity;
pub mod local;
pub mod magnetic;
pub mod radii;
pub mod rates;
pub mod wgs84;

pub use error::EarthError;
pub use frames::{Ecef, Enu, Ned};
pub use geodetic::Lla;
pub use gravity::{
    gravitation_j2_ecef, gravity_ecef, gravity_ned, normal_gravity, normal_gravity_on_ellipsoid,
    plumb_bob_gravity_ecef,
};
pub use local::{c_enu_e, c_ne, LocalTangentPlane};
pub use radii::Radii;
pub use rates::{
    earth_rate_ned, position_rate, transport_rate_ned, LocalEarth, PositionRate, OMEGA_IE_E,
};
