//! Single-point positioning and DGPS runs over RINEX observation and navigation files or
//! u-blox UBX logs.
//!
//! [`Spp::open`] opens the rover (and the base station's) observations and reads the
//! navigation data into an ephemeris store (both through [`crate::gnss_input`]: RINEX or UBX,
//! and without navigation files a UBX log's own broadcast ephemerides) and sets up the carrier smoothing of the pseudoranges
//! (Hatch filter); [`Spp::next_epoch`] then solves one rover epoch after the other, by least
//! squares with RAIM (single point) or with the base's pseudorange corrections (DGPS), each
//! fix seeding the next. Every epoch comes back as an [`EpochSolution`], fix or not; the
//! epochs without a fix are counted by reason in the [`SppSummary`].

mod config;
mod output;
pub mod plot;

use std::collections::BTreeMap;

use anyhow::{bail, Result};
use sextant::earth::Ecef;
use sextant::gnss::atmosphere::KlobucharParams;
use sextant::gnss::dgps::{corrections, solve_dgps};
use sextant::gnss::ephemeris::EphemerisStore;
use sextant::gnss::smoothing::HatchFilter;
use sextant::gnss::spp::{solve, IonoModel, Measurement, RaimOptions, SppOptions, SppSolution};
use sextant::gnss::{Constellation, GnssError, SPEED_OF_LIGHT_M_S};
use sextant_io::rinex::{measurements, NavData, ObsEpoch};

use crate::gnss_input::{navigation, ObsSource};

pub use config::{
    constellations_from_letters, BaseStation, Iono, SppConfig, DEFAULT_CONSTELLATIONS,
    DEFAULT_ELEVATION_MASK_DEG, DEFAULT_MAX_GDOP, DEFAULT_RAIM_PFA,
};
pub use output::{SolutionRow, SOLUTION_COLUMNS};
pub use sextant::gnss::GpsTime;

/// One rover epoch: its fix, or why there is none.
#[derive(Debug, Clone)]
pub struct EpochSolution {
    /// The epoch's time tag.
    pub time: GpsTime,
    /// The fix (`None`: no fix at this epoch).
    pub fix: Option<SppSolution>,
    /// Number of measurements the epoch had.
    pub n_measurements: usize,
    /// Fix quality: 1 single point, 2 DGPS (0 without a fix).
    pub quality: u8,
}

/// The counts of a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SppSummary {
    /// Rover epochs read.
    pub n_epochs: usize,
    /// Epochs with a fix.
    pub n_fix: usize,
    /// Per reason of a missing fix: (reason, epochs, the first one with file, line and error).
    pub failures: Vec<(String, usize, String)>,
    /// The rover file's skipped records.
    pub skipped: Vec<String>,
}

/// An SPP or DGPS run in progress.
pub struct Spp {
    store: EphemerisStore,
    options: SppOptions,
    systems: Vec<Constellation>,
    iflc: bool,
    rover: ObsSource,
    base: Option<(ObsSource, Ecef)>,
    base_epoch: Option<ObsEpoch>,
    rover_smoother: Option<HatchFilter>,
    base_smoother: Option<HatchFilter>,
    /// The last fix (first the header's approximate position, if plausible).
    previous: Option<Ecef>,
    /// The first navigation file and its first record's line, for the span check.
    span: NavSpanCheck,
    n_epochs: usize,
    n_fix: usize,
    failures: BTreeMap<String, (usize, String)>,
}

