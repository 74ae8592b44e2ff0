//! A GNSS/INS run: what it is asked to do ([`Job`]), the runner ([`run`]) and what it did
//! ([`Report`]).
//!
//! The run is the forward pass (`forward`) and, when smoothing, the smoother's backward and
//! output passes (`smoother`); the filter parameters are the configuration's, adjusted by the
//! job (a KF-GINS input's IMU noise and lever arm, the magnetometer switched off, smoothing).

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context};
use nalgebra::Vector3;
use sextant::attitude::Euler321;
use sextant::earth::Lla;
use sextant::fusion::ins::{
    GnssMeasurement, InsParams, MagnetometerUse, MeasurementOutcome, NominalState, PartOutcome,
    StateLayout, Verdict,
};
use sextant_io::nav_input::{GnssRecord, KfGinsConfig};
use sextant_io::sensor_csv::BadRowPolicy;

use super::config::{Config, InitialState, Settings};
use super::errors::ErrorTable;
use super::output::PartFlags;
use super::sources::{self, ImpliedSigmas, Source, Truth};

/// A GNSS window to drop, `START:END` in the input's time scale, s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// First dropped time, s.
    pub start_s: f64,
    /// Last dropped time, s.
    pub end_s: f64,
}

impl Window {
    /// Whether `t_s` is inside the window (both ends included).
    pub fn contains(&self, t_s: f64) -> bool {
        t_s >= self.start_s && t_s <= self.end_s
    }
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

/// What a run reads, computes and writes.
#[derive(Debug, Clone)]
pub struct Job {
    /// The IMU and GNSS input.
    pub source: Source,
    /// Dual-antenna heading CSV (`t_s, heading_deg, sigma_heading_deg`, optional `valid`,
    /// `pitch_deg`, `sigma_pitch_deg`).
    pub heading: Option<PathBuf>,
    /// Aiding CSV (`t_s, odometer_m_s, airspeed_m_s, dvl_{x,y,z}_m_s, baro_alt_m`): adds the
    /// aiding states to the filter.
    pub aiding: Option<PathBuf>,
    /// The navigation CSV: the smoothed solution when smoothing, else the filter's.
    pub output: PathBuf,
    /// Post-process with the RTS smoother.
    pub smooth: bool,
    /// Also write the forward filter's solution here (when smoothing).
    pub filter_output: Option<PathBuf>,
    /// Output rate, Hz (`None`: every IMU sample).
    pub rate_hz: Option<f64>,
    /// Also write the track as KML 2.2 (at most 10 points per second).
    pub kml: Option<PathBuf>,
    /// Reference trajectory: the report then holds the error tables.
    pub truth: Option<Truth>,
    /// GNSS fixes valid inside these windows are dropped.
    pub drop_gnss: Vec<Window>,
    /// Ignore the magnetometer.
    pub no_mag: bool,
    /// Also write the run's events ([`Report::events`]) here, as CSV
    /// (`t_s,event,value,sigmas`).
    pub events: Option<PathBuf>,
    /// Commit the outputs of a run whose solution falls short
    /// ([`Report::coverage_problem`]); without it they are not written.
    pub allow_partial: bool,
    /// Raw GNSS observations with their ephemerides (instead of GNSS fixes), loosely or
    /// tightly coupled.
    pub raw: Option<super::raw::RawGnssInput>,
    /// What to do with a bad row of the IMU CSV: stop (the default) or skip and count it
    /// (the count and first lines go to the readers' warning channel).
    pub bad_rows: BadRowPolicy,
}

impl Job {
    /// A run of `source` writing the filter's solution to `output`, nothing else.
    pub fn new(source: Source, output: impl Into<PathBuf>) -> Self {
        Self {
            source,
            heading: None,
            aiding: None,
            output: output.into(),
            smooth: false,
            filter_output: None,
            rate_hz: None,
            kml: None,
            truth: None,
            drop_gnss: Vec::new(),
            no_mag: false,
            allow_partial: false,
            events: None,
            raw: None,
            bad_rows: BadRowPolicy::Stop,
        }
    }

