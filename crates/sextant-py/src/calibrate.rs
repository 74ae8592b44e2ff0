//! `sextant.calibrate_mag` and `sextant.calibrate_imu`: the pipeline's magnetometer hard/soft-iron
//! fit (from an array or a sensor CSV) and IMU tumble calibration (eq. 3.1, from a sensor CSV),
//! each with the TOML the CLI writes.

use std::path::PathBuf;

use nalgebra::{Matrix3, Vector3};
use numpy::PyUntypedArrayMethods;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sextant_pipeline::calibrate::{self, ImuCalConfig, MagConfig, MagRecord};
use sextant_pipeline::progress::Silent;

use crate::arrays::{array2, rows3};
use crate::to_py;

fn vec3(v: &Vector3<f64>) -> Vec<f64> {
    v.as_slice().to_vec()
}

fn mat3(m: &Matrix3<f64>) -> Vec<Vec<f64>> {
    (0..3)
        .map(|i| (0..3).map(|j| m[(i, j)]).collect())
        .collect()
}

/// Hard/soft-iron calibration m_c = S (m − h) of magnetometer samples: an (N, 3) array in any
/// unit (the hard iron comes back in it), or a sensor CSV path (its `mag_*` columns).
#[pyfunction]
#[pyo3(signature = (mag, *, two_d = false, field_norm = None))]
fn calibrate_mag<'py>(
    py: Python<'py>,
    mag: &Bound<'py, PyAny>,
    two_d: bool,
    field_norm: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let record = if let Ok(path) = mag.extract::<PathBuf>() {
        py.detach(|| calibrate::read_mag(&path, &[], Default::default(), &Silent))
            .map_err(to_py)?
    } else {
        let a = array2(mag, "mag", 3)?;
        MagRecord {
            t_s: (0..a.shape()[0]).map(|k| k as f64).collect(),
            samples: rows3(&a)?,
            unit: "input".into(),
        }
    };
    let config = MagConfig {
        two_d,
        field_norm,
        t_range_s: None,
    };
    let run = py
        .detach(|| calibrate::calibrate_mag(record, &config))
        .map_err(to_py)?;
    let f = &run.fit;
    let d = PyDict::new(py);
    d.set_item("hard_iron", vec3(&f.calibration.hard_iron))?;
    d.set_item("soft_iron", mat3(&f.calibration.soft_iron))?;
    d.set_item("field_norm", f.field_norm)?;
    d.set_item("norm_mean_before", f.norm_mean_before)?;
    d.set_item("norm_std_before", f.norm_std_before)?;
    d.set_item("norm_std_after", f.norm_std_after)?;
    d.set_item("coverage", f.coverage)?;
    d.set_item("low_coverage", f.low_coverage)?;
    d.set_item("heading_error_deg", f.heading_error_deg)?;
    d.set_item("unit", run.unit.clone())?;
    d.set_item("toml", run.toml())?;
    Ok(d)
}

/// Multi-position tumble calibration of a sensor CSV (eq. 3.1): accelerometer bias, scale
/// factors and misalignment, gyro bias and scale/misalignment, and the TOML the CLI writes.
#[pyfunction]
#[pyo3(signature = (path, *, misalignment = true, g_sensitivity = false, gravity_m_s2 = None))]
fn calibrate_imu<'py>(
    py: Python<'py>,
    path: PathBuf,
    misalignment: bool,
    g_sensitivity: bool,
    gravity_m_s2: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut config = ImuCalConfig::new(path);
    config.misalignment = misalignment;
    config.g_sensitivity = g_sensitivity;
    if let Some(g) = gravity_m_s2 {
        config.gravity_m_s2 = g;
    }
    let mut notes = Vec::new();
    let run = py
        .detach(|| calibrate::calibrate_imu(&config, &Silent, &mut |n| notes.push(n)))
        .map_err(to_py)?;
    let c = &run.calibration;
    let d = PyDict::new(py);
    d.set_item("acc_bias_m_s2", vec3(&c.accel.bias_m_s2))?;
    d.set_item("acc_bias_sigma_m_s2", vec3(&c.accel.bias_sigma_m_s2))?;
    d.set_item("acc_scale_misalignment", mat3(&c.accel.scale_misalignment))?;
    d.set_item("acc_scale_factors", vec3(&c.accel.scale_factors))?;
    d.set_item("acc_misalignment_rad", c.accel.misalignment_rad.to_vec())?;
    d.set_item("gyr_bias_rad_s", vec3(&c.gyro.bias_rad_s))?;
    d.set_item("gyr_scale_misalignment", mat3(&c.gyro.scale_misalignment))?;
    d.set_item("gyr_residual_rms_rad_s", c.gyro.residual_rms_rad_s)?;
    d.set_item("n_static_intervals", c.n_static_intervals)?;
    d.set_item("n_orientations", c.n_orientations)?;
    d.set_item("notes", notes)?;
    d.set_item("toml", c.to_toml())?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(calibrate_mag, m)?)?;
    m.add_function(wrap_pyfunction!(calibrate_imu, m)?)
}