impl Spp {
    /// Reads the navigation files, opens the observation files and sets up the smoothing;
    /// `note` receives remarks on the inputs (skipped records, a missing ionosphere model).
    pub fn open(config: &SppConfig, note: &mut dyn FnMut(String)) -> Result<Self> {
        crate::validate::DOP.check("max_gdop", config.max_gdop)?;
        crate::validate::PROBABILITY.check("raim_pfa", config.raim_pfa)?;
        if !(0.0..90.0).contains(&config.elevation_mask_deg) {
            bail!(
                "--elevation-mask-deg {} must be in [0, 90)",
                config.elevation_mask_deg
            );
        }
        let mut rover = ObsSource::open(&config.obs)?;
        let mut base = match &config.base {
            Some(station) => {
                let p = station.position_ecef_m;
                if !p.iter().all(|c| c.is_finite()) {
                    bail!("the base position must be finite ECEF metres; got {p:?}");
                }
                Some((ObsSource::open(&station.obs)?, Ecef::new(p[0], p[1], p[2])))
            }
            None => None,
        };
        let sources: Vec<&ObsSource> = std::iter::once(&rover)
            .chain(base.as_ref().map(|(b, _)| b))
            .collect();
        let Navigation {
            store,
            klobuchar,
            glonass_channels,
            first: nav_first,
        } = collect_navigation(navigation(&config.nav, &sources)?, note)?;
        let iono = match config.iono {
            Iono::Klobuchar => match klobuchar {
                Some(k) if k.is_set() => IonoModel::Klobuchar(k),
                _ => {
                    note(
                        "no Klobuchar coefficients in the navigation file(s); ionosphere off"
                            .to_string(),
                    );
                    IonoModel::Off
                }
            },
            _ => IonoModel::Off,
        };
        let options = SppOptions {
            elevation_mask_rad: config.elevation_mask_deg.to_radians(),
            iono,
            troposphere: config.troposphere,
            raim: config.raim.then_some(RaimOptions {
                p_false_alarm: config.raim_pfa,
                ..RaimOptions::default()
            }),
            max_gdop: config.max_gdop,
            ..SppOptions::default()
        };
        rover.add_glonass_channels(glonass_channels.iter().copied());
        if let Some((b, _)) = base.as_mut() {
            b.add_glonass_channels(glonass_channels.iter().copied());
        }
        let window =
            config
                .smooth_window
                .unwrap_or_else(|| match (&base, rover.header().interval_s) {
                    (None, _) => 0,
                    (Some(_), Some(dt)) if dt > 0.0 => ((100.0 / dt).round() as usize).max(1),
                    (Some(_), _) => 10,
                });
        // Restart after a gap of more than 4 epochs (at least 2 min).
        let max_gap_s = rover
            .header()
            .interval_s
            .map_or(120.0, |dt| (4.0 * dt).max(120.0));
        let smoother = || -> Result<Option<HatchFilter>> {
            Ok(match window {
                0 => None,
                n => Some(HatchFilter::new(n, max_gap_s, 30.0)?),
            })
        };
        let (rover_smoother, base_smoother) = (smoother()?, smoother()?);
        // Start from the header's approximate position (if plausible), then from each fix.
        let previous = rover
            .header()
            .approx_position
            .filter(|p| p.norm() > 6.0e6 && p.norm() < 6.5e6);
        Ok(Self {
            store,
            options,
            systems: config.constellations.clone(),
            iflc: config.iono == Iono::Iflc,
            rover,
            base,
            base_epoch: None,
            rover_smoother,
            base_smoother,
            previous,
            span: NavSpanCheck::new(nav_first),
            n_epochs: 0,
            n_fix: 0,
            failures: BTreeMap::new(),
        })
    }

    /// Solves the next rover epoch (`None` at the end of the file). The first epoch must lie
    /// within 6 h of the navigation data.
    pub fn next_epoch(&mut self) -> Result<Option<EpochSolution>> {
        let Some(epoch) = self.rover.next_epoch()? else {
            return Ok(None);
        };
        self.n_epochs += 1;
        self.span
            .first_epoch(&self.store, &epoch.time, self.rover.file(), epoch.line)?;
        let (systems, iflc, store, options) =
            (&self.systems, self.iflc, &self.store, &self.options);
        let mut obs = measurements(self.rover.header(), &epoch, systems, iflc);
        smooth(&mut self.rover_smoother, &epoch.time, &mut obs);
        let result = match &mut self.base {
            Some((b, bp)) => match advance_base(b, &mut self.base_epoch, &epoch.time)? {
                Some(be) => {
                    let mut base_obs = measurements(b.header(), be, systems, iflc);
                    smooth(&mut self.base_smoother, &be.time, &mut base_obs);
                    corrections(&be.time, &base_obs, bp, store, options).and_then(|c| {
                        solve_dgps(&epoch.time, &obs, &c, store, options, self.previous)
                    })
                }
                None => Err(GnssError::TooFewSatellites {
                    usable: 0,
                    unknowns: 4,
                    systems: 1,
                }),
            },
            None => solve(&epoch.time, &obs, store, options, self.previous),
        };
        let quality = if self.base.is_some() { 2 } else { 1 };
        let fix = match result {
            Ok(sol) => {
                self.n_fix += 1;
                self.previous = Some(sol.position);
                Some(sol)
            }
            Err(e) => {
                let key = match &e {
                    GnssError::TooFewSatellites { .. } => "too few satellites".to_string(),
                    GnssError::GdopTooLarge { .. } => "GDOP above limit".to_string(),
                    other => other.to_string().chars().take(40).collect(),
                };
                let entry = self.failures.entry(key).or_insert((0, String::new()));
                entry.0 += 1;
                if entry.1.is_empty() {
                    entry.1 = format!(
                        "{}:{}: epoch {}: {e}",
                        self.rover.file(),
                        epoch.line,
                        epoch.time.to_calendar()
                    );
                }
                None
            }
        };
        Ok(Some(EpochSolution {
            time: epoch.time,
            fix,
            n_measurements: obs.len(),
            quality,
        }))
    }

