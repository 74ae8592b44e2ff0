//! `sextant ins`: the loosely coupled GNSS/INS over recorded data, with an optional
//! Rauch–Tung–Striebel smoother pass (`--smooth`), run by [`sextant_pipeline::ins`].
//!
//! The arguments become a [`Job`], the `--config` file a [`sextant_pipeline::ins::Config`]; the command
//! prints the run's summary and the `--truth` error table ([`output`]).

pub mod output;

use std::path::PathBuf;

use anyhow::{bail, Context};

use super::plot::draw_figure;
use sextant_pipeline::ins::raw::{Coupling, Observations, RawGnssInput};
use sextant_pipeline::ins::{Datasheet, IntegrityPolicy, Job, Overrides, Source, Truth, Window};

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
    /// Aiding CSV (`t_s, odometer_m_s, airspeed_m_s, dvl_{x,y,z}_m_s, baro_alt_m`, NaN where
    /// absent), e.g. `sextant simulate`'s aiding.csv; noise, lever arms and the DVL mounting
    /// are the `[aiding]` keys of --config (docs/gnss_ins.md, "Aiding sensors").
    #[arg(long, value_name = "AIDING.csv")]
    pub aiding: Option<PathBuf>,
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
    /// Also write the filter's events (alignment, forced updates, corrections beyond 3 σ,
    /// outage ends) as CSV.
    #[arg(long)]
    pub events: Option<PathBuf>,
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
    /// Print the summary (counts, alignment, run time) on standard error: the default, kept
    /// for scripts that pass it.
    #[arg(long, conflicts_with = "quiet")]
    pub verbose: bool,
    /// Print no summary on standard error (errors and warnings still are).
    #[arg(long)]
    pub quiet: bool,
    /// Accept a run whose solution covers less than half of the output rows (or none): warn
    /// instead of failing.
    #[arg(long)]
    pub allow_partial: bool,
    #[command(flatten)]
    pub bad_rows: crate::cmd::bad_rows::BadRowsArg,
    /// Print the run's summary (counts, alignment, mounting with 1-σ, error tables) as JSON
    /// on standard output.
    #[arg(long)]
    pub json: bool,
    /// Draw the track, the position and yaw errors against --truth (else the filter's 1-σ),
    /// the alignment time and the GNSS outages to this .png or .svg file.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Vehicle profile: car, pedestrian, uav, boat or static (docs/gnss_ins.md, "Vehicle
    /// profiles"); `--config` keys override it. Every profile finds the IMU mounting itself
    /// unless `imu_mounting_rpy_deg` is configured.
    #[arg(long)]
    pub profile: Option<String>,
    /// IMU grade of primer Table 3.2 (consumer, industrial, tactical, navigation) for the
    /// noise figures not given otherwise.
    #[arg(long)]
    pub imu_grade: Option<String>,
    /// Gyro noise density or ARW from the datasheet, in any unit `sextant noise` accepts
    /// (0.0038deg/s/rtHz, 0.23deg/rthr).
    #[arg(long, value_name = "DENSITY")]
    pub gyro_noise: Option<String>,
    /// Accelerometer noise density or VRW from the datasheet (70ug/rtHz, 0.04m/s/rthr).
    #[arg(long, value_name = "DENSITY")]
    pub accel_noise: Option<String>,
    /// Gyro bias instability (e.g. 10deg/h).
    #[arg(long, value_name = "RATE")]
    pub gyro_bias_instability: Option<String>,
    /// Accelerometer bias instability (e.g. 0.05mg).
    #[arg(long, value_name = "ACCEL")]
    pub accel_bias_instability: Option<String>,
    /// Gyro turn-on bias, 1-σ (e.g. 0.5deg/s).
    #[arg(long, value_name = "RATE")]
    pub gyro_turn_on_bias: Option<String>,
    /// Accelerometer turn-on bias, 1-σ (e.g. 20mg).
    #[arg(long, value_name = "ACCEL")]
    pub accel_turn_on_bias: Option<String>,
    /// GNSS antenna lever arm from the IMU, vehicle frame x forward, y right, z down, m:
    /// `X,Y,Z` (e.g. `--lever-arm-m=0,-0.05,0`).
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_lever_arm, allow_hyphen_values = true)]
    pub lever_arm_m: Option<[f64; 3]>,
    /// Align the heading by gyrocompassing: the Earth rate seen at rest (navigation and
    /// tactical grades; refused when the predicted heading σ exceeds
    /// `gyrocompass_max_sigma_deg`). Static time `align_static_time_s`, else 300 s.
    #[arg(long)]
    pub gyrocompass: bool,
    /// While spoofing is suspected (CUSUM of the GNSS innovations): `flag` the rows only, or
    /// `exclude` GNSS from the filter until the suspicion clears (in tight coupling, a
    /// constellation inconsistent with the others: its satellites) [default: flag].
    #[arg(long, value_name = "flag|exclude")]
    pub spoofing_policy: Option<IntegrityPolicy>,
    /// While jamming is suspected (C/N0 of every satellite dropping at once; raw GNSS only):
    /// `flag` the rows only, or `exclude` GNSS from the filter until the suspicion clears
    /// [default: flag].
    #[arg(long, value_name = "flag|exclude")]
    pub jamming_policy: Option<IntegrityPolicy>,
    /// Also write the run's self-contained HTML report (track, states with ±3σ, errors,
    /// NIS against the gate, biases, mounting, events) here.
    #[arg(long, value_name = "REPORT.html")]
    pub html: Option<PathBuf>,
    /// Estimate the IMU–GNSS time offset from the record's turns before the run and apply it
    /// to the GNSS time tags (the `estimate_time_offset` key; docs/gnss_ins.md).
    #[arg(long)]
    pub estimate_time_offset: bool,
    /// How GNSS aids the filter: `loose` (position and velocity fixes; from raw observations,
    /// single-point fixes) or `tight` (each satellite's pseudorange and Doppler; needs --obs
    /// or --gnss-raw). Default loose.
    #[arg(long, value_name = "loose|tight", value_parser = parse_coupling)]
    pub coupling: Option<Coupling>,
    /// Raw GNSS: a RINEX observation file (with --nav; epoch times as GPST seconds since
    /// 1970, the IMU's time base must be the same).
    #[arg(long, value_name = "OBS", requires = "nav", conflicts_with_all = ["gnss", "gnss_raw"])]
    pub obs: Option<PathBuf>,
    /// Raw GNSS: `sextant simulate`'s gnss_raw.csv (with --nav, the scenario's navigation
    /// file) or a u-blox UBX log (RXM-RAWX; without --nav, the ephemerides of its RXM-SFRBX).
    #[arg(long, value_name = "gnss_raw.csv|log.ubx", conflicts_with = "gnss")]
    pub gnss_raw: Option<PathBuf>,
    /// RINEX navigation file(s) of --obs or --gnss-raw (repeatable).
    #[arg(long, value_name = "NAV")]
    pub nav: Vec<PathBuf>,
}

