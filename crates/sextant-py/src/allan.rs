//! `sextant.allan` and `sextant.identify_noise`: the Allan family of deviations of a rate
//! record (`sextant::sensors::allan`, NIST SP 1065) and the IEEE 952 noise terms read off
//! the overlapping Allan deviation; the χ² quantile of the core's statistics.

use pyo3::prelude::*;
use pyo3::types::PyDict;
use sextant::sensors::allan::{AllanPoint, PhaseRecord};
use sextant_pipeline::allan::{
    deviation_parallel, AllanCurve, DeviationKind, FittedLine, NoiseTerms, TauGrid,
    DEFAULT_CONFIDENCE,
};

use crate::arrays::{array1, vector};
use crate::bad;

fn parse_kind(kind: &str) -> PyResult<DeviationKind> {
    match kind {
        "oadev" => Ok(DeviationKind::Overlapping),
        "mdev" => Ok(DeviationKind::Modified),
        "ohdev" => Ok(DeviationKind::Hadamard),
        other => Err(bad(format!(
            "kind \"{other}\": expected \"oadev\", \"mdev\" or \"ohdev\""
        ))),
    }
}

/// The τ grid: "octave", an integer k (k points per decade), or τ values in seconds
/// (averaging factors m = round(τ·rate)).
fn parse_grid(taus: &Bound<'_, PyAny>, rate_hz: f64) -> PyResult<TauGrid> {
    if let Ok(name) = taus.extract::<String>() {
        return match name.as_str() {
            "octave" => Ok(TauGrid::Octave),
            other => Err(bad(format!(
                "taus \"{other}\": expected \"octave\", points per decade (int) or τ values (s)"
            ))),
        };
    }
    if let Ok(k) = taus.extract::<u32>() {
        return Ok(TauGrid::PerDecade(k));
    }
    let tau = array1(taus, "taus")?;
    let factors = tau
        .as_slice()?
        .iter()
        .map(|&t| {
            let m = (t * rate_hz).round();
            if m.is_finite() && m >= 1.0 {
                Ok(m as usize)
            } else {
                Err(bad(format!(
                    "taus: τ = {t} s is below the sample period 1/{rate_hz} s"
                )))
            }
        })
        .collect::<PyResult<Vec<usize>>>()?;
    Ok(TauGrid::Factors(factors))
}

/// [`PhaseRecord::deviations_at`] compiled with AVX2: four values per register instead of the
/// baseline's two, the same operations in the same order (no fused multiply-add), so the same
/// numbers (measured in docs/scale-out.md).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn sweep_avx2(
    record: &PhaseRecord,
    kind: DeviationKind,
    ms: &[usize],
) -> Vec<Option<(f64, usize)>> {
    record.deviations_at(kind, ms)
}

/// The sweep of one thread's factors: [`sweep_avx2`] where the CPU has AVX2.
fn sweep(record: &PhaseRecord, kind: DeviationKind, ms: &[usize]) -> Vec<Option<(f64, usize)>> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2 (checked just above).
        return unsafe { sweep_avx2(record, kind, ms) };
    }
    record.deviations_at(kind, ms)
}

/// The curve of `kind` over `grid` of the rate samples `x` at `rate_hz`, GIL released, the
/// factors swept on the available cores (`deviation_parallel`: the numbers do not depend on
/// the thread count).
fn curve(
    py: Python<'_>,
    x: &Bound<'_, PyAny>,
    rate_hz: f64,
    kind: DeviationKind,
    grid: TauGrid,
    confidence: f64,
) -> PyResult<AllanCurve> {
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(bad(format!(
            "rate = {rate_hz}: expected a sample rate > 0 Hz"
        )));
    }
    let x = array1(x, "x")?;
    let samples = x.as_slice()?;
    py.detach(|| {
        let record = PhaseRecord::from_rate(samples, 1.0 / rate_hz)?;
        deviation_parallel(&record, kind, &grid, confidence, sweep)
    })
    .map_err(|e| bad(format!("allan: {e}")))
}

/// Allan-family deviation of a rate record: τ (s), the deviation and its confidence interval
/// (input unit), the number of summands and the equivalent degrees of freedom.
#[pyfunction]
#[pyo3(signature = (x, rate, kind = "oadev", taus = None, confidence = DEFAULT_CONFIDENCE))]
fn allan<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    rate: f64,
    kind: &str,
    taus: Option<&Bound<'py, PyAny>>,
    confidence: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let grid = match taus {
        Some(t) => parse_grid(t, rate)?,
        None => TauGrid::PerDecade(sextant_pipeline::allan::DEFAULT_PER_DECADE),
    };
    let c = curve(py, x, rate, parse_kind(kind)?, grid, confidence)?;
    let col = |f: fn(&AllanPoint) -> f64| vector(py, c.points.iter().map(f).collect::<Vec<f64>>());
    let d = PyDict::new(py);
    d.set_item("tau_s", col(|p| p.tau_s))?;
    d.set_item("dev", col(|p| p.deviation))?;
    d.set_item("dev_lo", col(|p| p.deviation_lo))?;
    d.set_item("dev_hi", col(|p| p.deviation_hi))?;
    d.set_item(
        "n",
        vector(
            py,
            c.points
                .iter()
                .map(|p| p.n_terms as u64)
                .collect::<Vec<u64>>(),
        ),
    )?;
    d.set_item("edf", col(|p| p.edf))?;
    Ok(d)
}

