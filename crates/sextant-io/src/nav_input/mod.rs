//! Streaming readers of GNSS/INS inputs: IMU samples, GNSS fixes and truth from the project's
//! CSV schemas and from other tools' files as they are (gnss-ins-sim folders, KF-GINS
//! configuration and text files, RTKLIB `.pos` solutions). See `docs/ins_inputs.md`.
//!
//! Every reader streams in constant memory (one reused line buffer, no allocation per record),
//! returns records in library units with their source line, and reports every problem as a
//! [`NavInputError`] naming the file, the line, the field and what was wrong. Non-finite
//! values are errors; so are times that go backwards (IMU times must increase).
//!
//! | source | IMU | GNSS | truth |
//! |---|---|---|---|
//! | gnss-ins-sim folder | [`GnssInsSim::imu`] | [`GnssInsSim::gnss`] | [`GnssInsSim::truth`] |
//! | KF-GINS | [`KfGinsImuReader`] (`imu.txt`) | [`KfGinsGnssReader`] (`gnss.txt`) | [`KfGinsNavReader`] (`.nav`) |
//! | RTKLIB | – | [`RtklibPosReader`] (`.pos`) | – |
//! | project CSV | [`ImuCsvReader`] | [`GnssCsvReader`] | [`TruthCsvReader`] |
//! | MCAP / ROS 2 bag | [`McapImuReader`] (`sensor_msgs/Imu`) | [`McapGnssReader`] (`sensor_msgs/NavSatFix`) | – |
//!
//! Dual-antenna headings: [`HeadingCsvReader`]; odometer, airspeed, DVL and barometer:
//! [`AidingCsvReader`]. Raw GNSS epochs for tight coupling: [`ObservationEpoch`], from
//! `sextant simulate`'s `gnss_raw.csv` by [`GnssRawCsvReader`].
//!
//! [`open_imu`], [`open_gnss`] and [`open_truth`] pick the reader from the path (folder or
//! extension) and return a boxed [`RecordSource`].

mod aiding_csv;
mod error;
mod gnss_csv;
mod gnss_ins_sim;
mod heading_csv;
mod imu_csv;
mod kf_gins;
mod mcap;
mod named_csv;
mod observations;
mod open;
mod records;
mod rtklib_pos;
mod text;
mod truth;

pub use aiding_csv::{AidingCsvReader, AidingRecord};
pub use error::{NavInputError, NavInputErrorKind};
pub use gnss_csv::GnssCsvReader;
pub use gnss_ins_sim::{
    GnssInsSim, GnssInsSimGnssReader, GnssInsSimImuReader, GnssInsSimTruthReader, GnssOutage,
};
pub use heading_csv::{HeadingCsvReader, HeadingRecord};
pub use imu_csv::{ImuCsvReader, INCREMENTS};
pub use kf_gins::{
    KfGinsConfig, KfGinsGnssReader, KfGinsImuNoise, KfGinsImuReader, KfGinsNavReader,
};
pub use mcap::{is_ros2_bag, mcap_files, nav_sat_fix_sigma_ned_m, McapGnssReader, McapImuReader};
pub use observations::{GnssRawCsvReader, ObservationEpoch, SignalCn0};
pub use open::{
    open_gnss, open_imu, open_imu_with, open_truth, GnssSource, ImuSource, TruthSource,
};
pub use records::{GnssQuality, GnssRecord, ImuData, ImuRecord, RecordSource, TruthRecord};
pub use rtklib_pos::{GeoidSeparation, PosFormat, PosHeight, PosTimeScale, RtklibPosReader};
pub use truth::TruthCsvReader;
