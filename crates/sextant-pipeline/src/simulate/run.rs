//! The run loop: truth stepped at the IMU rate, every sensor sampled on its own period, rows
//! streamed to the CSV files; Monte Carlo runs in parallel, run k with seed + k.

use super::gnss_raw::RawOutput;
use super::output::{gnss_row, truth_row, Extras, GNSS_COLUMNS, INCREMENT_COLUMNS, OUTPUT_FILES};
use super::Plan;
use crate::atomic::Outputs;
use crate::progress::Progress;
use anyhow::{bail, Context};
use rayon::prelude::*;
use sextant::sim::gnss_pvt::{EphemerisSky, GnssReceiver};
use sextant::sim::imu_model::ImuSimulator;
use sextant::sim::truth::{TruthConfig, TruthGenerator, TruthState};
use sextant_io::sensor_csv::{AccelUnit, GyroUnit, SensorLayout, SensorSample};
use std::path::Path;

/// What a set of runs simulated.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Length of the trajectory, s.
    pub duration_s: f64,
    /// Runs written.
    pub runs: usize,
    /// IMU output rate, Hz.
    pub imu_rate_hz: f64,
    /// GNSS fix rate, Hz, when the plan has a GNSS receiver.
    pub gnss_rate_hz: Option<f64>,
}

/// Runs `runs` simulations of `plan` into `dir` (one run: `dir` itself; more: `dir/run_000`,
/// `dir/run_001`, … in parallel, run k with seed `plan.seed + k`). `truth.csv` has the
/// first ten columns of the navigation output schema ([`crate::ins::output::COLUMNS`]), so that
/// `sextant ins --truth` reads it. Progress counts IMU samples over all runs.
pub fn run(
    plan: &Plan,
    runs: usize,
    dir: &Path,
    progress: &dyn Progress,
) -> anyhow::Result<Summary> {
    if runs == 0 {
        bail!("runs = 0: expected at least 1 run");
    }
    let bytes = plan.estimated_output_bytes() * runs as f64;
    if bytes.is_nan() || bytes > plan.max_output_bytes {
        bail!(
            "the simulation would write about {:.1} GB ({:.0} s at {} Hz × {runs} run(s)), more than the {:.1} GB allowed: shorten the scenario, lower the rates, or raise --max-output-gb",
            bytes / 1e9,
            plan.profile.duration_s(),
            plan.imu_rate_hz,
            plan.max_output_bytes / 1e9
        );
    }
    refuse_overwriting_inputs(plan, runs, dir)?;
    progress.start("IMU samples", plan.steps() * runs as u64);
    if runs == 1 {
        run_one(plan, plan.seed, dir, progress)?;
    } else {
        (0..runs).into_par_iter().try_for_each(|k| {
            run_one(
                plan,
                plan.seed.wrapping_add(k as u64),
                &run_dir(dir, runs, k),
                progress,
            )
        })?;
    }
    progress.finish();
    Ok(Summary {
        duration_s: plan.profile.duration_s(),
        runs,
        imu_rate_hz: plan.imu_rate_hz,
        gnss_rate_hz: plan.gnss.as_ref().map(|g| g.rate_hz),
    })
}

/// The folder of run `k` of `runs` inside the output folder `dir`.
fn run_dir(dir: &Path, runs: usize, k: usize) -> std::path::PathBuf {
    if runs == 1 {
        dir.to_path_buf()
    } else {
        dir.join(format!("run_{k:03}"))
    }
}

/// Refuses, before anything is written, a set of runs into `dir` that would replace one of
/// the plan's inputs (`-o` the scenario's own folder with `recorded = "truth.csv"`, say):
/// every file name a run may write, in every run's folder, is checked.
fn refuse_overwriting_inputs(plan: &Plan, runs: usize, dir: &Path) -> anyhow::Result<()> {
    let inputs: Vec<&Path> = plan.inputs.iter().map(|p| p.as_path()).collect();
    let outputs: Vec<std::path::PathBuf> = (0..runs)
        .flat_map(|k| OUTPUT_FILES.map(|name| run_dir(dir, runs, k).join(name)))
        .collect();
    let outputs: Vec<&Path> = outputs.iter().map(|p| p.as_path()).collect();
    crate::atomic::refuse_overwriting(&inputs, &outputs)
}

/// IMU samples between two progress reports.
const PROGRESS_CHUNK: u64 = 1000;

