//! `sextant.Ahrs`: the AHRS filter (`sextant::fusion::ahrs`) shaped like VQF's Python class —
//! a fixed sample period at construction, `update` per sample, `update_batch` over arrays
//! (continuing the filter's state), `offline` for the forward-backward smoother (the
//! pipeline's offline mode), all outputs as numpy arrays.

use std::path::PathBuf;

use nalgebra::Vector3;
use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sextant::attitude::Euler321;
use sextant::fusion::ahrs::Ahrs;
use sextant_pipeline::ahrs::{estimate, load_params, AhrsEstimate, AhrsSample, Frame, Mode};
use sextant_pipeline::ahrs::{Params, Status};

use crate::arrays::{array2, matrix, vector};
use crate::euler::EulerRows;
use crate::{bad, to_py};

/// Declares the scalar parameters a keyword argument may set: each name is the [`Params`]
/// field (SI units in the name).
macro_rules! scalar_params {
    ($($field:ident),* $(,)?) => {
        /// The scalar parameter called `name`, if there is one.
        fn scalar_param<'a>(p: &'a mut Params, name: &str) -> Option<&'a mut f64> {
            match name {
                $(stringify!($field) => Some(&mut p.$field),)*
                _ => None,
            }
        }
        /// Every scalar parameter's name, in declaration order.
        const SCALAR_PARAMS: &[&str] = &[$(stringify!($field)),*];
    };
}

scalar_params!(
    gyr_noise_rad_s_sqrt_hz,
    gyr_bias_rw_rad_s_sqrt_s,
    gyr_bias_sigma_init_rad_s,
    acc_noise_rad_sqrt_s,
    acc_lp_tau_s,
    offline_acc_noise_rad_sqrt_s,
    gravity_m_s2,
    acc_dynamic_fraction,
    acc_reject_fraction,
    acc_reject_timeout_s,
    mag_noise_rad_sqrt_s,
    offline_mag_noise_rad_sqrt_s,
    offline_mag_outlier_rad,
    offline_mag_outlier_tau_s,
    mag_norm_threshold,
    mag_dip_threshold_rad,
    mag_ref_tau_s,
    mag_new_field_time_s,
    mag_new_field_first_time_s,
    mag_startup_time_s,
    mag_new_field_min_rate_rad_s,
    mag_reject_timeout_s,
    declination_rad,
    rest_gyr_threshold_rad_s,
    rest_acc_threshold_m_s2,
    rest_min_time_s,
    rest_filter_tau_s,
    rest_bias_noise_rad_s_sqrt_s,
    update_period_s,
    sensor_latency_s,
    max_dt_s,
    init_tilt_sigma_rad,
    init_heading_sigma_rad,
);

/// Sets the parameters given as keyword arguments on `p`.
fn apply_kwargs(p: &mut Params, kwargs: &Bound<'_, PyDict>) -> PyResult<()> {
    for (key, value) in kwargs.iter() {
        let name: String = key.extract()?;
        if let Some(dst) = scalar_param(p, &name) {
            *dst = value
                .extract()
                .map_err(|_| bad(format!("`{name}`: expected a number")))?;
        } else if name == "hard_iron_ut" {
            let v: [f64; 3] = value
                .extract()
                .map_err(|_| bad("`hard_iron_ut`: expected 3 numbers (µT)"))?;
            p.hard_iron_ut = Vector3::from(v);
        } else if name == "soft_iron" {
            let m: [[f64; 3]; 3] = value
                .extract()
                .map_err(|_| bad("`soft_iron`: expected a 3×3 nested list"))?;
            p.soft_iron = nalgebra::Matrix3::from_fn(|i, j| m[i][j]);
        } else {
            return Err(bad(format!(
                "unknown AHRS parameter `{name}`; expected one of {}, hard_iron_ut, soft_iron",
                SCALAR_PARAMS.join(", ")
            )));
        }
    }
    Ok(())
}

fn parse_frame(frame: &str) -> PyResult<Frame> {
    match frame {
        "ned" => Ok(Frame::Ned),
        "enu" => Ok(Frame::Enu),
        other => Err(bad(format!(
            "frame \"{other}\": expected \"ned\" or \"enu\""
        ))),
    }
}

