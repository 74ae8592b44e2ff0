//! File formats and device protocols for Sextant.
//!
//! - [`nav_input`]: streaming readers of GNSS/INS inputs (project CSV, gnss-ins-sim, KF-GINS,
//!   RTKLIB `.pos`) into IMU, GNSS and truth records.
//! - [`sensor_csv`]: the self-describing sensor CSV schema (unit in every column name), a
//!   streaming reader and writers of sensor samples and of general named numeric columns.
//! - [`nmea_out`]: NMEA 0183 GGA/RMC/GSA/GSV sentence writers for `sextant spp --nmea`.
//! - [`rinex`]: RINEX 2/3 observation and navigation readers (gzip and Hatanaka transparent).
//! - [`stream`]: splitting chunked byte streams into VectorNav ASCII/binary, NMEA and UBX
//!   frames, with resynchronization and reject counters.
//! - [`vectornav`], [`nmea`], [`ubx`]: decoding and encoding single frames of each protocol.
//! - [`serial`]: serial ports with framing, reopening with backoff, raw recording/replay.
//! - [`line`](mod@line): the line policy of every text reader (a length limit; a cut last line is
//!   dropped with a warning); [`warnings`]: where such warnings go.
//! - [`timing`]: sensor-time → host-time mapping (drift and lower-envelope offset).
//! - [`export`]: GPX 1.1, KML 2.2 `gx:Track` and GeoJSON track writers; GPST/UTC time scales.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod decimal;
pub mod export;
pub mod line;
pub mod nav_input;
pub mod nmea;
pub mod nmea_out;
pub mod rinex;
pub mod sensor_csv;
pub mod serial;
pub mod stream;
pub mod timing;
pub mod ubx;
pub mod vectornav;
pub mod warnings;
pub mod whole_file;
