//! `PhaseRecord::from_rate_in_parts` against `PhaseRecord::from_rate`: the phase must be the
//! same bit for bit (the parts repeat the same operations in the same order), whatever order
//! the parts run in, for lengths around the part and block sizes, and records with a NaN or
//! an infinite sample must take `from_rate`'s path (its gaps and its error).

use sextant::sensors::allan::{
    DeviationKind, PartRunner, PhaseRecord, Sequential, TauGrid, PART_SAMPLES,
};

/// Runs the items last first, as threads finishing out of order might.
struct Backwards;

impl PartRunner for Backwards {
    fn run<T: Send>(&self, items: &mut [T], work: &(dyn Fn(&mut T) + Sync)) {
        items.iter_mut().rev().for_each(work);
    }
}

/// A gyro-like record: a large bias, white noise and a random walk (a small LCG, no crate).
fn record(n: usize, seed: u64) -> Vec<f64> {
    let mut state = seed;
    let mut uniform = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut walk = 0.0;
    (0..n)
        .map(|_| {
            walk += 1e-5 * uniform();
            0.3 + 0.01 * uniform() + walk
        })
        .collect()
}

#[test]
fn parts_give_the_phase_of_from_rate_bit_for_bit() {
    for n in [
        3,
        255,
        256,
        257,
        PART_SAMPLES - 1,
        PART_SAMPLES,
        3 * PART_SAMPLES + 77,
        400_000,
    ] {
        let x = record(n, n as u64);
        let whole = PhaseRecord::from_rate(&x, 0.01).unwrap();
        for parts in [
            PhaseRecord::from_rate_in_parts(&x, 0.01, &Sequential).unwrap(),
            PhaseRecord::from_rate_in_parts(&x, 0.01, &Backwards).unwrap(),
        ] {
            let bits = |r: &PhaseRecord| r.phase().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&parts), bits(&whole), "phase of {n} samples");
            assert_eq!(
                parts.mean().to_bits(),
                whole.mean().to_bits(),
                "mean of {n} samples"
            );
        }
    }
}

#[test]
fn gaps_and_bad_samples_take_the_path_of_from_rate() {
    let mut x = record(10_000, 7);
    x[4321] = f64::NAN;
    let whole = PhaseRecord::from_rate(&x, 0.01).unwrap();
    let parts = PhaseRecord::from_rate_in_parts(&x, 0.01, &Backwards).unwrap();
    let curve = |r: &PhaseRecord| {
        r.deviation(DeviationKind::Overlapping, &TauGrid::Octave, 0.683)
            .unwrap()
    };
    assert_eq!(curve(&parts), curve(&whole));
    assert_eq!(curve(&parts).n_nan, 1);
    x[4321] = f64::INFINITY;
    assert_eq!(
        PhaseRecord::from_rate_in_parts(&x, 0.01, &Sequential).unwrap_err(),
        PhaseRecord::from_rate(&x, 0.01).unwrap_err()
    );
    assert!(PhaseRecord::from_rate_in_parts(&x[..2], 0.01, &Sequential).is_err());
    assert!(PhaseRecord::from_rate_in_parts(&x[..100], 0.0, &Sequential).is_err());
}
