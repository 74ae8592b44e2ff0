//! The budgets as the pipeline evaluates them for `sextant budget`: `sextant.ins_budget`, the
//! free-inertial error budget (primer eq. 3.2–3.17) of a Table 3.2 grade or a datasheet TOML,
//! term by term; `sextant.heading_budget`, the heading error of a GNSS compass (eq. 1.5),
//! gyrocompassing (section 1.4.2) and a magnetometer under a tilt error (section 3.5.4);
//! `sextant.budget_ins`, `budget_gnss` (Table 3.3, DOP), `budget_heading`, `budget_serial`
//! (Table 4.1) and `budget_rf` (section 4.5.2): each budget as the dict of the JSON that
//! `sextant budget … --json` prints (`sextant_pipeline::budget::json`).

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use sextant_pipeline::budget::gnss::{
    gnss_budget, AzEl, Corrections, GnssBudgetConfig, Sky, DEFAULT_ALT_M, DEFAULT_MASK_DEG,
    DEFAULT_TIME_S,
};
use sextant_pipeline::budget::heading::{
    heading_budget as run_heading, GnssCompassInput, GyrocompassInput, HeadingConfig,
    HeadingReport, MagneticInput, DEFAULT_BASELINE_ERR_M,
};
use sextant_pipeline::budget::ins::{
    ins_budget as run_budget, BiasKnowledge, ErrorSigmas, Grade, ImuSource, InsBudgetConfig,
    InsBudgetReport, RandomWalkModel,
};
use sextant_pipeline::budget::json::{gnss_json, heading_json, ins_json, rf_json, serial_json};
use sextant_pipeline::budget::rf::{
    rf_budget, RfConfig, DEFAULT_MIN_NET_GAIN_DB, DEFAULT_SPLITTER_OUTPUTS, GPS_L1_MHZ,
};
use sextant_pipeline::budget::serial::{
    serial_budget, SerialConfig, DEFAULT_BAUD, DEFAULT_FRAMING, DEFAULT_MAX_UTIL_PCT,
};

use crate::arrays::vector;
use crate::{bad, to_py};

fn sigmas<'py>(py: Python<'py>, rows: &[ErrorSigmas]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item(
        "attitude_deg",
        vector(py, rows.iter().map(|e| e.attitude_deg).collect()),
    )?;
    d.set_item(
        "velocity_m_s",
        vector(py, rows.iter().map(|e| e.velocity_m_s).collect()),
    )?;
    d.set_item(
        "position_m",
        vector(py, rows.iter().map(|e| e.position_m).collect()),
    )?;
    Ok(d)
}

/// The INS budget configuration of the keyword arguments of `ins_budget` and `budget_ins`.
#[allow(clippy::too_many_arguments)]
fn ins_config(
    imu: &str,
    times_s: Option<Vec<f64>>,
    bias: &str,
    random_walk: &str,
    turn_rate_deg_s: f64,
    accel_m_s2: f64,
    init_att_deg: f64,
    init_vel_m_s: f64,
    init_pos_m: f64,
) -> PyResult<InsBudgetConfig> {
    let source = match Grade::from_name(imu) {
        Ok(g) => ImuSource::Grade(g),
        Err(_) => ImuSource::File(PathBuf::from(imu)),
    };
    let mut config = InsBudgetConfig::new(source);
    if let Some(t) = times_s {
        config.times_s = t;
    }
    config.bias = match bias {
        "in-run" => BiasKnowledge::InRun,
        "turn-on" => BiasKnowledge::TurnOn,
        other => {
            return Err(bad(format!(
                "bias \"{other}\": expected \"in-run\" or \"turn-on\""
            )))
        }
    };
    config.random_walk_model = match random_walk {
        "stochastic" => RandomWalkModel::Stochastic,
        "primer" => RandomWalkModel::Primer,
        other => {
            return Err(bad(format!(
                "random_walk \"{other}\": expected \"stochastic\" or \"primer\""
            )))
        }
    };
    config.turn_rate_deg_s = turn_rate_deg_s;
    config.accel_m_s2 = accel_m_s2;
    config.init_att_deg = init_att_deg;
    config.init_vel_m_s = init_vel_m_s;
    config.init_pos_m = init_pos_m;
    Ok(config)
}