    /// The files the job writes.
    pub fn outputs(&self) -> Vec<&Path> {
        let mut v = vec![self.output.as_path()];
        v.extend(self.filter_output.as_deref());
        v.extend(self.kml.as_deref());
        v.extend(self.events.as_deref());
        v
    }

    /// The files and folders the job reads (a KF-GINS configuration's data files once it is
    /// read, `kf_gins`).
    pub fn inputs<'a>(&'a self, kf_gins: Option<&'a KfGinsConfig>) -> Vec<&'a Path> {
        let mut v: Vec<&Path> = match &self.source {
            Source::Files { imu, gnss } => [Some(imu.as_path()), gnss.as_deref()]
                .into_iter()
                .flatten()
                .collect(),
            Source::GnssInsSim(dir) => vec![dir.as_path()],
            Source::KfGins { config, .. } => vec![config.as_path()],
        };
        if let Some(k) = kf_gins {
            v.extend([k.imu_path.as_path(), k.gnss_path.as_path()]);
        }
        v.extend(self.heading.as_deref());
        if let Some(r) = &self.raw {
            v.push(r.observations.path());
            v.extend(r.nav.iter().map(PathBuf::as_path));
        }
        v.extend(self.aiding.as_deref());
        match &self.truth {
            Some(Truth::Csv(p)) | Some(Truth::GnssInsSim(p)) => v.push(p.as_path()),
            None => {}
        }
        v
    }
}

/// What became of one kind of measurement.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct Counts {
    /// Read from the input.
    pub read: u64,
    /// Used by the filter (including down-weighted ones).
    pub used: u64,
    /// Used with an inflated noise (robust down-weighting).
    pub down_weighted: u64,
    /// Rejected by the filter's gate or checks.
    pub rejected: u64,
    /// Dropped by a [`Job::drop_gnss`] window.
    pub dropped: u64,
    /// Skipped for their quality (`use_float_fixes = false`).
    pub skipped: u64,
}

/// What became of one part (position or velocity) of the GNSS fixes handed to the filter:
/// `delivered = used + rejected + not_applied`, and `down_weighted ≤ used`.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct PartCounts {
    /// Parts handed to the filter (fixes neither dropped nor skipped that carry this part).
    pub delivered: u64,
    /// Used (including down-weighted ones).
    pub used: u64,
    /// Used with an inflated noise.
    pub down_weighted: u64,
    /// Rejected (χ² gate, invalid values, too old or ahead, numerical failure).
    pub rejected: u64,
    /// Neither used nor rejected: before alignment (they feed it), or not applicable.
    pub not_applied: u64,
}

impl PartCounts {
    /// Counts one part's verdict; the row's flags get the same.
    pub(super) fn count(&mut self, v: Verdict, flags: &mut PartFlags) {
        self.delivered += 1;
        if v.used() {
            self.used += 1;
            flags.used = true;
            if v == Verdict::DownWeighted {
                self.down_weighted += 1;
                flags.down_weighted = true;
            }
        } else if v.rejected() {
            self.rejected += 1;
            flags.rejected = true;
        } else {
            self.not_applied += 1;
        }
    }
}

/// Something the filter did that moves the solution more than its σ says, or restarts it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Event {
    /// Time, s, in the input's time scale.
    pub t_s: f64,
    /// What happened.
    pub kind: EventKind,
    /// Its size: the position correction, m, for a correction; the rejected fixes before a
    /// forced update; the outage length, s, for an outage end; the CUSUM statistic when
    /// spoofing becomes suspected; the jump, m, for a GNSS position jump; the mean C/N0 drop,
    /// dB, when jamming becomes suspected (NaN when every signal was lost); the step, s, of a
    /// time tag going backwards or jumping; the change of the clock bias, m, for a clock jump.
    pub value: f64,
    /// The correction in units of the σ before it (NaN when not a correction).
    pub sigmas: f64,
}

