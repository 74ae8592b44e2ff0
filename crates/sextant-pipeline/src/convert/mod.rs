//! Conversions between raw device logs (VectorNav ASCII/binary, UBX, NMEA, mixed on one
//! stream), the sensor CSV schema, a navigation CSV, and track formats (NMEA, VectorNav ASCII,
//! GPX 1.1, KML 2.2 `gx:Track`, GeoJSON, MCAP and ROS 2 bag directories with
//! `sensor_msgs/Imu` and `nav_msgs/Odometry`).
//!
//! Formats come from the extensions ([`infer_input`], [`infer_output`]: `.csv`, `.nmea`,
//! `.vna`, `.vnb`, `.ubx`, `.pos`, `.gpx`, `.kml`, `.geojson`, `.mcap`, a path ending in `/`
//! for a ROS 2 bag directory; anything else is read as a raw log) or are given.
//!
//! **Navigation CSV**: the schema of `ins` output ([`crate::ins::output::COLUMNS`]): `t_s` (or
//! `t_ns`), `lat_deg`, `lon_deg`, `alt_m` (ellipsoidal), optional `vn_m_s, ve_m_s, vd_m_s` and
//! `roll_deg, pitch_deg, yaw_deg`, and optional `t_utc_s`; other columns are ignored, and the
//! older `vel_n_m_s, vel_e_m_s, vel_d_m_s` are still read. A `t_s` ≥ 10⁸ is absolute: seconds
//! since 1970-01-01 in GPS time; a `t_utc_s` column gives UTC instead; otherwise an epoch (UTC
//! Unix seconds of t_s = 0) is added to `t_s`. Rows without a solution (an empty or NaN time,
//! latitude, longitude or height, as `ins` writes before alignment) are skipped and counted
//! ([`Input::unsolved`]).
//!
//! **Heights**: GPX and KML carry heights above mean sea level (EGM96), converted from and to
//! the ellipsoidal heights used everywhere else by `sextant_io::export`; an RTKLIB `.pos` is
//! read as ellipsoidal unless [`ReadOptions::pos_heights`] says otherwise.
//!
//! **Outputs** are written atomically: into a temporary file in the target's folder, renamed
//! over the target only when complete, so a failed run leaves an existing file as it was.
//!
//! **From raw logs** ([`Extractor`]): IMU samples (VectorNav YMR/QMR/MAR/IMU/ACC/GYR/MAG,
//! binary common and IMU groups, UBX ESF-MEAS) become sensor samples (rad/s, m/s², µT; times
//! from the sensor clock — VectorNav `TimeStartup`, UBX `timeTag` — or a given rate for
//! untimed ASCII messages). Positions (VectorNav INS/GPS/ISL, binary INS/GNSS/common, NMEA GGA
//! (RMC if no GGA), UBX NAV-PVT) become navigation points ([`NavPoint`]) with GPS time.
//!
//! **To RINEX** ([`to_rinex`]): a UBX log's RXM-RAWX and RXM-SFRBX become RINEX 3.04
//! observation and navigation files (an output named `.rnx`, `.obs` or `.YYo`).

mod extract;
mod read;
mod read_mcap;
mod read_nav;
mod rinex_out;
mod ros;
mod write;

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use sextant_io::sensor_csv::SensorSample;
use sextant_io::stream::Counters;

pub use extract::{read_raw, Extractor, RawContent};
pub use read::{infer_input, infer_output, read_input, ReadOptions};
pub use rinex_out::{is_rinex_output, nav_path_for, to_rinex, RinexReport};
/// The EGM96 geoid (primer §2.2.1) behind the sea-level heights of GPX, KML and NMEA.
pub use sextant::earth::geoid::{ellipsoidal_height, msl_height, undulation};
pub use sextant_io::nav_input::{GeoidSeparation, PosHeight};
pub use write::{point_utc, vn_ins_line, write_nmea_point, write_output, Output, WriteReport};

/// Gauss → µT.
pub(crate) const UT_PER_GAUSS: f64 = 100.0;
pub use sextant_io::export::time::ABSOLUTE_T_S;
/// The NMEA talker of written sentences unless one is given (gpsd drops `HE`).
pub const DEFAULT_TALKER: &str = "GN";
/// The track name in GPX/KML/GeoJSON unless one is given.
pub const DEFAULT_TRACK_NAME: &str = "sextant";

/// Input formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputFormat {
    /// Raw device log (VectorNav, UBX, NMEA, mixed).
    Raw,
    /// Sensor CSV schema.
    SensorCsv,
    /// Navigation CSV.
    NavCsv,
    /// RTKLIB `.pos` solution.
    Pos,
    /// GPX 1.0/1.1 track, route or waypoints.
    Gpx,
    /// KML 2.2 `gx:Track` or `coordinates`.
    Kml,
    /// GeoJSON LineString, MultiLineString or Point.
    Geojson,
    /// MCAP file or ROS 2 bag directory (`sensor_msgs/Imu`, `sensor_msgs/NavSatFix`).
    Mcap,
}

