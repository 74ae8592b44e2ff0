//! Loosely coupled GNSS/INS: an error-state extended Kalman filter around the strapdown
//! mechanization of [`crate::ins`] (primer sections 1.7–1.9, 2.8–2.10, 5.4.1). See
//! docs/ins_ekf.md.
//!
//! * [`GnssIns`]: the filter (`N` = 15 error states plus the optional scale-factor,
//!   lever-arm and mounting blocks, [`StateLayout`]); feed it [`GnssIns::imu`] samples in time
//!   order and measurements as they arrive ([`GnssIns::gnss`], [`GnssIns::heading`],
//!   [`GnssIns::magnetometer`], [`GnssIns::baro`]; ZUPT/ZARU and the non-holonomic constraint
//!   run internally).
//! * Aiding sensors ([`aiding`]): [`GnssIns::odometer`], [`GnssIns::airspeed`],
//!   [`GnssIns::dvl`] and the barometer bias, with their states.
//! * [`InsParams`]: every tunable, datasheet units in the field names.
//! * [`MeasurementOutcome`]: what became of each measurement (accepted, down-weighted,
//!   rejected, with its NIS).
//! * [`SpoofingMonitor`]: CUSUM of the GNSS innovations and position jumps (spoofing).
//! * [`ConstellationMonitor`]: disagreement between the constellations' velocity solutions
//!   in tightly coupled epochs (one spoofed constellation).
//! * [`JammingMonitor`]: a C/N0 drop on every satellite at once, with the receiver's RF
//!   monitors when present, or the receiver's own report (jamming).
//! * [`ClockDriftMonitor`]: steps of the receiver clock drift too small for a bias jump.
//! * [`NominalState`] and its ⊕ ([`NominalState::inject`]); smoother nodes
//!   ([`crate::estimate::RtsNode`]).
//! * `TimeOffsetEstimator` (with `alloc`): the IMU–GNSS time offset of a record from its
//!   turns.
//!
//! The filter has no heap and is `no_std`.

pub mod aiding;
mod alignment;
mod clock_drift;
mod coarse;
mod constellation_consistency;
mod error;
mod filter;
mod gating;
mod gyrocompass;
mod history;
mod integrity;
mod jamming;
pub mod measurement;
mod params;
mod process;
mod range_update;
mod state;
#[cfg(feature = "alloc")]
mod time_offset;

pub use aiding::{AidingEstimates, AidingParams, AidingStates};
pub use alignment::HeadingSource;
pub use clock_drift::{clock_free_drift_m_s, ClockDriftMonitor, ClockDriftParams};
pub use coarse::Mounting;
pub use constellation_consistency::{
    epoch_test, ConsistencyEvent, ConsistencyParams, ConstellationMonitor, ConstellationVelocity,
    EpochTest, MAX_CONSTELLATIONS,
};
pub use error::InsFilterError;
pub use filter::{
    heading_frame_sigma, AttitudeCovariance, ClockFix, GnssIns, ImuStatus, MountingCovariance,
    RangeCounts, RangeEpochOutcome, Solution, SolutionFlags, CLOCK_JUMP_M, GNSS_OUTAGE_S,
    MAX_SATELLITES,
};
pub use gating::{MeasurementKind, MeasurementOutcome, PartOutcome, Verdict};
pub use gyrocompass::{
    gyrocompass_sigma_rad, gyrocompass_sigma_within_limit_rad, gyrocompass_yaw_rad,
};
pub use integrity::{IntegrityEvent, SpoofingMonitor, SpoofingParams};
pub use jamming::{
    JammingEvent, JammingIndicator, JammingMonitor, JammingParams, RfIndicators, MAX_SIGNALS,
};
pub use measurement::gnss::GnssMeasurement;
pub use measurement::heading::{heading_sigma_rad, HeadingMeasurement};
pub use measurement::pseudorange::ReceiverClock;
pub use params::{InsParams, MagnetometerUse, StateLayout, ATT, BA, BG, POS, VEL};
pub use range_update::{RangeKind, RangeUpdate};
pub use state::NominalState;
#[cfg(feature = "alloc")]
pub use time_offset::{TimeOffset, TimeOffsetEstimator};

/// The 15-state filter (position, velocity, attitude, gyro bias, accelerometer bias).
pub type GnssIns15 = GnssIns<15>;
#[cfg(test)]
mod jacobian_tests;
