//! The `sextant` Python package's native module (`sextant._sextant`), built by maturin.
//!
//! Every function here is a thin layer over the pipeline (`sextant-pipeline`) and the core's
//! types: numpy arrays in (float64, read in place when C-contiguous), numpy arrays out (built
//! from the result vectors without a copy), the GIL released while a run computes, and every
//! failure raised as `sextant.SextantError` with the pipeline's message (file, line, key).
//! The Python layer (`python/sextant/__init__.py`) adds keyword defaults, path-or-array inputs
//! and pandas output.

use pyo3::prelude::*;

mod ahrs;
mod allan;
mod arrays;
mod attitude;
mod budget;
mod calibrate;
mod euler;
mod geo;
mod nav;

pyo3::create_exception!(
    _sextant,
    SextantError,
    pyo3::exceptions::PyValueError,
    "A Sextant run failed or was given bad input; the message names the file, line or key."
);

/// The pipeline's error as a `SextantError`, with its whole chain of causes.
pub(crate) fn to_py(e: anyhow::Error) -> PyErr {
    SextantError::new_err(format!("{e:#}"))
}

/// A `SextantError` with `message`.
pub(crate) fn bad(message: impl Into<String>) -> PyErr {
    SextantError::new_err(message.into())
}

#[pymodule]
fn _sextant(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("SextantError", m.py().get_type::<SextantError>())?;
    arrays::register(m)?;
    ahrs::register(m)?;
    allan::register(m)?;
    attitude::register(m)?;
    budget::register(m)?;
    calibrate::register(m)?;
    geo::register(m)?;
    nav::register(m)?;
    Ok(())
}
