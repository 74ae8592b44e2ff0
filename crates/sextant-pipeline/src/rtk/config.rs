//! The configuration of an RTK / PPK run, with its defaults.

use std::path::PathBuf;

use sextant::gnss::Constellation;

/// Default constellations, as RINEX letters (GLONASS is left out: inter-channel biases keep
/// its ambiguities from being fixed).
pub const DEFAULT_RTK_CONSTELLATIONS: &str = "G,E,C,J";
/// Default ratio-test threshold.
pub const DEFAULT_RATIO_THRESHOLD: f64 = 3.0;
/// Default number of carriers.
pub const DEFAULT_FREQUENCIES: usize = 2;
/// Default code/phase noise ratio (RTKLIB's).
pub const DEFAULT_CODE_PHASE_RATIO: f64 = 100.0;
/// Default correlation time of the code errors, s.
pub const DEFAULT_CODE_CORRELATION_S: f64 = 0.0;
pub use sextant::gnss::rtk::filter::{DEFAULT_FIX_VALIDATION_PROBABILITY, DEFAULT_MIN_LOCK_EPOCHS};

/// How the rover (and the base) move.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RtkMode {
    /// A moving rover, fixed base at a known position: a new rover position at every epoch.
    #[default]
    Kinematic,
    /// Both antennas fixed: one rover position for the whole run.
    Static,
    /// Both antennas moving (two antennas on one vehicle): the base position is its own
    /// single-point fix at each epoch and the result of interest is the baseline.
    MovingBase,
}

/// An RTK run.
#[derive(Clone, Debug, PartialEq)]
pub struct RtkConfig {
    /// Rover RINEX observation file (2.10/2.11 or 3.0x; gzip and Hatanaka accepted).
    pub rover: PathBuf,
    /// Base RINEX observation file.
    pub base: PathBuf,
    /// Known base position, ECEF m (required except in moving-base mode, where it is ignored).
    pub base_position_ecef_m: Option<[f64; 3]>,
    /// RINEX navigation files.
    pub nav: Vec<PathBuf>,
    /// Rover (and base) dynamics.
    pub mode: RtkMode,
    /// Constellations to use.
    pub constellations: Vec<Constellation>,
    /// Carriers: 1 (primary band) or 2 (primary and secondary).
    pub frequencies: usize,
    /// Elevation mask, degrees, in [0, 90).
    pub elevation_mask_deg: f64,
    /// C/N₀ mask, dB-Hz (0 = off).
    pub snr_mask_dbhz: f64,
    /// Ratio-test threshold.
    pub ratio_threshold: f64,
    /// Partial ambiguity resolution.
    pub partial_ar: bool,
    /// Fix-and-hold.
    pub fix_and_hold: bool,
    /// Epochs an ambiguity must be tracked without a break before it is resolved.
    pub min_lock_epochs: u32,
    /// Probability of the post-fix phase-residual test (0: off).
    pub fix_validation_probability: f64,
    /// Correlation time of the code errors (multipath), s (0: white).
    pub code_correlation_s: f64,
    /// Code noise over phase noise.
    pub code_phase_ratio: f64,
    /// PPK: forward and backward passes combined, fixes validated across the directions.
    pub combined: bool,
}

impl RtkConfig {
    /// A kinematic run with the defaults: [`DEFAULT_RTK_CONSTELLATIONS`], dual frequency, 15°
    /// elevation mask, no SNR mask, ratio 3, partial resolution on, fix-and-hold off,
    /// [`DEFAULT_MIN_LOCK_EPOCHS`], [`DEFAULT_FIX_VALIDATION_PROBABILITY`],
    /// [`DEFAULT_CODE_CORRELATION_S`], [`DEFAULT_CODE_PHASE_RATIO`], forward only.
    pub fn new(
        rover: impl Into<PathBuf>,
        base: impl Into<PathBuf>,
        base_position_ecef_m: Option<[f64; 3]>,
        nav: Vec<PathBuf>,
    ) -> Self {
        Self {
            rover: rover.into(),
            base: base.into(),
            base_position_ecef_m,
            nav,
            mode: RtkMode::default(),
            constellations: DEFAULT_RTK_CONSTELLATIONS
                .chars()
                .filter_map(Constellation::from_letter)
                .collect(),
            frequencies: DEFAULT_FREQUENCIES,
            elevation_mask_deg: crate::spp::DEFAULT_ELEVATION_MASK_DEG,
            snr_mask_dbhz: 0.0,
            ratio_threshold: DEFAULT_RATIO_THRESHOLD,
            partial_ar: true,
            fix_and_hold: false,
            min_lock_epochs: DEFAULT_MIN_LOCK_EPOCHS,
            fix_validation_probability: DEFAULT_FIX_VALIDATION_PROBABILITY,
            code_correlation_s: DEFAULT_CODE_CORRELATION_S,
            code_phase_ratio: DEFAULT_CODE_PHASE_RATIO,
            combined: false,
        }
    }

    /// The files the run reads.
    pub fn inputs(&self) -> Vec<&std::path::Path> {
        let mut v = vec![self.rover.as_path(), self.base.as_path()];
        v.extend(self.nav.iter().map(PathBuf::as_path));
        v
    }
}
