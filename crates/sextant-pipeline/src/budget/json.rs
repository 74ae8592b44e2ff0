//! The budgets as JSON values, the form `sextant budget … --json` prints and the Python
//! package's `sextant.budget_*` return: one builder per budget of this module.

use anyhow::{bail, Result};
use serde_json::{json, Map, Value};

use super::gnss::{GnssBudgetReport, SkyReport};
use super::heading::{gyrocompass_from_imu, GyrocompassImuInput, HeadingError, HeadingReport};
use super::ins::{BiasKnowledge, InsBudgetReport, InsBudgetRow, RandomWalkModel};
use super::rf::RfReport;
use super::serial::SerialReport;

/// The GNSS budget as `sextant budget gnss --json` prints it: corrections, the terms (m), UERE,
/// the plain sum and, with a sky, its DOP and position error.
pub fn gnss_json(r: &GnssBudgetReport) -> Value {
    let c = &r.corrections;
    let mut terms = Map::new();
    for t in &r.terms {
        terms.insert(t.source.into(), t.sigma_m.into());
    }
    let mut v = json!({
        "corrections": {"sbas": c.sbas, "dgnss": c.dgnss, "dual_frequency": c.dual_frequency},
        "terms_m": terms,
        "uere_m": r.uere_m,
        "sum_m": r.sum_m,
    });
    match &r.sky {
        None => {}
        Some(SkyReport::GivenPdop { pdop, position_m }) => {
            v["sky"] = "given PDOP".into();
            v["dop"] = json!({ "pdop": pdop });
            v["position_error"] = json!({ "position_m": position_m });
        }
        Some(SkyReport::Dop {
            description,
            dop: d,
            error: e,
        }) => {
            v["sky"] = description.as_str().into();
            v["dop"] = json!({"gdop": d.gdop, "pdop": d.pdop, "hdop": d.hdop, "vdop": d.vdop,
                              "tdop": d.tdop, "satellites": d.satellites});
            v["position_error"] = json!({
                "position_m": e.position_m, "horizontal_m": e.horizontal_m,
                "vertical_m": e.vertical_m, "time_s": e.time_s,
            });
        }
    }
    v
}

/// The heading budget as `sextant budget heading --json` prints it: each method with inputs,
/// its inputs and heading error (°).
///
/// Errors: no method has inputs.
pub fn heading_json(r: &HeadingReport, imu: Option<&GyrocompassImuInput>) -> Result<Value> {
    let mut v = Map::new();
    if let Some(input) = imu {
        let p = gyrocompass_from_imu(input)?;
        v.insert(
            "gyrocompass_imu".into(),
            json!({"imu_grade": input.imu_grade, "lat_deg": input.lat_deg,
                   "gyro_bias_deg_hr": p.gyro_bias_deg_hr,
                   "arw_deg_per_sqrt_hr": p.arw_deg_per_sqrt_hr,
                   "static_time_s": p.static_time_s, "heading_sigma_deg": p.heading_sigma_deg,
                   "limit_deg": p.limit_deg}),
        );
    } else if r.is_empty() {
        bail!(
            "give --baseline-m with --rel-pos-err-m (GNSS compass), --gyro-bias-deg-hr with \
             --lat-deg or --gyrocompass with --lat-deg and --imu-grade (gyrocompass), or \
             --tilt-err-deg with --inclination-deg (magnetic)"
        );
    }
    let methods = [
        (
            "gnss_compass",
            r.gnss_compass.map(
                |HeadingError {
                     input: c,
                     heading_error_deg: deg,
                 }| {
                    json!({"baseline_m": c.baseline_m, "rel_pos_err_m": c.rel_pos_err_m,
                       "baseline_err_m": c.baseline_err_m, "heading_error_deg": deg})
                },
            ),
        ),
        (
            "gyrocompass",
            r.gyrocompass.map(
                |HeadingError {
                     input: g,
                     heading_error_deg: deg,
                 }| {
                    json!({"gyro_bias_deg_hr": g.gyro_bias_deg_hr, "lat_deg": g.lat_deg,
                       "arw_deg_per_sqrt_hr": g.arw_deg_per_sqrt_hr, "averaging_s": g.averaging_s,
                       "heading_error_deg": deg})
                },
            ),
        ),
        (
            "magnetic",
            r.magnetic.map(
                |HeadingError {
                     input: m,
                     heading_error_deg: deg,
                 }| {
                    json!({"tilt_err_deg": m.tilt_err_deg, "inclination_deg": m.inclination_deg,
                       "heading_error_deg": deg})
                },
            ),
        ),
    ];
    for (name, method) in methods {
        if let Some(m) = method {
            v.insert(name.into(), m);
        }
    }
    Ok(Value::Object(v))
}

