//! The report of a GNSS/INS run, from its navigation CSV (the [`crate::ins::output`] schema)
//! and, when given, its GNSS input, reference trajectory, IMU input and summary — or the
//! run's own [`Report`] when `sextant ins --html` writes it.
//!
//! Panels: the run's summary; the track in local ENU metres (origin: the first aligned
//! position) with the GNSS fixes by quality, the fixes the filter rejected, the solution
//! during GNSS outages and the alignment point; position (ENU), velocity (NED) and attitude
//! against time with their ±3σ bands; errors against the reference with ±3σ and RMS / max per
//! GNSS outage; the GNSS position and velocity NIS against their χ² gates and each
//! innovation component against its ±√S (from the run); with tight coupling, each satellite's
//! pseudorange and range-rate innovation against ±√S and the gate, and with dual-antenna
//! headings their innovation ([`super::innovations`]); gyro and accelerometer biases with
//! ±3σ; the scale factors, lever arm and time offset with their σ (from the run, a one-line
//! note when not estimated); the mounting with 1-σ; an events table (alignment, outages,
//! rejections, ZUPT spans and the run's resets, forced updates, corrections and integrity
//! alarms); the raw IMU rates.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use sextant::earth::{Lla, LocalTangentPlane};
use sextant_io::nav_input::{self, GnssQuality, GnssRecord};

use super::downsample::{bucket_ranges, path_indices, reduce_x, reduce_y};
use super::{
    cell, filter, innovations, since, Chart, Document, Note, Panel, Series, Table, PALETTE,
    TIME_BUCKETS,
};
use crate::ins::output::COLUMNS;
use crate::ins::truth::TruthCursor;
use crate::ins::Report;
use crate::progress::Silent;
use sextant_io::sensor_csv::BadRowPolicy;

use crate::series::{read_columns, read_schema, triad_column_names};

/// The files a GNSS/INS report is made from.
#[derive(Debug, Clone, Default)]
pub struct InsFiles {
    /// The navigation CSV a run wrote.
    pub nav: PathBuf,
    /// The run's GNSS input (project CSV or RTKLIB `.pos`).
    pub gnss: Option<PathBuf>,
    /// A reference trajectory (truth CSV in the navigation schema).
    pub truth: Option<PathBuf>,
    /// The run's IMU input (sensor CSV).
    pub imu: Option<PathBuf>,
    /// The run's summary as JSON (`sextant ins --json`), shown as a table.
    pub summary: Option<PathBuf>,
    /// What to do with a bad row of the IMU input: stop (the default) or skip and count it.
    pub bad_rows: BadRowPolicy,
}

/// The navigation CSV's columns in memory, by [`COLUMNS`] index.
struct Nav {
    columns: Vec<Vec<f64>>,
}

impl Nav {
    fn read(path: &Path) -> Result<Self> {
        let columns = read_columns(path, &COLUMNS, BadRowPolicy::Stop, &Silent)
            .with_context(|| format!("{}: a navigation CSV of `sextant ins`", path.display()))?
            .into_iter()
            .map(|c| c.values)
            .collect::<Vec<_>>();
        if columns[0].is_empty() {
            bail!("{}: no rows", path.display());
        }
        Ok(Self { columns })
    }

    fn col(&self, name: &str) -> &[f64] {
        let i = COLUMNS
            .iter()
            .position(|c| *c == name)
            .expect("a navigation column");
        &self.columns[i]
    }

    fn flag(&self, name: &str, i: usize) -> bool {
        self.col(name)[i] == 1.0
    }

    fn len(&self) -> usize {
        self.columns[0].len()
    }
}

/// Time origin and tangent plane of a report.
struct Frame {
    t0_s: f64,
    plane: LocalTangentPlane,
}

impl Frame {
    fn enu(&self, lat_deg: f64, lon_deg: f64, alt_m: f64) -> [f64; 3] {
        match Lla::from_degrees(lat_deg, lon_deg, alt_m) {
            Ok(p) => {
                let e = self.plane.lla_to_enu(&p).0;
                [e.x, e.y, e.z]
            }
            Err(_) => [f64::NAN; 3],
        }
    }
}