/// Declares a Python function over the INS budget's keyword arguments: `$name(py, config)`
/// turns the configuration into the function's result.
macro_rules! ins_budget_fn {
    ($(#[$doc:meta])* $name:ident, $body:expr) => {
        $(#[$doc])*
        #[pyfunction]
        #[pyo3(signature = (imu, times_s = None, *, bias = "in-run", random_walk = "stochastic",
            turn_rate_deg_s = 0.0, accel_m_s2 = 0.0, init_att_deg = 0.0, init_vel_m_s = 0.0,
            init_pos_m = 0.0))]
        #[allow(clippy::too_many_arguments)]
        fn $name<'py>(
            py: Python<'py>,
            imu: &str,
            times_s: Option<Vec<f64>>,
            bias: &str,
            random_walk: &str,
            turn_rate_deg_s: f64,
            accel_m_s2: f64,
            init_att_deg: f64,
            init_vel_m_s: f64,
            init_pos_m: f64,
        ) -> PyResult<Bound<'py, PyAny>> {
            let config = ins_config(
                imu, times_s, bias, random_walk, turn_rate_deg_s, accel_m_s2, init_att_deg,
                init_vel_m_s, init_pos_m,
            )?;
            let report = run_budget(&config).map_err(to_py)?;
            let f: fn(Python<'py>, InsBudgetReport) -> PyResult<Bound<'py, PyAny>> = $body;
            f(py, report)
        }
    };
}

ins_budget_fn!(
    /// The INS budget at `times_s`: `imu` is a grade name (consumer, industrial, tactical,
    /// navigation) or a datasheet TOML path. Per channel (horizontal, vertical): the 1-σ RSS, the
    /// linear sum and every term's attitude (°), velocity (m/s) and position (m) error per time.
    ins_budget,
    |py, report| Ok(ins_arrays(py, &report)?.into_any())
);

ins_budget_fn!(
    /// The INS budget as `sextant budget ins --json` prints it, as a dict (same arguments as
    /// `ins_budget`).
    budget_ins,
    |py, report| from_json(py, &ins_json(&report))
);

/// The arrays of `ins_budget`.
fn ins_arrays<'py>(py: Python<'py>, report: &InsBudgetReport) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("source", report.source.clone())?;
    d.set_item("t_s", vector(py, report.times_s.clone()))?;
    for channel in &report.channels {
        let c = PyDict::new(py);
        let rss: Vec<ErrorSigmas> = channel.rows.iter().map(|r| r.rss).collect();
        let sum: Vec<ErrorSigmas> = channel.rows.iter().map(|r| r.linear_sum).collect();
        c.set_item("rss", sigmas(py, &rss)?)?;
        c.set_item("linear_sum", sigmas(py, &sum)?)?;
        let terms = PyDict::new(py);
        if let Some(first) = channel.rows.first() {
            for (k, term) in first.terms.iter().enumerate() {
                let rows: Vec<ErrorSigmas> =
                    channel.rows.iter().map(|r| r.terms[k].error).collect();
                terms.set_item(term.term, sigmas(py, &rows)?)?;
            }
        }
        c.set_item("terms", terms)?;
        d.set_item(channel.name, c)?;
    }
    Ok(d)
}