fn parse_coupling(s: &str) -> Result<Coupling, String> {
    s.parse()
}

fn parse_lever_arm(s: &str) -> Result<[f64; 3], String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect::<Option<_>>()
        .ok_or_else(|| format!("`{s}`: expected X,Y,Z in metres"))?;
    <[f64; 3]>::try_from(v).map_err(|_| format!("`{s}`: expected three values X,Y,Z"))
}

impl Args {
    /// What the command line sets around the configuration file.
    fn overrides(&self) -> Overrides {
        Overrides {
            profile: self.profile.clone(),
            imu_grade: self.imu_grade.clone(),
            datasheet: Datasheet {
                gyro_noise: self.gyro_noise.clone(),
                accel_noise: self.accel_noise.clone(),
                gyro_bias_instability: self.gyro_bias_instability.clone(),
                accel_bias_instability: self.accel_bias_instability.clone(),
                gyro_turn_on_bias: self.gyro_turn_on_bias.clone(),
                accel_turn_on_bias: self.accel_turn_on_bias.clone(),
            },
            lever_arm_b_m: self.lever_arm_m,
            gyrocompass: self.gyrocompass,
            spoofing_policy: self.spoofing_policy,
            jamming_policy: self.jamming_policy,
        }
    }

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
        let coupling = self.coupling.unwrap_or_default();
        let raw = match (&self.obs, &self.gnss_raw) {
            (Some(obs), _) => Some(Observations::Rinex(obs.clone())),
            (None, Some(raw)) => Some(Observations::raw(raw.clone())),
            (None, None) if coupling == Coupling::Tight => bail!(
                "--coupling tight needs raw observations: --obs OBS --nav NAV, --gnss-raw log.ubx or --gnss-raw gnss_raw.csv --nav NAV"
            ),
            (None, None) => None,
        }
        .map(|o| RawGnssInput::new(o, self.nav.clone(), coupling));
        Ok(Job {
            raw,
            source,
            heading: self.heading.clone(),
            aiding: self.aiding.clone(),
            output: self.output.clone(),
            smooth: self.smooth,
            filter_output: self.filter_output.clone(),
            rate_hz: self.rate_hz,
            kml: self.kml.clone(),
            truth,
            drop_gnss: self.drop_gnss.clone(),
            no_mag: self.no_mag,
            allow_partial: self.allow_partial,
            events: self.events.clone(),
            bad_rows: self.bad_rows.policy(),
        })
    }
}

/// Runs `sextant ins`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let mut cfg =
        sextant_pipeline::ins::config::load_with(args.config.as_deref(), &args.overrides())
            .context("--config")?;
    cfg.settings.estimate_time_offset |= args.estimate_time_offset;
    let job = args.job()?;
    let report = sextant_pipeline::ins::run(&job, &cfg)?;
    if let Some(path) = &args.html {
        let files = sextant_pipeline::report::ins::InsFiles::of_job(&job);
        sextant_pipeline::report::ins::document(&files, Some(&report))?.write(path)?;
    }
    if let Some(path) = &args.plot {
        draw_figure(path, &sextant_pipeline::ins::plot::figure(&job, &report)?)?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&output::json(&report))?);
    } else {
        if !args.quiet {
            eprint!(
                "{}",
                output::summary(&report, cfg.settings.estimate_time_offset)
            );
        }
        if !report.tables.is_empty() {
            println!("{}", output::markdown(&report.tables));
        }
    }
    match report.coverage_problem() {
        Some(problem) if args.allow_partial => eprintln!("warning: {problem}"),
        Some(problem) => {
            bail!("{problem}; no output written (--allow-partial accepts a partial solution)")
        }
        None => {}
    }
    Ok(())
}
