//! What `sextant ins` prints: the run summary and the `--truth` error table (Markdown).

use sextant_pipeline::ins::{ErrorTable, Report};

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
    s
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