    /// The counts so far (at the end: of the whole run).
    pub fn summary(&self) -> SppSummary {
        SppSummary {
            n_epochs: self.n_epochs,
            n_fix: self.n_fix,
            failures: self
                .failures
                .iter()
                .map(|(reason, (count, first))| (reason.clone(), *count, first.clone()))
                .collect(),
            skipped: self.rover.skipped().to_vec(),
        }
    }
}

/// The broadcast ephemerides of a run, gathered from its navigation data.
pub(crate) struct Navigation {
    /// Every usable ephemeris.
    pub store: EphemerisStore,
    /// The first source's Klobuchar coefficients, if any.
    pub klobuchar: Option<KlobucharParams>,
    /// GLONASS slot → frequency channel.
    pub glonass_channels: Vec<(u8, i8)>,
    /// The first source and its first record's line, for the span check.
    pub first: Option<(String, u64)>,
}

/// Gathers the navigation data `navs` (each with its source's name, from
/// [`crate::gnss_input::navigation`]) into one ephemeris store; `note` receives their skipped
/// records. Errors when none is usable.
pub(crate) fn collect_navigation(
    navs: Vec<(String, NavData)>,
    note: &mut dyn FnMut(String),
) -> Result<Navigation> {
    let mut store = EphemerisStore::new();
    let mut klobuchar = None;
    let mut nav_first: Option<(String, u64)> = None;
    let mut glonass_channels = Vec::new();
    let names: Vec<String> = navs.iter().map(|(n, _)| n.clone()).collect();
    for (path, nav) in navs {
        for msg in nav.skipped.iter().take(3) {
            note(msg.clone());
        }
        if nav.skipped.len() > 3 {
            note(format!(
                "… {} records skipped in all in {path}",
                nav.skipped.len()
            ));
        }
        klobuchar = klobuchar.or(nav.klobuchar);
        nav_first.get_or_insert((path, nav.first_record_line));
        nav.ephemerides.into_iter().for_each(|e| store.insert(e));
        for e in nav.glonass {
            glonass_channels.push((e.sat.prn, e.channel));
            store.insert(e);
        }
    }
    if store.is_empty() {
        bail!("no usable ephemerides in {names:?}");
    }
    Ok(Navigation {
        store,
        klobuchar,
        glonass_channels,
        first: nav_first,
    })
}

/// Replaces each pseudorange by its carrier-smoothed value (when smoothing is on).
fn smooth(filter: &mut Option<HatchFilter>, t: &GpsTime, obs: &mut [Measurement]) {
    let Some(f) = filter else { return };
    for m in obs {
        let phase_m = m
            .phase_cycles
            .map(|l| l * SPEED_OF_LIGHT_M_S / m.frequency_hz);
        m.pseudorange_m = f.update(t, m.sat, m.pseudorange_m, phase_m, m.loss_of_lock);
    }
}

/// The check of the first observation epoch against the span of the ephemerides, made once.
pub(crate) struct NavSpanCheck {
    /// The first navigation source and its first record's line, for the message.
    nav_first: Option<(String, u64)>,
    done: bool,
}