/// The report of the run whose files are `files`; `run` is the run's own summary when the
/// run writes the report itself.
pub fn document(files: &InsFiles, run: Option<&Report>) -> Result<Document> {
    let nav = Nav::read(&files.nav)?;
    let n = nav.len();
    let t = nav.col("t_s");
    let first_aligned = (0..n).find(|&i| nav.flag("aligned", i));
    let origin = first_aligned.unwrap_or(0);
    let origin_lla = Lla::from_degrees(
        nav.col("lat_deg")[origin],
        nav.col("lon_deg")[origin],
        nav.col("alt_m")[origin],
    )
    .or_else(|_| Lla::from_degrees(0.0, 0.0, 0.0))
    .context("origin")?;
    let frame = Frame {
        t0_s: t[0],
        plane: LocalTangentPlane::new(origin_lla),
    };
    let enu: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            frame.enu(
                nav.col("lat_deg")[i],
                nav.col("lon_deg")[i],
                nav.col("alt_m")[i],
            )
        })
        .collect();
    let gnss = match &files.gnss {
        Some(p) => read_gnss(p)?,
        None => Vec::new(),
    };
    let rel_t: Vec<f64> = t.iter().map(|v| v - frame.t0_s).collect();
    let ranges = bucket_ranges(n, TIME_BUCKETS);
    let x = reduce_x(&rel_t, &ranges);
    let red = |v: &[f64]| reduce_y(v, &ranges);
    let col = |name: &str| red(nav.col(name));
    let axis = |k: usize| -> Vec<f64> { enu.iter().map(|p| p[k]).collect() };

    let mut panels = vec![summary_table(files, run)?];
    panels.push(track(&nav, &enu, &gnss, &frame, run));
    let mut pos = Chart::new(
        "Position (local ENU) with ±3σ",
        "t − t0 (s)",
        "m",
        x.clone(),
    );
    for (k, (name, sigma)) in [
        ("east", "sigma_e_m"),
        ("north", "sigma_n_m"),
        ("up", "sigma_d_m"),
    ]
    .into_iter()
    .enumerate()
    {
        pos.with_band(
            &format!("{name} (m)"),
            PALETTE[k],
            red(&axis(k)),
            Some(col(sigma)),
        );
    }
    pos.note = note(n, x.len());
    panels.push(pos.panel());
    panels.push(triad_chart(
        "Velocity (NED) with ±3σ",
        "m/s",
        &x,
        &col,
        &[
            ("vn_m_s", "sigma_vn_m_s"),
            ("ve_m_s", "sigma_ve_m_s"),
            ("vd_m_s", "sigma_vd_m_s"),
        ],
        n,
    ));
    panels.push(triad_chart(
        "Attitude (3-2-1) with ±3σ",
        "°",
        &x,
        &col,
        &[
            ("roll_deg", "sigma_roll_deg"),
            ("pitch_deg", "sigma_pitch_deg"),
            ("yaw_deg", "sigma_yaw_deg"),
        ],
        n,
    ));
    let outages = outage_spans(&nav);
    if let Some(truth) = &files.truth {
        panels.extend(errors(&nav, truth, &rel_t, &ranges, &outages, run)?);
    }
    match run {
        Some(r) => {
            panels.extend(nis_chart(r, frame.t0_s));
            panels.extend(filter::innovation_charts(r, frame.t0_s));
            panels.extend(innovations::satellite_charts(r, frame.t0_s));
            panels.extend(innovations::heading_chart(r, frame.t0_s));
        }
        None => panels.push(Note::panel(
            "GNSS innovations and calibration states",
            "only in the report a run writes itself (sextant ins --html): the navigation \
             file does not carry them",
        )),
    }
    panels.push(triad_chart(
        "Gyroscope bias with ±3σ",
        "°/h",
        &x,
        &col,
        &[
            ("gyr_bias_x_deg_h", "sigma_gyr_bias_x_deg_h"),
            ("gyr_bias_y_deg_h", "sigma_gyr_bias_y_deg_h"),
            ("gyr_bias_z_deg_h", "sigma_gyr_bias_z_deg_h"),
        ],
        n,
    ));
    panels.push(triad_chart(
        "Accelerometer bias with ±3σ",
        "mg",
        &x,
        &col,
        &[
            ("acc_bias_x_mg", "sigma_acc_bias_x_mg"),
            ("acc_bias_y_mg", "sigma_acc_bias_y_mg"),
            ("acc_bias_z_mg", "sigma_acc_bias_z_mg"),
        ],
        n,
    ));
    if let Some(r) = run {
        panels.extend(filter::calibration_panels(r, frame.t0_s));
    }
    if let Some(m) = run.and_then(|r| r.mounting.as_ref()) {
        let rows = (0..3)
            .map(|k| {
                vec![
                    ["roll", "pitch", "yaw"][k].to_string(),
                    cell(m.rpy_deg[k], 3),
                    cell(m.sigma_deg[k], 3),
                ]
            })
            .collect();
        panels.push(
            Table {
                title: format!(
                    "IMU mounting ({}; nearest axis arrangement {:?}°, {:.2}° from it)",
                    if m.estimated {
                        "estimated"
                    } else {
                        "as configured"
                    },
                    m.arrangement_rpy_deg,
                    m.off_arrangement_deg
                ),
                columns: vec!["angle".into(), "value (°)".into(), "1-σ (°)".into()],
                rows,
            }
            .panel(),
        );
    }
    panels.push(events(&nav, &rel_t, &outages, run));
    if let Some(imu) = &files.imu {
        panels.extend(imu_charts(imu, files.bad_rows, frame.t0_s)?);
    }
    Ok(Document {
        title: format!("Sextant GNSS/INS report: {}", file_name(&files.nav)),
        subtitle: format!(
            "navigation {}{}{}; t0 = {} s",
            files.nav.display(),
            files
                .gnss
                .as_ref()
                .map_or(String::new(), |p| format!(", GNSS {}", p.display())),
            files
                .truth
                .as_ref()
                .map_or(String::new(), |p| format!(", truth {}", p.display())),
            frame.t0_s
        ),
        panels,
    })
}

