//! Sensor CSV: a self-describing, comma-separated format for IMU and magnetometer samples.
//!
//! # Schema
//!
//! The first line is a header naming every column with its unit; each further line is one
//! sample. Fields are separated by `,` with no quoting; lines end in LF or CR LF; blank lines are
//! skipped; spaces or tabs around a field are ignored; a UTF-8 byte-order mark is ignored.
//! Columns may come in any order.
//!
//! | column | unit | notes |
//! |---|---|---|
//! | `t_s` | s | decimal; **or** `t_ns`: integer nanoseconds (exactly one time column) |
//! | `gyr_x_rad_s`, `gyr_y_rad_s`, `gyr_z_rad_s` | rad/s | or suffix `deg_s` (°/s) |
//! | `acc_x_m_s2`, `acc_y_m_s2`, `acc_z_m_s2` | m/s² | or `g`, `mg` (g = 9.80665 m/s² exactly); specific force |
//! | `mag_x_uT`, `mag_y_uT`, `mag_z_uT` | µT | or `nT`, `gauss` (100 µT), `mG` (0.1 µT) |
//! | any other name | – | an *extra* f64 column kept by name (e.g. `ref_qw`, `movement`) |
//!
//! - Each sensor (gyroscope, accelerometer, magnetometer) is optional, but if one axis is
//!   present all three must be, in one unit. A column named `gyr_`/`acc_`/`mag_` + `x`/`y`/`z`
//!   (+ `_unit`) is a sensor column and its unit suffix must be one listed above
//!   (case-insensitive); anything else is an extra. Column names must be unique.
//! - Values are read into the library's units: rad/s, m/s² and µT; time into f64 seconds
//!   (`t_ns` is divided by 10⁹, correctly rounded for |t| up to about 104 days).
//! - **Time** must be present on every line and must not decrease (equal times are allowed).
//! - **NaN policy**: time and sensor fields must be finite numbers; NaN, infinity or an empty
//!   field there is an error. Extra columns accept any f64 including `NaN`/`nan` and `inf`;
//!   an empty extra field reads as NaN. Writers write NaN as `NaN`.
//! - Numbers use Rust float syntax (`1.5`, `-2e-3`, `.5`). Writers use the shortest text that
//!   reads back to the same f64 (`ryu`), so writing and reading in library units is bit-exact.
//! - Every error names the source, the 1-based line (header = 1), the column and the problem.
//!   A reader stops at the first bad data row, or, under [`BadRowPolicy::Skip`], skips and
//!   counts bad rows and reports the count and their first lines ([`SkippedRows`]).
//!
//! # Reading and writing
//!
//! [`SensorCsvReader`] streams [`SensorSample`]s from any `BufRead` in constant memory,
//! reusing the caller's sample. [`SensorCsvWriter`] writes samples ([`SensorLayout`] picks
//! sensors, units and extras) on top of [`NumericCsvWriter`], which writes any named f64
//! columns (e.g. navigation results).

mod bad_rows;
mod error;
mod number_text;
mod reader;
mod schema;
mod writer;

use nalgebra::Vector3;

pub use bad_rows::{BadRowPolicy, SkippedRows, SKIPPED_LINES_KEPT};
pub use error::{CsvError, CsvErrorKind};
pub use reader::SensorCsvReader;
pub use schema::{
    AccelUnit, ExtraColumn, GyroUnit, MagUnit, SensorSchema, SensorUnit, TimeUnit, Triad,
};
pub use writer::{ColumnFormat, NumericCsvWriter, SensorCsvWriter, SensorLayout, MAX_DECIMALS};

/// One sample, in library units. Reused across reads: [`SensorCsvReader::read_sample`]
/// overwrites every field and resizes `extras` only when its length differs from the schema's.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SensorSample {
    /// Time, s.
    pub t_s: f64,
    /// Angular rate, rad/s, sensor frame (if the file has gyroscope columns).
    pub gyr_rad_s: Option<Vector3<f64>>,
    /// Specific force, m/s², sensor frame (if the file has accelerometer columns).
    pub acc_m_s2: Option<Vector3<f64>>,
    /// Magnetic flux density, µT, sensor frame (if the file has magnetometer columns).
    pub mag_ut: Option<Vector3<f64>>,
    /// Extra columns, indexed like [`SensorSchema::extras`].
    pub extras: Vec<f64>,
}
