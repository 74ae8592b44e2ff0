//! The report of an AHRS run: Euler angles, heading σ (from the attitude covariance's down
//! component), the magnetometer's use and disturbance flags and the other update flags, the
//! gyroscope bias with ±3σ, the configured hard iron and, when the run estimated it, the online
//! hard iron with ±σ and its resets.
//!
//! The run hands every estimate it writes to an [`AhrsCollector`]
//! ([`crate::ahrs::run_observed`]), so the report is the estimate CSV's rows, from the one
//! filter pass, in about 60 bytes per sample.

use anyhow::Result;
use sextant::fusion::ahrs::{AhrsEstimate, Status};

use super::downsample::{bucket_ranges, reduce_x, reduce_y};
use super::{cell, Chart, Document, Series, Table, PALETTE, TIME_BUCKETS};
use crate::ahrs::{estimate_row, Frame, Run, RunReport};

/// What the report keeps of each estimate of a run.
#[derive(Debug, Default, Clone)]
pub struct AhrsCollector {
    times_s: Vec<f64>,
    /// Roll, pitch, yaw (3-2-1, NED), °.
    euler_deg: Vec<[f32; 3]>,
    /// Heading and tilt 1-σ, °.
    sigma_deg: Vec<[f32; 2]>,
    /// Gyro bias and its 1-σ per axis, °/s.
    bias_deg_s: Vec<[[f32; 3]; 2]>,
    /// Online hard iron and its 1-σ per axis, µT: empty when the run did not estimate it
    /// (its σ zero or not finite); NaN for samples before the first estimate.
    hard_iron_ut: Vec<[[f32; 3]; 2]>,
    status: Vec<Status>,
}

impl AhrsCollector {
    /// Keeps the estimate `e` of the sample at `t_s`.
    pub fn push(&mut self, t_s: f64, e: &AhrsEstimate) {
        // The estimate CSV's yaw, pitch, roll columns (5, 6, 7), the primer's 3-2-1 angles.
        let row = estimate_row(t_s, e, Frame::Ned);
        let c = &e.attitude_cov;
        self.times_s.push(t_s);
        self.euler_deg
            .push([row[7] as f32, row[6] as f32, row[5] as f32]);
        self.sigma_deg.push([
            c[(2, 2)].max(0.0).sqrt().to_degrees() as f32,
            (c[(0, 0)].max(0.0) + c[(1, 1)].max(0.0))
                .sqrt()
                .to_degrees() as f32,
        ]);
        self.bias_deg_s.push([
            [0, 1, 2].map(|k| e.gyr_bias_rad_s[k].to_degrees() as f32),
            [0, 1, 2].map(|k| e.gyr_bias_sigma_rad_s[k].to_degrees() as f32),
        ]);
        let estimated = e
            .mag_bias_sigma_ut
            .iter()
            .any(|s| s.is_finite() && *s > 0.0);
        if estimated || !self.hard_iron_ut.is_empty() {
            self.hard_iron_ut
                .resize(self.times_s.len() - 1, [[f32::NAN; 3]; 2]);
            self.hard_iron_ut.push([
                [0, 1, 2].map(|k| e.mag_bias_ut[k] as f32),
                [0, 1, 2].map(|k| e.mag_bias_sigma_ut[k] as f32),
            ]);
        }
        self.status.push(e.status);
    }
}