fn file_name(p: &Path) -> String {
    p.file_name().map_or_else(
        || p.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

fn note(samples: usize, points: usize) -> String {
    if points < samples {
        format!("{samples} rows drawn as {points} points: minimum and maximum per bucket")
    } else {
        format!("{samples} rows")
    }
}

/// A chart of three columns, each with its ±3σ band.
fn triad_chart(
    title: &str,
    unit: &str,
    x: &[f64],
    col: &dyn Fn(&str) -> Vec<f32>,
    names: &[(&str, &str); 3],
    samples: usize,
) -> Panel {
    let mut c = Chart::new(title, "t − t0 (s)", unit, x.to_vec());
    for (k, (value, sigma)) in names.iter().enumerate() {
        c.with_band(value, PALETTE[k], col(value), Some(col(sigma)));
    }
    c.note = note(samples, x.len());
    c.panel()
}

fn read_gnss(path: &Path) -> Result<Vec<GnssRecord>> {
    let mut source = nav_input::open_gnss(path)?;
    let mut out = Vec::new();
    while let Some(r) = source.next_record()? {
        out.push(r);
    }
    Ok(out)
}

fn quality_name(q: GnssQuality) -> &'static str {
    match q {
        GnssQuality::Fixed => "RTK fixed",
        GnssQuality::Float => "RTK float",
        GnssQuality::Sbas => "SBAS",
        GnssQuality::Dgps => "DGPS",
        GnssQuality::Single => "single",
        GnssQuality::Ppp => "PPP",
        GnssQuality::Unknown => "quality not given",
    }
}

/// The GNSS fix nearest in time to `t_s`.
fn nearest_fix(gnss: &[GnssRecord], t_s: f64) -> Option<&GnssRecord> {
    let i = gnss.partition_point(|g| g.t_s < t_s);
    [i.checked_sub(1), Some(i)]
        .into_iter()
        .flatten()
        .filter_map(|j| gnss.get(j))
        .min_by(|a, b| (a.t_s - t_s).abs().total_cmp(&(b.t_s - t_s).abs()))
}

fn track(
    nav: &Nav,
    enu: &[[f64; 3]],
    gnss: &[GnssRecord],
    frame: &Frame,
    run: Option<&Report>,
) -> Panel {
    let e: Vec<f64> = enu.iter().map(|p| p[0]).collect();
    let nn: Vec<f64> = enu.iter().map(|p| p[1]).collect();
    let pick =
        |idx: &[usize], v: &[f64]| -> Vec<f32> { idx.iter().map(|&i| v[i] as f32).collect() };
    let mut series = Vec::new();
    let idx = path_indices(&e, &nn, TIME_BUCKETS);
    series.push(Series::xy(
        "solution",
        "#1f77b4",
        pick(&idx, &e),
        pick(&idx, &nn),
    ));
    let outage: Vec<usize> = idx
        .iter()
        .copied()
        .filter(|&i| nav.flag("gnss_outage", i))
        .collect();
    if !outage.is_empty() {
        series.push(
            Series::xy(
                "solution in GNSS outage",
                "#ff7f0e",
                pick(&outage, &e),
                pick(&outage, &nn),
            )
            .dots(),
        );
    }
    let qualities = [
        GnssQuality::Fixed,
        GnssQuality::Float,
        GnssQuality::Sbas,
        GnssQuality::Dgps,
        GnssQuality::Single,
        GnssQuality::Ppp,
        GnssQuality::Unknown,
    ];
    let colors = [
        "#2ca02c", "#bcbd22", "#17becf", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    ];
    for (q, color) in qualities.iter().zip(colors) {
        let p: Vec<[f64; 3]> = gnss
            .iter()
            .filter(|g| g.quality == *q)
            .map(|g| frame.enu(g.lat_deg, g.lon_deg, g.alt_m))
            .collect();
        if !p.is_empty() {
            series.push(
                Series::xy(
                    format!("GNSS {}", quality_name(*q)),
                    color,
                    p.iter().map(|v| v[0] as f32).collect(),
                    p.iter().map(|v| v[1] as f32).collect(),
                )
                .dots(),
            );
        }
    }
    // Rejected fixes: the run's own verdicts, else the rows flagged `gnss_rejected`.
    let rejected_t: Vec<f64> = match run {
        Some(r) => r
            .gnss_updates
            .iter()
            .filter(|u| u.rejected && !u.used)
            .map(|u| u.t_valid_s)
            .collect(),
        None => (0..nav.len())
            .filter(|&i| nav.flag("gnss_rejected", i))
            .map(|i| nav.col("t_s")[i])
            .collect(),
    };
    let rejected: Vec<[f64; 3]> = rejected_t
        .iter()
        .filter_map(|&t| nearest_fix(gnss, t))
        .map(|g| frame.enu(g.lat_deg, g.lon_deg, g.alt_m))
        .collect();
    if !rejected.is_empty() {
        series.push(
            Series::xy(
                "GNSS rejected by the filter",
                "#d62728",
                rejected.iter().map(|v| v[0] as f32).collect(),
                rejected.iter().map(|v| v[1] as f32).collect(),
            )
            .dots(),
        );
    }
    if let Some(i) = (0..nav.len()).find(|&i| nav.flag("aligned", i)) {
        series.push(Series::xy("aligned", "#000000", vec![e[i] as f32], vec![nn[i] as f32]).dots());
    }
    let mut c = Chart::new("Track (local ENU)", "east (m)", "north (m)", Vec::new());
    c.series = series;
    c.note = format!(
        "origin: the first aligned position; {} GNSS fixes, {} rejected; the solution is \
         drawn from {} of its {} rows (the extremes of each bucket)",
        gnss.len(),
        rejected.len(),
        idx.len(),
        nav.len()
    );
    c.panel()
}

/// Spans `[first, last]` row indices where the aligned solution is in a GNSS outage.
fn outage_spans(nav: &Nav) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for i in 0..nav.len() {
        let on = nav.flag("aligned", i) && nav.flag("gnss_outage", i);
        match (on, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                out.push((s, i - 1));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s, nav.len() - 1));
    }
    out
}

