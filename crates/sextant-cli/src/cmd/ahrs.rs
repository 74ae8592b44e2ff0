//! `sextant ahrs IN.csv -o OUT.csv`: attitude and heading from a sensor CSV file (gyroscope,
//! accelerometer, optional magnetometer), in real time (streaming) or offline
//! (forward-backward smoother), run by [`sextant_pipeline::ahrs::run`]. One output row per
//! input row.

use std::path::PathBuf;

use super::plot::draw_figure;
pub use sextant_pipeline::ahrs::load_params;
use sextant_pipeline::ahrs::{self as pipeline, Mode, WmmSite};
use sextant_pipeline::report::ahrs::AhrsCollector;

/// Output navigation frame.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Frame {
    /// North-east-down (the library's frame).
    Ned,
    /// East-north-up (BROAD's reference frame): q_enu_s = q_enu_ned ⊗ q_ned_s.
    Enu,
}

/// Arguments of `sextant ahrs`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Sensor CSV file with gyroscope and accelerometer columns (magnetometer optional).
    pub input: PathBuf,
    /// Output CSV file.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Navigation frame of the output quaternion (Euler angles are always NED 3-2-1).
    #[arg(long, value_enum, default_value = "ned")]
    pub frame: Frame,
    /// Ignore the magnetometer (6-axis mode; heading relative to the start).
    #[arg(long)]
    pub no_mag: bool,
    /// Offline mode: forward-backward smoothing over the whole file.
    #[arg(long)]
    pub offline: bool,
    /// TOML file overriding parameters (keys listed in docs/ahrs.md; angles in degrees).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Magnetic declination, degrees east (overrides the WMM declination).
    #[arg(long, allow_hyphen_values = true)]
    pub declination_deg: Option<f64>,
    /// Latitude for the WMM2025 declination, degrees (with --lon-deg and --year).
    #[arg(long, allow_hyphen_values = true, requires_all = ["lon_deg", "year"])]
    pub lat_deg: Option<f64>,
    /// Longitude for the WMM2025 declination, degrees.
    #[arg(long, allow_hyphen_values = true)]
    pub lon_deg: Option<f64>,
    /// Height above the WGS84 ellipsoid for the declination, m.
    #[arg(long, default_value_t = WmmSite::DEFAULT_HEIGHT_M, allow_hyphen_values = true)]
    pub height_m: f64,
    /// Decimal year for the declination (e.g. 2026.5).
    #[arg(long)]
    pub year: Option<f64>,
    /// Print the filter's compute time (file I/O excluded; thread CPU time where the platform
    /// reports it, and wall-clock time) to stderr; the filter is run repeatedly for it.
    #[arg(long)]
    pub timing: bool,
    #[command(flatten)]
    pub bad_rows: crate::cmd::bad_rows::BadRowsArg,
    /// Also write the run's self-contained HTML report (Euler angles, heading σ,
    /// magnetometer flags, gyro bias, the online hard iron when estimated) here.
    #[arg(long, value_name = "REPORT.html")]
    pub html: Option<PathBuf>,
    /// Print the run's summary (samples, mode, frame, and the timing with --timing) as JSON on
    /// standard output.
    #[arg(long)]
    pub json: bool,
    /// Draw yaw, pitch and roll and the gyro-bias estimates with their 1-σ to this .png or
    /// .svg file.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
}

impl From<Frame> for pipeline::Frame {
    fn from(f: Frame) -> Self {
        match f {
            Frame::Ned => pipeline::Frame::Ned,
            Frame::Enu => pipeline::Frame::Enu,
        }
    }
}

/// Runs `sextant ahrs`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let wmm = match (args.lat_deg, args.lon_deg, args.year) {
        (Some(lat_deg), Some(lon_deg), Some(year)) => Some(WmmSite {
            lat_deg,
            lon_deg,
            height_m: args.height_m,
            year,
        }),
        _ => None,
    };
    let params = load_params(args.config.as_deref(), args.declination_deg, wmm)?;
    let run = pipeline::Run {
        input: args.input.clone(),
        output: args.output.clone(),
        params,
        frame: args.frame.into(),
        use_mag: !args.no_mag,
        mode: if args.offline {
            Mode::Offline
        } else {
            Mode::RealTime
        },
        timing: args.timing,
        bad_rows: args.bad_rows.policy(),
    };
    let mut html = args.html.as_ref().map(|_| AhrsCollector::default());
    let report = pipeline::run_observed(&run, |t_s, e| {
        if let Some(h) = html.as_mut() {
            h.push(t_s, e);
        }
    })?;
    if let (Some(path), Some(h)) = (&args.html, &html) {
        sextant_pipeline::report::ahrs::document(&run, &report, h)?.write(path)?;
    }
    if let Some(path) = &args.plot {
        draw_figure(path, &pipeline::plot::figure(&args.output)?)?;
    }
    if args.json {
        let json = serde_json::json!({
            "input": args.input.display().to_string(),
            "output": args.output.display().to_string(),
            "samples": report.samples,
            "mode": if args.offline { "offline" } else { "real_time" },
            "frame": match args.frame { Frame::Ned => "ned", Frame::Enu => "enu" },
            "magnetometer": !args.no_mag,
            "timing": report.timing.map(|t| serde_json::json!({
                "filter_time_s": t.filter_time_s,
                "filter_wall_s": t.filter_wall_s,
                "samples_per_s": report.samples_per_s(),
            })),
            "skipped_rows": crate::cmd::bad_rows::json([("input", &report.skipped_rows)]),
        });
        println!("{}", serde_json::to_string_pretty(&json)?);
    } else if let Some(t) = report.timing {
        eprintln!(
            "filter_time_s={:.6} filter_wall_s={:.6} samples={} samples_per_s={:.0}",
            t.filter_time_s,
            t.filter_wall_s,
            report.samples,
            report.samples_per_s()
        );
    }
    Ok(())
}