impl Event {
    /// An event that is not a correction (`sigmas` NaN).
    pub fn at(t_s: f64, kind: EventKind, value: f64) -> Self {
        Self {
            t_s,
            kind,
            value,
            sigmas: f64::NAN,
        }
    }
}

/// The kinds of [`Event`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    /// The filter aligned: its state was set from the alignment (a reset).
    Aligned,
    /// A GNSS position was forced in after too many consecutive rejections (a reset of the
    /// gate: `max_consecutive_rejections`).
    ForcedUpdate,
    /// A GNSS update moved the position by more than 3 σ of the filter's position before it
    /// (per axis, north, east or down).
    Correction,
    /// The first used GNSS fix after an outage (`gnss_outage` ended).
    OutageEnd,
    /// The spoofing detector's CUSUM of the GNSS innovations crossed its threshold.
    SpoofingSuspected,
    /// The spoofing detector's CUSUM came back to zero.
    SpoofingCleared,
    /// A GNSS fix jumped from the previous one beyond what their velocities explain.
    GnssPositionJump,
    /// The jamming monitor saw the C/N0 of every tracked signal drop at once (at the raw
    /// epoch's time of validity).
    GnssJammingSuspected,
    /// The receiver's own RF monitors (UBX MON-HW / MON-RF jamming state, or its CW jamming
    /// indicator) reported interference, which raised the jamming suspicion (value: the CW
    /// indicator, 0 … 255).
    GnssJammingReported,
    /// The jamming monitor's suspicion cleared.
    GnssJammingCleared,
    /// A raw GNSS epoch's time of validity was not after the previous one's (the epoch was
    /// left out).
    GnssTimeBackwards,
    /// A receiver time tag advanced differently from the run's time base.
    GnssTimeJump,
    /// The tightly coupled filter re-initialized its receiver clock bias (a jump beyond its
    /// prediction).
    GnssClockJump,
    /// The receiver clock drift stepped (value: the step, m/s), too little for a bias jump
    /// ([`sextant::fusion::ins::ClockDriftMonitor`]).
    GnssClockDriftJump,
    /// One constellation's range rates disagree with the others' in tightly coupled epochs
    /// ([`sextant::fusion::ins::ConstellationMonitor`]; value: the CUSUM statistic): that
    /// constellation is suspected of being spoofed.
    GnssConstellationInconsistent(
        #[serde(serialize_with = "constellation_name")] sextant::gnss::Constellation,
    ),
    /// The constellations agree again (the monitor's CUSUM came back to zero).
    GnssConstellationConsistent,
}

/// A constellation as its name.
fn constellation_name<S: serde::Serializer>(
    c: &sextant::gnss::Constellation,
    s: S,
) -> Result<S::Ok, S::Error> {
    s.serialize_str(c.name())
}

impl EventKind {
    /// The name written in the events CSV.
    pub fn name(self) -> &'static str {
        match self {
            Self::Aligned => "aligned",
            Self::ForcedUpdate => "forced_update",
            Self::Correction => "correction",
            Self::OutageEnd => "outage_end",
            Self::SpoofingSuspected => "spoofing_suspected",
            Self::SpoofingCleared => "spoofing_cleared",
            Self::GnssPositionJump => "gnss_position_jump",
            Self::GnssJammingSuspected => "gnss_jamming_suspected",
            Self::GnssJammingReported => "gnss_jamming_reported",
            Self::GnssJammingCleared => "gnss_jamming_cleared",
            Self::GnssTimeBackwards => "gnss_time_backwards",
            Self::GnssTimeJump => "gnss_time_jump",
            Self::GnssClockJump => "gnss_clock_jump",
            Self::GnssClockDriftJump => "gnss_clock_drift_jump",
            Self::GnssConstellationInconsistent(c) => {
                use sextant::gnss::Constellation as C;
                match c {
                    C::Gps => "gnss_constellation_inconsistent_gps",
                    C::Glonass => "gnss_constellation_inconsistent_glonass",
                    C::Galileo => "gnss_constellation_inconsistent_galileo",
                    C::Beidou => "gnss_constellation_inconsistent_beidou",
                    C::Qzss => "gnss_constellation_inconsistent_qzss",
                    C::Irnss => "gnss_constellation_inconsistent_irnss",
                    C::Sbas => "gnss_constellation_inconsistent_sbas",
                }
            }
            Self::GnssConstellationConsistent => "gnss_constellation_consistent",
        }
    }
}

