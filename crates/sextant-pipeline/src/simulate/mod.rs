//! Simulation runs: a scenario (TOML, docs/simulate.md) or a motion definition resolved into a
//! [`Plan`], then exact truth and sensor outputs written as CSV files, deterministically from
//! the seed, one run or Monte Carlo runs in parallel.
//!
//! A run writes `imu.csv` (sensor CSV schema: `t_s, gyr_*_rad_s, acc_*_m_s2, temp_c`, or Δθ/Δv
//! increments), `truth.csv` (the navigation schema's first ten columns at the IMU rate),
//! `gnss.csv`, and, when the scenario asks for them, `mag.csv`, `dual_antenna.csv`,
//! `aiding.csv` and `gnss_raw.csv`. The scenario's TOML is parsed here with unknown keys
//! rejected and every value error naming the file, line and key; the core library takes SI
//! values.

mod gnss_raw;
mod gnss_rinex;
mod output;
mod raw_spoof;
mod run;
mod scenario;
mod sensors;
#[cfg(test)]
mod tests;
mod trajectory;

pub use gnss_raw::RawPlan;
pub use run::{run, run_one, Summary};

use anyhow::{anyhow, bail, Context};
use scenario::{Located, Scenario};
use sextant::sim::aiding::AidingConfig;
use sextant::sim::dual_antenna::DualAntennaConfig;
use sextant::sim::gnss_pvt::GnssConfig;
use sextant::sim::imu_model::ImuErrorModel;
use sextant::sim::magnetometer::MagConfig;
use sextant::sim::trajectory::MotionProfile;
use sextant_io::whole_file;
use std::path::{Path, PathBuf};

/// IMU output rate when neither the caller nor the scenario gives one, Hz.
pub const DEFAULT_IMU_RATE_HZ: f64 = 200.0;
/// GNSS fix rate when neither the caller nor the scenario gives one, Hz.
pub const DEFAULT_GNSS_RATE_HZ: f64 = 10.0;
/// IMU grade preset when neither the caller nor the scenario names one.
pub const DEFAULT_IMU_GRADE: &str = "industrial";
/// Runs of a simulation when the caller asks for no other number.
pub const DEFAULT_RUNS: usize = 1;
/// Random seed when neither the caller nor the scenario gives one.
pub const DEFAULT_SEED: u64 = 1;

/// What to simulate: a scenario file and the values that override its keys.
#[derive(Debug, Clone, Default)]
pub struct Config {
    /// Scenario file (TOML); without one, the motion definition alone with default sensors.
    pub scenario: Option<PathBuf>,
    /// gnss-ins-sim motion definition, instead of the scenario's trajectory.
    pub motion_def: Option<PathBuf>,
    /// IMU grade preset (primer Table 3.2): consumer, industrial, tactical, navigation, ideal.
    pub imu_grade: Option<String>,
    /// IMU output rate, Hz (replaces `[imu] rate_hz`).
    pub imu_rate_hz: Option<f64>,
    /// GNSS fix rate, Hz (replaces `[gnss] rate_hz`).
    pub gnss_rate_hz: Option<f64>,
    /// Random seed (replaces the scenario's `seed`).
    pub seed: Option<u64>,
    /// Largest estimated output of a set of runs, GB (default [`DEFAULT_MAX_OUTPUT_GB`]).
    pub max_output_gb: Option<f64>,
}

/// Largest estimated output of a set of runs unless the caller allows more, GB.
pub const DEFAULT_MAX_OUTPUT_GB: f64 = 4.0;

/// Bytes of one CSV value as written (sign, digits, point, separator): the simulator's files
/// of examples/scenarios/car_tunnel.toml hold 11.5 (truth.csv), 13.9 (gnss.csv) and 17.8
/// (imu.csv) bytes per value.
const BYTES_PER_VALUE: f64 = 16.0;

