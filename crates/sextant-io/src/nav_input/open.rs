//! Opening an input by what the path is: a gnss-ins-sim folder, a KF-GINS text file, an
//! RTKLIB `.pos`, an MCAP file or ROS 2 bag directory, or a project CSV. For CLIs that take `--imu PATH`, `--gnss PATH`,
//! `--truth PATH`.

use std::path::Path;

use super::error::{NavInputError, NavInputErrorKind};
use super::records::{GnssRecord, ImuRecord, RecordSource, TruthRecord};
use super::{
    is_ros2_bag, GnssCsvReader, GnssInsSim, ImuCsvReader, KfGinsGnssReader, KfGinsImuReader,
    KfGinsNavReader, McapGnssReader, McapImuReader, RtklibPosReader, TruthCsvReader,
};
use crate::sensor_csv::BadRowPolicy;

/// A boxed IMU source.
pub type ImuSource = Box<dyn RecordSource<Item = ImuRecord>>;
/// A boxed GNSS source.
pub type GnssSource = Box<dyn RecordSource<Item = GnssRecord>>;
/// A boxed truth source.
pub type TruthSource = Box<dyn RecordSource<Item = TruthRecord>>;

/// The lower-cased extension of `path`.
fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase()
}

fn unknown(path: &Path, expected: &str) -> NavInputError {
    NavInputError::new(
        &path.display().to_string(),
        0,
        None,
        NavInputErrorKind::Syntax {
            problem: format!("cannot tell the input format from the path; expected {expected}"),
        },
    )
}

/// Opens IMU samples: a ROS 2 bag directory or `.mcap` → its `sensor_msgs/Imu` messages; a
/// folder → gnss-ins-sim (`time.csv`, `gyro-0.csv`, …); `.csv` → the sensor CSV schema
/// ([`ImuCsvReader`]); `.txt`/`.imu` → KF-GINS `imu.txt`.
pub fn open_imu(path: impl AsRef<Path>) -> Result<ImuSource, NavInputError> {
    open_imu_with(path, BadRowPolicy::Stop)
}

/// Like [`open_imu`], with `policy` for bad rows of a sensor CSV
/// ([`ImuCsvReader::open_with`]). Skipping is for sensor CSVs only: with
/// [`BadRowPolicy::Skip`] any other format is an error rather than a flag without effect.
pub fn open_imu_with(
    path: impl AsRef<Path>,
    policy: BadRowPolicy,
) -> Result<ImuSource, NavInputError> {
    let path = path.as_ref();
    let csv = !path.is_dir() && extension(path) == "csv";
    if policy == BadRowPolicy::Skip && !csv {
        return Err(NavInputError::new(
            &path.display().to_string(),
            0,
            None,
            NavInputErrorKind::Syntax {
                problem: "skipping bad rows applies to a sensor CSV (.csv) IMU input only"
                    .to_string(),
            },
        ));
    }
    if is_ros2_bag(path) || extension(path) == "mcap" {
        return Ok(Box::new(McapImuReader::open(path)?));
    }
    if path.is_dir() {
        return Ok(Box::new(GnssInsSim::new(path).imu()?));
    }
    match extension(path).as_str() {
        "csv" => Ok(Box::new(ImuCsvReader::open_with(path, policy)?)),
        "txt" | "imu" => Ok(Box::new(KfGinsImuReader::open(path)?)),
        _ => Err(unknown(
            path,
            "a gnss-ins-sim folder, a sensor CSV (.csv), a KF-GINS IMU file (.txt), an MCAP file (.mcap) or a ROS 2 bag directory",
        )),
    }
}

/// Opens GNSS fixes: a ROS 2 bag directory or `.mcap` → its `sensor_msgs/NavSatFix` messages;
/// a folder → gnss-ins-sim (`gps_time.csv`, `gps-0.csv`, visibility); `.pos` → RTKLIB; `.csv`
/// → the GNSS CSV schema; `.txt`/`.gnss` → KF-GINS `gnss.txt`.
pub fn open_gnss(path: impl AsRef<Path>) -> Result<GnssSource, NavInputError> {
    let path = path.as_ref();
    if is_ros2_bag(path) || extension(path) == "mcap" {
        return Ok(Box::new(McapGnssReader::open(path)?));
    }
    if path.is_dir() {
        return Ok(Box::new(GnssInsSim::new(path).gnss()?));
    }
    match extension(path).as_str() {
        "pos" => Ok(Box::new(RtklibPosReader::open(path)?)),
        "csv" => Ok(Box::new(GnssCsvReader::open(path)?)),
        "txt" | "gnss" => Ok(Box::new(KfGinsGnssReader::open(path)?)),
        _ => Err(unknown(
            path,
            "a gnss-ins-sim folder, an RTKLIB .pos, a GNSS CSV (.csv), a KF-GINS GNSS file (.txt), an MCAP file (.mcap) or a ROS 2 bag directory",
        )),
    }
}

/// Opens truth: a folder → gnss-ins-sim (`ref_*.csv`); `.csv` → the nav-output schema;
/// `.nav` → a KF-GINS solution.
pub fn open_truth(path: impl AsRef<Path>) -> Result<TruthSource, NavInputError> {
    let path = path.as_ref();
    if path.is_dir() {
        return Ok(Box::new(GnssInsSim::new(path).truth()?));
    }
    match extension(path).as_str() {
        "csv" => Ok(Box::new(TruthCsvReader::open(path)?)),
        "nav" => Ok(Box::new(KfGinsNavReader::open(path)?)),
        _ => Err(unknown(
            path,
            "a gnss-ins-sim folder, a nav-schema CSV (.csv) or a KF-GINS solution (.nav)",
        )),
    }
}
