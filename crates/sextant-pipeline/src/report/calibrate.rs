//! The reports of the calibrations. Magnetometer ([`document`]): the samples before and after
//! the hard/soft-iron correction in the three projections with the fitted sphere's circle, and
//! the field norm against time before and after (the residual of the fit), from
//! [`MagRun::plot_data`]. IMU tumble ([`imu_document`]): the fit with its σ and the residuals
//! of every static interval before and after.

use anyhow::Result;
use sextant::sensors::imu_calibration::AccelModel;

use super::downsample::{bucket_ranges, reduce_x, reduce_y};
use super::{cell, since, Chart, Document, Series, Table, PALETTE, TIME_BUCKETS};
use crate::calibrate::{ImuRun, MagRun};

/// Dots per series of a projection chart.
const PROJECTION_POINTS: usize = 1500;

/// The report of `run`, computed from `input`.
pub fn document(run: &MagRun, input: &str) -> Result<Document> {
    let plot = run.plot_data();
    let unit = run.unit.as_str();
    let mut panels = Vec::new();
    let r = plot.reference;
    let circle: (Vec<f32>, Vec<f32>) = (0..=180)
        .map(|k| {
            let a = k as f64 * std::f64::consts::PI / 90.0;
            ((r * a.cos()) as f32, (r * a.sin()) as f32)
        })
        .unzip();
    for (a, b, name) in [(0, 1, "x–y"), (0, 2, "x–z"), (1, 2, "y–z")] {
        let mut c = Chart::new(
            &format!("Magnetometer {name} projection, before and after"),
            &format!("{} ({unit})", &name[..1]),
            &format!("{} ({unit})", &name[name.len() - 1..]),
            Vec::new(),
        );
        // At most PROJECTION_POINTS dots per series (every k-th sample).
        let step = plot.raw.len().div_ceil(PROJECTION_POINTS).max(1);
        let proj = |v: &[[f64; 3]]| -> (Vec<f32>, Vec<f32>) {
            v.iter()
                .step_by(step)
                .map(|m| (m[a] as f32, m[b] as f32))
                .unzip()
        };
        let (rx, ry) = proj(&plot.raw);
        let (cx, cy) = proj(&plot.calibrated);
        c.series.push(Series::xy("raw", "#d62728", rx, ry).dots());
        c.series
            .push(Series::xy("calibrated", "#2ca02c", cx, cy).dots());
        c.series.push(
            Series::xy(
                "field norm circle",
                "#000000",
                circle.0.clone(),
                circle.1.clone(),
            )
            .thin(),
        );
        c.note = format!(
            "{} of {} samples drawn",
            plot.raw.len().div_ceil(step),
            run.samples.len()
        );
        panels.push(c.panel());
    }
    let (t0, _) = plot.t_range_s;
    // The raw and calibrated norms share their times: one time series, min/max per bucket.
    let t: Vec<f64> = plot.norms_raw.iter().map(|p| p.0).collect();
    let ranges = bucket_ranges(t.len(), TIME_BUCKETS);
    let norms = |v: &[(f64, f64)]| -> Vec<f32> {
        reduce_y(&v.iter().map(|p| p.1).collect::<Vec<_>>(), &ranges)
    };
    let x = reduce_x(&since(t0, t.iter().copied()), &ranges);
    let reference = vec![r as f32; x.len()];
    let mut c = Chart::new(
        "Field norm before and after (residual of the sphere fit)",
        "t − t0 (s)",
        &format!("|m| ({unit})"),
        x,
    );
    c.series
        .push(Series::line("raw |m|", "#d62728", norms(&plot.norms_raw)));
    c.series.push(Series::line(
        "calibrated |m|",
        "#2ca02c",
        norms(&plot.norms_calibrated),
    ));
    c.series
        .push(Series::line("field norm", "#000000", reference).thin());
    panels.push(c.panel());
    let fit = &run.fit;
    let h = fit.calibration.hard_iron;
    let s = fit.calibration.soft_iron;
    let row = |i: usize| {
        format!(
            "{}, {}, {}",
            cell(s[(i, 0)], 5),
            cell(s[(i, 1)], 5),
            cell(s[(i, 2)], 5)
        )
    };
    panels.insert(
        0,
        Table::key_values(
            "Calibration",
            vec![
                ("mode".into(), if run.two_d { "2d" } else { "3d" }.into()),
                (
                    format!("hard iron ({unit})"),
                    format!("{}, {}, {}", cell(h.x, 4), cell(h.y, 4), cell(h.z, 4)),
                ),
                ("soft iron row 1".into(), row(0)),
                ("soft iron row 2".into(), row(1)),
                ("soft iron row 3".into(), row(2)),
                (format!("field norm ({unit})"), cell(fit.field_norm, 4)),
                (
                    format!("norm σ before → after ({unit})"),
                    format!(
                        "{} → {}",
                        cell(fit.norm_std_before, 4),
                        cell(fit.norm_std_after, 4)
                    ),
                ),
                ("coverage".into(), format!("{:.0} %", fit.coverage * 100.0)),
                ("heading error (°)".into(), cell(fit.heading_error_deg, 2)),
            ],
        )
        .panel(),
    );
    Ok(Document {
        title: format!("Sextant magnetometer calibration report: {input}"),
        subtitle: format!("input {input}; {} samples", run.samples.len()),
        panels,
    }
    .with_skipped_rows([&run.skipped_rows]))
}