/// What a run did.
#[derive(Debug, Default)]
pub struct Report {
    /// Data set name.
    pub name: String,
    /// IMU samples read.
    pub imu_samples: u64,
    /// The IMU CSV's rows skipped under [`Job::bad_rows`] (a count of 0 otherwise, and for
    /// inputs that are not a sensor CSV).
    pub imu_skipped_rows: sextant_io::sensor_csv::SkippedRows,
    /// What became of the GNSS fixes (`used`: any part used; `rejected`: no part used and
    /// one rejected).
    pub gnss: Counts,
    /// What became of the GNSS positions.
    pub gnss_position: PartCounts,
    /// What became of the GNSS velocities.
    pub gnss_velocity: PartCounts,
    /// Resets, forced updates, corrections beyond 3 σ, outage ends and the integrity events
    /// (spoofing suspected and cleared, GNSS position jumps, jamming suspected and cleared,
    /// time-tag and clock jumps, constellations inconsistent and consistent again), in time
    /// order.
    pub events: Vec<Event>,
    /// GNSS fixes not handed to the filter because spoofing was suspected, and tightly coupled
    /// epochs whose suspected constellation was left out
    /// ([`crate::ins::IntegrityPolicy::Exclude`]).
    pub spoofing_excluded: u64,
    /// GNSS fixes tested while the spoofing detector was armed (its innovations consistent
    /// enough for the CUSUM, [`sextant::fusion::ins::SpoofingMonitor::armed`]).
    pub spoofing_armed_fixes: u64,
    /// Raw GNSS epochs whose C/N0 went to the jamming monitor (0: jamming not monitored, the
    /// GNSS input has no C/N0).
    pub jamming_epochs: u64,
    /// Raw GNSS epochs not handed to the filter because jamming was suspected
    /// ([`crate::ins::IntegrityPolicy::Exclude`] as `jamming_policy`).
    pub jamming_excluded: u64,
    /// What became of the dual-antenna headings (`dropped`, `skipped` unused).
    pub heading: Counts,
    /// Time alignment completed, s, and how heading was found.
    pub aligned: Option<(f64, String)>,
    /// The IMU-to-vehicle mounting at the end of the forward pass (configured or found, with
    /// its 1-σ), once aligned.
    pub mounting: Option<sextant::fusion::ins::Mounting>,
    /// The IMU–GNSS time offset applied to the GNSS time tags, when
    /// [`Settings::estimate_time_offset`] asked for it and the record's turns gave one.
    pub time_offset: Option<sextant::fusion::ins::TimeOffset>,
    /// Wall-clock time of the whole run, s.
    pub run_time_s: f64,
    /// Error tables against [`Job::truth`]: `"filter"`, then `"smoother"` when smoothing.
    pub tables: Vec<(&'static str, ErrorTable)>,
    /// Output rows written by the forward pass, and how many of them have a solution.
    pub rows: RowCounts,
    /// The largest horizontal speed of a GNSS fix with velocity, m/s (`None`: no fix had one).
    pub gnss_max_speed_m_s: Option<f64>,
    /// The in-motion alignment's speed threshold in force (`align_min_speed_m_s`), m/s.
    pub align_min_speed_m_s: f64,
    /// Whether the outputs were written (committed): not for a run whose solution falls
    /// short unless the job allows a partial one.
    pub outputs_written: bool,
    /// Every GNSS fix the filter was handed, with its normalized innovations squared and
    /// their χ² gates (what the HTML report draws; one entry per fix, not per IMU sample).
    pub gnss_updates: Vec<GnssUpdate>,
    /// The scale-factor and lever-arm states with their 1-σ after every GNSS fix handed to
    /// the aligned filter (empty when neither block is estimated).
    pub calibration_states: Vec<super::estimates::CalibrationStates>,
    /// Every satellite's pseudorange and range-rate update of a tightly coupled run.
    pub satellite_updates: Vec<super::innovations::SatelliteUpdate>,
    /// Every dual-antenna heading update the aligned filter processed.
    pub heading_updates: Vec<super::innovations::ScalarUpdate>,
    /// Raw GNSS epochs (with [`Job::raw`]).
    pub raw: Option<super::raw::RawSummary>,
    /// What became of the aiding measurements, and the aiding states at the end.
    pub aiding: super::aiding::AidingReport,
}

/// What the filter made of one GNSS fix: the NIS of its position and velocity parts (NaN
/// when not computed) against the χ² gate of their degrees of freedom (`gate_probability`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GnssUpdate {
    /// Time of validity, s.
    pub t_valid_s: f64,
    /// Position NIS `yᵀ S⁻¹ y` with the nominal noise.
    pub position_nis: f64,
    /// χ² gate of the position NIS.
    pub position_gate: f64,
    /// Velocity NIS (NaN without a velocity part).
    pub velocity_nis: f64,
    /// χ² gate of the velocity NIS.
    pub velocity_gate: f64,
    /// Any part was used.
    pub used: bool,
    /// Any part was rejected.
    pub rejected: bool,
    /// The position part was used with an inflated noise.
    pub down_weighted: bool,
    /// Position innovation (measured − predicted antenna position), NED m, and the `√S_ii`
    /// of each component with the nominal noise (NaN when not computed).
    pub position_innovation_ned_m: [[f64; 3]; 2],
    /// Velocity innovation, NED m/s, and its `√S_ii` (NaN without a velocity part).
    pub velocity_innovation_ned_m_s: [[f64; 3]; 2],
}