/// Declares a Python function over the heading budget's keyword arguments: `$body(py,
/// report)` turns the evaluated budget into the function's result.
macro_rules! heading_budget_fn {
    ($(#[$doc:meta])* $name:ident, $body:expr) => {
        $(#[$doc])*
        #[pyfunction]
        #[pyo3(signature = (*, baseline_m = None, rel_pos_err_m = None,
            baseline_err_m = DEFAULT_BASELINE_ERR_M, gyro_bias_deg_hr = None, lat_deg = None,
            arw_deg_per_sqrt_hr = None, averaging_s = None, tilt_err_deg = None,
            inclination_deg = None))]
        #[allow(clippy::too_many_arguments)]
        fn $name<'py>(
            py: Python<'py>,
            baseline_m: Option<f64>,
            rel_pos_err_m: Option<f64>,
            baseline_err_m: f64,
            gyro_bias_deg_hr: Option<f64>,
            lat_deg: Option<f64>,
            arw_deg_per_sqrt_hr: Option<f64>,
            averaging_s: Option<f64>,
            tilt_err_deg: Option<f64>,
            inclination_deg: Option<f64>,
        ) -> PyResult<Bound<'py, PyAny>> {
            let both = |a: Option<f64>, b: Option<f64>, names: &str| match (a, b) {
                (Some(a), Some(b)) => Ok(Some((a, b))),
                (None, None) => Ok(None),
                _ => Err(bad(format!("{}: give {names} together", stringify!($name)))),
            };
            let config = HeadingConfig {
                gnss_compass: both(baseline_m, rel_pos_err_m, "baseline_m and rel_pos_err_m")?
                    .map(|(baseline_m, rel_pos_err_m)| GnssCompassInput {
                        baseline_m,
                        rel_pos_err_m,
                        baseline_err_m,
                    }),
                gyrocompass: both(gyro_bias_deg_hr, lat_deg, "gyro_bias_deg_hr and lat_deg")?
                    .map(|(gyro_bias_deg_hr, lat_deg)| GyrocompassInput {
                        gyro_bias_deg_hr,
                        lat_deg,
                        arw_deg_per_sqrt_hr,
                        averaging_s,
                    }),
                magnetic: both(tilt_err_deg, inclination_deg, "tilt_err_deg and inclination_deg")?
                    .map(|(tilt_err_deg, inclination_deg)| MagneticInput {
                        tilt_err_deg,
                        inclination_deg,
                    }),
            };
            let report = run_heading(&config).map_err(to_py)?;
            let f: fn(Python<'py>, HeadingReport) -> PyResult<Bound<'py, PyAny>> = $body;
            f(py, report)
        }
    };
}

heading_budget_fn!(
    /// Heading error, 1-σ degrees, of each method whose inputs are given: a GNSS compass
    /// (`baseline_m`, `rel_pos_err_m`, `baseline_err_m`), gyrocompassing (`gyro_bias_deg_hr`,
    /// `lat_deg`, optional `arw_deg_per_sqrt_hr` with `averaging_s`) and a magnetic compass
    /// (`tilt_err_deg`, `inclination_deg`). Methods without inputs are None.
    heading_budget,
    |py, report| {
        let d = PyDict::new(py);
        d.set_item("gnss_compass_deg", report.gnss_compass.map(|e| e.heading_error_deg))?;
        d.set_item("gyrocompass_deg", report.gyrocompass.map(|e| e.heading_error_deg))?;
        d.set_item("magnetic_deg", report.magnetic.map(|e| e.heading_error_deg))?;
        Ok(d.into_any())
    }
);

heading_budget_fn!(
    /// The heading budget as `sextant budget heading --json` prints it, as a dict (the
    /// arguments of `heading_budget`); no method with inputs is an error.
    budget_heading,
    |_py, report| from_json(_py, &heading_json(&report, None).map_err(to_py)?)
);

/// The GNSS budget as `sextant budget gnss --json` prints it, as a dict: the corrections, the
/// pseudorange terms (m), UERE and, with a sky, DOP and position error. The sky is a given
/// `pdop`, satellites `sky` as (azimuth, elevation) pairs in degrees, or the nominal GPS
/// constellation seen from `lat_deg`, `lon_deg` (`alt_m`, `time_s` after the slot epoch).
#[pyfunction]
#[pyo3(signature = (*, sbas = false, dgnss = false, dual_frequency = false, pdop = None,
    sky = None, lat_deg = None, lon_deg = None, alt_m = DEFAULT_ALT_M, time_s = DEFAULT_TIME_S,
    mask_deg = DEFAULT_MASK_DEG))]
