//! Errors of the GNSS/INS filter.

use crate::ins::InsError;

/// What went wrong in a filter call. A call that fails leaves the filter unchanged.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum InsFilterError {
    /// A parameter is out of range.
    #[error("parameter {name} = {value}: expected {expected}")]
    Param {
        /// The parameter's field name (with its unit).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
    /// The const-generic state dimension does not match the states enabled in the parameters.
    #[error("state dimension N = {n}, but the enabled states need {needed}")]
    StateDimension {
        /// The filter's `N`.
        n: usize,
        /// 15 plus the enabled optional blocks.
        needed: usize,
    },
    /// An IMU sample is not later than the previous one.
    #[error("IMU time {t_s} s is not after the previous sample at {previous_s} s")]
    TimeNotIncreasing {
        /// The offending time, s.
        t_s: f64,
        /// The previous sample's time, s.
        previous_s: f64,
    },
    /// A NaN or infinite input.
    #[error("{what} = {value}: expected a finite number")]
    NonFinite {
        /// Which input.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// Gyrocompassing was asked for, but its predicted heading σ is beyond the limit.
    #[error("gyrocompassing refused: predicted heading 1-σ {sigma_deg:.2}° at latitude {lat_deg:.2}° exceeds gyrocompass_max_sigma_deg = {limit_deg}° (gyros too poor or latitude too high; align the heading another way)")]
    GyrocompassRefused {
        /// The predicted 1-σ, °.
        sigma_deg: f64,
        /// The limit, °.
        limit_deg: f64,
        /// The latitude, °.
        lat_deg: f64,
    },
    /// The mechanization rejected the sample or the propagated state.
    #[error("mechanization: {0}")]
    Mechanization(#[from] InsError),
}
