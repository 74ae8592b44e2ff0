//! `sextant report --nav nav.csv [--gnss …] [--truth …] [--imu …] [--summary run.json] -o
//! report.html`: the self-contained HTML report of a GNSS/INS run from its files, built by
//! [`sextant_pipeline::report::ins`]. The runs themselves write theirs with `--html`.

use std::path::PathBuf;

use sextant_pipeline::report::ins::{document, InsFiles};

/// Arguments of `sextant report`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Navigation CSV written by `sextant ins`.
    #[arg(long)]
    pub nav: PathBuf,
    /// The run's GNSS input (project CSV, RTKLIB `.pos` or gnss-ins-sim folder): the fixes on
    /// the track, coloured by quality.
    #[arg(long)]
    pub gnss: Option<PathBuf>,
    /// Reference trajectory (truth CSV in the navigation schema): errors with ±3σ, RMS and
    /// maximum per GNSS outage.
    #[arg(long)]
    pub truth: Option<PathBuf>,
    /// The run's IMU input (sensor CSV): angular rate and specific force panels.
    #[arg(long)]
    pub imu: Option<PathBuf>,
    /// The run's summary (`sextant ins --json` output), shown as a table.
    #[arg(long)]
    pub summary: Option<PathBuf>,
    /// Output HTML file (one file; scripts and styles inline).
    #[arg(short, long)]
    pub output: PathBuf,
    #[command(flatten)]
    pub bad_rows: crate::cmd::bad_rows::BadRowsArg,
}

/// Runs `sextant report`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let files = InsFiles {
        nav: args.nav.clone(),
        gnss: args.gnss.clone(),
        truth: args.truth.clone(),
        imu: args.imu.clone(),
        summary: args.summary.clone(),
        bad_rows: args.bad_rows.policy(),
    };
    document(&files, None)?.write(&args.output)
}