impl GnssUpdate {
    /// The update record of `outcome`, against `gates`.
    pub fn new(outcome: &MeasurementOutcome, gates: &ChiSquareGates) -> Self {
        let (velocity_nis, velocity_gate) = outcome
            .second
            .map_or((f64::NAN, f64::NAN), |v| (v.nis, gates.of(v.dof)));
        let innovation = |p: &PartOutcome| [p.innovation, p.innovation_sigma];
        Self {
            t_valid_s: outcome.t_valid_s,
            position_nis: outcome.main.nis,
            position_gate: gates.of(outcome.main.dof),
            velocity_nis,
            velocity_gate,
            used: outcome.used(),
            rejected: outcome.rejected(),
            down_weighted: outcome.main.r_scale > 1.0,
            position_innovation_ned_m: innovation(&outcome.main),
            velocity_innovation_ned_m_s: outcome
                .second
                .as_ref()
                .map_or([[f64::NAN; 3]; 2], innovation),
        }
    }
}

/// The χ² gates of one probability for the degrees of freedom a GNSS fix has (1 to 6),
/// computed once per run: the quantile is an iterative inversion of the incomplete gamma
/// function, far too costly for every fix.
#[derive(Debug, Clone, Copy)]
pub struct ChiSquareGates {
    probability: f64,
    by_dof: [f64; 6],
}

impl ChiSquareGates {
    /// The gates of `probability`.
    pub fn new(probability: f64) -> Self {
        Self {
            probability,
            by_dof: core::array::from_fn(|k| Self::quantile(probability, k as u8 + 1)),
        }
    }

    /// The gate for `dof` degrees of freedom (NaN where the quantile is undefined).
    pub fn of(&self, dof: u8) -> f64 {
        match usize::from(dof)
            .checked_sub(1)
            .and_then(|k| self.by_dof.get(k))
        {
            Some(&g) => g,
            None => Self::quantile(self.probability, dof),
        }
    }

    fn quantile(probability: f64, dof: u8) -> f64 {
        sextant::stats::chi_square_quantile(probability, f64::from(dof)).unwrap_or(f64::NAN)
    }
}

/// Output rows of a run.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct RowCounts {
    /// Rows written.
    pub written: u64,
    /// Rows with a solution (aligned); the others hold NaN.
    pub with_solution: u64,
}

