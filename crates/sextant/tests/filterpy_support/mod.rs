//! Helpers shared by the tests that compare with filterpy's reference vectors
//! (estimate_filterpy.rs, rts_filterpy.rs): JSON rows to static matrices and the relative
//! comparison at their common tolerance.
#![allow(dead_code)] // each test binary uses its own subset

use nalgebra::{SMatrix, SVector};

/// A matrix from JSON rows (the dimensions must match).
pub fn m<const R: usize, const C: usize>(rows: &[Vec<f64>]) -> SMatrix<f64, R, C> {
    assert_eq!((rows.len(), rows[0].len()), (R, C));
    SMatrix::from_fn(|i, j| rows[i][j])
}

/// A vector from a JSON array.
pub fn v<const R: usize>(values: &[f64]) -> SVector<f64, R> {
    SVector::from_row_slice(values)
}

/// Relative agreement required with filterpy.
pub const TOL: f64 = 1e-9;

/// Asserts `ours` equals `theirs` to [`TOL`] relative to `theirs`' largest element; `at`
/// names the step or node in the message.
#[track_caller]
pub fn close<const R: usize, const C: usize>(
    what: &str,
    at: &str,
    ours: &SMatrix<f64, R, C>,
    theirs: &SMatrix<f64, R, C>,
) {
    let err = (ours - theirs).amax() / theirs.amax().max(f64::MIN_POSITIVE);
    assert!(
        err < TOL,
        "{at} {what}: relative error {err:e}\nours {ours}\ntheirs {theirs}"
    );
}
