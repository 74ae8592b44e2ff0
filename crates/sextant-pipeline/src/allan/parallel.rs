//! One record's deviation curve with its averaging factors swept on several threads (the rayon
//! pool): the Python package's `sextant.allan` on a single long column. The factors are dealt
//! round-robin to one group per thread (every factor costs about one pass over the phase), each
//! group is swept by the caller's [`Sweep`] ([`PhaseRecord::deviations_at`], or that function
//! compiled for a wider instruction set), and the curve is assembled as
//! [`PhaseRecord::deviation`] does. Each factor's sum does not depend on the other factors of its
//! sweep, so the numbers are those of the one-thread curve, bit for bit, for any thread count.

use rayon::prelude::*;
use sextant::sensors::allan::{AllanCurve, AllanError, DeviationKind, PhaseRecord, TauGrid};

/// The sweep of one thread's factors: [`PhaseRecord::deviations_at`] or a function with its
/// results (the Python package passes it compiled with AVX2 where the CPU has it: the same
/// arithmetic in wider registers, so the same numbers).
pub type Sweep = fn(&PhaseRecord, DeviationKind, &[usize]) -> Vec<Option<(f64, usize)>>;

/// [`PhaseRecord::deviation`] of `record` with the factors of `grid` split over the rayon pool,
/// each thread's share swept by `sweep`.
///
/// Errors: as [`PhaseRecord::deviation`].
pub fn deviation_parallel(
    record: &PhaseRecord,
    kind: DeviationKind,
    grid: &TauGrid,
    confidence: f64,
    sweep: Sweep,
) -> Result<AllanCurve, AllanError> {
    let ms = grid.factors(record.n_samples(), kind)?;
    let groups = rayon::current_num_threads().clamp(1, ms.len().max(1));
    let swept: Vec<Vec<Option<(f64, usize)>>> = (0..groups)
        .into_par_iter()
        .map(|g| {
            let mine: Vec<usize> = ms.iter().copied().skip(g).step_by(groups).collect();
            sweep(record, kind, &mine)
        })
        .collect();
    let values = (0..ms.len())
        .map(|i| swept[i % groups][i / groups])
        .collect();
    record.curve_from(kind, &ms, values, confidence)
}
