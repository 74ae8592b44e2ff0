//! What `sextant ins` prints: the run summary and the `--truth` error table (Markdown).

use sextant_pipeline::ins::aiding::AidingReport;
use sextant_pipeline::ins::raw::RawSummary;
use sextant_pipeline::ins::{ErrorTable, EventKind, PartCounts, Report};

/// Integrity events (spoofing suspected and cleared, GNSS position jumps, jamming suspected
/// and cleared, time-tag and clock jumps, constellations inconsistent and consistent again)
/// the summary lists.
const INTEGRITY_EVENTS_SHOWN: usize = 10;

/// Whether `kind` is an integrity event.
fn integrity(kind: EventKind) -> bool {
    matches!(
        kind,
        EventKind::SpoofingSuspected
            | EventKind::SpoofingCleared
            | EventKind::GnssPositionJump
            | EventKind::GnssJammingSuspected
            | EventKind::GnssJammingReported
            | EventKind::GnssJammingCleared
            | EventKind::GnssTimeBackwards
            | EventKind::GnssTimeJump
            | EventKind::GnssClockJump
            | EventKind::GnssClockDriftJump
            | EventKind::GnssConstellationInconsistent(_)
            | EventKind::GnssConstellationConsistent
    )
}

/// A few lines for the terminal: counts, alignment, run time; the time offset when
/// `time_offset_asked`.
pub fn summary(report: &Report, time_offset_asked: bool) -> String {
    let g = &report.gnss;
    let skipped = match report.imu_skipped_rows.count {
        0 => String::new(),
        n => format!(" ({n} rows skipped)"),
    };
    let mut s = format!(
        "{}: {} IMU samples{skipped} in {:.3} s ({:.2} M samples/s)\nGNSS: {} fixes, {} used ({} down-weighted), {} rejected, {} dropped (--drop-gnss), {} skipped (quality)\n",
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
    match (&report.time_offset, time_offset_asked) {
        (Some(t), _) => {
            s += &format!(
                "IMU–GNSS time offset: {:.1} ms (1-σ {:.1} ms, {} fixes), added to the GNSS time tags\n",
                t.offset_s * 1e3,
                t.sigma_s * 1e3,
                t.epochs
            )
        }
        (None, true) => {
            s += "IMU–GNSS time offset: not observable (too few turns at speed), none applied\n"
        }
        (None, false) => {}
    }
    if let Some(r) = &report.raw {
        s += &raw_summary(r);
    }
    let events: Vec<_> = report.events.iter().filter(|e| integrity(e.kind)).collect();
    if g.read > 0 {
        let jamming = match report.jamming_epochs {
            0 => {
                "jamming not monitored (needs raw GNSS with C/N0: --obs or --gnss-raw)".to_string()
            }
            n => format!(
                "jamming monitored on {n} epoch(s), {} excluded while jamming was suspected",
                report.jamming_excluded
            ),
        };
        s += &format!(
            "integrity: spoofing detector armed on {} fix(es); {} event(s), {} fix(es) excluded while spoofing was suspected; {jamming}\n",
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

/// The raw GNSS lines of the summary.
fn raw_summary(r: &RawSummary) -> String {
    let mut s = format!(
        "raw GNSS: {} epochs, {} single-point fixes ({} epochs without), {} applied per satellite\n",
        r.epochs, r.fixes, r.epochs_without_fix, r.tight_epochs
    );
    if r.tight_epochs > 0 {
        let [n0, n1, n2, n3, n4] = r.epochs_by_satellites_used;
        s += &format!(
            "  pseudoranges {} used, {} excluded; Doppler {} used, {} excluded; epochs by satellites used: 0: {n0}, 1: {n1}, 2: {n2}, 3: {n3}, ≥4: {n4}; clock resets {}\n",
            r.pseudoranges_used,
            r.pseudoranges_excluded,
            r.range_rates_used,
            r.range_rates_excluded,
            r.clock_resets
        );
    }
    for n in &r.notes {
        s += &format!("  note: {n}\n");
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
        "integrity_events": report.events.iter().filter(|e| integrity(e.kind)).map(|e| serde_json::json!({
            "t_s": e.t_s, "event": e.kind.name(), "value": e.value.is_finite().then_some(e.value),
        })).collect::<Vec<_>>(),
        "spoofing_excluded": report.spoofing_excluded,
        "spoofing_armed_fixes": report.spoofing_armed_fixes,
        "jamming_epochs": report.jamming_epochs,
        "jamming_excluded": report.jamming_excluded,
        "aligned": report.aligned.as_ref().map(|(t, how)| serde_json::json!({"t_s": t, "method": how})),
        "mounting": report.mounting.map(|m| serde_json::json!({
            "imu_mounting_rpy_deg": m.rpy_deg,
            "sigma_deg": m.sigma_deg,
            "nearest_arrangement_rpy_deg": m.arrangement_rpy_deg,
            "off_arrangement_deg": m.off_arrangement_deg,
            "estimated": m.estimated,
        })),
        "tables": tables,
        "skipped_rows": crate::cmd::bad_rows::json([("imu", &report.imu_skipped_rows)]),
    });
    if let Some(t) = &report.time_offset {
        v["time_offset"] = serde_json::json!({
            "offset_s": t.offset_s, "sigma_s": t.sigma_s, "fixes": t.epochs,
        });
    }
    if let Some(r) = &report.raw {
        v["raw"] = serde_json::to_value(r).unwrap_or_default();
    }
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
