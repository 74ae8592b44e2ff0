//! What `sextant ins` prints: the run summary and the `--truth` error table (Markdown).

use sextant_pipeline::ins::{ErrorTable, EventKind, PartCounts, Report};

/// Integrity events (spoofing suspected and cleared, GNSS position jumps) the summary lists.
const INTEGRITY_EVENTS_SHOWN: usize = 10;

/// Whether `kind` is an integrity event.
fn integrity(kind: EventKind) -> bool {
    matches!(
        kind,
        EventKind::SpoofingSuspected | EventKind::SpoofingCleared | EventKind::GnssPositionJump
    )
}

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
    let events: Vec<_> = report.events.iter().filter(|e| integrity(e.kind)).collect();
    if g.read > 0 {
        s += &format!(
            "integrity: spoofing detector armed on {} fix(es); {} event(s), {} fix(es) excluded while spoofing was suspected\n",
            report.spoofing_armed_fixes,
            events.len(),
            report.spoofing_excluded
        );
    }
    for e in events.iter().take(INTEGRITY_EVENTS_SHOWN) {
        s += &format!("  t = {:.3} s: {}", e.t_s, e.kind.name());
        if e.value.is_finite() {
            s += &format!(" ({:.1})", e.value);
        }
        s += "\n";
    }
    if events.len() > INTEGRITY_EVENTS_SHOWN {
        s += &format!(
            "  … {} more (--events FILE writes them all)\n",
            events.len() - INTEGRITY_EVENTS_SHOWN
        );
    }
    s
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
    serde_json::json!({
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
        "integrity_events": report.events.iter().filter(|e| integrity(e.kind)).map(|e| serde_json::json!({
            "t_s": e.t_s, "event": e.kind.name(), "value": e.value.is_finite().then_some(e.value),
        })).collect::<Vec<_>>(),
        "spoofing_excluded": report.spoofing_excluded,
        "spoofing_armed_fixes": report.spoofing_armed_fixes,
        "aligned": report.aligned.as_ref().map(|(t, how)| serde_json::json!({"t_s": t, "method": how})),
        "mounting": report.mounting.map(|m| serde_json::json!({
            "imu_mounting_rpy_deg": m.rpy_deg,
            "sigma_deg": m.sigma_deg,
            "nearest_arrangement_rpy_deg": m.arrangement_rpy_deg,
            "off_arrangement_deg": m.off_arrangement_deg,
            "estimated": m.estimated,
        })),
        "tables": tables,
    })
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