/// Everything a run needs, resolved to SI.
pub struct Plan {
    /// The vehicle's motion.
    pub profile: Box<dyn MotionProfile + Sync>,
    /// IMU output rate, Hz; truth is written at the same rate.
    pub imu_rate_hz: f64,
    /// Write Δθ/Δv increments instead of rates.
    pub increments: bool,
    /// The IMU error model.
    pub imu: ImuErrorModel,
    /// IMU position from the vehicle's reference point, body frame, m.
    pub lever_arm_b: nalgebra::Vector3<f64>,
    /// The GNSS PVT receiver, if any.
    pub gnss: Option<GnssConfig>,
    /// The magnetometer and its rate, Hz.
    pub mag: Option<(MagConfig, f64)>,
    /// The dual-antenna heading receiver.
    pub dual: Option<DualAntennaConfig>,
    /// The aiding sensors and their rate, Hz.
    pub aiding: Option<(AidingConfig, f64)>,
    /// Raw GNSS measurements from a broadcast ephemeris.
    pub gnss_raw: Option<RawPlan>,
    /// Seed of run 0 (run k uses seed + k).
    pub seed: u64,
    /// Largest estimated output of a set of runs ([`Plan::estimated_output_bytes`] × runs),
    /// bytes: [`run`] refuses more before writing anything.
    pub max_output_bytes: f64,
    /// The files the plan was read from (scenario, motion definition, recorded trajectory,
    /// navigation file): [`run`] refuses to write over any of them.
    pub inputs: Vec<PathBuf>,
}