/// Errors of the solution against the reference (solution − reference, NED m), per row.
fn errors(
    nav: &Nav,
    truth: &Path,
    rel_t: &[f64],
    ranges: &[std::ops::Range<usize>],
    outages: &[(usize, usize)],
    run: Option<&Report>,
) -> Result<Vec<Panel>> {
    let mut cursor = TruthCursor::new(nav_input::open_truth(truth)?);
    let n = nav.len();
    let mut err = vec![[f64::NAN; 3]; n];
    let (lat, lon, alt, t) = (
        nav.col("lat_deg"),
        nav.col("lon_deg"),
        nav.col("alt_m"),
        nav.col("t_s"),
    );
    for i in 0..n {
        if !nav.flag("aligned", i) {
            continue;
        }
        let Some(r) = cursor.at(t[i])? else { continue };
        let (Ok(reference), Ok(sol)) = (
            Lla::new(r.lat_rad, r.lon_rad, r.alt_m),
            Lla::from_degrees(lat[i], lon[i], alt[i]),
        ) else {
            continue;
        };
        let d = LocalTangentPlane::new(reference).lla_to_ned(&sol).0;
        err[i] = [d.x, d.y, d.z];
    }
    let x = reduce_x(rel_t, ranges);
    let mut c = Chart::new(
        "Error against the reference (solution − reference) with ±3σ",
        "t − t0 (s)",
        "m",
        x.clone(),
    );
    for (k, (name, sigma)) in [
        ("north", "sigma_n_m"),
        ("east", "sigma_e_m"),
        ("down", "sigma_d_m"),
    ]
    .into_iter()
    .enumerate()
    {
        let e: Vec<f64> = err.iter().map(|v| v[k]).collect();
        let s = nav.col(sigma);
        let edge = |sign: f64| -> Vec<f64> { s.iter().map(|s| sign * 3.0 * s).collect() };
        let at = c.series.len();
        c.series.push(Series::line(
            format!("{name} error (m)"),
            PALETTE[k],
            reduce_y(&e, ranges),
        ));
        c.series.push(
            Series::line(
                format!("{name} +3σ"),
                PALETTE[k],
                reduce_y(&edge(1.0), ranges),
            )
            .thin(),
        );
        c.series.push(
            Series::line(
                format!("{name} −3σ"),
                PALETTE[k],
                reduce_y(&edge(-1.0), ranges),
            )
            .thin(),
        );
        c.bands.push([at + 1, at + 2]);
    }
    c.note = note(n, x.len());
    let horizontal = |i: usize| err[i][0].hypot(err[i][1]);
    let stats = |a: usize, b: usize| {
        let h: Vec<f64> = (a..=b).map(horizontal).filter(|v| v.is_finite()).collect();
        let rms = (h.iter().map(|v| v * v).sum::<f64>() / h.len().max(1) as f64).sqrt();
        let max = h.iter().copied().fold(f64::NAN, f64::max);
        (h.len(), rms, max)
    };
    let mut rows = Vec::new();
    let (count, rms, max) = stats(0, n - 1);
    rows.push(vec![
        "whole run".to_string(),
        cell(rel_t[0], 1),
        cell(rel_t[n - 1] - rel_t[0], 1),
        count.to_string(),
        cell(rms, 3),
        cell(max, 3),
    ]);
    for &(a, b) in outages {
        let (count, rms, max) = stats(a, b);
        rows.push(vec![
            "GNSS outage".to_string(),
            cell(rel_t[a], 1),
            cell(rel_t[b] - rel_t[a], 1),
            count.to_string(),
            cell(rms, 3),
            cell(max, 3),
        ]);
    }
    let mut panels = vec![
        c.panel(),
        Table {
            title: "Horizontal error per GNSS outage".into(),
            columns: vec![
                "span".into(),
                "start t − t0 (s)".into(),
                "duration (s)".into(),
                "epochs".into(),
                "RMS (m)".into(),
                "max (m)".into(),
            ],
            rows,
        }
        .panel(),
    ];
    if let Some(r) = run.filter(|r| !r.tables.is_empty()) {
        let rows = r
            .tables
            .iter()
            .map(|(name, t)| {
                vec![
                    name.to_string(),
                    t.epochs.to_string(),
                    cell(t.horizontal_rms_m, 3),
                    cell(t.horizontal_p95_m, 3),
                    cell(t.horizontal_max_m, 3),
                    cell(t.vertical_rms_m, 3),
                    cell(t.velocity_rms_m_s, 3),
                    cell(t.outage_peak_m, 3),
                ]
            })
            .collect();
        panels.push(
            Table {
                title: "Error table of the run".into(),
                columns: [
                    "solution",
                    "epochs",
                    "horizontal RMS (m)",
                    "horizontal 95 % (m)",
                    "horizontal max (m)",
                    "vertical RMS (m)",
                    "velocity RMS (m/s)",
                    "outage peak (m)",
                ]
                .map(String::from)
                .to_vec(),
                rows,
            }
            .panel(),
        );
    }
    Ok(panels)
}

