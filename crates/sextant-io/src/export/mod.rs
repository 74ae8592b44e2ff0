//! Writers of navigation tracks for GIS and robotics tools: GPX 1.1 ([`gpx`]), KML 2.2 with a
//! `gx:Track` ([`kml`]) and GeoJSON (RFC 7946, [`geojson`]); time scales and ISO 8601 UTC
//! text in [`time`]; MCAP with ROS 2 `sensor_msgs/Imu`, `nav_msgs/Odometry` and
//! `sensor_msgs/NavSatFix` in [`mcap`] (read back by [`mcap_read`]), and the same as a ROS 2 bag
//! directory (`metadata.yaml` + MCAP) in [`ros2bag`].
//!
//! All take a slice of [`TrackPoint`]s: WGS84 latitude/longitude in degrees, ellipsoidal
//! height in metres, and time as seconds since 1970-01-01 **GPST** (see [`time`]), written out
//! as UTC. GPX and KML mean heights above mean sea level, so their writers write
//! H = h − N with the EGM96 undulation N ([`sextant::earth::geoid`], primer §2.2.1) and say
//! so in the file; GeoJSON (RFC 7946 §3.1.1) and ROS keep the ellipsoidal height.
//! [`rtklib_pos`] writes RTKLIB `.pos` solution files. [`track_read`] reads GPX, KML and GeoJSON tracks back, to ellipsoidal heights.

pub mod geojson;
pub mod gpx;
pub mod kml;
pub mod mcap;
mod mcap_framing;
pub mod mcap_read;
pub mod ros2bag;
pub mod rtklib_pos;
pub mod time;
pub mod track_read;

/// One point of a track.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackPoint {
    /// Seconds since 1970-01-01 00:00:00 in GPS time (no leap seconds), or `None`.
    pub t_gpst_s: Option<f64>,
    /// Latitude, degrees.
    pub lat_deg: f64,
    /// Longitude, degrees.
    pub lon_deg: f64,
    /// Height above the WGS84 ellipsoid, m.
    pub alt_m: f64,
}

/// Errors writing tracks.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// A value that cannot be written.
    #[error("point {index}: {what} = {value} is invalid: expected {expected}")]
    BadValue {
        /// Index of the point.
        index: usize,
        /// Which value.
        what: &'static str,
        /// The value.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
    /// The output failed.
    #[error("writing the track: {0}")]
    Io(#[from] std::io::Error),
}

pub(crate) fn check_point(index: usize, p: &TrackPoint) -> Result<(), ExportError> {
    let bad = |what, value, expected| ExportError::BadValue {
        index,
        what,
        value,
        expected,
    };
    if !(p.lat_deg.is_finite() && (-90.0..=90.0).contains(&p.lat_deg)) {
        return Err(bad("lat_deg", p.lat_deg, "a finite value in [-90, 90]"));
    }
    if !(p.lon_deg.is_finite() && (-180.0..=180.0).contains(&p.lon_deg)) {
        return Err(bad("lon_deg", p.lon_deg, "a finite value in [-180, 180]"));
    }
    if !p.alt_m.is_finite() {
        return Err(bad("alt_m", p.alt_m, "a finite height"));
    }
    if let Some(t) = p.t_gpst_s {
        if !(t.is_finite() && t >= time::GPS_EPOCH_UNIX_S) {
            return Err(bad(
                "t_gpst_s",
                t,
                "a finite time after the GPS epoch (1980-01-06)",
            ));
        }
    }
    Ok(())
}

/// The height above mean sea level (EGM96) of a point checked by [`check_point`].
pub(crate) fn msl_height(index: usize, p: &TrackPoint) -> Result<f64, ExportError> {
    sextant::earth::geoid::msl_height(p.lat_deg.to_radians(), p.lon_deg.to_radians(), p.alt_m)
        .map_err(|_| ExportError::BadValue {
            index,
            what: "lat_deg",
            value: p.lat_deg,
            expected: "a latitude and longitude of the EGM96 grid",
        })
}
