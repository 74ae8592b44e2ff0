//! What `sextant ins` prints: the run summary and the `--truth` error table (Markdown).

use sextant_pipeline::ins::aiding::AidingReport;
use sextant_pipeline::ins::{ErrorTable, PartCounts, Report};

/// A few lines for the terminal: counts, alignment, run time.
pub fn summary(report: &Report) -> String {
    let g = &report.gnss;
    let mut s = format!(
        "{}: {} IMU samples in {:.3} s ({:.2} M samples/s)\nGNSS: {} fixes, {} used ({} down-weighted), {} rejected, {} dropped (--drop-gnss), {} skipped (quality)\n",
        report.name,
        report.imu_samples,
        report.run_time_s,
        report.imu_samples as f64 / report.run_time_s.max(1e-9) / 1e6,
        g.read,
        g.used,
        g.down_weighted,
        g.rejected,
        g.dropped,
        g.skipped,
    );
    let h = &report.heading;
    if h.read > 0 {
        s += &format!(
            "heading: {} read, {} used, {} rejected\n",
            h.read, h.used, h.rejected
        );
    }
    s += &aiding_summary(&report.aiding);
    match &report.aligned {
        Some((t, how)) => s += &format!("aligned at t = {t:.3} s ({how})\n"),
        None => s += "never aligned (not enough static time, speed or heading information)\n",
    }
    if let Some(m) = report.mounting.as_ref().filter(|m| m.estimated) {
        let [r, p, y] = m.rpy_deg;
        let [sr, sp, sy] = m.sigma_deg;
        let [ar, ap, ay] = m.arrangement_rpy_deg;
        s += &format!(
            "mounting (estimated): imu_mounting_rpy_deg = [{r:.2}, {p:.2}, {y:.2}]  1-σ [{sr:.2}, {sp:.2}, {sy:.2}] °; nearest axis arrangement [{ar:.0}, {ap:.0}, {ay:.0}], {:.2}° off\n",
            m.off_arrangement_deg,
        );
    }
    s
}

/// The aiding sensors' counts and the estimated wind, scale factors and barometer bias (empty
/// without aiding input).
fn aiding_summary(a: &AidingReport) -> String {
    if a.rows == 0 {
        return String::new();
    }
    let mut s = String::new();
    for (name, c) in [
        ("odometer", &a.odometer),
        ("airspeed", &a.airspeed),
        ("DVL", &a.dvl),
        ("baro", &a.baro),
    ] {
        if c.delivered > 0 {
            s += &format!(
                "{name}: {} delivered, {} used ({} down-weighted), {} rejected, {} not applied\n",
                c.delivered, c.used, c.down_weighted, c.rejected, c.not_applied
            );
        }
    }
    if let Some(e) = &a.estimates {
        let (x, sd) = (&e.states, &e.sigma);
        s += &format!(
            "aiding states: odometer scale {:+.0} ± {:.0} ppm, airspeed scale {:+.0} ± {:.0} ppm, DVL scale {:+.0} ± {:.0} ppm, wind N {:+.2} ± {:.2} E {:+.2} ± {:.2} m/s, baro bias {:+.2} ± {:.2} m\n",
            x.odometer_scale * 1e6, sd[0] * 1e6, x.airspeed_scale * 1e6, sd[1] * 1e6,
            x.dvl_scale * 1e6, sd[2] * 1e6, x.wind_ne_m_s[0], sd[3], x.wind_ne_m_s[1], sd[4],
            x.baro_bias_m, sd[5],
        );
    }
    s
}