/// One channel of [`ins_json`]: the rows over time.
fn channel_json(per_t: &[InsBudgetRow]) -> Value {
    let arr = |f: &dyn Fn(&InsBudgetRow) -> f64| -> Value { per_t.iter().map(f).collect() };
    let mut terms = Map::new();
    let term_count = per_t.first().map_or(0, |e| e.terms.len());
    for k in 0..term_count {
        terms.insert(
            per_t[0].terms[k].term.into(),
            json!({
                "attitude_error_deg": arr(&|e| e.terms[k].error.attitude_deg),
                "velocity_error_m_s": arr(&|e| e.terms[k].error.velocity_m_s),
                "position_error_m": arr(&|e| e.terms[k].error.position_m),
            }),
        );
    }
    json!({
        "attitude_error_deg": arr(&|e| e.rss.attitude_deg),
        "velocity_error_m_s": arr(&|e| e.rss.velocity_m_s),
        "position_error_m": arr(&|e| e.rss.position_m),
        "attitude_error_3sigma_deg": arr(&|e| e.three_sigma.attitude_deg),
        "velocity_error_3sigma_m_s": arr(&|e| e.three_sigma.velocity_m_s),
        "position_error_3sigma_m": arr(&|e| e.three_sigma.position_m),
        "position_error_linear_sum_m": arr(&|e| e.linear_sum.position_m),
        "dominant_position_term": per_t
            .iter()
            .map(|e| e.dominant_position_term)
            .collect::<Vec<_>>(),
        "terms": terms,
    })
}

/// The INS budget as `sextant budget ins --json` prints it: the IMU, the options, and per
/// channel the 1-σ and 3-σ errors, the linear sum, the dominant terms and every term per time.
pub fn ins_json(r: &InsBudgetReport) -> Value {
    let mut v = json!({
        "source": r.source,
        "imu": {
            "accel_bias_mg": r.imu.accel_bias_mg,
            "vrw_m_s_per_sqrt_hr": r.imu.vrw_m_s_per_sqrt_hr,
            "gyro_bias_deg_hr": r.imu.gyro_bias_deg_hr,
            "arw_deg_per_sqrt_hr": r.imu.arw_deg_per_sqrt_hr,
        },
        "bias_knowledge": match r.bias_knowledge {
            BiasKnowledge::InRun => "in-run",
            BiasKnowledge::TurnOn => "turn-on",
        },
        "random_walk_model": match r.random_walk_model {
            RandomWalkModel::Stochastic => "stochastic",
            RandomWalkModel::Primer => "primer",
        },
        "times_s": r.times_s,
    });
    for channel in &r.channels {
        v[channel.name] = channel_json(&channel.rows);
        v[channel.name]["dominance"] = channel
            .dominance
            .iter()
            .map(|d| json!({"from_s": d.from_s, "term": d.term}))
            .collect();
    }
    v
}

/// The serial link as `sextant budget serial --json` prints it: per stream its load, time per
/// message and latency, and the link's utilization, what fits and the advice.
pub fn serial_json(report: &SerialReport) -> Value {
    let r = &report.link;
    let mut streams = Vec::new();
    for (k, s) in r.streams.iter().enumerate() {
        let mut o = json!({
            "name": s.name, "bytes": s.bytes, "rate_hz": s.rate_hz, "bits_per_s": s.bits_per_s,
            "utilization_pct": 100.0 * s.utilization, "time_per_message_ms": 1e3 * s.time_per_message_s,
            "max_rate_hz": s.max_rate_hz,
        });
        if let Some(l) = report.latency.as_ref().and_then(|l| l.get(k)) {
            o["latency_ms"] = json!({"rise_time": 1e3 * l.rise_time_s,
                "transmission": 1e3 * l.transmission_s, "total": 1e3 * l.total_s});
        }
        streams.push(o);
    }
    json!({
        "baud": r.baud, "framing": r.framing.name(), "bits_per_byte": r.framing.bits_per_byte(),
        "max_utilization_pct": 100.0 * r.max_utilization, "streams": streams,
        "utilization_pct": 100.0 * r.utilization, "fits": r.fits(),
        "required_baud": r.required_baud, "required_standard_baud": r.required_standard_baud,
        "drop": r.drop, "advice": r.advice(),
    })
}

/// The RF chain as `sextant budget rf --json` prints it: gains and losses (dB), margin.
pub fn rf_json(b: &RfReport) -> Value {
    json!({
        "lna_gain_db": b.lna_gain_db, "freq_mhz": b.freq_mhz,
        "splitter_loss_db": b.splitter_loss_db, "cable_loss_db": b.cable_loss_db,
        "connector_loss_db": b.connector_loss_db, "net_gain_db": b.net_gain_db,
        "min_net_gain_db": b.min_net_gain_db, "margin_db": b.margin_db,
    })
}