/// Runs one simulation of `plan` with `seed` into `dir` (created if missing); `progress`
/// advances by the IMU samples written, without [`Progress::start`] or [`Progress::finish`].
pub fn run_one(plan: &Plan, seed: u64, dir: &Path, progress: &dyn Progress) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let config = TruthConfig {
        lever_arm_b: plan.lever_arm_b,
        ..TruthConfig::at_rate(plan.imu_rate_hz)
    };
    let mut truth = TruthGenerator::new(plan.profile.as_ref(), config)?;
    let mut imu = ImuSimulator::new(plan.imu, plan.imu_rate_hz, seed)?;
    // With [gnss_raw], the PVT receiver sees the same real satellites.
    let mut gnss = plan
        .gnss
        .clone()
        .map(|c| GnssReceiver::new(c, seed))
        .transpose()?
        .map(|g| match &plan.gnss_raw {
            Some(r) => g.with_sky(EphemerisSky {
                eph: r.eph.clone(),
                start: r.start,
                constellations: r.config.constellations.clone(),
            }),
            None => g,
        });
    let mut outs = Outputs::new();
    let mut truth_csv = outs.csv(dir.join("truth.csv"), &crate::ins::output::COLUMNS[..10])?;
    let mut imu_rates = if plan.increments {
        None
    } else {
        let layout = SensorLayout {
            gyr: Some(GyroUnit::RadPerS),
            acc: Some(AccelUnit::MPerS2),
            mag: None,
            extras: vec!["temp_c".into()],
        };
        Some(outs.sensor_csv(dir.join("imu.csv"), layout)?)
    };
    let mut imu_incr = if plan.increments {
        Some(outs.csv(dir.join("imu.csv"), &INCREMENT_COLUMNS)?)
    } else {
        None
    };
    let mut gnss_csv = match gnss {
        Some(_) => Some(outs.csv(dir.join("gnss.csv"), &GNSS_COLUMNS)?),
        None => None,
    };
    let gnss_period = gnss
        .as_ref()
        .map(|g| (plan.imu_rate_hz / g.config().rate_hz).round().max(1.0) as u64);
    let mut write_gnss =
        |k: u64, s: &TruthState, gnss: &mut Option<GnssReceiver>| -> anyhow::Result<()> {
            if let (Some(g), Some(w), Some(p)) = (gnss.as_mut(), gnss_csv.as_mut(), gnss_period) {
                if k % p == 0 {
                    let f = g.fix(s.t_s, &s.lla, &s.v_ned);
                    w.write_row(&gnss_row(&f))?;
                }
            }
            Ok(())
        };
    let mut extras = Extras::new(plan, seed, dir, &mut outs)?;
    let mut raw = RawOutput::new(plan, seed, dir, &mut outs)?;
    if let Some(r) = raw.as_mut() {
        r.write(0, truth.current())?;
    }
    truth_csv.write_row(&truth_row(truth.current()))?;
    write_gnss(0, truth.current(), &mut gnss)?;
    extras.write(0, truth.current(), gnss.as_ref())?;
    let mut sample = SensorSample {
        extras: vec![0.0],
        ..Default::default()
    };
    let mut k = 0u64;
    while let Some(step) = truth.step()? {
        k += 1;
        let m = imu.measure(step.state.t_s, &step.delta_theta_b, &step.delta_v_b);
        if let Some(w) = imu_rates.as_mut() {
            sample.t_s = step.state.t_s;
            sample.gyr_rad_s = Some(m.gyro_rad_s);
            sample.acc_m_s2 = Some(m.accel_m_s2);
            sample.extras[0] = m.temperature_c;
            w.write_sample(&sample)?;
        }
        if let Some(w) = imu_incr.as_mut() {
            let (a, b) = (m.gyro_rad_s * step.dt_s, m.accel_m_s2 * step.dt_s);
            w.write_row(&[step.state.t_s, a.x, a.y, a.z, b.x, b.y, b.z])?;
        }
        truth_csv.write_row(&truth_row(&step.state))?;
        write_gnss(k, &step.state, &mut gnss)?;
        extras.write(k, &step.state, gnss.as_ref())?;
        if let Some(r) = raw.as_mut() {
            r.write(k, &step.state)?;
        }
        if k % PROGRESS_CHUNK == 0 {
            progress.advance(PROGRESS_CHUNK);
        }
    }
    progress.advance(k % PROGRESS_CHUNK);
    extras.flush()?;
    if let Some(mut r) = raw {
        r.csv.flush()?;
        if let Some(rinex) = r.rinex.as_mut() {
            rinex.flush()?;
        }
    }
    truth_csv.flush()?;
    if let Some(mut w) = imu_rates {
        w.flush()?;
    }
    if let Some(mut w) = imu_incr {
        w.flush()?;
    }
    if let Some(mut w) = gnss_csv {
        w.flush()?;
    }
    outs.commit()
}