/// The GNSS NIS of the run against its χ² gates.
fn nis_chart(run: &Report, t0_s: f64) -> Option<Panel> {
    let u = &run.gnss_updates;
    if u.iter().all(|u| !u.position_nis.is_finite()) {
        return None;
    }
    let x = since(t0_s, u.iter().map(|u| u.t_valid_s));
    let pick = |f: &dyn Fn(&crate::ins::GnssUpdate) -> f64| -> Vec<f32> {
        u.iter().map(|u| f(u) as f32).collect()
    };
    let mut c = Chart::new(
        "GNSS innovations: NIS against the χ² gate",
        "t − t0 (s)",
        "NIS",
        x,
    );
    c.log_y = true;
    let positive = |v: f64| if v > 0.0 { v } else { f64::NAN };
    c.series.push(
        Series::line(
            "position NIS, used",
            PALETTE[2],
            pick(&|u| {
                if u.used {
                    positive(u.position_nis)
                } else {
                    f64::NAN
                }
            }),
        )
        .dots(),
    );
    c.series.push(
        Series::line(
            "position NIS, rejected",
            PALETTE[0],
            pick(&|u| {
                if u.used {
                    f64::NAN
                } else {
                    positive(u.position_nis)
                }
            }),
        )
        .dots(),
    );
    c.series.push(
        Series::line(
            "velocity NIS",
            PALETTE[1],
            pick(&|u| positive(u.velocity_nis)),
        )
        .dots(),
    );
    c.series.push(Series::line(
        "position gate",
        PALETTE[0],
        pick(&|u| u.position_gate),
    ));
    c.series.push(Series::line(
        "velocity gate",
        PALETTE[3],
        pick(&|u| u.velocity_gate),
    ));
    c.note = format!(
        "{} fixes handed to the filter, {} rejected, {} down-weighted",
        u.len(),
        u.iter().filter(|u| u.rejected && !u.used).count(),
        u.iter().filter(|u| u.down_weighted).count()
    );
    Some(c.panel())
}

