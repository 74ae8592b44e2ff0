//! `sextant allan`: overlapping Allan (or modified Allan, Hadamard) deviation of static sensor
//! records, noise identification, the `[imu.noise]` filter configuration, and a plot. The run
//! is `sextant_pipeline::allan`; this module turns the arguments into its configuration, writes
//! the curve CSV and the TOML, prints the report or JSON and draws the plot.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::bar::{Bar, Unit};
use super::plot::{log_log_chart, plot_err, save_plot};
use anyhow::{bail, Result};
use plotters::prelude::*;
use sextant_pipeline::allan::{
    self, AllanColumn, AllanConfig, AllanPanel, AllanPlot, CurveTable, DeviationKind,
    DEFAULT_CONFIDENCE, DEFAULT_KIND, DEFAULT_PER_DECADE,
};
use sextant_pipeline::atomic;

/// Arguments of `sextant allan`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Input CSV; its header names the columns with units (`t_s, gyr_x_rad_s, acc_x_m_s2, …`).
    pub input: PathBuf,
    /// Columns to analyse (default: every `gyr_*` and `acc_*` column).
    #[arg(long, value_delimiter = ',')]
    pub columns: Vec<String>,
    /// Output CSV: `tau_s`, then `<column>_<kind>`, `<column>_<kind>_lo`, `<column>_<kind>_hi`
    /// (`<kind>` = adev, mdev or hdev).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Which deviation: overlapping Allan (adev), modified Allan (mdev) or overlapping Hadamard
    /// (hdev). Noise identification (--report, --json, --noise-toml, fitted lines) needs adev.
    #[arg(long, value_enum, default_value_t = Kind::from(DEFAULT_KIND))]
    pub kind: Kind,
    /// Write a log-log plot (`.png` or `.svg`) with the confidence band and fitted slopes.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Print the identified noise terms as text.
    #[arg(long)]
    pub report: bool,
    /// Write the self-contained HTML report (log-log curves with confidence bands and
    /// fitted slopes, noise terms) here.
    #[arg(long, value_name = "REPORT.html")]
    pub html: Option<PathBuf>,
    /// Print the identified noise terms per column as JSON on standard output.
    #[arg(long)]
    pub json: bool,
    /// Write the `[imu.noise]` TOML table for the filters to this file.
    #[arg(long)]
    pub noise_toml: Option<PathBuf>,
    /// τ points per decade (0: octave grid m = 1, 2, 4, …).
    #[arg(long, default_value_t = DEFAULT_PER_DECADE)]
    pub per_decade: u32,
    /// Two-sided confidence level of the band (0.683 = 1σ).
    #[arg(long, default_value_t = DEFAULT_CONFIDENCE)]
    pub confidence: f64,
    /// Sample rate in Hz (default: from the median step of the `t_s` column).
    #[arg(long)]
    pub rate_hz: Option<f64>,
    #[command(flatten)]
    pub bad_rows: crate::cmd::bad_rows::BadRowsArg,
}

/// The deviation to compute.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Overlapping Allan deviation.
    Adev,
    /// Modified Allan deviation.
    Mdev,
    /// Overlapping Hadamard deviation.
    Hdev,
}

impl From<DeviationKind> for Kind {
    fn from(kind: DeviationKind) -> Self {
        match kind {
            DeviationKind::Overlapping => Kind::Adev,
            DeviationKind::Modified => Kind::Mdev,
            DeviationKind::Hadamard => Kind::Hdev,
        }
    }
}

impl Kind {
    fn deviation(self) -> DeviationKind {
        match self {
            Kind::Adev => DeviationKind::Overlapping,
            Kind::Mdev => DeviationKind::Modified,
            Kind::Hdev => DeviationKind::Hadamard,
        }
    }

    fn title(self) -> &'static str {
        match self {
            Kind::Adev => "Overlapping Allan deviation",
            Kind::Mdev => "Modified Allan deviation",
            Kind::Hdev => "Overlapping Hadamard deviation",
        }
    }
}

