//! The demo's car drive: a simulated drive with a 60 s tunnel, navigated by GNSS alone, by the
//! GNSS/INS filter and by the filter plus the RTS smoother, and held to stated bounds.
//!
//! The scenario is examples/scenarios/car_tunnel.toml and the filter configuration
//! examples/configs/ins_car_tunnel.toml, both compiled in. The front end writes them ([`Files`]),
//! simulates the scenario into [`Files::sim`], and calls [`navigate`]. The simulator's truth
//! refers to the GNSS antenna, so the solutions are scored there (`output_point = "antenna"`).

use std::path::{Path, PathBuf};

use anyhow::Context;
use sextant_io::nav_input::{GnssCsvReader, RecordSource, TruthCsvReader};

use crate::ins::truth::TruthCursor;
use crate::ins::{config, ErrorTable, Job, Pose, Report, Source, TrajectoryErrors, Truth};

/// The simulation scenario (examples/scenarios/car_tunnel.toml).
pub const SCENARIO_TOML: &str = include_str!("../../../../examples/scenarios/car_tunnel.toml");
/// The filter configuration (examples/configs/ins_car_tunnel.toml).
pub const INS_CONFIG_TOML: &str = include_str!("../../../../examples/configs/ins_car_tunnel.toml");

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

/// The demo's files in its folder.
#[derive(Debug, Clone)]
pub struct Files {
    /// The folder.
    pub dir: PathBuf,
    /// The scenario, [`SCENARIO_TOML`].
    pub scenario: PathBuf,
    /// The filter configuration, [`INS_CONFIG_TOML`].
    pub ins_config: PathBuf,
    /// The simulator's output folder (imu.csv, gnss.csv, truth.csv).
    pub sim: PathBuf,
}

impl Files {
    /// The files in `dir`.
    pub fn new(dir: &Path) -> Self {
        Self {
            dir: dir.to_path_buf(),
            scenario: dir.join("car_tunnel.toml"),
            ins_config: dir.join("ins_car_tunnel.toml"),
            sim: dir.join("sim"),
        }
    }

    /// A folder of its own under the system's temporary folder.
    pub fn temporary_dir() -> PathBuf {
        std::env::temp_dir().join(format!("sextant-demo-{}", std::process::id()))
    }

    /// Writes the scenario and the filter configuration.
    pub fn write_inputs(&self) -> anyhow::Result<()> {
        std::fs::write(&self.scenario, SCENARIO_TOML)?;
        std::fs::write(&self.ins_config, INS_CONFIG_TOML)?;
        Ok(())
    }

    /// The GNSS/INS run over the simulated drive: smoothed (smoothed.csv, smoothed.kml), the
    /// filter's solution in filter.csv, scored against the simulator's truth.
    pub fn job(&self) -> Job {
        Job {
            heading: None,
            smooth: true,
            filter_output: Some(self.dir.join("filter.csv")),
            kml: Some(self.dir.join("smoothed.kml")),
            truth: Some(Truth::Csv(self.sim.join("truth.csv"))),
            ..Job::new(
                Source::Files {
                    imu: self.sim.join("imu.csv"),
                    gnss: Some(self.sim.join("gnss.csv")),
                },
                self.dir.join("smoothed.csv"),
            )
        }
    }
}

/// The three solutions of the drive, scored.
#[derive(Debug)]
pub struct Outcome {
    /// The GNSS/INS run.
    pub report: Report,
    /// GNSS alone (its fixes).
    pub gnss: ErrorTable,
    /// The longest gap between two GNSS fixes (the tunnel), s.
    pub gnss_gap_s: f64,
    /// The GNSS/INS filter.
    pub filter: ErrorTable,
    /// The filter plus the RTS smoother.
    pub smoother: ErrorTable,
}

impl Outcome {
    /// The stated bounds the result breaks, each as a sentence (none when all hold).
    ///
    /// Away from the tunnel the position error is the GNSS's own slowly varying (atmosphere,
    /// orbit, clock) error, which a loosely coupled filter follows, so the filter is held to
    /// GNSS's level there; through the tunnel the industrial IMU must coast to within 10 m and
    /// the smoother must do better than the filter.
    pub fn problems(&self) -> Vec<String> {
        let (gnss, filter, smoother) = (&self.gnss, &self.filter, &self.smoother);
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
        problems
    }
}

/// Navigates the drive simulated into `files.sim` and scores the solutions.
pub fn navigate(files: &Files) -> anyhow::Result<Outcome> {
    let cfg = config::load(Some(&files.ins_config))?;
    let report = crate::ins::run(&files.job(), &cfg).context("navigating the demo scenario")?;
    let (gnss, gnss_gap_s) = gnss_only(&files.sim.join("gnss.csv"), &files.sim.join("truth.csv"))?;
    let table = |name: &str| {
        report
            .table(name)
            .cloned()
            .with_context(|| format!("no {name} error table"))
    };
    let (filter, smoother) = (table("filter")?, table("smoother")?);
    Ok(Outcome {
        report,
        gnss,
        gnss_gap_s,
        filter,
        smoother,
    })
}
