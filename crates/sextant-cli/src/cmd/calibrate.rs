//! `sextant calibrate mag|imu`: magnetometer hard/soft-iron calibration (primer §3.6) and IMU
//! tumble calibration (primer eq. 3.1), written as TOML. The fits are
//! `sextant_pipeline::calibrate`; this module turns the arguments into its configuration,
//! writes the TOML, prints the summary on standard error and draws the plots.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use plotters::prelude::*;
use sextant_pipeline::atomic;
use sextant_pipeline::calibrate::{
    self, ImuCalConfig, ImuCalibration, IntervalResidual, MagConfig, MagPlot, DEFAULT_GRAVITY_M_S2,
    DEFAULT_MIN_DURATION_S, DEFAULT_THRESHOLD_FACTOR, DEFAULT_WINDOW_S,
};

use super::bar::{Bar, Unit};
use super::plot::{plot_err, register_font, save_plot, FONT};

/// Arguments of `sextant calibrate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// What to calibrate.
    #[command(subcommand)]
    pub what: What,
}

/// The calibrations.
#[derive(clap::Subcommand, Debug)]
pub enum What {
    /// Magnetometer hard and soft iron: m_c = soft_iron · (m − hard_iron).
    Mag(MagArgs),
    /// IMU tumble: accelerometer scale/misalignment/bias and gyro bias.
    Imu(ImuArgs),
}

/// Arguments of `sextant calibrate mag`.
#[derive(clap::Args, Debug)]
pub struct MagArgs {
    /// Input CSV with magnetometer columns (`mag_x_uT, mag_y_uT, mag_z_uT` or `mag_*_gauss`).
    pub input: PathBuf,
    #[command(flatten)]
    pub bad_rows: crate::cmd::bad_rows::BadRowsArg,
    /// 2D calibration (rotations about gravity with the sensor level; z left as is).
    #[arg(long = "2d")]
    pub two_d: bool,
    /// Output TOML.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Plot of the x–y, x–z, y–z projections before and after (`.png` or `.svg`).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write the self-contained HTML report (projections before and after with the fitted
    /// circle, field norm residuals) here.
    #[arg(long, value_name = "REPORT.html")]
    pub html: Option<PathBuf>,
    /// Reference field norm in the input's unit (default: the fit's mean semi-axis).
    #[arg(long)]
    pub field_norm: Option<f64>,
    /// The three magnetometer columns (default: the header's `mag_x_*`, `mag_y_*`, `mag_z_*`).
    #[arg(long, value_delimiter = ',')]
    pub columns: Vec<String>,
    /// Use only the samples with START < t_s < END (e.g. `--t-range-s 42,94`).
    #[arg(long, value_delimiter = ',', value_name = "START,END")]
    pub t_range_s: Vec<f64>,
    /// Print the fit's summary and the calibration written (the output file's content) as
    /// JSON on standard output instead of the summary on standard error.
    #[arg(long)]
    pub json: bool,
    /// Print no summary on standard error (warnings and notes still are).
    #[arg(long)]
    pub quiet: bool,
}

