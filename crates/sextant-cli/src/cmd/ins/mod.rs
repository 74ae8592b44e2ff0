//! `sextant ins`: the loosely coupled GNSS/INS over recorded data, with an optional
//! Rauch–Tung–Striebel smoother pass (`--smooth`), run by [`sextant_pipeline::ins`].
//!
//! The arguments become a [`Job`], the `--config` file a [`sextant_pipeline::ins::Config`]; the command
//! prints the run's summary and the `--truth` error table ([`output`]).

pub mod output;

use std::path::PathBuf;

use anyhow::{bail, Context};
use sextant_pipeline::ins::{Job, Source, Truth, Window};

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
    /// TOML file of tunables (keys and defaults in docs/gnss_ins.md; units in the names).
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

impl Args {
    /// The pipeline's job for these arguments.
    fn job(&self) -> anyhow::Result<Job> {
        let source = match (&self.gnss_ins_sim, &self.kf_gins, &self.imu) {
            (Some(dir), _, _) => Source::GnssInsSim(dir.clone()),
            (None, Some(yaml), _) => Source::KfGins {
                config: yaml.clone(),
                use_initial_state: self.kf_gins_initial_state,
            },
            (None, None, Some(imu)) => Source::Files {
                imu: imu.clone(),
                gnss: self.gnss.clone(),
            },
            (None, None, None) => bail!(
                "no IMU input: give --imu FILE.csv, --gnss-ins-sim DIR or --kf-gins CONFIG.yaml"
            ),
        };
        let truth = match (self.truth.as_deref(), &self.gnss_ins_sim) {
            (None, _) => None,
            (Some("gnss-ins-sim"), Some(dir)) => Some(Truth::GnssInsSim(dir.clone())),
            (Some("gnss-ins-sim"), None) => bail!("--truth gnss-ins-sim needs --gnss-ins-sim DIR"),
            (Some(t), _) => Some(Truth::Csv(t.into())),
        };
        if let Some(r) = self.rate_hz {
            if !(r.is_finite() && r > 0.0) {
                bail!("--rate-hz {r}: expected a finite positive rate");
            }
        }
        Ok(Job {
            source,
            heading: self.heading.clone(),
            output: self.output.clone(),
            smooth: self.smooth,
            filter_output: self.filter_output.clone(),
            rate_hz: self.rate_hz,
            kml: self.kml.clone(),
            truth,
            drop_gnss: self.drop_gnss.clone(),
            no_mag: self.no_mag,
        })
    }
}

/// Runs `sextant ins`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let cfg = sextant_pipeline::ins::config::load(args.config.as_deref()).context("--config")?;
    let report = sextant_pipeline::ins::run(&args.job()?, &cfg)?;
    if args.verbose || args.truth.is_some() {
        eprint!("{}", output::summary(&report));
    }
    if !report.tables.is_empty() {
        println!("{}", output::markdown(&report.tables));
    }
    Ok(())
}
