//! Carrier-phase relative positioning runs (RTK over recorded files, PPK) over RINEX rover and
//! base observation files and navigation files.
//!
//! [`Rtk::open`] reads the navigation data and opens both observation files; each rover epoch
//! is matched with the base epoch nearest in time (within 0.5 s), solved by single-point
//! positioning (the linearization point and the fallback) and handed to the core's
//! [`RtkFilter`] (double differences, float ambiguities, LAMBDA with the ratio test).
//! [`Rtk::next_epoch`] streams the forward solution; [`Rtk::combined`] runs forward and
//! backward over the whole file and combines the two (see [`combine`]). Every epoch comes
//! back as an [`RtkEpoch`], with a solution or not; the [`RtkSummary`] counts them.

mod combine;
mod config;
mod heading;
mod output;

use std::collections::BTreeMap;

use anyhow::{bail, Result};
use sextant::earth::Ecef;
use sextant::gnss::ephemeris::EphemerisStore;
use sextant::gnss::rtk::{
    Dynamics, EpochInput, FixStatus, RawObs, RtkFilter, RtkOptions, RtkSolution,
};
use sextant::gnss::spp::{solve, IonoModel, RaimOptions, SppOptions, SppSolution};
use sextant::gnss::GpsTime;
use sextant_io::rinex::{measurements, raw_observations, ObsEpoch};

pub use combine::combine;
pub use config::{
    RtkConfig, RtkMode, DEFAULT_CODE_CORRELATION_S, DEFAULT_CODE_PHASE_RATIO,
    DEFAULT_FIX_VALIDATION_PROBABILITY, DEFAULT_FREQUENCIES, DEFAULT_MIN_LOCK_EPOCHS,
    DEFAULT_RATIO_THRESHOLD, DEFAULT_RTK_CONSTELLATIONS,
};
pub use heading::{baseline_attitude, HEADING_COLUMNS};
pub use output::{quality, rtk_columns, N_RTK_COLUMNS};

use crate::gnss_input::{navigation, ObsSource};
use crate::spp::{advance_base, collect_navigation, NavSpanCheck, Navigation};

/// What an epoch's solution is.
#[derive(Debug, Clone, PartialEq)]
pub enum Solution {
    /// Integer ambiguities fixed.
    Fixed(RtkSolution),
    /// Float ambiguities.
    Float(RtkSolution),
    /// No relative solution; the rover's single-point fix.
    Single,
    /// Nothing.
    None,
}

/// One rover epoch's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct RtkEpoch {
    /// The epoch.
    pub time: GpsTime,
    /// The relative solution, or what there is instead.
    pub solution: Solution,
    /// The rover's single-point fix at the epoch, if any.
    pub spp: Option<SppSolution>,
    /// Rover measurements at the epoch.
    pub n_measurements: usize,
    /// The base position used (known, or its own fix in moving-base mode), ECEF.
    pub base_position: Ecef,
}

/// The counts of a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RtkSummary {
    /// Rover epochs read.
    pub n_epochs: usize,
    /// Epochs with fixed ambiguities.
    pub n_fixed: usize,
    /// Epochs with a float solution.
    pub n_float: usize,
    /// Epochs with a single-point fix only.
    pub n_single: usize,
    /// Per reason of a missing relative solution: (reason, epochs, the first with file, line
    /// and error).
    pub failures: Vec<(String, usize, String)>,
    /// The rover file's skipped records.
    pub skipped: Vec<String>,
    /// Time to first fix: from the first rover epoch to the first fixed one, s.
    pub time_to_first_fix_s: Option<f64>,
    /// Time of the first rover epoch.
    pub first_epoch: Option<GpsTime>,
}

/// One epoch's inputs, ready for the filter (kept in memory for the combined passes).
#[derive(Debug, Clone)]
struct Prepared {
    time: GpsTime,
    line: u64,
    rover: Vec<RawObs>,
    base: Vec<RawObs>,
    base_time: GpsTime,
    base_position: Option<Ecef>,
    spp: Option<SppSolution>,
    n_measurements: usize,
}

/// An RTK run in progress.
pub struct Rtk {
    store: EphemerisStore,
    spp_options: SppOptions,
    options: RtkOptions,
    config: RtkConfig,
    rover: ObsSource,
    base: ObsSource,
    base_epoch: Option<ObsEpoch>,
    filter: RtkFilter,
    rover_previous: Option<Ecef>,
    base_previous: Option<Ecef>,
    span: NavSpanCheck,
    summary: RtkSummary,
    failures: BTreeMap<String, (usize, String)>,
}