/// Arguments of `sextant calibrate imu`.
#[derive(clap::Args, Debug)]
pub struct ImuArgs {
    /// Input CSV with `t_s`, `gyr_{x,y,z}_rad_s`, `acc_{x,y,z}_m_s2` of a multi-position tumble.
    pub input: PathBuf,
    #[command(flatten)]
    pub bad_rows: crate::cmd::bad_rows::BadRowsArg,
    /// Output TOML.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Local gravity magnitude, m/s².
    #[arg(long, default_value_t = DEFAULT_GRAVITY_M_S2)]
    pub gravity_m_s2: f64,
    /// Fit scale factors and biases only (6 unknowns, ≥ 6 orientations) instead of the
    /// lower-triangular scale + misalignment model (9 unknowns, ≥ 9 orientations).
    #[arg(long)]
    pub no_misalignment: bool,
    /// Static detector window, s.
    #[arg(long, default_value_t = DEFAULT_WINDOW_S)]
    pub window_s: f64,
    /// Static threshold: factor on the median rolling variance.
    #[arg(long, default_value_t = DEFAULT_THRESHOLD_FACTOR)]
    pub threshold_factor: f64,
    /// Shortest static interval, s.
    #[arg(long, default_value_t = DEFAULT_MIN_DURATION_S)]
    pub min_duration_s: f64,
    /// Also fit the gyro g-sensitivity (3×3, rad/s per m/s²) from the static intervals.
    #[arg(long)]
    pub g_sensitivity: bool,
    /// Order of the gyro and accelerometer bias temperature polynomials, fitted from the
    /// `temp_c` (or `temperature_c`) column (default 1 when that column exists, 0 to turn off;
    /// the accelerometer one needs 3 static intervals more than its unknowns).
    #[arg(long)]
    pub temp_order: Option<usize>,
    /// Plot of the calibration residuals per static interval (`.png` or `.svg`): the
    /// accelerometer norm residual |T (ā − b)| − g and the gyro mean minus the modelled bias.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write the self-contained HTML report (the fit with its σ, the residuals of every static
    /// interval before and after) here.
    #[arg(long, value_name = "REPORT.html")]
    pub html: Option<PathBuf>,
    /// Print the fit's summary and the calibration written (the output file's content) as
    /// JSON on standard output instead of the summary on standard error.
    #[arg(long)]
    pub json: bool,
    /// Print no summary on standard error (warnings and notes still are).
    #[arg(long)]
    pub quiet: bool,
}

/// Refuses an output (the calibration or the plot) that is the input.
fn refuse_overwriting(input: &Path, output: &Path, plot: Option<&Path>) -> Result<()> {
    let mut outputs = vec![output];
    outputs.extend(plot);
    atomic::refuse_overwriting(&[input], &outputs)
}

/// Runs `sextant calibrate`.
pub fn run(args: &Args) -> Result<()> {
    match &args.what {
        What::Mag(a) => run_mag(a),
        What::Imu(a) => run_imu(a),
    }
}

fn run_mag(a: &MagArgs) -> Result<()> {
    refuse_overwriting(&a.input, &a.output, a.plot.as_deref())?;
    let record = calibrate::read_mag(
        &a.input,
        &a.columns,
        a.bad_rows.policy(),
        &Bar::new(Unit::Bytes),
    )?;
    let t_range_s = match a.t_range_s[..] {
        [] => None,
        [start, end] if start < end => Some((start, end)),
        _ => bail!(
            "--t-range-s {:?}: expected START,END with START < END",
            a.t_range_s
        ),
    };
    let config = MagConfig {
        two_d: a.two_d,
        field_norm: a.field_norm,
        t_range_s,
    };
    let cal = calibrate::calibrate_mag(record, &config)?;
    let toml = cal.toml();
    atomic::write_text(&a.output, &toml)?;
    let (fit, unit) = (&cal.fit, cal.unit.as_str());
    if a.json {
        // The file's content holds the fit's quality figures too.
        let json = serde_json::json!({
            "output": a.output.display().to_string(),
            "calibration": toml_as_json(&toml)?,
        });
        println!("{}", serde_json::to_string_pretty(&json)?);
    } else if !a.quiet {
        eprintln!(
            "norm std {:.4} → {:.4} {unit} (field {:.4}), coverage {:.0} %, heading error ≈ {:.2}°",
            fit.norm_std_before,
            fit.norm_std_after,
            fit.field_norm,
            fit.coverage * 100.0,
            fit.heading_error_deg
        );
    }
    if fit.low_coverage {
        eprintln!(
            "warning: the motion covered only {:.0} % of the directions: {}",
            fit.coverage * 100.0,
            if a.two_d {
                "turn through full 360° circles"
            } else {
                "rotate about all axes to cover the sphere"
            }
        );
    }
    if let Some(path) = &a.plot {
        plot_mag(path, &cal.plot_data(), unit)?;
    }
    if let Some(path) = &a.html {
        let input = a.input.display().to_string();
        sextant_pipeline::report::calibrate::document(&cal, &input)?.write(path)?;
    }
    Ok(())
}

fn plot_mag(path: &Path, plot: &MagPlot, unit: &str) -> Result<()> {
    save_plot(
        path,
        (1500, 900),
        |root| draw_mag(root, plot, unit),
        |root| draw_mag(root, plot, unit),
    )
}