/// The batch outputs, one row per sample, filled without reallocation.
struct Batch {
    /// The Euler angles of the NED quaternions, converted a block at a time during the loop
    /// (`crate::euler`); `None` when the angles are not asked for.
    ypr_deg: Option<EulerRows>,
    quat: Vec<f64>,
    bias: Vec<f64>,
    bias_sigma: Vec<f64>,
    rest: Vec<bool>,
    acc_rejected: Vec<bool>,
    mag_disturbed: Vec<bool>,
    skipped: Vec<bool>,
    time_jump: Vec<bool>,
}

impl Batch {
    fn with_capacity(n: usize, euler: bool) -> Self {
        Batch {
            ypr_deg: euler.then(|| EulerRows::with_capacity(n)),
            quat: Vec::with_capacity(4 * n),
            bias: Vec::with_capacity(3 * n),
            bias_sigma: Vec::with_capacity(3 * n),
            rest: Vec::with_capacity(n),
            acc_rejected: Vec::with_capacity(n),
            mag_disturbed: Vec::with_capacity(n),
            skipped: Vec::with_capacity(n),
            time_jump: Vec::with_capacity(n),
        }
    }

    /// Appends one estimate: the quaternion in `frame`, q_nb (NED) for the 3-2-1 Euler angles
    /// when asked for, the gyro bias and its σ (rad/s) and the status flags.
    fn push(&mut self, e: &AhrsEstimate, frame: Frame) {
        let q = frame.express(&e.q_nb);
        let q = q.quaternion();
        self.quat.extend_from_slice(&[q.w, q.i, q.j, q.k]);
        if let Some(ypr_deg) = &mut self.ypr_deg {
            ypr_deg.push(&e.q_nb);
        }
        self.bias.extend_from_slice(e.gyr_bias_rad_s.as_slice());
        self.bias_sigma
            .extend_from_slice(e.gyr_bias_sigma_rad_s.as_slice());
        let s = e.status;
        self.rest.push(s.rest);
        self.acc_rejected.push(s.acc_rejected);
        self.mag_disturbed.push(s.mag_disturbed);
        self.skipped.push(s.skipped);
        self.time_jump.push(s.time_jump);
    }

    fn into_dict(self, py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("quat", matrix(py, self.quat, 4)?)?;
        if let Some(ypr_deg) = self.ypr_deg {
            // The last block (under BLOCK samples) is converted here.
            d.set_item("ypr_deg", matrix(py, ypr_deg.finish(), 3)?)?;
        }
        d.set_item("bias", matrix(py, self.bias, 3)?)?;
        d.set_item("bias_sigma", matrix(py, self.bias_sigma, 3)?)?;
        d.set_item("rest", vector(py, self.rest))?;
        d.set_item("acc_rejected", vector(py, self.acc_rejected))?;
        d.set_item("mag_disturbed", vector(py, self.mag_disturbed))?;
        d.set_item("skipped", vector(py, self.skipped))?;
        d.set_item("time_jump", vector(py, self.time_jump))?;
        Ok(d)
    }
}

/// Gyroscope, accelerometer and optional magnetometer samples, flat row-major (x, y, z, x, …).
type Slices<'a> = (&'a [f64], &'a [f64], Option<&'a [f64]>);

/// The gyroscope, accelerometer and optional magnetometer arrays of a batch call, checked for
/// shape (N, 3) and equal length.
struct Inputs<'py> {
    gyr: PyReadonlyArray2<'py, f64>,
    acc: PyReadonlyArray2<'py, f64>,
    mag: Option<PyReadonlyArray2<'py, f64>>,
}

impl<'py> Inputs<'py> {
    fn new(
        gyr: &Bound<'py, PyAny>,
        acc: &Bound<'py, PyAny>,
        mag: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Self> {
        let gyr = array2(gyr, "gyr", 3)?;
        let acc = array2(acc, "acc", 3)?;
        let mag = mag.map(|m| array2(m, "mag", 3)).transpose()?;
        let n = gyr.shape()[0];
        for (name, len) in [
            ("acc", Some(acc.shape()[0])),
            ("mag", mag.as_ref().map(|m| m.shape()[0])),
        ] {
            if let Some(len) = len.filter(|&l| l != n) {
                return Err(bad(format!("`{name}` has {len} rows, `gyr` has {n}")));
            }
        }
        Ok(Inputs { gyr, acc, mag })
    }

    /// The three arrays as flat row-major slices (they are C-contiguous).
    fn slices(&self) -> PyResult<Slices<'_>> {
        Ok((
            flat(&self.gyr)?,
            flat(&self.acc)?,
            self.mag.as_ref().map(flat).transpose()?,
        ))
    }
}