/// The report of `run` (what it did: `report`) from the estimates it handed to `collected`.
pub fn document(run: &Run, report: &RunReport, collected: &AhrsCollector) -> Result<Document> {
    let AhrsCollector {
        times_s,
        euler_deg,
        sigma_deg,
        bias_deg_s,
        hard_iron_ut,
        status,
    } = collected;
    let use_mag = report.magnetometer;
    let n = times_s.len();
    let t0 = times_s.first().copied().unwrap_or(0.0);
    let rel_t: Vec<f64> = times_s.iter().map(|t| t - t0).collect();
    let ranges = bucket_ranges(n, TIME_BUCKETS);
    let x = reduce_x(&rel_t, &ranges);
    let series = |f: &dyn Fn(usize) -> f64| -> Vec<f32> {
        let v: Vec<f64> = (0..n).map(f).collect();
        reduce_y(&v, &ranges)
    };
    let note = format!(
        "{n} samples drawn as {} points: minimum and maximum per bucket",
        x.len()
    );
    let mut att = Chart::new("Attitude (3-2-1, NED)", "t − t0 (s)", "°", x.clone());
    for (k, name) in ["roll", "pitch", "yaw"].into_iter().enumerate() {
        att.series.push(Series::line(
            format!("{name} (°)"),
            PALETTE[k],
            series(&|i| f64::from(euler_deg[i][k])),
        ));
    }
    att.note = note.clone();
    let mut sigma = Chart::new("Heading 1-σ", "t − t0 (s)", "°", x.clone());
    sigma.series.push(Series::line(
        "heading σ (°)",
        PALETTE[2],
        series(&|i| f64::from(sigma_deg[i][0])),
    ));
    sigma.series.push(Series::line(
        "tilt σ (°)",
        PALETTE[3],
        series(&|i| f64::from(sigma_deg[i][1])),
    ));
    sigma.note = note.clone();
    let mut flags = Chart::new(
        "Updates: magnetometer used / disturbed, accelerometer rejected, rest (0/1, offset)",
        "t − t0 (s)",
        "flag",
        x.clone(),
    );
    let flag = |on: bool, offset: f64| if on { 1.0 + offset } else { offset };
    for (k, (name, f)) in [
        (
            "magnetometer used",
            &(|i: usize| status[i].mag_used) as &dyn Fn(usize) -> bool,
        ),
        ("magnetometer disturbed", &|i: usize| {
            status[i].mag_disturbed
        }),
        ("accelerometer rejected", &|i: usize| status[i].acc_rejected),
        ("rest", &|i: usize| status[i].rest),
    ]
    .into_iter()
    .enumerate()
    {
        let offset = 1.5 * k as f64;
        flags.series.push(Series::line(
            name,
            PALETTE[k],
            series(&|i| flag(f(i), offset)),
        ));
    }
    flags.note = "each flag is drawn 0/1 above its own offset; a bucket with both values draws a \
                  bar"
    .into();
    let mut bias = Chart::new("Gyroscope bias with ±3σ", "t − t0 (s)", "°/s", x.clone());
    for (k, name) in ["x", "y", "z"].into_iter().enumerate() {
        bias.with_band(
            &format!("gyro bias {name} (°/s)"),
            PALETTE[k],
            series(&|i| f64::from(bias_deg_s[i][0][k])),
            Some(series(&|i| f64::from(bias_deg_s[i][1][k]))),
        );
    }
    let hard_iron = (!hard_iron_ut.is_empty()).then(|| {
        let at = |i: usize| hard_iron_ut.get(i).copied().unwrap_or([[f32::NAN; 3]; 2]);
        let mut c = Chart::new(
            "Online hard iron with ±σ (sensor frame), resets marked",
            "t − t0 (s)",
            "µT",
            x.clone(),
        );
        for (k, name) in ["x", "y", "z"].into_iter().enumerate() {
            c.with_band_about(
                Series::line(
                    format!("hard iron {name} (µT)"),
                    PALETTE[k],
                    series(&|i| f64::from(at(i)[0][k])),
                ),
                None,
                &series(&|i| f64::from(at(i)[1][k])),
                1.0,
                "σ",
            );
        }
        c.series.push(
            Series::line(
                "reset (mag_bias_reset)",
                "#000000",
                series(&|i| {
                    if status[i].mag_bias_reset {
                        0.0
                    } else {
                        f64::NAN
                    }
                }),
            )
            .dots(),
        );
        c.note = format!("{note}; a reset is a dot at 0 µT");
        c
    });
    bias.note = note;
    let count = |f: &dyn Fn(usize) -> bool| (0..n).filter(|&i| f(i)).count().to_string();
    let h = run.params.hard_iron_ut;
    let online = hard_iron_ut.last().map(|[b, s]| {
        let axis = |k: usize| {
            format!(
                "{} ± {}",
                cell(f64::from(b[k]), 2),
                cell(f64::from(s[k]), 2)
            )
        };
        format!("{}, {}, {}", axis(0), axis(1), axis(2))
    });
    let mut rows = vec![
        ("input".into(), run.input.display().to_string()),
        ("samples".into(), n.to_string()),
        (
            "magnetometer".into(),
            if use_mag { "used" } else { "not used" }.into(),
        ),
        (
            "samples with the magnetometer used / disturbed".into(),
            format!(
                "{} / {}",
                count(&|i| status[i].mag_used),
                count(&|i| status[i].mag_disturbed)
            ),
        ),
        (
            "samples with the accelerometer rejected".into(),
            count(&|i| status[i].acc_rejected),
        ),
        ("samples at rest".into(), count(&|i| status[i].rest)),
        (
            "hard iron (configured, µT)".into(),
            format!("{}, {}, {}", cell(h.x, 3), cell(h.y, 3), cell(h.z, 3)),
        ),
        (
            "final heading σ (°)".into(),
            sigma_deg
                .last()
                .map_or("—".into(), |s| cell(f64::from(s[0]), 3)),
        ),
    ];
    if let Some(online) = online {
        rows.push(("online hard iron, final ± σ (µT)".into(), online));
        rows.push((
            "hard-iron resets".into(),
            count(&|i| status[i].mag_bias_reset),
        ));
    }
    let summary = Table::key_values("Run summary", rows);
    Ok(Document {
        title: format!("Sextant AHRS report: {}", run.input.display()),
        subtitle: format!("input {}; t0 = {t0} s", run.input.display()),
        panels: [
            summary.panel(),
            att.panel(),
            sigma.panel(),
            flags.panel(),
            bias.panel(),
        ]
        .into_iter()
        .chain(hard_iron.map(Chart::panel))
        .collect(),
    }
    .with_skipped_rows([&report.skipped_rows]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ahrs::{load_params, run_observed, Mode};
    use crate::report::Panel;

    #[test]
    fn the_report_holds_every_row_the_run_wrote_from_its_one_pass() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("imu.csv");
        let mut text = String::from(
            "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n",
        );
        // 4 s at 50 Hz turning at 0.2 rad/s about down, level.
        for k in 0..200 {
            text.push_str(&format!("{},0,0,0.2,0,0,-9.80665\n", f64::from(k) * 0.02));
        }
        std::fs::write(&input, text).unwrap();
        for mode in [Mode::RealTime, Mode::Offline] {
            let run = Run {
                mode,
                ..Run::new(
                    &input,
                    dir.path().join("att.csv"),
                    load_params(None, None, None).unwrap(),
                )
            };
            let mut collected = AhrsCollector::default();
            let report = run_observed(&run, |t, e| collected.push(t, e)).unwrap();
            assert_eq!(collected.times_s.len(), report.samples);
            // The yaw of every row of the estimate CSV (column 5) is the report's.
            let csv = std::fs::read_to_string(&run.output).unwrap();
            let yaw: Vec<f32> = csv
                .lines()
                .skip(1)
                .map(|l| l.split(',').nth(5).unwrap().parse::<f64>().unwrap() as f32)
                .collect();
            let kept: Vec<f32> = collected.euler_deg.iter().map(|e| e[2]).collect();
            assert_eq!(yaw.len(), 200, "{mode:?}");
            for (a, b) in yaw.iter().zip(&kept) {
                assert!(
                    (a - b).abs() <= 1e-4 * a.abs().max(1.0),
                    "{mode:?}: {a} vs {b}"
                );
            }
            // 0.2 rad/s for 3.98 s: 45.6° of yaw.
            let turned = (kept[199] - kept[0]).rem_euclid(360.0);
            assert!((turned - 45.6).abs() < 1.0, "{mode:?}: turned {turned}°");
            let doc = document(&run, &report, &collected).unwrap();
            assert_eq!(doc.panels.len(), 5);
        }
    }

    #[test]
    fn the_online_hard_iron_has_a_panel_only_when_it_was_estimated() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("imu.csv");
        let mut text = String::from(
            "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,\
             mag_x_uT,mag_y_uT,mag_z_uT\n",
        );
        // 40 s at 50 Hz, level, turning at 0.3 rad/s about down, in a field of (20, 0, 45) µT
        // (NED) seen through a carried hard iron of (10, −5, 3) µT.
        for k in 0..2000 {
            let t = f64::from(k) * 0.02;
            let yaw = 0.3 * t;
            let (mx, my) = (20.0 * yaw.cos() + 10.0, -20.0 * yaw.sin() - 5.0);
            text.push_str(&format!("{t},0,0,0.3,0,0,-9.80665,{mx},{my},48\n"));
        }
        std::fs::write(&input, text).unwrap();
        let defaults = load_params(None, None, None).unwrap();
        for (sigma_init_ut, panels) in [(0.0, 5), (150.0, 6)] {
            let run = Run::new(
                &input,
                dir.path().join("att.csv"),
                sextant::fusion::ahrs::Params {
                    mag_bias_sigma_init_ut: sigma_init_ut,
                    ..defaults
                },
            );
            let mut collected = AhrsCollector::default();
            let report = run_observed(&run, |t, e| collected.push(t, e)).unwrap();
            let doc = document(&run, &report, &collected).unwrap();
            assert_eq!(doc.panels.len(), panels, "σ_init {sigma_init_ut} µT");
            if sigma_init_ut == 0.0 {
                assert!(collected.hard_iron_ut.is_empty());
                continue;
            }
            let Some(Panel::Chart(c)) = doc.panels.last() else {
                panic!("the last panel is not a chart");
            };
            assert!(c.title.starts_with("Online hard iron"), "{}", c.title);
            // Per axis the estimate and its ±σ edges, then the reset dots.
            assert_eq!(c.series.len(), 10);
            assert_eq!(c.bands.len(), 3);
            let x_sigma: Vec<f32> = collected.hard_iron_ut.iter().map(|b| b[1][0]).collect();
            assert_eq!(x_sigma.len(), 2000);
            assert!(x_sigma.iter().all(|s| s.is_finite()));
            // Rotation makes the hard iron observable: its σ shrinks from the initial 150 µT.
            assert!(
                x_sigma[1999] < 0.1 * x_sigma[0],
                "σ {} → {} µT",
                x_sigma[0],
                x_sigma[1999]
            );
        }
    }
}