/// Rejected fixes closer together than this, s, are one event of the events table.
const REJECTION_GAP_S: f64 = 5.0;

/// Alignment, GNSS outages, rejected fixes and ZUPT spans, the run's own events
/// ([`filter::event_rows`]) and its warnings.
fn events(nav: &Nav, rel_t: &[f64], outages: &[(usize, usize)], run: Option<&Report>) -> Panel {
    let mut rows: Vec<(f64, String, String)> = Vec::new();
    if let Some(i) = (0..nav.len()).find(|&i| nav.flag("aligned", i)) {
        let how = run
            .and_then(|r| r.aligned.as_ref())
            .map_or(String::new(), |(_, how)| format!("heading by {how}"));
        rows.push((rel_t[i], "aligned".into(), how));
    }
    for &(a, b) in outages {
        rows.push((
            rel_t[a],
            "GNSS outage".into(),
            format!(
                "{:.1} s, until t − t0 = {:.1} s",
                rel_t[b] - rel_t[a],
                rel_t[b]
            ),
        ));
    }
    let mut run_start = None;
    for i in 0..=nav.len() {
        let on = i < nav.len() && nav.flag("zupt", i);
        match (on, run_start) {
            (true, None) => run_start = Some(i),
            (false, Some(s)) => {
                rows.push((
                    rel_t[s],
                    "zero-velocity updates".into(),
                    format!("{} rows", i - s),
                ));
                run_start = None;
            }
            _ => {}
        }
    }
    // Rejections closer than REJECTION_GAP_S to the previous one form one event.
    let mut burst: Option<(f64, f64, usize)> = None;
    let push_burst = |b: (f64, f64, usize), rows: &mut Vec<(f64, String, String)>| {
        rows.push((
            b.0,
            "GNSS fixes rejected".into(),
            format!("{} rows flagged, until t − t0 = {:.1} s", b.2, b.1),
        ));
    };
    for i in (0..nav.len()).filter(|&i| nav.flag("gnss_rejected", i)) {
        let t = rel_t[i];
        burst = match burst {
            Some((a, last, k)) if t - last <= REJECTION_GAP_S => Some((a, t, k + 1)),
            Some(b) => {
                push_burst(b, &mut rows);
                Some((t, t, 1))
            }
            None => Some((t, t, 1)),
        };
    }
    if let Some(b) = burst {
        push_burst(b, &mut rows);
    }
    if let Some(r) = run {
        rows.extend(filter::event_rows(r, nav.col("t_s")[0]));
    }
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut table: Vec<Vec<String>> = rows
        .into_iter()
        .map(|(t, what, detail)| vec![cell(t, 3), what, detail])
        .collect();
    if let Some(problem) = run.and_then(Report::coverage_problem) {
        table.push(vec!["—".into(), "warning".into(), problem]);
    }
    Table {
        title: "Events".into(),
        columns: vec!["t − t0 (s)".into(), "event".into(), "detail".into()],
        rows: table,
    }
    .panel()
}

