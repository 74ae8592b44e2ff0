//! The second part of `sextant demo`: a simulated car drive with a 60 s tunnel, navigated by
//! GNSS alone, by the GNSS/INS filter and by the filter plus the RTS smoother.
//!
//! The scenario is examples/car_tunnel.toml and the filter configuration
//! examples/ins_car_tunnel.toml, both compiled into the binary. The simulator's truth refers to
//! the GNSS antenna, so the solutions are scored there (`output_point = "antenna"`).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use sextant_io::nav_input::{GnssCsvReader, RecordSource, TruthCsvReader};

use crate::cmd::ins::driver::TruthCursor;
use crate::cmd::ins::errors::{markdown, ErrorTable, Pose, TrajectoryErrors};
use crate::cmd::{ins, simulate};

const SCENARIO: &str = include_str!("../../../../../examples/car_tunnel.toml");
const INS_CONFIG: &str = include_str!("../../../../../examples/ins_car_tunnel.toml");

/// GNSS alone: every fix against the truth at its time; the longest gap between fixes, s.
fn gnss_only(gnss_csv: &Path, truth_csv: &Path) -> anyhow::Result<(ErrorTable, f64)> {
    let mut gnss = GnssCsvReader::open(gnss_csv)?;
    let mut truth = TruthCursor::new(Box::new(TruthCsvReader::open(truth_csv)?));
    let mut errors = TrajectoryErrors::new();
    let mut last_fix: Option<f64> = None;
    let mut longest_gap = 0.0_f64;
    while let Some(g) = gnss.next_record()? {
        if let Some(t) = last_fix {
            longest_gap = longest_gap.max(g.t_s - t);
        }
        last_fix = Some(g.t_s);
        let Some(reference) = truth.at(g.t_s)? else {
            continue;
        };
        let fix = Pose {
            t_s: g.t_s,
            lat_rad: g.lat_deg.to_radians(),
            lon_rad: g.lon_deg.to_radians(),
            alt_m: g.alt_m,
            rpy_rad: [f64::NAN; 3],
            v_ned_m_s: g.v_ned_m_s.map_or([f64::NAN; 3], Into::into),
        };
        errors.push(&fix, &reference, false);
    }
    Ok((errors.table(), longest_gap))
}

/// `value ≤ bound`, false for NaN (a missing result is out of bounds).
fn below(value: f64, bound: f64) -> bool {
    value.partial_cmp(&bound).is_some_and(|o| o.is_le())
}

/// Simulates, navigates and prints the comparison; `keep` keeps the files there.
pub fn run(keep: Option<&Path>) -> anyhow::Result<()> {
    let dir: PathBuf = match keep {
        Some(d) => d.to_path_buf(),
        None => std::env::temp_dir().join(format!("sextant-demo-{}", std::process::id())),
    };
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let result = navigate(&dir);
    if keep.is_none() {
        // Best effort: a leftover temporary folder is not worth failing the demo over.
        let _ = std::fs::remove_dir_all(&dir);
    }
    result
}

fn navigate(dir: &Path) -> anyhow::Result<()> {
    println!(
        "GNSS/INS: a simulated 347 s car drive with a 60 s tunnel (examples/car_tunnel.toml)\n"
    );
    let scenario = dir.join("car_tunnel.toml");
    let config = dir.join("ins_car_tunnel.toml");
    std::fs::write(&scenario, SCENARIO)?;
    std::fs::write(&config, INS_CONFIG)?;
    let sim = dir.join("sim");
    simulate::run(&simulate::Args {
        scenario: Some(scenario),
        motion_def: None,
        imu_grade: None,
        imu_rate_hz: None,
        gnss_rate_hz: None,
        seed: None,
        runs: 1,
        output: sim.clone(),
    })
    .context("simulating the demo scenario")?;
    let args = ins::Args {
        imu: Some(sim.join("imu.csv")),
        gnss: Some(sim.join("gnss.csv")),
        heading: None,
        gnss_ins_sim: None,
        kf_gins: None,
        kf_gins_initial_state: false,
        output: dir.join("smoothed.csv"),
        config: Some(config.clone()),
        smooth: true,
        filter_output: Some(dir.join("filter.csv")),
        rate_hz: None,
        kml: Some(dir.join("smoothed.kml")),
        truth: Some(sim.join("truth.csv").display().to_string()),
        drop_gnss: Vec::new(),
        no_mag: false,
        verbose: false,
    };
    let cfg = ins::config::load(Some(&config))?;
    let report = ins::driver::run(&args, &cfg).context("navigating the demo scenario")?;
    let (gnss, gap_s) = gnss_only(&sim.join("gnss.csv"), &sim.join("truth.csv"))?;
    let table = |name: &str| {
        report
            .tables
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, t)| t.clone())
            .with_context(|| format!("no {name} error table"))
    };
    let (filter, smoother) = (table("filter")?, table("smoother")?);
    print!("{}", report.summary());
    println!();
    print!(
        "{}",
        markdown(&[
            ("GNSS alone (fixes)", gnss.clone()),
            ("GNSS/INS filter", filter.clone()),
            ("filter + RTS smoother", smoother.clone())
        ])
    );
    println!(
        "\nGNSS alone has no position for {gap_s:.1} s in the tunnel; the filter coasts through it on the IMU \
         (peak {:.2} m, {:.2} m when GNSS returns) and the smoother bridges it (peak {:.2} m). \
         With GNSS, the position error is the receiver's own slowly varying error, which the \
         filter follows; it adds velocity and attitude, which GNSS alone does not give.",
        filter.outage_peak_m, filter.outage_end_m, smoother.outage_peak_m
    );
    // The stated bounds. Away from the tunnel the position error is the GNSS's own slowly
    // varying (atmosphere, orbit, clock) error, which a loosely coupled filter follows, so the
    // filter is held to GNSS's level there; through the tunnel the industrial IMU must coast to
    // within 10 m and the smoother must do better than the filter.
    let mut problems = Vec::new();
    if !below(filter.aided_horizontal_rms_m, 1.25 * gnss.horizontal_rms_m) {
        problems.push(format!(
            "filter horizontal RMS with GNSS {:.3} m is above 1.25 × GNSS alone ({:.3} m)",
            filter.aided_horizontal_rms_m, gnss.horizontal_rms_m
        ));
    }
    if !below(filter.outage_peak_m, 10.0) {
        problems.push(format!(
            "filter peak error in the tunnel {:.3} m is not below 10 m",
            filter.outage_peak_m
        ));
    }
    if !(smoother.outage_peak_m < filter.outage_peak_m
        && smoother.horizontal_rms_m < filter.horizontal_rms_m)
    {
        problems.push(format!(
            "smoother (RMS {:.3} m, tunnel peak {:.3} m) is not better than the filter (RMS {:.3} m, peak {:.3} m)",
            smoother.horizontal_rms_m, smoother.outage_peak_m, filter.horizontal_rms_m, filter.outage_peak_m
        ));
    }
    if !below(filter.rpy_rms_rad[2].to_degrees(), 0.5) {
        problems.push(format!(
            "filter yaw RMS {:.3}° is not below 0.5°",
            filter.rpy_rms_rad[2].to_degrees()
        ));
    }
    if !problems.is_empty() {
        bail!(
            "the demo's navigation result is out of bounds: {}",
            problems.join("; ")
        );
    }
    println!("All navigation results are inside their bounds.");
    Ok(())
}