/// The report of an IMU tumble calibration (primer eq. 3.1) of `input`: the fitted
/// accelerometer scale factors, misalignments and bias and the gyro bias, each with its σ;
/// per static interval (one orientation of the tumble), the accelerometer norm residual
/// against gravity and the gyro mean before the calibration (`|ā| − g`, `ω̄`) and after it
/// (`|T (ā − b)| − g`, `ω̄ − b_g`, [`ImuRun::interval_residuals`]), as charts and a table.
pub fn imu_document(run: &ImuRun, input: &str) -> Result<Document> {
    let cal = &run.calibration;
    let (a, g) = (&cal.accel, cal.gyro_static.as_ref());
    let deg_h = 180.0 / std::f64::consts::PI * 3600.0;
    let triple = |v: [f64; 3], s: [f64; 3], scale: f64, digits: usize| {
        (0..3)
            .map(|k| {
                format!(
                    "{} ± {}",
                    cell(v[k] * scale, digits),
                    cell(s[k] * scale, digits)
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let v3 = |v: &nalgebra::Vector3<f64>| [v.x, v.y, v.z];
    let gyro_sigma = g.map_or([f64::NAN; 3], |g| v3(&g.bias_sigma_rad_s));
    let mut rows = vec![
        (
            "accelerometer model (primer eq. 3.1)".into(),
            match a.model {
                AccelModel::ScaleBias => "scale + bias",
                AccelModel::ScaleMisalignmentBias => "scale + misalignment + bias",
            }
            .into(),
        ),
        (
            "accelerometer bias (mm/s²) ± σ".into(),
            triple(v3(&a.bias_m_s2), v3(&a.bias_sigma_m_s2), 1e3, 3),
        ),
        (
            "accelerometer scale factors ± σ".into(),
            triple(v3(&a.scale_factors), v3(&a.scale_factor_sigma), 1.0, 6),
        ),
        (
            "misalignments α₃, α₅, α₆ (mrad) ± σ".into(),
            triple(a.misalignment_rad, a.misalignment_sigma_rad, 1e3, 3),
        ),
        (
            "gyro bias (°/h) ± σ".into(),
            triple(v3(&cal.gyro.bias_rad_s), gyro_sigma, deg_h, 2),
        ),
        (
            "accelerometer residual RMS (mm/s²)".into(),
            cell(a.residual_rms_m_s2 * 1e3, 3),
        ),
        (
            "static intervals / orientations".into(),
            format!("{} / {}", cal.n_static_intervals, cal.n_orientations),
        ),
        ("gravity (m/s²)".into(), cell(run.gravity_m_s2, 5)),
    ];
    if let Some(g) = g {
        rows.push((
            "gyro static model".into(),
            format!(
                "residual RMS {} °/h over {} intervals{}{}",
                cell(g.residual_rms_rad_s * deg_h, 3),
                g.n_intervals,
                if g.g_sensitivity.is_some() {
                    ", g-sensitivity fitted"
                } else {
                    ""
                },
                g.temperature.as_ref().map_or(String::new(), |p| format!(
                    ", temperature polynomial of order {}",
                    p.coefficients.len()
                ))
            ),
        ));
    }
    let after = run.interval_residuals();
    let intervals = &cal.intervals;
    let x: Vec<f64> = since(run.t_s[0], after.iter().map(|r| r.t_mid_s));
    let before_accel: Vec<f64> = intervals
        .iter()
        .map(|iv| (iv.mean_accel.norm() - run.gravity_m_s2) * 1e3)
        .collect();
    let before_gyro: Vec<[f64; 3]> = intervals
        .iter()
        .map(|iv| v3(&(iv.mean_gyro * deg_h)))
        .collect();
    let dots = |label: String, color: &str, v: Vec<f64>| {
        Series::line(label, color, v.into_iter().map(|v| v as f32).collect()).dots()
    };
    let mut accel = Chart::new(
        "Accelerometer norm residual per static interval, before and after",
        "t − t0 (s)",
        "mm/s²",
        x.clone(),
    );
    accel.series.push(dots(
        "before: |ā| − g (mm/s²)".into(),
        "#d62728",
        before_accel.clone(),
    ));
    accel.series.push(dots(
        "after: |T (ā − b)| − g (mm/s²)".into(),
        "#2ca02c",
        after.iter().map(|r| r.accel_norm_mm_s2).collect(),
    ));
    accel.note = format!("{} static intervals, one dot each", after.len());
    let mut gyro = Chart::new(
        "Gyro mean per static interval, before and after the modelled bias",
        "t − t0 (s)",
        "°/h",
        x,
    );
    for (k, axis) in ["x", "y", "z"].into_iter().enumerate() {
        gyro.series.push(dots(
            format!("{axis} before: ω̄ (°/h)"),
            PALETTE[k + 3],
            before_gyro.iter().map(|v| v[k]).collect(),
        ));
        gyro.series.push(dots(
            format!("{axis} after: ω̄ − b_g (°/h)"),
            PALETTE[k],
            after.iter().map(|r| r.gyro_deg_h[k]).collect(),
        ));
    }
    gyro.note = accel.note.clone();
    let t = &run.t_s;
    let table = Table {
        title: "Residuals per static interval".into(),
        columns: [
            "interval",
            "start t − t0 (s)",
            "duration (s)",
            "|ā| − g before (mm/s²)",
            "after (mm/s²)",
            "gyro before x, y, z (°/h)",
            "after x, y, z (°/h)",
        ]
        .map(String::from)
        .to_vec(),
        rows: intervals
            .iter()
            .zip(&after)
            .enumerate()
            .map(|(i, (iv, r))| {
                let three = |v: [f64; 3]| {
                    format!("{}, {}, {}", cell(v[0], 2), cell(v[1], 2), cell(v[2], 2))
                };
                vec![
                    (i + 1).to_string(),
                    cell(t[iv.start] - t[0], 2),
                    cell(t[iv.end.saturating_sub(1).max(iv.start)] - t[iv.start], 2),
                    cell(before_accel[i], 3),
                    cell(r.accel_norm_mm_s2, 3),
                    three(before_gyro[i]),
                    three(r.gyro_deg_h),
                ]
            })
            .collect(),
    };
    Ok(Document {
        title: format!("Sextant IMU calibration report: {input}"),
        subtitle: format!("input {input}; {} samples; t0 = {} s", t.len(), t[0]),
        panels: vec![
            Table::key_values("Calibration", rows).panel(),
            accel.panel(),
            gyro.panel(),
            table.panel(),
        ],
    }
    .with_skipped_rows([&run.skipped_rows]))
}