fn line<'py>(py: Python<'py>, l: &Option<FittedLine>) -> PyResult<Option<Bound<'py, PyDict>>> {
    let Some(l) = l else { return Ok(None) };
    let d = PyDict::new(py);
    d.set_item("value", l.value)?;
    d.set_item("value_lo", l.value_lo)?;
    d.set_item("value_hi", l.value_hi)?;
    d.set_item("slope", l.slope)?;
    d.set_item("tau_min_s", l.tau_min_s)?;
    d.set_item("tau_max_s", l.tau_max_s)?;
    d.set_item("n_points", l.n_points)?;
    Ok(Some(d))
}

fn terms_dict<'py>(py: Python<'py>, t: &NoiseTerms) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("quantization", line(py, &t.quantization)?)?;
    d.set_item("white", line(py, &t.white)?)?;
    d.set_item("rate_random_walk", line(py, &t.rate_random_walk)?)?;
    d.set_item("rate_ramp", line(py, &t.rate_ramp)?)?;
    let bi = match &t.bias_instability {
        Some(b) => {
            let e = PyDict::new(py);
            e.set_item("value", b.value)?;
            e.set_item("deviation_min", b.deviation_min)?;
            e.set_item("tau_s", b.tau_s)?;
            e.set_item("is_interior_minimum", b.is_interior_minimum)?;
            Some(e)
        }
        None => None,
    };
    d.set_item("bias_instability", bi)?;
    let g = t.gyro_datasheet();
    let gyro = PyDict::new(py);
    gyro.set_item("quantization_urad", g.quantization_urad)?;
    gyro.set_item("arw_deg_per_sqrt_hr", g.arw_deg_per_sqrt_hr)?;
    gyro.set_item("bias_instability_deg_per_hr", g.bias_instability_deg_per_hr)?;
    gyro.set_item("bias_corr_time_s", g.bias_corr_time_s)?;
    gyro.set_item("rrw_deg_per_hr_per_sqrt_hr", g.rrw_deg_per_hr_per_sqrt_hr)?;
    gyro.set_item("rate_ramp_deg_per_hr2", g.rate_ramp_deg_per_hr2)?;
    d.set_item("gyro_datasheet", gyro)?;
    let a = t.accel_datasheet();
    let accel = PyDict::new(py);
    accel.set_item("quantization_m_s", a.quantization_m_s)?;
    accel.set_item("vrw_m_s_per_sqrt_hr", a.vrw_m_s_per_sqrt_hr)?;
    accel.set_item("bias_instability_mg", a.bias_instability_mg)?;
    accel.set_item("bias_corr_time_s", a.bias_corr_time_s)?;
    accel.set_item("rrw_m_s2_per_sqrt_hr", a.rrw_m_s2_per_sqrt_hr)?;
    accel.set_item("rate_ramp_m_s3", a.rate_ramp_m_s3)?;
    d.set_item("accel_datasheet", accel)?;
    Ok(d)
}

/// IEEE 952 noise terms of a rate record from its overlapping Allan deviation: each term's
/// value in SI (for gyro data in rad/s: rad, rad/√s, rad/s, rad/s/√s, rad/s²) with its
/// interval, and the same terms in gyro and accelerometer datasheet units.
#[pyfunction]
#[pyo3(signature = (x, rate, taus = None))]
fn identify_noise<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    rate: f64,
    taus: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let grid = match taus {
        Some(t) => parse_grid(t, rate)?,
        None => TauGrid::PerDecade(sextant_pipeline::allan::DEFAULT_PER_DECADE),
    };
    let c = curve(
        py,
        x,
        rate,
        DeviationKind::Overlapping,
        grid,
        DEFAULT_CONFIDENCE,
    )?;
    let terms = sextant::sensors::allan::identify_noise(&c)
        .map_err(|e| bad(format!("identify_noise: {e}")))?;
    terms_dict(py, &terms)
}

/// The χ² quantile: x with P(X ≤ x) = `p` for `dof` degrees of freedom (for NEES and
/// innovation bounds).
#[pyfunction]
fn chi2_quantile(p: f64, dof: f64) -> PyResult<f64> {
    sextant::stats::chi_square_quantile(p, dof).ok_or_else(|| {
        bad(format!(
            "chi2_quantile({p}, {dof}): expected 0 < p < 1 and dof > 0"
        ))
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(chi2_quantile, m)?)?;
    m.add_function(wrap_pyfunction!(allan, m)?)?;
    m.add_function(wrap_pyfunction!(identify_noise, m)?)
}