/// The summary: the run's own counts, else the `--summary` JSON flattened to key/value rows.
fn summary_table(files: &InsFiles, run: Option<&Report>) -> Result<Panel> {
    let mut rows: Vec<(String, String)> = Vec::new();
    if let Some(r) = run {
        let g = &r.gnss;
        rows.push(("input".into(), r.name.clone()));
        rows.push(("IMU samples".into(), r.imu_samples.to_string()));
        rows.push((
            "GNSS fixes read / used / down-weighted / rejected / dropped / skipped".into(),
            format!(
                "{} / {} / {} / {} / {} / {}",
                g.read, g.used, g.down_weighted, g.rejected, g.dropped, g.skipped
            ),
        ));
        if r.heading.read > 0 {
            rows.push((
                "headings read / used / rejected".into(),
                format!(
                    "{} / {} / {}",
                    r.heading.read, r.heading.used, r.heading.rejected
                ),
            ));
        }
        rows.push((
            "aligned".into(),
            r.aligned.as_ref().map_or("never".into(), |(t, how)| {
                format!("t = {t:.3} s, heading by {how}")
            }),
        ));
        rows.push((
            "output rows (with a solution)".into(),
            format!("{} ({})", r.rows.written, r.rows.with_solution),
        ));
        rows.push(("run time (s)".into(), cell(r.run_time_s, 3)));
    }
    if let Some(path) = &files.summary {
        let text = sextant_io::whole_file::read_text(
            path,
            sextant_io::whole_file::MAX_CONFIG_BYTES,
            "run summary",
        )
        .with_context(|| format!("reading {}", path.display()))?;
        let json: serde_json::Value =
            serde_json::from_str(&text).with_context(|| format!("{}: not JSON", path.display()))?;
        flatten("", &json, &mut rows);
    }
    if rows.is_empty() {
        rows.push(("navigation CSV".into(), files.nav.display().to_string()));
    }
    Ok(Table::key_values("Run summary", rows).panel())
}