impl Rtk {
    /// Checks the configuration, reads the navigation files and opens the observation files;
    /// `note` receives remarks on the inputs.
    pub fn open(config: &RtkConfig, note: &mut dyn FnMut(String)) -> Result<Self> {
        if !(0.0..90.0).contains(&config.elevation_mask_deg) {
            bail!(
                "--elevation-mask-deg {} must be in [0, 90)",
                config.elevation_mask_deg
            );
        }
        let base_fixed = match (config.mode, config.base_position_ecef_m) {
            (RtkMode::MovingBase, _) => None,
            (_, Some(p))
                if p.iter().all(|c| c.is_finite())
                    && Ecef::new(p[0], p[1], p[2]).norm() > 6.0e6 =>
            {
                Some(Ecef::new(p[0], p[1], p[2]))
            }
            (_, Some(p)) => bail!(
                "the base position must be finite ECEF metres on the Earth's surface; got {p:?}"
            ),
            (_, None) => bail!("kinematic and static modes need the base position (--base-pos)"),
        };
        let mut rover = ObsSource::open(&config.rover)?;
        let mut base = ObsSource::open(&config.base)?;
        let Navigation {
            store,
            klobuchar,
            first: nav_first,
            glonass_channels,
        } = collect_navigation(navigation(&config.nav, &[&rover, &base])?, note)?;
        let options = RtkOptions {
            dynamics: match config.mode {
                RtkMode::Static => Dynamics::Static,
                _ => Dynamics::Kinematic,
            },
            n_freq: config.frequencies,
            elevation_mask_rad: config.elevation_mask_deg.to_radians(),
            snr_mask_dbhz: config.snr_mask_dbhz,
            ratio_threshold: config.ratio_threshold,
            partial_ar: config.partial_ar,
            fix_and_hold: config.fix_and_hold,
            min_lock_epochs: config.min_lock_epochs,
            fix_validation_probability: config.fix_validation_probability,
            code_correlation_s: config.code_correlation_s,
            code_phase_ratio: config.code_phase_ratio,
            ..RtkOptions::default()
        };
        let filter = RtkFilter::new(options)?;
        let spp_options = SppOptions {
            elevation_mask_rad: options.elevation_mask_rad,
            iono: klobuchar
                .filter(|k| k.is_set())
                .map_or(IonoModel::Off, IonoModel::Klobuchar),
            raim: Some(RaimOptions::default()),
            ..SppOptions::default()
        };
        rover.add_glonass_channels(glonass_channels.iter().copied());
        base.add_glonass_channels(glonass_channels.iter().copied());
        let plausible = |p: Option<Ecef>| p.filter(|p| p.norm() > 6.0e6 && p.norm() < 6.5e6);
        let rover_previous = plausible(rover.header().approx_position);
        let base_previous = base_fixed.or(plausible(base.header().approx_position));
        let mut config = config.clone();
        config.base_position_ecef_m = base_fixed.map(|p| [p.x(), p.y(), p.z()]);
        Ok(Self {
            store,
            spp_options,
            options,
            config,
            rover,
            base,
            base_epoch: None,
            filter,
            rover_previous,
            base_previous,
            span: NavSpanCheck::new(nav_first),
            summary: RtkSummary::default(),
            failures: BTreeMap::new(),
        })
    }

    /// Reads the next rover epoch, its base epoch and the single-point fixes.
    fn prepare_next(&mut self) -> Result<Option<Prepared>> {
        let Some(epoch) = self.rover.next_epoch()? else {
            return Ok(None);
        };
        self.summary.n_epochs += 1;
        self.span
            .first_epoch(&self.store, &epoch.time, self.rover.file(), epoch.line)?;
        let systems = &self.config.constellations;
        let code = measurements(self.rover.header(), &epoch, systems, false);
        let spp = solve(
            &epoch.time,
            &code,
            &self.store,
            &self.spp_options,
            self.rover_previous,
        )
        .ok();
        if let Some(f) = &spp {
            self.rover_previous = Some(f.position);
        }
        let rover = raw_observations(self.rover.header(), &epoch, systems);
        let (base, base_time, base_position) =
            match advance_base(&mut self.base, &mut self.base_epoch, &epoch.time)? {
                Some(be) => {
                    let base = raw_observations(self.base.header(), be, systems);
                    let position = match self.config.base_position_ecef_m {
                        Some([x, y, z]) => Some(Ecef::new(x, y, z)),
                        None => {
                            let code = measurements(self.base.header(), be, systems, false);
                            solve(
                                &be.time,
                                &code,
                                &self.store,
                                &self.spp_options,
                                self.base_previous,
                            )
                            .ok()
                            .map(|f| f.position)
                        }
                    };
                    (base, be.time, position)
                }
                None => (Vec::new(), epoch.time, None),
            };
        if base_position.is_some() {
            self.base_previous = base_position;
        }
        Ok(Some(Prepared {
            time: epoch.time,
            line: epoch.line,
            rover,
            base,
            base_time,
            base_position,
            spp,
            n_measurements: code.len(),
        }))
    }