/// Top row: the x–y, x–z, y–z projections before (grey) and after (blue) with the reference
/// circle (red); bottom row: the field norm over time before and after, and the reference.
fn draw_mag<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    plot: &MagPlot,
    unit: &str,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    register_font()?;
    root.fill(&WHITE).map_err(plot_err)?;
    let lim = plot.limit;
    let (top, bottom) = root.split_vertically(520);
    for (area, (i, j, label)) in
        top.split_evenly((1, 3))
            .iter()
            .zip([(0, 1, "x–y"), (0, 2, "x–z"), (1, 2, "y–z")])
    {
        let mut chart = ChartBuilder::on(area)
            .margin(15)
            .caption(
                format!("{label} [{unit}]: raw (grey), calibrated (blue)"),
                (FONT, 18),
            )
            .x_label_area_size(30)
            .y_label_area_size(50)
            .build_cartesian_2d(-lim..lim, -lim..lim)
            .map_err(plot_err)?;
        chart.configure_mesh().draw().map_err(plot_err)?;
        chart
            .draw_series(
                plot.raw
                    .iter()
                    .map(|m| Circle::new((m[i], m[j]), 1, BLACK.mix(0.3).filled())),
            )
            .map_err(plot_err)?;
        chart
            .draw_series(
                plot.calibrated
                    .iter()
                    .map(|m| Circle::new((m[i], m[j]), 1, BLUE.mix(0.6).filled())),
            )
            .map_err(plot_err)?;
        let r = plot.reference;
        chart
            .draw_series(LineSeries::new(
                (0..=180).map(|k| {
                    let t = k as f64 * std::f64::consts::PI / 90.0;
                    (r * t.cos(), r * t.sin())
                }),
                RED.stroke_width(1),
            ))
            .map_err(plot_err)?;
    }
    draw_norms(&bottom, plot, unit)?;
    root.present().map_err(plot_err)?;
    Ok(())
}

/// The field norm over time before (grey) and after (blue) calibration, reference in red.
fn draw_norms<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    plot: &MagPlot,
    unit: &str,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let (t0, t1) = plot.t_range_s;
    let (lo, hi) = plot.norm_range;
    let reference = plot.reference;
    let mut chart = ChartBuilder::on(area)
        .margin(15)
        .caption(
            format!(
                "field norm [{unit}] over time: raw (grey), calibrated (blue), reference (red)"
            ),
            (FONT, 18),
        )
        .x_label_area_size(35)
        .y_label_area_size(60)
        .build_cartesian_2d(t0..t1.max(t0 + 1e-9), lo..hi)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .draw()
        .map_err(plot_err)?;
    chart
        .draw_series(LineSeries::new(
            plot.norms_raw.iter().copied(),
            BLACK.mix(0.4).stroke_width(1),
        ))
        .map_err(plot_err)?;
    chart
        .draw_series(LineSeries::new(
            plot.norms_calibrated.iter().copied(),
            BLUE.stroke_width(1),
        ))
        .map_err(plot_err)?;
    chart
        .draw_series(LineSeries::new(
            [(t0, reference), (t1, reference)],
            RED.stroke_width(1),
        ))
        .map_err(plot_err)?;
    Ok(())
}

fn run_imu(a: &ImuArgs) -> Result<()> {
    refuse_overwriting(&a.input, &a.output, a.plot.as_deref())?;
    let config = ImuCalConfig {
        input: a.input.clone(),
        gravity_m_s2: a.gravity_m_s2,
        misalignment: !a.no_misalignment,
        window_s: a.window_s,
        threshold_factor: a.threshold_factor,
        min_duration_s: a.min_duration_s,
        g_sensitivity: a.g_sensitivity,
        temp_order: a.temp_order,
        bad_rows: a.bad_rows.policy(),
    };
    let run = calibrate::calibrate_imu(&config, &Bar::new(Unit::Bytes), &mut |note| {
        eprintln!("note: {note}");
    })?;
    let cal = &run.calibration;
    let toml = cal.to_toml();
    atomic::write_text(&a.output, &toml)?;
    if a.json {
        // The file's content holds the orientations and residuals too.
        let json = serde_json::json!({
            "output": a.output.display().to_string(),
            "static_intervals": cal.n_static_intervals,
            "calibration": toml_as_json(&toml)?,
        });
        println!("{}", serde_json::to_string_pretty(&json)?);
    } else if !a.quiet {
        print_imu_summary(cal);
    }
    if let Some(path) = &a.plot {
        let res = run.interval_residuals();
        save_plot(
            path,
            (1200, 800),
            |root| draw_imu(root, &res),
            |root| draw_imu(root, &res),
        )?;
    }
    if let Some(path) = &a.html {
        let input = a.input.display().to_string();
        sextant_pipeline::report::calibrate::imu_document(&run, &input)?.write(path)?;
    }
    Ok(())
}

