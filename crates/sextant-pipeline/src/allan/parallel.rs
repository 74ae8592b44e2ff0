//! One record's deviation curve with its averaging factors swept on several threads (the rayon
//! pool): the Python package's `sextant.allan` on a single long column. The factors are dealt
//! round-robin to one group per thread (every factor costs about one pass over the phase), each
//! group is swept by [`PhaseRecord::deviations_at`], and the curve is assembled as
//! [`PhaseRecord::deviation`] does. Each factor's sum does not depend on the other factors of its
//! sweep, so the numbers are those of the one-thread curve, bit for bit, for any thread count.

use rayon::prelude::*;
use sextant::sensors::allan::{AllanCurve, AllanError, DeviationKind, PhaseRecord, TauGrid};

/// [`PhaseRecord::deviation`] of `record` with the factors of `grid` split over the rayon pool.
///
/// Errors: as [`PhaseRecord::deviation`].
pub fn deviation_parallel(
    record: &PhaseRecord,
    kind: DeviationKind,
    grid: &TauGrid,
    confidence: f64,
) -> Result<AllanCurve, AllanError> {
    let ms = grid.factors(record.n_samples(), kind)?;
    let groups = rayon::current_num_threads().clamp(1, ms.len().max(1));
    let swept: Vec<Vec<Option<(f64, usize)>>> = (0..groups)
        .into_par_iter()
        .map(|g| {
            let mine: Vec<usize> = ms.iter().copied().skip(g).step_by(groups).collect();
            record.deviations_at(kind, &mine)
        })
        .collect();
    let values = (0..ms.len())
        .map(|i| swept[i % groups][i / groups])
        .collect();
    record.curve_from(kind, &ms, values, confidence)
}
