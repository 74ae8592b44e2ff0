//! A GNSS/INS run as a library user writes it: a gnss-ins-sim folder navigated with the default
//! configuration, smoothed, written as the navigation CSV and scored against the folder's own
//! reference trajectory.
//!
//! `cargo run --release -p sextant-pipeline --example ins -- ../shared/data/gnss-ins-sim/dev_city_outage nav.csv`

use std::path::PathBuf;

use sextant_pipeline::ins::{self, Config, Job, Source, Truth};

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args_os().skip(1);
    let (Some(dir), Some(output)) = (args.next(), args.next()) else {
        anyhow::bail!("usage: ins GNSS_INS_SIM_DIR OUTPUT.csv");
    };
    let dir = PathBuf::from(dir);
    let job = Job {
        smooth: true,
        truth: Some(Truth::GnssInsSim(dir.clone())),
        ..Job::new(Source::GnssInsSim(dir), output)
    };
    let report = ins::run(&job, &Config::default())?;
    println!(
        "{} IMU samples, {} of {} GNSS fixes used",
        report.imu_samples, report.gnss.used, report.gnss.read
    );
    for (solution, table) in &report.tables {
        println!(
            "{solution}: horizontal RMS {:.3} m, outage peak {:.3} m",
            table.horizontal_rms_m, table.outage_peak_m
        );
    }
    Ok(())
}
