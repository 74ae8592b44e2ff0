//! The per-measurement records of a run that the HTML report draws beside the GNSS fixes'
//! ([`super::GnssUpdate`]): every satellite's pseudorange and range-rate update of a tightly
//! coupled run, and every dual-antenna heading update. One record per satellite per epoch and
//! one per heading, never per IMU sample.

use sextant::fusion::ins::{MeasurementOutcome, PartOutcome, RangeKind, RangeUpdate, Verdict};
use sextant::gnss::SatId;

use super::run::ChiSquareGates;

/// What the filter made of one innovation of one scalar measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScalarUpdate {
    /// Time of validity, s.
    pub t_valid_s: f64,
    /// Innovation `y = z − h(x̂)` in the measurement's unit (NaN when not computed).
    pub innovation: f64,
    /// `√S` of the innovation with the nominal noise (primer eq. 2.49).
    pub sigma: f64,
    /// The χ²(1) gate of the NIS `y²/S` (`gate_probability`).
    pub gate_nis: f64,
    /// Used (accepted or down-weighted).
    pub used: bool,
    /// Excluded by the χ² gate.
    pub excluded: bool,
}

impl ScalarUpdate {
    fn new(t_valid_s: f64, o: &PartOutcome, gates: &ChiSquareGates) -> Self {
        Self {
            t_valid_s,
            innovation: o.innovation[0],
            sigma: o.innovation_sigma[0],
            gate_nis: gates.of(1),
            used: o.verdict.used(),
            excluded: o.verdict == Verdict::RejectedGate,
        }
    }
}

/// One satellite's update of a tightly coupled epoch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SatelliteUpdate {
    /// The satellite.
    pub sat: SatId,
    /// Pseudorange (innovation in m) or range rate (m/s).
    pub kind: RangeKind,
    /// The update.
    pub update: ScalarUpdate,
}

impl SatelliteUpdate {
    /// The record of `u`, the update of satellite `sat`.
    pub fn new(sat: SatId, u: &RangeUpdate<'_>, gates: &ChiSquareGates) -> Self {
        Self {
            sat,
            kind: u.kind,
            update: ScalarUpdate::new(u.t_valid_s, u.outcome, gates),
        }
    }
}

/// The heading part of a dual-antenna heading update, innovation in rad (`None` for an
/// update the filter did not process: before alignment, invalid).
pub fn heading_update(o: &MeasurementOutcome, gates: &ChiSquareGates) -> Option<ScalarUpdate> {
    o.main.innovation[0]
        .is_finite()
        .then(|| ScalarUpdate::new(o.t_valid_s, &o.main, gates))
}