/// A run whose solution covers less than this share of its output rows is a failed run unless
/// the caller accepts a partial one.
pub const MIN_SOLUTION_SHARE: f64 = 0.5;

impl Report {
    /// The error table of the solution `name` (`"filter"` or `"smoother"`).
    pub fn table(&self, name: &str) -> Option<&ErrorTable> {
        self.tables.iter().find(|(n, _)| *n == name).map(|(_, t)| t)
    }

    /// Why the run's solution falls short: it never aligned (with the cause and the key or
    /// flag to change), or it covers less than [`MIN_SOLUTION_SHARE`] of the output rows.
    /// `None` for a run with a solution for most of its rows.
    pub fn coverage_problem(&self) -> Option<String> {
        let g = &self.gnss;
        if self.aligned.is_none() {
            let cause = if g.read == 0 {
                "no GNSS fix was read (is the GNSS input empty, or outside the IMU's time span?)"
                    .to_string()
            } else if g.read == g.dropped + g.skipped {
                format!(
                    "all {} GNSS fixes were dropped (--drop-gnss) or skipped for their quality \
                     (use_float_fixes)",
                    g.read
                )
            } else {
                match self.gnss_max_speed_m_s {
                    Some(v) if v < self.align_min_speed_m_s => format!(
                        "GNSS speed never exceeded align_min_speed_m_s = {} m/s (max {v:.1} m/s); \
                         use a --profile for the platform (pedestrian, car, …) or set \
                         align_min_speed_m_s in --config",
                        self.align_min_speed_m_s
                    ),
                    _ => format!(
                        "{} GNSS fixes, {} used, {} rejected; a static start needs \
                         align_static_time_s at rest, a moving one a course from GNSS \
                         (see docs/gnss_ins.md, \"your own log\")",
                        g.read, g.used, g.rejected
                    ),
                }
            };
            return Some(format!("{}: never aligned: {cause}", self.name));
        }
        let r = self.rows;
        if r.written > 0 && (r.with_solution as f64) < MIN_SOLUTION_SHARE * r.written as f64 {
            let (t, how) = self.aligned.as_ref().expect("aligned");
            return Some(format!(
                "{}: a solution for only {} of {} output rows ({:.0} %; aligned at t = {t:.3} s \
                 by {how}), below the {:.0} % a run must cover",
                self.name,
                r.with_solution,
                r.written,
                100.0 * r.with_solution as f64 / r.written as f64,
                100.0 * MIN_SOLUTION_SHARE
            ));
        }
        None
    }
}

/// Runs `job` with the configuration `cfg`. An output that is one of the inputs is refused
/// before any output is started; the outputs are written atomically
/// ([`crate::atomic`]) and only when the run succeeds: a run whose solution falls short
/// ([`Report::coverage_problem`]) replaces nothing unless [`Job::allow_partial`].
pub fn run(job: &Job, cfg: &Config) -> anyhow::Result<Report> {
    let start = Instant::now();
    crate::atomic::refuse_overwriting(&job.inputs(None), &job.outputs())?;
    let inputs = sources::open(
        &job.source,
        job.heading.as_deref(),
        job.aiding.as_deref(),
        job.bad_rows,
    )?;
    crate::atomic::refuse_overwriting(&job.inputs(inputs.kf_gins.as_ref()), &job.outputs())?;
    let mut params = cfg.params;
    if let Some(k) = &inputs.kf_gins {
        let use_initial_state = matches!(
            job.source,
            Source::KfGins {
                use_initial_state: true,
                ..
            }
        );
        apply_kf_gins(&mut params, k, use_initial_state);
    }
    if job.no_mag {
        params.magnetometer = MagnetometerUse::Off;
    }
    params.smoothing = job.smooth;
    params.aiding.estimate_states |= job.aiding.is_some();
    if let Some(init) = &cfg.initial_state {
        params.initial_state = Some(initial_state(init, &params)?);
    }
    if let Some(r) = job.rate_hz {
        if !(r.is_finite() && r > 0.0) {
            bail!("output rate {r} Hz: expected a finite positive rate");
        }
    }
    let time_offset = if cfg.settings.estimate_time_offset {
        super::time_offset::estimate(&job.source, job.bad_rows)?
    } else {
        None
    };
    let offset_s = time_offset.map_or(0.0, |t| t.offset_s);
    let (raw, notes) = open_raw(job, &inputs, &cfg.settings, &mut params)?;
    let layout = StateLayout::from_params(&params);
    if layout.n > 27 {
        bail!(
            "tight coupling adds 3 receiver-clock states; with scale factors, lever arm and \
             mounting all estimated that makes {} states, more than the 27 supported: turn one \
             of them off",
            layout.n
        );
    }
    let (mut report, mut outputs) = crate::with_state_dimension!(layout.n, N => {
        super::forward::run::<N>(job, &cfg.settings, params, inputs, offset_s, raw)?
    });
    report.time_offset = time_offset;
    if let Some(s) = report.raw.as_mut() {
        s.notes = notes;
    }
    report.run_time_s = start.elapsed().as_secs_f64();
    if let Some(path) = &job.events {
        write_events(&mut outputs, path, &report.events)?;
    }
    report.outputs_written = job.allow_partial || report.coverage_problem().is_none();
    if report.outputs_written {
        outputs.commit()?;
    }
    Ok(report)
}