/// The text summary of an IMU calibration on standard error.
fn print_imu_summary(cal: &ImuCalibration) {
    eprintln!(
        "{} static intervals, {} orientations; accelerometer residual RMS {:.3e} m/s²",
        cal.n_static_intervals, cal.n_orientations, cal.accel.residual_rms_m_s2
    );
    if let Some(st) = &cal.gyro_static {
        eprintln!(
            "gyro static model: residual RMS {:.3e} rad/s over {} intervals{}{}",
            st.residual_rms_rad_s,
            st.n_intervals,
            if st.g_sensitivity.is_some() {
                ", g-sensitivity fitted"
            } else {
                ""
            },
            st.temperature.as_ref().map_or(String::new(), |p| format!(
                ", temperature polynomial of order {} about {:.2} °C",
                p.coefficients.len(),
                p.reference_c
            ))
        );
    }
}

/// The TOML a calibration wrote, as JSON (the same keys and values).
fn toml_as_json(toml: &str) -> Result<serde_json::Value> {
    toml::from_str(toml).context("internal: the calibration TOML does not parse")
}

/// A panel title and its point series.
type Panel = (&'static str, Vec<Vec<(f64, f64)>>);

/// Two panels over the static intervals (by mid time): the accelerometer norm residual and the
/// gyro residual per axis (x red, y green, z blue).
fn draw_imu<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    res: &[IntervalResidual],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    register_font()?;
    root.fill(&WHITE).map_err(plot_err)?;
    let (t0, t1) = res
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
            (a.min(r.t_mid_s), b.max(r.t_mid_s))
        });
    let (t0, t1) = if t1 > t0 {
        let pad = 0.03 * (t1 - t0);
        (t0 - pad, t1 + pad)
    } else {
        (t0 - 1.0, t0 + 1.0)
    };
    let panels = root.split_evenly((2, 1));
    let series: [Panel; 2] = [
        (
            "accelerometer |T (ā − b)| − g per static interval [mm/s²]",
            vec![res
                .iter()
                .map(|r| (r.t_mid_s, r.accel_norm_mm_s2))
                .collect()],
        ),
        (
            "gyro mean − modelled bias per static interval [°/h]: x red, y green, z blue",
            (0..3)
                .map(|k| res.iter().map(|r| (r.t_mid_s, r.gyro_deg_h[k])).collect())
                .collect(),
        ),
    ];
    for (area, (title, lines)) in panels.iter().zip(series) {
        let m = lines
            .iter()
            .flatten()
            .fold(0.0f64, |m, p| m.max(p.1.abs()))
            .max(1e-12)
            * 1.2;
        let mut chart = ChartBuilder::on(area)
            .margin(15)
            .caption(title, (FONT, 18))
            .x_label_area_size(35)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1, -m..m)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("t [s]")
            .draw()
            .map_err(plot_err)?;
        let single = lines.len() == 1;
        // Axes side by side around each interval's time.
        let dx = 0.004 * (t1 - t0);
        for (k, line) in lines.into_iter().enumerate() {
            let shift = if single { 0.0 } else { (k as f64 - 1.0) * dx };
            let line: Vec<(f64, f64)> = line.into_iter().map(|(x, y)| (x + shift, y)).collect();
            let color = if single { BLACK } else { [RED, GREEN, BLUE][k] };
            chart
                .draw_series(
                    line.iter()
                        .map(|&(x, y)| PathElement::new([(x, 0.0), (x, y)], color.stroke_width(2))),
                )
                .map_err(plot_err)?;
            chart
                .draw_series(line.iter().map(|&p| Circle::new(p, 4, color.filled())))
                .map_err(plot_err)?;
        }
    }
    root.present().map_err(plot_err)?;
    Ok(())
}