impl NavSpanCheck {
    /// A check still to make; `nav_first` is [`Navigation::first`].
    pub(crate) fn new(nav_first: Option<(String, u64)>) -> Self {
        Self {
            nav_first,
            done: false,
        }
    }

    /// At the first call only: [`check_nav_span`] of the epoch at `t` (`obs_file:obs_line`).
    pub(crate) fn first_epoch(
        &mut self,
        store: &EphemerisStore,
        t: &GpsTime,
        obs_file: &str,
        obs_line: u64,
    ) -> Result<()> {
        if self.done {
            return Ok(());
        }
        self.done = true;
        check_nav_span(store, t, self.nav_first.as_ref(), obs_file, obs_line)
    }
}

/// Errors if the first observation epoch is farther than 6 h from every ephemeris.
fn check_nav_span(
    store: &EphemerisStore,
    t: &GpsTime,
    nav_first: Option<&(String, u64)>,
    obs_file: &str,
    obs_line: u64,
) -> Result<()> {
    let Some((lo, hi)) = store.toe_span() else {
        return Ok(());
    };
    let margin = 6.0 * 3600.0;
    if t.diff(&lo) < -margin || t.diff(&hi) > margin {
        let (nav_file, nav_line) = nav_first.cloned().unwrap_or_default();
        bail!(
            "{nav_file}:{nav_line}: the navigation data cover toe {} to {} (GPS week {}–{}) but \
             the observations start at {} (GPS week {}, {obs_file}:{obs_line}): no ephemeris \
             can be used (navigation file for another week?)",
            lo.to_calendar(),
            hi.to_calendar(),
            lo.week(),
            hi.week(),
            t.to_calendar(),
            t.week()
        );
    }
    Ok(())
}

/// Advances the base reader to the epoch nearest `t` (within 0.5 s), if any.
pub(crate) fn advance_base<'a>(
    reader: &mut ObsSource,
    current: &'a mut Option<ObsEpoch>,
    t: &GpsTime,
) -> Result<Option<&'a ObsEpoch>> {
    loop {
        match current {
            Some(e) if e.time.diff(t) >= -0.5 => break,
            _ => match reader.next_epoch()? {
                Some(e) => *current = Some(e),
                None => {
                    *current = None;
                    break;
                }
            },
        }
    }
    Ok(current.as_ref().filter(|e| e.time.diff(t).abs() <= 0.5))
}

#[cfg(test)]
mod tests {
    use super::*;
    use sextant::gnss::ephemeris::KeplerEphemeris;
    use sextant::gnss::SatId;

    #[test]
    fn navigation_file_for_another_week_is_reported_with_file_and_line() {
        let toe = GpsTime::new(1300, 518_400.0).unwrap();
        let mut store = EphemerisStore::new();
        store.insert(KeplerEphemeris {
            sat: SatId::new(Constellation::Gps, 1).unwrap(),
            toc: toe,
            toe,
            af0_s: 0.0,
            af1_s_s: 0.0,
            af2_s_s2: 0.0,
            iode: 1,
            crs_m: 0.0,
            delta_n_rad_s: 0.0,
            m0_rad: 0.0,
            cuc_rad: 0.0,
            e: 0.0,
            cus_rad: 0.0,
            sqrt_a: 5153.0,
            cic_rad: 0.0,
            omega0_rad: 0.0,
            cis_rad: 0.0,
            i0_rad: 0.9,
            crc_m: 0.0,
            omega_rad: 0.0,
            omega_dot_rad_s: 0.0,
            idot_rad_s: 0.0,
            tgd_s: [0.0; 2],
            accuracy_m: 2.0,
            health: 0,
            data_source: 0,
        });
        let obs_t = GpsTime::new(1316, 518_400.0).unwrap();
        let nav = ("old.05n".to_string(), 13);
        let err = check_nav_span(&store, &obs_t, Some(&nav), "rover.05o", 18).unwrap_err();
        let text = err.to_string();
        assert!(text.starts_with("old.05n:13:"), "{text}");
        assert!(
            text.contains("rover.05o:18") && text.contains("another week"),
            "{text}"
        );
        assert!(check_nav_span(&store, &toe.add_seconds(3600.0), Some(&nav), "r", 1).is_ok());
    }
}
