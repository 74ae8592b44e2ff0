//! `sextant ins`: the loosely coupled GNSS/INS ([`sextant::fusion::ins`]) over recorded data,
//! with an optional Rauch–Tung–Striebel smoother pass (`--smooth`).
//!
//! - [`sources`]: the inputs (project CSV, gnss-ins-sim folders, KF-GINS configurations,
//!   RTKLIB `.pos`) as time-ordered record streams.
//! - [`config`]: `--config ins.toml`, every filter tunable plus the command's own settings.
//! - [`driver`]: the forward pass (one filter step per IMU sample, measurements at their time
//!   of validity) and the smoother's backward and output passes.
//! - [`output`]: the navigation CSV columns and the KML track.
//! - [`errors`]: the `--truth` error table.

/// Evaluates `$body` with the const `$n` bound to the filter's error-state dimension `$dim`
/// (15, plus 3 per enabled optional block: [`sextant::fusion::ins::StateLayout`]), so that
/// `GnssIns::<$n>` can be named; an unknown dimension is an error.
macro_rules! with_state_dimension {
    ($dim:expr, $n:ident => $body:expr) => {
        match $dim {
            15 => {
                const $n: usize = 15;
                $body
            }
            18 => {
                const $n: usize = 18;
                $body
            }
            21 => {
                const $n: usize = 21;
                $body
            }
            24 => {
                const $n: usize = 24;
                $body
            }
            27 => {
                const $n: usize = 27;
                $body
            }
            other => anyhow::bail!("internal: unsupported error-state dimension {other}"),
        }
    };
}
pub(crate) use with_state_dimension;

pub mod config;
pub mod driver;
pub mod errors;
pub mod output;
pub mod sources;

use std::path::PathBuf;

use anyhow::Context;

/// A GNSS window to drop, `START:END` in the input's time scale, s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// First dropped time, s.
    pub start_s: f64,
    /// Last dropped time, s.
    pub end_s: f64,
}

impl std::str::FromStr for Window {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let (a, b) = s
            .split_once(':')
            .ok_or_else(|| format!("`{s}`: expected START:END in seconds"))?;
        let parse = |x: &str| {
            x.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("`{x}` in `{s}` is not a finite number of seconds"))
        };
        let (start_s, end_s) = (parse(a)?, parse(b)?);
        if end_s < start_s {
            return Err(format!("`{s}`: END {end_s} is before START {start_s}"));
        }
        Ok(Self { start_s, end_s })
    }
}

/// Arguments of `sextant ins`.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    /// IMU CSV in the sensor schema (gyroscope and accelerometer rates, or `dtheta_*_rad` /
    /// `dv_*_m_s` increments; magnetometer columns used when present).
    #[arg(long, conflicts_with_all = ["gnss_ins_sim", "kf_gins"])]
    pub imu: Option<PathBuf>,
    /// GNSS input: the project's GNSS CSV, or an RTKLIB solution file (`.pos`).
    #[arg(long, conflicts_with_all = ["gnss_ins_sim", "kf_gins"])]
    pub gnss: Option<PathBuf>,
    /// Dual-antenna heading CSV (`t_s, heading_deg, sigma_heading_deg`, optional `valid`,
    /// `pitch_deg`, `sigma_pitch_deg`), e.g. `sextant simulate`'s dual_antenna.csv.
    #[arg(long)]
    pub heading: Option<PathBuf>,
    /// A gnss-ins-sim output folder (time.csv, gyro-0.csv, accel-0.csv, mag-0.csv, gps-0.csv,
    /// gps_time.csv, gps_visibility.csv).
    #[arg(long, value_name = "DIR")]
    pub gnss_ins_sim: Option<PathBuf>,
    /// A KF-GINS configuration (YAML) with its IMU and GNSS text files; its IMU noise and
    /// antenna lever arm are used (its initial state only with --kf-gins-initial-state).
    #[arg(long, value_name = "CONFIG.yaml")]
    pub kf_gins: Option<PathBuf>,
    /// Start from the initial state in the KF-GINS configuration instead of self-aligning.
    #[arg(long, requires = "kf_gins")]
    pub kf_gins_initial_state: bool,
    /// Output navigation CSV.
    #[arg(short, long)]
    pub output: PathBuf,
    /// TOML file of tunables (keys and defaults in docs/ins.md; units in the names).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Post-process with the RTS smoother: the output is the smoothed solution.
    #[arg(long)]
    pub smooth: bool,
    /// Also write the forward-filter solution here (with --smooth).
    #[arg(long, requires = "smooth")]
    pub filter_output: Option<PathBuf>,
    /// Output rate, Hz (default: every IMU sample).
    #[arg(long)]
    pub rate_hz: Option<f64>,
    /// Also write the track as KML 2.2 (`gx:Track`, at most 10 points per second).
    #[arg(long)]
    pub kml: Option<PathBuf>,
    /// Reference trajectory (truth CSV in the output schema, or the gnss-ins-sim folder's own
    /// ref_*.csv with `--truth gnss-ins-sim`): prints the error table.
    #[arg(long)]
    pub truth: Option<String>,
    /// Drop GNSS in this window (repeatable), `START:END` s in the input's time scale.
    #[arg(
        long = "drop-gnss",
        value_name = "START:END",
        allow_hyphen_values = true
    )]
    pub drop_gnss: Vec<Window>,
    /// Ignore the magnetometer.
    #[arg(long)]
    pub no_mag: bool,
    /// Print a summary (counts, alignment, run time) even without --truth.
    #[arg(long)]
    pub verbose: bool,
}

/// Runs `sextant ins`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let cfg = config::load(args.config.as_deref()).context("--config")?;
    let report = driver::run(args, &cfg)?;
    if args.verbose || args.truth.is_some() {
        eprint!("{}", report.summary());
    }
    if let Some(table) = &report.truth_table {
        println!("{table}");
    }
    Ok(())
}
