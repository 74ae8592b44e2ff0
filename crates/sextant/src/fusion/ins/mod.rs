//! Loosely coupled GNSS/INS: an error-state extended Kalman filter around the strapdown
//! mechanization of [`crate::ins`] (primer sections 1.7–1.9, 2.8–2.10, 5.4.1). See
//! docs/ins_ekf.md.
//!
//! * [`GnssIns`]: the filter (`N` = 15 error states plus the optional scale-factor,
//!   lever-arm and mounting blocks, [`StateLayout`]); feed it [`GnssIns::imu`] samples in time
//!   order and measurements as they arrive ([`GnssIns::gnss`], [`GnssIns::heading`],
//!   [`GnssIns::magnetometer`], [`GnssIns::baro`]; ZUPT/ZARU and the non-holonomic constraint
//!   run internally).
//! * [`InsParams`]: every tunable, datasheet units in the field names.
//! * [`MeasurementOutcome`]: what became of each measurement (accepted, down-weighted,
//!   rejected, with its NIS).
//! * [`SpoofingMonitor`]: CUSUM of the GNSS innovations and position jumps (spoofing).
//! * [`NominalState`] and its ⊕ ([`NominalState::inject`]); smoother nodes
//!   ([`crate::estimate::RtsNode`]).
//!
//! No heap, `no_std`.

mod alignment;
mod coarse;
mod error;
mod filter;
mod gating;
mod gyrocompass;
mod history;
mod integrity;
pub mod measurement;
mod params;
mod process;
mod state;

pub use alignment::HeadingSource;
pub use coarse::Mounting;
pub use error::InsFilterError;
pub use filter::{GnssIns, ImuStatus, Solution, SolutionFlags, GNSS_OUTAGE_S};
pub use gating::{MeasurementKind, MeasurementOutcome, PartOutcome, Verdict};
pub use gyrocompass::{gyrocompass_sigma_rad, gyrocompass_yaw_rad};
pub use integrity::{IntegrityEvent, SpoofingMonitor, SpoofingParams};
pub use measurement::gnss::GnssMeasurement;
pub use measurement::heading::{heading_sigma_rad, HeadingMeasurement};
pub use params::{InsParams, MagnetometerUse, StateLayout, ATT, BA, BG, POS, VEL};
pub use state::NominalState;

/// The 15-state filter (position, velocity, attitude, gyro bias, accelerometer bias).
pub type GnssIns15 = GnssIns<15>;
#[cfg(test)]
mod jacobian_tests;