/// `value`'s leaves as (dotted path, text) rows.
fn flatten(prefix: &str, value: &serde_json::Value, rows: &mut Vec<(String, String)>) {
    let key = |k: &str| {
        if prefix.is_empty() {
            k.to_string()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match value {
        serde_json::Value::Object(m) => {
            for (k, v) in m {
                flatten(&key(k), v, rows);
            }
        }
        serde_json::Value::Array(a) if a.iter().any(|v| v.is_object() || v.is_array()) => {
            for (i, v) in a.iter().enumerate() {
                flatten(&key(&i.to_string()), v, rows);
            }
        }
        serde_json::Value::String(text) => rows.push((prefix.to_string(), text.clone())),
        other => rows.push((prefix.to_string(), other.to_string())),
    }
}

/// The IMU's angular rates (°/s) and specific forces (m/s²) against time (bad rows handled
/// by `bad_rows`).
fn imu_charts(path: &Path, bad_rows: BadRowPolicy, t0_s: f64) -> Result<Vec<Panel>> {
    let schema = read_schema(path)?;
    let mut names: Vec<String> = vec![schema.columns[schema.time.0].clone()];
    let gyr = triad_column_names(&schema, &schema.gyr);
    let acc = triad_column_names(&schema, &schema.acc);
    for t in [&gyr, &acc].into_iter().flatten() {
        names.extend(t.iter().cloned());
    }
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let cols = read_columns(path, &refs, bad_rows, &Silent)?;
    let rel_t: Vec<f64> = cols[0].values.iter().map(|t| t - t0_s).collect();
    let ranges = bucket_ranges(rel_t.len(), TIME_BUCKETS);
    let x = reduce_x(&rel_t, &ranges);
    let mut panels = Vec::new();
    let mut next = 1;
    for (triad, title, unit, scale) in [
        (
            &gyr,
            "IMU angular rate",
            "°/s",
            180.0 / std::f64::consts::PI,
        ),
        (&acc, "IMU specific force", "m/s²", 1.0),
    ] {
        let Some(labels) = triad else { continue };
        let mut c = Chart::new(title, "t − t0 (s)", unit, x.clone());
        for (k, label) in labels.iter().enumerate() {
            let v: Vec<f64> = cols[next + k].values.iter().map(|v| v * scale).collect();
            c.series.push(Series::line(
                format!("{label} ({unit})"),
                PALETTE[k],
                reduce_y(&v, &ranges),
            ));
        }
        next += 3;
        c.note = note(rel_t.len(), x.len());
        panels.push(c.panel());
    }
    Ok(panels)
}

impl InsFiles {
    /// The files of `job` a report reads: its navigation output (the smoothed one when
    /// smoothing), its GNSS input (a project CSV, `.pos` or gnss-ins-sim folder) and its
    /// reference trajectory when that is a CSV.
    pub fn of_job(job: &crate::ins::Job) -> Self {
        use crate::ins::{Source, Truth};
        Self {
            nav: job.output.clone(),
            gnss: match &job.source {
                Source::Files { gnss, .. } => gnss.clone(),
                Source::GnssInsSim(dir) => Some(dir.clone()),
                Source::KfGins { .. } => None,
            },
            truth: match &job.truth {
                Some(Truth::Csv(p)) => Some(p.clone()),
                _ => None,
            },
            imu: None,
            summary: None,
            bad_rows: job.bad_rows,
        }
    }
}