    /// Solves a prepared epoch with `filter`. The rover's single-point fix is the
    /// linearization point, so that an epoch without one (too few satellites, GDOP or RAIM)
    /// has no relative solution either, as in RTKLIB. Failures are counted in `failures`
    /// (reason → epochs, first occurrence) when given.
    fn solve(
        filter: &mut RtkFilter,
        store: &EphemerisStore,
        p: &Prepared,
        file: &str,
        failures: Option<&mut BTreeMap<String, (usize, String)>>,
    ) -> RtkEpoch {
        let approx = p.spp.as_ref().map(|f| f.position);
        let result = match (approx, p.base_position, p.base.is_empty()) {
            (_, _, true) => Err("no base epoch within 0.5 s".to_string()),
            (None, _, _) => Err("no single-point fix of the rover".to_string()),
            (_, None, _) => Err("no base position (moving base without a fix)".to_string()),
            (Some(rover_approx), Some(base_position), false) => filter
                .update(
                    &EpochInput {
                        time: p.time,
                        rover: &p.rover,
                        base: &p.base,
                        base_time: p.base_time,
                        base_position,
                        rover_approx,
                    },
                    store,
                )
                .map_err(|e| e.to_string()),
        };
        let solution = match result {
            Ok(s) => match s.status {
                FixStatus::Fixed => Solution::Fixed(s),
                FixStatus::Float => Solution::Float(s),
            },
            Err(reason) => {
                if let Some(failures) = failures {
                    let key: String = reason.chars().take(40).collect();
                    let entry = failures.entry(key).or_insert((0, String::new()));
                    entry.0 += 1;
                    if entry.1.is_empty() {
                        entry.1 = format!(
                            "{file}:{}: epoch {}: {reason}",
                            p.line,
                            p.time.to_calendar()
                        );
                    }
                }
                if p.spp.is_some() {
                    Solution::Single
                } else {
                    Solution::None
                }
            }
        };
        RtkEpoch {
            time: p.time,
            solution,
            spp: p.spp.clone(),
            n_measurements: p.n_measurements,
            base_position: p.base_position.unwrap_or(Ecef::new(0.0, 0.0, 0.0)),
        }
    }

    fn count(&mut self, e: &RtkEpoch) {
        let first = *self.summary.first_epoch.get_or_insert(e.time);
        if matches!(e.solution, Solution::Fixed(_)) && self.summary.time_to_first_fix_s.is_none() {
            self.summary.time_to_first_fix_s = Some(e.time.diff(&first));
        }
        match e.solution {
            Solution::Fixed(_) => self.summary.n_fixed += 1,
            Solution::Float(_) => self.summary.n_float += 1,
            Solution::Single => self.summary.n_single += 1,
            Solution::None => {}
        }
    }

    /// The next epoch of the forward solution (`None` at the end of the rover file).
    pub fn next_epoch(&mut self) -> Result<Option<RtkEpoch>> {
        let Some(p) = self.prepare_next()? else {
            return Ok(None);
        };
        let e = Self::solve(
            &mut self.filter,
            &self.store,
            &p,
            self.rover.file(),
            Some(&mut self.failures),
        );
        self.count(&e);
        Ok(Some(e))
    }

    /// Forward and backward passes over the whole run, combined epoch by epoch ([`combine`]).
    pub fn combined(&mut self) -> Result<Vec<RtkEpoch>> {
        let mut epochs = Vec::new();
        while let Some(p) = self.prepare_next()? {
            epochs.push(p);
        }
        let file = self.rover.file().to_string();
        let forward: Vec<RtkEpoch> = epochs
            .iter()
            .map(|p| {
                Self::solve(
                    &mut self.filter,
                    &self.store,
                    p,
                    &file,
                    Some(&mut self.failures),
                )
            })
            .collect();
        let mut backward_filter = RtkFilter::new(self.options)?;
        let reversed = reverse_for_backward(&epochs);
        let mut backward: Vec<RtkEpoch> = reversed
            .iter()
            .map(|p| Self::solve(&mut backward_filter, &self.store, p, &file, None))
            .collect();
        backward.reverse();
        let out: Vec<RtkEpoch> = forward
            .into_iter()
            .zip(backward)
            .map(|(f, b)| combine(f, b))
            .collect();
        for e in &out {
            self.count(e);
        }
        Ok(out)
    }

    /// The counts so far (at the end: of the whole run).
    pub fn summary(&self) -> RtkSummary {
        let mut s = self.summary.clone();
        s.failures = self
            .failures
            .iter()
            .map(|(reason, (count, first))| (reason.clone(), *count, first.clone()))
            .collect();
        s.skipped = self.rover.skipped().to_vec();
        s
    }
}

/// The epochs in reverse order for the backward pass. A loss-of-lock flag marks a slip
/// between an epoch and the one before it, so going backwards it belongs to the epoch before:
/// each epoch takes the flags of its successor.
fn reverse_for_backward(epochs: &[Prepared]) -> Vec<Prepared> {
    let shifted = |now: &[RawObs], next: Option<&[RawObs]>| -> Vec<RawObs> {
        now.iter()
            .map(|o| {
                let mut o = *o;
                o.lli = next
                    .and_then(|n| n.iter().find(|x| x.sat == o.sat))
                    .map_or([false; sextant::gnss::rtk::N_FREQ], |x| x.lli);
                o
            })
            .collect()
    };
    (0..epochs.len())
        .rev()
        .map(|i| {
            let next = epochs.get(i + 1);
            let mut p = epochs[i].clone();
            p.rover = shifted(&epochs[i].rover, next.map(|n| n.rover.as_slice()));
            p.base = shifted(&epochs[i].base, next.map(|n| n.base.as_slice()));
            p
        })
        .collect()
}