fn flat<'a>(a: &'a PyReadonlyArray2<'_, f64>) -> PyResult<&'a [f64]> {
    a.as_slice().map_err(|e| bad(e.to_string()))
}

fn v3(s: &[f64], k: usize) -> Vector3<f64> {
    Vector3::new(s[3 * k], s[3 * k + 1], s[3 * k + 2])
}

/// A 3-vector from a sequence or numpy array of 3 numbers.
fn triad(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vector3<f64>> {
    let v: Vec<f64> = obj
        .extract()
        .or_else(|_| obj.call_method0("tolist")?.extract())
        .map_err(|_| bad(format!("`{name}`: expected 3 numbers")))?;
    match v.as_slice() {
        [x, y, z] => Ok(Vector3::new(*x, *y, *z)),
        _ => Err(bad(format!(
            "`{name}`: expected 3 numbers, got {}",
            v.len()
        ))),
    }
}

/// Attitude and heading reference system: a multiplicative error-state Kalman filter on the
/// sensor → NED quaternion with gyro-bias states (docs/ahrs.md).
#[pyclass(name = "Ahrs", module = "sextant._sextant")]
pub struct PyAhrs {
    filter: Ahrs,
    params: Params,
    dt_s: f64,
    frame: Frame,
    use_mag: bool,
    last: Status,
}

#[pymethods]
impl PyAhrs {
    #[new]
    #[pyo3(signature = (dt, *, frame = "ned", use_mag = true, config = None, **params))]
    fn new(
        dt: f64,
        frame: &str,
        use_mag: bool,
        config: Option<PathBuf>,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(bad(format!("dt = {dt}: expected a sample period > 0 s")));
        }
        let mut p = load_params(config.as_deref(), None, None).map_err(to_py)?;
        if let Some(kwargs) = params {
            apply_kwargs(&mut p, kwargs)?;
        }
        let filter = new_filter(p, use_mag)?;
        Ok(PyAhrs {
            filter,
            params: p,
            dt_s: dt,
            frame: parse_frame(frame)?,
            use_mag,
            last: Status::default(),
        })
    }

    /// One sample: gyro (rad/s), accelerometer (m/s², or None) and magnetometer (µT, or
    /// None), sensor frame.
    #[pyo3(signature = (gyr, acc = None, mag = None))]
    fn update(
        &mut self,
        gyr: &Bound<'_, PyAny>,
        acc: Option<&Bound<'_, PyAny>>,
        mag: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let g = triad(gyr, "gyr")?;
        let a = acc.map(|a| triad(a, "acc")).transpose()?;
        let m = mag.map(|m| triad(m, "mag")).transpose()?;
        self.last = self.filter.update(&g, a.as_ref(), m.as_ref(), self.dt_s);
        Ok(())
    }

    /// Runs the filter over arrays of shape (N, 3), continuing from its current state, and
    /// returns one row per sample (see the stub for the keys; `euler` adds `ypr_deg`).
    #[pyo3(signature = (gyr, acc, mag = None, *, euler = true))]
    fn update_batch<'py>(
        &mut self,
        py: Python<'py>,
        gyr: &Bound<'py, PyAny>,
        acc: &Bound<'py, PyAny>,
        mag: Option<&Bound<'py, PyAny>>,
        euler: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let inputs = Inputs::new(gyr, acc, mag)?;
        let (g, a, m) = inputs.slices()?;
        let (dt, frame) = (self.dt_s, self.frame);
        let filter = &mut self.filter;
        let (batch, last) = py.detach(|| {
            let n = g.len() / 3;
            let mut batch = Batch::with_capacity(n, euler);
            let mut last = Status::default();
            for k in 0..n {
                let mag_k = m.map(|m| v3(m, k));
                last = filter.update(&v3(g, k), Some(&v3(a, k)), mag_k.as_ref(), dt);
                batch.push(&AhrsEstimate::of(filter, last), frame);
            }
            (batch, last)
        });
        if g.len() >= 3 {
            self.last = last;
        }
        batch.into_dict(py)
    }

    /// The offline forward-backward smoother over arrays of shape (N, 3) with this filter's
    /// parameters (the filter's own state is not used or changed).
    #[pyo3(signature = (gyr, acc, mag = None, *, euler = true))]
    fn offline<'py>(
        &self,
        py: Python<'py>,
        gyr: &Bound<'py, PyAny>,
        acc: &Bound<'py, PyAny>,
        mag: Option<&Bound<'py, PyAny>>,
        euler: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let inputs = Inputs::new(gyr, acc, mag)?;
        let (g, a, m) = inputs.slices()?;
        let (dt, frame, params) = (self.dt_s, self.frame, self.params);
        let use_mag = self.use_mag && m.is_some();
        let batch = py
            .detach(|| {
                let samples: Vec<AhrsSample> = (0..g.len() / 3)
                    .map(|k| AhrsSample {
                        gyr_rad_s: v3(g, k),
                        acc_m_s2: Some(v3(a, k)),
                        mag_ut: m.map(|m| v3(m, k)),
                        dt_s: if k == 0 { 0.0 } else { dt },
                    })
                    .collect();
                let estimates = estimate(params, use_mag, Mode::Offline, &samples)?;
                let mut batch = Batch::with_capacity(estimates.len(), euler);
                for e in &estimates {
                    batch.push(e, frame);
                }
                anyhow::Ok(batch)
            })
            .map_err(to_py)?;
        batch.into_dict(py)
    }

    /// Restarts the filter (uninitialized, parameters kept).
    fn reset(&mut self) -> PyResult<()> {
        self.filter = new_filter(self.params, self.use_mag)?;
        self.last = Status::default();
        Ok(())
    }

    /// Sample period, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.dt_s
    }

    /// Current quaternion (w, x, y, z), sensor → NED (or ENU with frame="enu").
    #[getter]
    fn quat<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let q = self.frame.express(&self.filter.q_nb_output());
        let q = q.quaternion();
        vector(py, vec![q.w, q.i, q.j, q.k])
    }

    /// Current 3-2-1 Euler angles (yaw, pitch, roll) of the sensor in NED, degrees.
    #[getter]
    fn ypr_deg<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        vector(
            py,
            Euler321::from_quat(&self.filter.q_nb_output())
                .to_deg()
                .to_vec(),
        )
    }

    /// Current gyro-bias estimate, rad/s.
    #[getter]
    fn bias<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        vector(py, self.filter.gyr_bias_rad_s().as_slice().to_vec())
    }

    /// Current 1σ of the gyro bias, rad/s.
    #[getter]
    fn bias_sigma<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        vector(py, self.filter.gyr_bias_sigma_rad_s().as_slice().to_vec())
    }

    /// The flags of the last update.
    #[getter]
    fn status<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.last;
        let d = PyDict::new(py);
        for (k, v) in [
            ("skipped", s.skipped),
            ("initialized", s.initialized),
            ("time_jump", s.time_jump),
            ("rest", s.rest),
            ("acc_rejected", s.acc_rejected),
            ("mag_disturbed", s.mag_disturbed),
            ("mag_new_reference", s.mag_new_reference),
            ("mag_used", s.mag_used),
        ] {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// The filter's parameters by name (SI units in the names).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let mut p = self.params;
        let d = PyDict::new(py);
        for name in SCALAR_PARAMS {
            d.set_item(*name, scalar_param(&mut p, name).map(|v| *v))?;
        }
        d.set_item("hard_iron_ut", p.hard_iron_ut.as_slice().to_vec())?;
        let s = p.soft_iron;
        let rows: Vec<Vec<f64>> = (0..3)
            .map(|i| (0..3).map(|j| s[(i, j)]).collect())
            .collect();
        d.set_item("soft_iron", rows)?;
        Ok(d)
    }
}

fn new_filter(params: Params, use_mag: bool) -> PyResult<Ahrs> {
    let filter = if use_mag {
        Ahrs::new(params)
    } else {
        Ahrs::new_6axis(params)
    };
    filter.map_err(|e| bad(e.to_string()))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyAhrs>()
}