impl InputFormat {
    /// What the format is, for messages.
    pub fn describe(self) -> &'static str {
        match self {
            InputFormat::Raw => "a raw device log (VectorNav ASCII/binary, UBX, NMEA)",
            InputFormat::SensorCsv => "a sensor CSV (IMU samples)",
            InputFormat::NavCsv => "a navigation CSV",
            InputFormat::Pos => "an RTKLIB .pos solution",
            InputFormat::Gpx => "a GPX track",
            InputFormat::Kml => "a KML track",
            InputFormat::Geojson => "a GeoJSON track",
            InputFormat::Mcap => "an MCAP file or ROS 2 bag (Imu and NavSatFix messages)",
        }
    }
}

/// Output formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputFormat {
    /// Sensor CSV schema.
    SensorCsv,
    /// Navigation CSV.
    NavCsv,
    /// NMEA 0183 (GGA, RMC, HDT).
    Nmea,
    /// VectorNav ASCII ($VNINS for navigation, $VNMAR for sensors).
    VnAscii,
    /// VectorNav binary (common group: time, rates, acceleration; IMU group: magnetic).
    VnBinary,
    /// GPX 1.1.
    Gpx,
    /// KML 2.2 with gx:Track.
    Kml,
    /// GeoJSON.
    Geojson,
    /// MCAP with ROS 2 sensor_msgs/Imu (/imu) and nav_msgs/Odometry (/odom).
    Mcap,
    /// ROS 2 bag directory (metadata.yaml + DIR_0.mcap, the MCAP of `mcap`).
    Ros2bag,
}

/// A navigation point: GPS time since 1970 (absolute) or relative seconds.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NavPoint {
    /// Time, s (absolute GPST since 1970 when ≥ [`ABSOLUTE_T_S`]).
    pub t_s: f64,
    /// Latitude, deg.
    pub lat_deg: f64,
    /// Longitude, deg.
    pub lon_deg: f64,
    /// Ellipsoidal height, m.
    pub alt_m: f64,
    /// Velocity NED, m/s.
    pub vel_ned_m_s: Option<[f64; 3]>,
    /// Yaw, pitch, roll, deg.
    pub ypr_deg: Option<[f64; 3]>,
    /// 1-σ position error north, east, down, m.
    pub sigma_ned_m: Option<[f64; 3]>,
    /// 1-σ velocity error north, east, down, m/s.
    pub sigma_vel_ned_m_s: Option<[f64; 3]>,
    /// 1-σ attitude error yaw, pitch, roll, deg.
    pub sigma_ypr_deg: Option<[f64; 3]>,
    /// The receiver's fix quality, satellites and HDOP, when the point is a receiver's fix.
    pub quality: Option<FixQuality>,
}

/// What a receiver said of the quality of a fix (`None`: not reported).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FixQuality {
    /// GGA fix quality (1 GNSS, 2 DGNSS, 4 RTK fixed, 5 RTK float, 6 estimated).
    pub gga_quality: Option<u8>,
    /// Satellites used.
    pub num_sats: Option<u8>,
    /// Horizontal dilution of precision.
    pub hdop: Option<f64>,
}

/// Decoding statistics of a raw log.
#[derive(Debug, Default, Clone, Copy)]
pub struct RawStats {
    /// Splitter counters.
    pub counters: Counters,
    /// Frames with a valid checksum that could not be decoded.
    pub undecoded: u64,
    /// Untimed IMU messages dropped for lack of a rate.
    pub untimed_dropped: u64,
}

/// What an input file yields.
#[derive(Debug, Default)]
pub struct Input {
    /// The file read.
    pub path: PathBuf,
    /// The format it was read as.
    pub format: Option<InputFormat>,
    /// IMU samples.
    pub samples: Vec<SensorSample>,
    /// Navigation points.
    pub points: Vec<NavPoint>,
    /// Decoding statistics, for a raw log.
    pub raw: Option<RawStats>,
    /// Rows without a solution (no finite time or position) that were skipped.
    pub unsolved: u64,
    /// The bad rows of a sensor CSV skipped under [`ReadOptions::bad_rows`] (a count of 0
    /// otherwise, and for the other formats).
    pub skipped_rows: sextant_io::sensor_csv::SkippedRows,
}

/// `[x, y, z]` as a vector.
pub(crate) fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

/// The lower-case extension of `p` ("" without one).
pub(crate) fn ext(p: &Path) -> String {
    p.extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase()
}