/// Opens the job's raw GNSS (if any; refused beside GNSS fixes) and switches the receiver
/// clock states on for a tightly coupled run; the notes on its inputs.
fn open_raw(
    job: &Job,
    inputs: &sources::Inputs,
    settings: &Settings,
    params: &mut InsParams,
) -> anyhow::Result<(Option<super::raw::RawGnss>, Vec<String>)> {
    let Some(r) = &job.raw else {
        return Ok((None, Vec::new()));
    };
    if inputs.gnss.is_some() {
        bail!("give GNSS fixes or raw observations, not both");
    }
    let mut notes = Vec::new();
    let sigma = settings.range_rate_sigma_m_s;
    let raw = super::raw::RawGnss::open(r, sigma, &mut |n| notes.push(n))?;
    params.estimate_receiver_clock = r.coupling == super::raw::Coupling::Tight;
    Ok((Some(raw), notes))
}

/// Starts the events CSV `path` in `outputs`: one row per event, `value` and `sigmas` as
/// [`Event`] says (empty when NaN).
fn write_events(
    outputs: &mut crate::atomic::Outputs,
    path: &Path,
    events: &[Event],
) -> anyhow::Result<()> {
    use std::io::Write;
    let mut w = std::io::BufWriter::new(outputs.file(path)?);
    let num = |v: f64| {
        if v.is_finite() {
            format!("{v:.3}")
        } else {
            String::new()
        }
    };
    let io = |e: std::io::Error| anyhow::anyhow!("writing {}: {e}", path.display());
    writeln!(w, "t_s,event,value,sigmas").map_err(io)?;
    for e in events {
        writeln!(
            w,
            "{},{},{},{}",
            e.t_s,
            e.kind.name(),
            num(e.value),
            num(e.sigmas)
        )
        .map_err(io)?;
    }
    w.flush().map_err(io)
}

