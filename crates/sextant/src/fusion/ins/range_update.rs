//! One satellite's measurement update within a tightly coupled epoch, as
//! [`GnssIns::satellite_ranges`](super::GnssIns::satellite_ranges) hands it
//! to its caller: which satellite, which kind, and the gate's outcome (innovation, `√S`, NIS,
//! verdict). Nothing is stored in the filter; the caller keeps what it wants.

use super::gating::PartOutcome;

/// The kind of a satellite measurement.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RangeKind {
    /// Pseudorange, m.
    Pseudorange,
    /// Range rate from the Doppler, m/s.
    RangeRate,
}

/// One satellite's update of an epoch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeUpdate<'a> {
    /// Time of validity of the epoch, s.
    pub t_valid_s: f64,
    /// Index of the satellite in the epoch's slice of ranges.
    pub satellite: usize,
    /// Pseudorange or range rate.
    pub kind: RangeKind,
    /// The scalar update's outcome: `innovation[0]` (m or m/s) and `innovation_sigma[0]`
    /// (`√S`, primer eq. 2.49), its χ²(1) NIS and verdict.
    pub outcome: &'a PartOutcome,
}