#[allow(clippy::too_many_arguments)]
fn budget_gnss<'py>(
    py: Python<'py>,
    sbas: bool,
    dgnss: bool,
    dual_frequency: bool,
    pdop: Option<f64>,
    sky: Option<Vec<(f64, f64)>>,
    lat_deg: Option<f64>,
    lon_deg: Option<f64>,
    alt_m: f64,
    time_s: f64,
    mask_deg: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let given = [
        pdop.is_some(),
        sky.is_some(),
        lat_deg.is_some() || lon_deg.is_some(),
    ];
    if given.iter().filter(|&&g| g).count() > 1 {
        return Err(bad("budget_gnss: give one of pdop, sky or lat_deg/lon_deg"));
    }
    let sky = match (pdop, sky, lat_deg, lon_deg) {
        (Some(p), ..) => Sky::GivenPdop(p),
        (_, Some(sats), ..) => Sky::Satellites(
            sats.iter()
                .map(|&(az, el)| {
                    AzEl::from_degrees(az, el)
                        .map_err(|e| bad(format!("budget_gnss: sky ({az}, {el}): {e}")))
                })
                .collect::<PyResult<_>>()?,
        ),
        (_, _, Some(lat_deg), Some(lon_deg)) => Sky::NominalGps {
            lat_deg,
            lon_deg,
            alt_m,
            time_s,
        },
        (_, _, None, None) => Sky::None,
        _ => return Err(bad("budget_gnss: give lat_deg and lon_deg together")),
    };
    let config = GnssBudgetConfig {
        corrections: Corrections {
            sbas,
            dgnss,
            dual_frequency,
        },
        sky,
        mask_deg,
    };
    from_json(py, &gnss_json(&gnss_budget(&config).map_err(to_py)?))
}

/// The serial link as `sextant budget serial --json` prints it, as a dict: `messages` as
/// `NAME@HZ,…` (e.g. "VNINS@50,VNIMU@200"), per stream its load and time per message (with
/// `bandwidth_hz`, the latency), the utilization, whether the set fits and the advice.
#[pyfunction]
#[pyo3(signature = (messages, *, baud = DEFAULT_BAUD, framing = DEFAULT_FRAMING,
    max_util_pct = DEFAULT_MAX_UTIL_PCT, bandwidth_hz = None))]
fn budget_serial<'py>(
    py: Python<'py>,
    messages: &str,
    baud: f64,
    framing: &str,
    max_util_pct: f64,
    bandwidth_hz: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let config = SerialConfig {
        baud,
        framing: framing.into(),
        messages: messages.into(),
        max_util_pct,
        bandwidth_hz,
    };
    from_json(py, &serial_json(&serial_budget(&config).map_err(to_py)?))
}

/// The GNSS antenna chain as `sextant budget rf --json` prints it, as a dict: `cables` as
/// "TYPE:LENGTH_M" (lmr400, lmr240 or a loss in dB/m), `connectors` (sma, mmcx or a loss in
/// dB), the splitter, the net gain and the margin (dB) over `min_net_gain_db`.
#[pyfunction]
#[pyo3(signature = (lna_gain_db, *, cables = Vec::new(), connectors = Vec::new(),
    splitter_outputs = DEFAULT_SPLITTER_OUTPUTS, freq_mhz = GPS_L1_MHZ,
    min_net_gain_db = DEFAULT_MIN_NET_GAIN_DB))]
fn budget_rf<'py>(
    py: Python<'py>,
    lna_gain_db: f64,
    cables: Vec<String>,
    connectors: Vec<String>,
    splitter_outputs: u32,
    freq_mhz: f64,
    min_net_gain_db: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let config = RfConfig {
        lna_gain_db,
        cables,
        connectors,
        splitter_outputs,
        freq_mhz,
        min_net_gain_db,
    };
    from_json(py, &rf_json(&rf_budget(&config).map_err(to_py)?))
}

/// A JSON value as the Python object `json.loads` makes of it (dicts, lists, numbers, None).
fn from_json<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (v.to_string(),))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(ins_budget, m)?)?;
    m.add_function(wrap_pyfunction!(heading_budget, m)?)?;
    m.add_function(wrap_pyfunction!(budget_ins, m)?)?;
    m.add_function(wrap_pyfunction!(budget_heading, m)?)?;
    m.add_function(wrap_pyfunction!(budget_gnss, m)?)?;
    m.add_function(wrap_pyfunction!(budget_serial, m)?)?;
    m.add_function(wrap_pyfunction!(budget_rf, m)?)
}