impl Plan {
    /// Reads the scenario of `config` (if any) and resolves it, with the overrides of `config`
    /// and the defaults, into a plan. Errors name the file, line and key.
    pub fn load(config: &Config) -> anyhow::Result<Plan> {
        let (scenario, text, path) = match &config.scenario {
            Some(p) => {
                let text = whole_file::read_text(p, whole_file::MAX_CONFIG_BYTES, "scenario")
                    .with_context(|| format!("reading {}", p.display()))?;
                let s: Scenario =
                    toml::from_str(&text).map_err(|e| anyhow!("{}: {e}", p.display()))?;
                (s, text, p.clone())
            }
            None => (
                Scenario::default(),
                String::new(),
                PathBuf::from("<command line>"),
            ),
        };
        let at = Located {
            path: &path,
            text: &text,
            section: None,
        };
        let scenario_dir = path.parent().unwrap_or(Path::new("."));
        let at_imu = at.in_section("imu");
        let traj = scenario.trajectory.unwrap_or_default();
        let imu_t = scenario.imu.unwrap_or_default();
        let imu_rate_hz = at_imu.in_range(
            "rate_hz",
            config
                .imu_rate_hz
                .or(imu_t.rate_hz)
                .unwrap_or(DEFAULT_IMU_RATE_HZ),
            crate::validate::RATE_HZ,
        )?;
        if let Some(l) = &imu_t.lever_arm_m {
            for (i, v) in l.iter().enumerate() {
                at_imu.in_range(
                    &format!("lever_arm_m[{i}]"),
                    *v,
                    crate::validate::LEVER_ARM_M,
                )?;
            }
        }
        let md_path = match (&config.motion_def, &traj.motion_def) {
            (Some(p), _) => Some(p.clone()),
            (None, Some(p)) => Some(scenario_dir.join(p)),
            (None, None) => None,
        };
        let recorded = traj.recorded.as_ref().map(|p| scenario_dir.join(p));
        let raw_nav = scenario.gnss_raw.as_ref().and_then(|t| t.nav.as_ref());
        let inputs = [config.scenario.clone(), md_path.clone(), recorded.clone()]
            .into_iter()
            .flatten()
            .chain(raw_nav.map(|p| scenario_dir.join(p)))
            .collect();
        let profile: Box<dyn MotionProfile + Sync> = match (md_path, &scenario.segment) {
            (Some(md), _) => Box::new(trajectory::motion_def_profile(
                &md,
                &traj,
                imu_rate_hz,
                &at.in_section("trajectory"),
            )?),
            (None, _) if recorded.is_some() => Box::new(trajectory::recorded_profile(
                recorded.as_deref().unwrap_or(Path::new("")),
            )?),
            (None, Some(segs)) => Box::new(trajectory::segment_profile(
                &traj,
                &scenario.limits.unwrap_or_default(),
                segs,
                &at,
            )?),
            (None, None) => bail!(
                "no trajectory: give --motion-def FILE, [trajectory] motion_def = \"FILE\", or [[segment]] tables"
            ),
        };
        let grade = config
            .imu_grade
            .clone()
            .or(imu_t.grade.clone())
            .unwrap_or_else(|| DEFAULT_IMU_GRADE.into());
        let imu = sensors::imu_model(&grade, &imu_t, &at_imu)?;
        let increments = match imu_t.output.as_deref() {
            None | Some("rates") => false,
            Some("increments") => true,
            Some(o) => {
                return Err(at_imu.bad(
                    "output",
                    format!("`{o}`: expected \"rates\" or \"increments\""),
                ))
            }
        };
        let gnss_t = scenario.gnss.unwrap_or_default();
        let gnss = if gnss_t.enabled.unwrap_or(true) {
            Some(sensors::gnss_config(
                &gnss_t,
                &at.in_section("gnss"),
                config.gnss_rate_hz,
            )?)
        } else {
            None
        };
        let mag = scenario
            .magnetometer
            .as_ref()
            .map(|m| sensors::mag_config(m, &at.in_section("magnetometer")))
            .transpose()?;
        let dual = scenario
            .dual_antenna
            .as_ref()
            .map(|d| sensors::dual_config(d, &at.in_section("dual_antenna")))
            .transpose()?;
        let aiding = scenario
            .aiding
            .as_ref()
            .map(|a| sensors::aiding_config(a, &at.in_section("aiding")))
            .transpose()?;
        let gnss_raw = match &scenario.gnss_raw {
            Some(t) if t.enabled.unwrap_or(true) => Some(gnss_raw::gnss_raw_plan(
                t,
                scenario_dir,
                &at.in_section("gnss_raw"),
            )?),
            _ => None,
        };
        Ok(Plan {
            gnss_raw,
            profile,
            mag,
            dual,
            aiding,
            imu_rate_hz,
            increments,
            imu,
            lever_arm_b: imu_t
                .lever_arm_m
                .map(nalgebra::Vector3::from)
                .unwrap_or_default(),
            gnss,
            seed: config.seed.or(scenario.seed).unwrap_or(DEFAULT_SEED),
            max_output_bytes: {
                let gb = config.max_output_gb.unwrap_or(DEFAULT_MAX_OUTPUT_GB);
                crate::validate::Range::positive_gb().check("--max-output-gb", gb)?;
                gb * 1e9
            },
            inputs,
        })
    }

    /// The size of one run's CSV files, estimated from the rows and columns each file gets
    /// (16 bytes per value, as the simulator writes them), bytes.
    pub fn estimated_output_bytes(&self) -> f64 {
        let duration_s = self.profile.duration_s();
        let rows = |rate_hz: f64| (duration_s * rate_hz).max(0.0) + 1.0;
        // truth.csv: 10 columns; imu.csv: time, 6 axes, temperature (or 7 increments).
        let mut values = rows(self.imu_rate_hz) * 18.0;
        if let Some(g) = &self.gnss {
            values += rows(g.rate_hz) * output::GNSS_COLUMNS.len() as f64;
        }
        if let Some((_, r)) = &self.mag {
            values += rows(*r) * 5.0;
        }
        if let Some(d) = &self.dual {
            values += rows(d.rate_hz) * 6.0;
        }
        if let Some((_, r)) = &self.aiding {
            values += rows(*r) * 7.0;
        }
        values * BYTES_PER_VALUE
    }

    /// IMU samples one run writes after its first (the unit of [`run`]'s progress).
    pub fn steps(&self) -> u64 {
        (self.profile.duration_s() * self.imu_rate_hz) as u64
    }
}
