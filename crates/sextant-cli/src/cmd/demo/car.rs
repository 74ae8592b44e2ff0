//! The second part of `sextant demo`: a simulated car drive with a 60 s tunnel, navigated by
//! GNSS alone, by the GNSS/INS filter and by the filter plus the RTS smoother
//! ([`sextant_pipeline::demo::car`]), the comparison printed and held to its bounds.

use std::path::Path;

use anyhow::{bail, Context};
use sextant_pipeline::demo::car::{self, Files};

use crate::cmd::ins::output::{markdown, summary};
use crate::cmd::simulate;

/// Simulates, navigates and prints the comparison; `keep` keeps the files there.
pub fn run(keep: Option<&Path>) -> anyhow::Result<()> {
    let dir = keep.map_or_else(Files::temporary_dir, Path::to_path_buf);
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let result = navigate(&Files::new(&dir));
    if keep.is_none() {
        // Best effort: a leftover temporary folder is not worth failing the demo over.
        let _ = std::fs::remove_dir_all(&dir);
    }
    result
}

fn navigate(files: &Files) -> anyhow::Result<()> {
    println!(
        "GNSS/INS: a simulated 347 s car drive with a 60 s tunnel (examples/scenarios/car_tunnel.toml)\n"
    );
    files.write_inputs()?;
    simulate::run(&simulate::Args {
        scenario: Some(files.scenario.clone()),
        motion_def: None,
        imu_grade: None,
        imu_rate_hz: None,
        gnss_rate_hz: None,
        seed: None,
        runs: 1,
        output: files.sim.clone(),
        max_output_gb: sextant_pipeline::simulate::DEFAULT_MAX_OUTPUT_GB,
        json: false,
        quiet: false,
    })
    .context("simulating the demo scenario")?;
    let outcome = car::navigate(files)?;
    let (filter, smoother) = (&outcome.filter, &outcome.smoother);
    print!("{}", summary(&outcome.report, false));
    println!();
    print!(
        "{}",
        markdown(&[
            ("GNSS alone (fixes)", outcome.gnss.clone()),
            ("GNSS/INS filter", filter.clone()),
            ("filter + RTS smoother", smoother.clone())
        ])
    );
    println!(
        "\nGNSS alone has no position for {:.1} s in the tunnel; the filter coasts through it on the IMU \
         (peak {:.2} m, {:.2} m when GNSS returns) and the smoother bridges it (peak {:.2} m). \
         With GNSS, the position error is the receiver's own slowly varying error, which the \
         filter follows; it adds velocity and attitude, which GNSS alone does not give.",
        outcome.gnss_gap_s, filter.outage_peak_m, filter.outage_end_m, smoother.outage_peak_m
    );
    let problems = outcome.problems();
    if !problems.is_empty() {
        bail!(
            "the demo's navigation result is out of bounds: {}",
            problems.join("; ")
        );
    }
    println!("All navigation results are inside their bounds.");
    Ok(())
}