/// Runs `sextant allan`.
pub fn run(args: &Args) -> Result<()> {
    let outputs: Vec<&Path> = [&args.output, &args.noise_toml, &args.plot]
        .into_iter()
        .filter_map(|p| p.as_deref())
        .collect();
    atomic::refuse_overwriting(&[&args.input], &outputs)?;
    let config = AllanConfig {
        input: args.input.clone(),
        columns: args.columns.clone(),
        kind: args.kind.deviation(),
        per_decade: args.per_decade,
        confidence: args.confidence,
        rate_hz: args.rate_hz,
        bad_rows: args.bad_rows.policy(),
    };
    let selection = allan::select(&config)?;
    if args.kind != Kind::Adev && (args.report || args.json || args.noise_toml.is_some()) {
        bail!(
            "--report, --json and --noise-toml identify noise terms from the Allan deviation: \
             use --kind adev (the default)"
        );
    }
    let result = allan::run(
        &config,
        selection,
        &Bar::new(Unit::Bytes),
        &Bar::new(Unit::Steps),
    )?;

    if let Some(path) = &args.output {
        atomic::write_text(path, &curves_csv(&result.curve_table()))?;
    }
    if let Some(path) = &args.noise_toml {
        atomic::write_text(path, &result.noise_config().to_toml())?;
    }
    if let Some(path) = &args.plot {
        plot_curves(path, &result.plot_data()?, args.kind)?;
    }
    if let Some(path) = &args.html {
        let input = args.input.display().to_string();
        sextant_pipeline::report::allan::document(&result, &input)?.write(path)?;
    }
    if args.report {
        for column in result.columns.iter().filter(|c| c.terms.is_some()) {
            print!("{}", report_text(column));
        }
    }
    if args.json {
        let mut map = serde_json::Map::new();
        for column in result.columns.iter().filter(|c| c.terms.is_some()) {
            map.insert(column.name.clone(), terms_json(column));
        }
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::Value::Object(map))?
        );
    }
    Ok(())
}

/// The curve table as CSV text (`nan` where a column has no point at a τ).
fn curves_csv(table: &CurveTable) -> String {
    let mut out = table.header.join(",");
    out.push('\n');
    for row in &table.rows {
        let _ = write!(out, "{:e}", row.tau_s);
        for c in &row.cells {
            match c {
                Some((d, lo, hi)) => {
                    let _ = write!(out, ",{d:e},{lo:e},{hi:e}");
                }
                None => out.push_str(",nan,nan,nan"),
            }
        }
        out.push('\n');
    }
    out
}

fn report_text(column: &AllanColumn) -> String {
    let curve = &column.curve;
    let mut s = format!(
        "{}: {} samples ({} NaN), {} τ points\n",
        column.name,
        curve.n_samples,
        curve.n_nan,
        curve.points.len()
    );
    for (key, value) in column.datasheet() {
        match value {
            Some(v) => {
                let _ = writeln!(s, "  {key} = {v:.6e}");
            }
            None => {
                let _ = writeln!(s, "  {key}: not identified");
            }
        }
    }
    for (key, l) in column.fitted_lines() {
        let _ = writeln!(
            s,
            "  {key}: slope {:+.1} fitted on τ = {:.3e} … {:.3e} s ({} points, EDF {:.1}; \
             SI value {:.4e}, interval {:.4e} … {:.4e})",
            l.slope, l.tau_min_s, l.tau_max_s, l.n_points, l.edf, l.value, l.value_lo, l.value_hi
        );
    }
    if let Some(b) = column.terms.and_then(|t| t.bias_instability) {
        let _ = writeln!(
            s,
            "  bias_instability: curve minimum at τ = {:.3e} s",
            b.tau_s
        );
        if !b.is_interior_minimum {
            let _ = writeln!(
                s,
                "  note: minimum at the longest τ: bias instability is an upper bound"
            );
        }
    }
    s
}

