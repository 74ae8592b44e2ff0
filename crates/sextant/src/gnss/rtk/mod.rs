//! Carrier-phase relative positioning (RTK, and PPK when run over recorded files; primer
//! §1.5.3): a rover's position relative to a base station of known (or, moving-base,
//! separately estimated) position from double-differenced carrier phases and pseudoranges.
//!
//! * [`RawObs`]: one satellite's code, phase, Doppler, SNR and loss-of-lock per carrier.
//! * [`slip`]: cycle-slip detectors (loss of lock, geometry-free, Melbourne–Wübbena, Doppler).
//! * [`troposphere`]: hydrostatic delay with the Niell mapping function.
//! * [`lambda`]: integer least squares by LAMBDA decorrelation and MLAMBDA search.
//! * [`filter`]: the extended Kalman filter of the baseline and the single-differenced float
//!   ambiguities, with integer resolution, the ratio test, partial ambiguity resolution and
//!   fix-and-hold.

pub mod filter;
pub mod lambda;
pub mod slip;
pub mod troposphere;

pub use filter::{Dynamics, EpochInput, FixStatus, RtkFilter, RtkOptions, RtkSolution};

use super::signals::SatId;

/// Number of carriers per satellite the filter handles: the constellation's primary band (0)
/// and its secondary band (1), as [`crate::gnss::Constellation::primary_band`] and
/// [`crate::gnss::Constellation::secondary_band`] name them.
pub const N_FREQ: usize = 2;

/// One satellite's raw observations at one receiver and epoch, per carrier (index 0 the
/// primary band, 1 the secondary band); `None` where not measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RawObs {
    /// The satellite.
    pub sat: SatId,
    /// Carrier frequency of each band, Hz (0 when the band is not observed).
    pub frequency_hz: [f64; N_FREQ],
    /// Pseudorange, m.
    pub code_m: [Option<f64>; N_FREQ],
    /// Carrier phase, cycles (RINEX sign: grows with the range).
    pub phase_cycles: [Option<f64>; N_FREQ],
    /// Doppler, Hz (positive when the satellite approaches).
    pub doppler_hz: [Option<f64>; N_FREQ],
    /// Carrier-to-noise density, dB-Hz.
    pub snr_dbhz: [Option<f64>; N_FREQ],
    /// Loss of lock since the previous epoch (RINEX LLI bit 0).
    pub lli: [bool; N_FREQ],
}

impl RawObs {
    /// No observations of `sat`.
    pub fn empty(sat: SatId) -> Self {
        Self {
            sat,
            frequency_hz: [0.0; N_FREQ],
            code_m: [None; N_FREQ],
            phase_cycles: [None; N_FREQ],
            doppler_hz: [None; N_FREQ],
            snr_dbhz: [None; N_FREQ],
            lli: [false; N_FREQ],
        }
    }
}

/// What can go wrong in a relative-positioning epoch.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RtkError {
    /// Integer ambiguity resolution could not run.
    #[error("ambiguity resolution failed: {0}")]
    Ambiguity(&'static str),
    /// An option is out of range.
    #[error("RTK option {what} = {value} is invalid; expected {expected}")]
    InvalidOption {
        /// The option.
        what: &'static str,
        /// The value given.
        value: f64,
        /// The valid range, in words.
        expected: &'static str,
    },
    /// Too few satellites common to rover and base with phase on a reference satellite.
    #[error("{usable} satellites common to rover and base above the masks; at least 4 needed")]
    TooFewSatellites {
        /// Satellites usable at the epoch.
        usable: usize,
    },
    /// The measurement update failed (singular innovation covariance).
    #[error("the RTK measurement update failed: {0}")]
    Update(&'static str),
}