/// The aiding section of the JSON summary (`None` without aiding input).
fn aiding_json(a: &AidingReport) -> Option<serde_json::Value> {
    (a.rows > 0).then(|| {
        serde_json::json!({
            "rows": a.rows,
            "odometer": parts(&a.odometer),
            "airspeed": parts(&a.airspeed),
            "dvl": parts(&a.dvl),
            "baro": parts(&a.baro),
            "estimates": a.estimates.map(|e| serde_json::json!({
                "odometer_scale": e.states.odometer_scale,
                "airspeed_scale": e.states.airspeed_scale,
                "dvl_scale": e.states.dvl_scale,
                "wind_ne_m_s": e.states.wind_ne_m_s,
                "baro_bias_m": e.states.baro_bias_m,
                "sigma": e.sigma,
            })),
        })
    })
}

/// The counts of one GNSS part as JSON.
fn parts(c: &PartCounts) -> serde_json::Value {
    serde_json::json!({
        "delivered": c.delivered, "used": c.used, "down_weighted": c.down_weighted,
        "rejected": c.rejected, "not_applied": c.not_applied,
    })
}

/// The summary as JSON: counts (per fix and per part), alignment, mounting (with 1-σ), the
/// number of events and the error tables.
pub fn json(report: &Report) -> serde_json::Value {
    let g = &report.gnss;
    let tables: serde_json::Map<String, serde_json::Value> = report
        .tables
        .iter()
        .map(|(name, t)| {
            let num = |x: f64| serde_json::json!(x.is_finite().then_some(x));
            (
                name.to_string(),
                serde_json::json!({
                    "horizontal_rms_m": num(t.horizontal_rms_m),
                    "horizontal_max_m": num(t.horizontal_max_m),
                    "vertical_rms_m": num(t.vertical_rms_m),
                    "velocity_rms_m_s": num(t.velocity_rms_m_s),
                    "outage_peak_m": num(t.outage_peak_m),
                }),
            )
        })
        .collect();
    let mut v = serde_json::json!({
        "name": report.name,
        "imu_samples": report.imu_samples,
        "run_time_s": report.run_time_s,
        "gnss": {
            "read": g.read, "used": g.used, "down_weighted": g.down_weighted,
            "rejected": g.rejected, "dropped": g.dropped, "skipped": g.skipped,
        },
        "gnss_position": parts(&report.gnss_position),
        "gnss_velocity": parts(&report.gnss_velocity),
        "events": report.events.len(),
        "aligned": report.aligned.as_ref().map(|(t, how)| serde_json::json!({"t_s": t, "method": how})),
        "mounting": report.mounting.map(|m| serde_json::json!({
            "imu_mounting_rpy_deg": m.rpy_deg,
            "sigma_deg": m.sigma_deg,
            "nearest_arrangement_rpy_deg": m.arrangement_rpy_deg,
            "off_arrangement_deg": m.off_arrangement_deg,
            "estimated": m.estimated,
        })),
        "tables": tables,
    });
    if let Some(a) = aiding_json(&report.aiding) {
        v["aiding"] = a;
    }
    v
}

/// Formats error tables as a Markdown table, one row per named solution.
pub fn markdown(rows: &[(&str, ErrorTable)]) -> String {
    let mut s = String::from(
        "| solution | horizontal RMS m | with GNSS m | 95 % m | max m | vertical RMS m | velocity RMS m/s | roll RMS ° | pitch RMS ° | yaw RMS ° | outage peak m | outage end m |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for (name, t) in rows {
        let cells = [
            t.horizontal_rms_m,
            t.aided_horizontal_rms_m,
            t.horizontal_p95_m,
            t.horizontal_max_m,
            t.vertical_rms_m,
            t.velocity_rms_m_s,
            t.rpy_rms_rad[0].to_degrees(),
            t.rpy_rms_rad[1].to_degrees(),
            t.rpy_rms_rad[2].to_degrees(),
            t.outage_peak_m,
            t.outage_end_m,
        ];
        let text: Vec<String> = cells
            .iter()
            .map(|x| {
                if x.is_finite() {
                    format!("{x:.3}")
                } else {
                    "–".to_string()
                }
            })
            .collect();
        s += &format!("| {name} | {} |\n", text.join(" | "));
    }
    s
}