fn terms_json(column: &AllanColumn) -> serde_json::Value {
    let curve = &column.curve;
    let mut m = serde_json::Map::new();
    m.insert("n_samples".into(), curve.n_samples.into());
    m.insert("n_nan".into(), curve.n_nan.into());
    m.insert("tau0_s".into(), curve.tau0_s.into());
    m.insert("unit".into(), column.unit.label.into());
    for (key, value) in column.datasheet() {
        m.insert(
            key.into(),
            value.map_or(serde_json::Value::Null, Into::into),
        );
    }
    let mut fits = serde_json::Map::new();
    for (key, l) in column.fitted_lines() {
        fits.insert(
            key.into(),
            serde_json::json!({
                "slope": l.slope,
                "deviation_at_1s": l.coefficient * column.unit.per_library,
                "value_si": l.value, "value_si_lo": l.value_lo, "value_si_hi": l.value_hi,
                "edf": l.edf, "tau_min_s": l.tau_min_s, "tau_max_s": l.tau_max_s,
                "n_points": l.n_points,
            }),
        );
    }
    if let Some(b) = column.terms.and_then(|t| t.bias_instability) {
        fits.insert(
            "bias_instability".into(),
            serde_json::json!({
                "value_si": b.value,
                "deviation_min": b.deviation_min * column.unit.per_library,
                "tau_min_s": b.tau_s, "tau_max_s": b.tau_s, "tau_s": b.tau_s,
                "is_interior_minimum": b.is_interior_minimum,
            }),
        );
    }
    m.insert("fits".into(), fits.into());
    serde_json::Value::Object(m)
}

fn plot_curves(path: &Path, plot: &AllanPlot, kind: Kind) -> Result<()> {
    // One 1000 × 500 panel per quantity, stacked.
    let size = (1000, 500 * plot.panels.len().max(1) as u32);
    save_plot(
        path,
        size,
        |root| draw_allan(root, plot, kind),
        |root| draw_allan(root, plot, kind),
    )
}

fn draw_allan<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    plot: &AllanPlot,
    kind: Kind,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let areas = root.split_evenly((plot.panels.len().max(1), 1));
    for (area, panel) in areas.iter().zip(&plot.panels) {
        draw_panel(area, panel, kind)?;
    }
    root.present().map_err(plot_err)?;
    Ok(())
}

/// One quantity's columns on log-log axes labelled with their unit.
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &AllanPanel,
    kind: Kind,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let caption = format!("{}: {}", kind.title(), panel.quantity);
    let y_desc = if panel.unit.is_empty() {
        "σ(τ) [column unit]".to_string()
    } else {
        format!("σ(τ) [{}]", panel.unit)
    };
    let mut chart = log_log_chart(
        area,
        &caption,
        ("τ [s]", &y_desc),
        panel.tau_range_s,
        panel.deviation_range,
    )?;
    for (i, s) in panel.series.iter().enumerate() {
        let color = Palette99::pick(i).to_rgba();
        chart
            .draw_series(std::iter::once(Polygon::new(
                s.band.clone(),
                color.mix(0.15),
            )))
            .map_err(plot_err)?;
        let series = chart
            .draw_series(LineSeries::new(
                s.curve.iter().copied(),
                color.stroke_width(2),
            ))
            .map_err(plot_err)?;
        series
            .label(s.name.as_str())
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2)));
        for line in &s.fitted_lines {
            chart
                .draw_series(LineSeries::new(*line, BLACK.mix(0.6).stroke_width(1)))
                .map_err(plot_err)?;
        }
        if let Some(point) = s.bias_instability {
            chart
                .draw_series(std::iter::once(Circle::new(
                    point,
                    5,
                    BLACK.stroke_width(2),
                )))
                .map_err(plot_err)?;
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerLeft)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(plot_err)?;
    Ok(())
}