/// KF-GINS's IMU noise and lever arm (and, if asked, its initial state) as filter parameters.
fn apply_kf_gins(p: &mut InsParams, k: &KfGinsConfig, use_initial_state: bool) {
    let n = &k.imu_noise;
    let mean = |v: &Vector3<f64>| (v.x + v.y + v.z) / 3.0;
    let rad_to_deg = 180.0 / std::f64::consts::PI;
    p.gyro_arw_deg_per_sqrt_hr = mean(&n.arw_rad_per_sqrt_s) * rad_to_deg * 60.0;
    p.accel_vrw_m_s_per_sqrt_hr = mean(&n.vrw_m_s_per_sqrt_s) * 60.0;
    p.gyro_bias_instability_deg_per_hr = mean(&n.gyr_bias_std_rad_s) * rad_to_deg * 3600.0;
    p.accel_bias_instability_mg =
        mean(&n.acc_bias_std_m_s2) / sextant::sensors::units::G0_M_S2 * 1000.0;
    p.gyro_bias_corr_time_s = n.corr_time_s;
    p.accel_bias_corr_time_s = n.corr_time_s;
    p.gnss_lever_arm_b_m = k.antenna_lever_arm_b_m;
    if use_initial_state {
        let layout = StateLayout::from_params(p);
        let rpy = k.init_rpy_rad;
        if let Ok(e) = Euler321::new(rpy.z, rpy.y, rpy.x) {
            let mut s = NominalState::new(
                k.start_time_s,
                k.init_position,
                k.init_v_ned_m_s,
                e.to_quat(),
                layout,
            );
            s.gyro_bias_rad_s = k.init_gyr_bias_rad_s;
            s.accel_bias_m_s2 = k.init_acc_bias_m_s2;
            p.initial_state = Some(s);
            p.initial_pos_sigma_m = k.init_pos_std_ned_m.amax();
            p.initial_vel_sigma_m_s = k.init_vel_std_ned_m_s.amax();
            p.initial_tilt_sigma_deg = k.init_att_std_rad.x.max(k.init_att_std_rad.y).to_degrees();
            p.initial_yaw_sigma_deg = k.init_att_std_rad.z.to_degrees();
        }
    }
}

/// The filter's initial state for the configuration's `[initial_state]` (time unset: the filter
/// starts it at its first IMU sample).
pub fn initial_state(i: &InitialState, p: &InsParams) -> anyhow::Result<NominalState> {
    let lla = Lla::from_degrees(i.lat_deg, i.lon_deg, i.alt_m).context("[initial_state]")?;
    let e = Euler321::from_deg(i.rpy_deg[2], i.rpy_deg[1], i.rpy_deg[0])
        .context("[initial_state] rpy_deg")?;
    Ok(NominalState::new(
        f64::NAN,
        lla,
        Vector3::from(i.v_ned_m_s),
        e.to_quat(),
        StateLayout::from_params(p),
    ))
}

/// The filter's GNSS measurement for record `g` (valid at `g.t_s`), delivered at
/// `arrival_s` = `g.t_s` + the configured latency: the filter takes `t_s` as the receiver's
/// time tag and applies the fix at `t_s − gnss_latency_s`, its time of validity. Record σ
/// first, then the configuration's, then those the source implies.
pub fn gnss_measurement(
    g: &GnssRecord,
    arrival_s: f64,
    implied: &ImpliedSigmas,
    s: &Settings,
) -> GnssMeasurement {
    let ne = s.gnss_sigma_ne_m.unwrap_or(implied.ne_m);
    let d = s.gnss_sigma_d_m.unwrap_or(implied.d_m);
    let v = s.gnss_sigma_v_m_s.unwrap_or(implied.v_m_s);
    GnssMeasurement {
        t_s: arrival_s,
        lat_rad: g.lat_deg.to_radians(),
        lon_rad: g.lon_deg.to_radians(),
        alt_m: g.alt_m,
        sigma_ned_m: g.sigma_ned_m.unwrap_or(Vector3::new(ne, ne, d)),
        v_ned_m_s: if s.use_gnss_velocity {
            g.v_ned_m_s
        } else {
            None
        },
        sigma_v_ned_m_s: g.sigma_v_ned_m_s.unwrap_or(Vector3::repeat(v)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_parse_and_contain_their_ends() {
        let w: Window = "-5:12.5".parse().unwrap();
        assert_eq!(
            w,
            Window {
                start_s: -5.0,
                end_s: 12.5
            }
        );
        assert!(w.contains(-5.0) && w.contains(12.5) && !w.contains(12.6));
        assert!("3".parse::<Window>().unwrap_err().contains("START:END"));
        assert!("4:3"
            .parse::<Window>()
            .unwrap_err()
            .contains("before START"));
        assert!("0:inf".parse::<Window>().unwrap_err().contains("`inf`"));
    }
}
