//! Raw GNSS inputs of a GNSS/INS run: observation epochs ([`ObservationEpoch`], from a RINEX
//! observation file, a u-blox UBX log's RXM-RAWX (decoded as `rtk` and `convert` decode it,
//! [`crate::gnss_input::ObsSource`]) or `sextant simulate`'s `gnss_raw.csv`; any other
//! receiver log plugs in by implementing [`ObservationSource`]) with broadcast ephemerides
//! from RINEX navigation files or, without any, from the UBX log's own RXM-SFRBX. Each epoch becomes either a single-point fix (`gnss::spp::solve`, for the alignment
//! and for loosely coupled runs) or, tightly coupled, corrected satellite ranges
//! (`gnss::spp::satellite_ranges`, the same corrections as the fix) for the filter's
//! pseudorange and Doppler updates.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use nalgebra::Vector3;
use sextant::earth::Ecef;
use sextant::fusion::ins::{ClockFix, RangeEpochOutcome};
use sextant::gnss::ephemeris::EphemerisStore;
use sextant::gnss::ranging::SatelliteRange;
use sextant::gnss::spp::{satellite_ranges, solve, IonoModel, RaimOptions, SppOptions};
use sextant::gnss::Constellation;
use sextant_io::nav_input::{GnssQuality, GnssRawCsvReader, GnssRecord, ObservationEpoch};
use sextant_io::rinex::{measurements, signal_cn0};

use crate::gnss_input::{is_ubx, navigation, ObsSource};
use crate::spp::{collect_navigation, Navigation};

/// How GNSS aids the filter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Coupling {
    /// Position and velocity fixes (from raw observations: single-point fixes). The default.
    #[default]
    Loose,
    /// Pseudorange and Doppler of each satellite (raw observations only).
    Tight,
}

impl std::str::FromStr for Coupling {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "loose" => Ok(Self::Loose),
            "tight" => Ok(Self::Tight),
            other => Err(format!("coupling {other:?}: expected loose or tight")),
        }
    }
}

/// Where raw observations come from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Observations {
    /// A RINEX 2/3 observation file (epoch times become GPST seconds since 1970).
    Rinex(PathBuf),
    /// A u-blox UBX log: its RXM-RAWX epochs (GPST seconds since 1970, as RINEX) and, when no
    /// navigation file is given, the ephemerides of its RXM-SFRBX.
    Ubx(PathBuf),
    /// `sextant simulate`'s `gnss_raw.csv` (its `t_s` column is the run's time base).
    SimulatedCsv(PathBuf),
}

impl Observations {
    /// A raw GNSS file of either kind that `ins --gnss-raw` takes: a UBX log when
    /// [`is_ubx`] says so, a `gnss_raw.csv` otherwise.
    pub fn raw(path: PathBuf) -> Self {
        if is_ubx(&path) {
            Self::Ubx(path)
        } else {
            Self::SimulatedCsv(path)
        }
    }

    /// The observation file.
    pub fn path(&self) -> &std::path::Path {
        match self {
            Self::Rinex(p) | Self::Ubx(p) | Self::SimulatedCsv(p) => p,
        }
    }
}

/// Raw GNSS input of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct RawGnssInput {
    /// The observations.
    pub observations: Observations,
    /// RINEX navigation files (broadcast ephemerides, Klobuchar coefficients); may be empty
    /// for a UBX log, whose RXM-SFRBX are used then.
    pub nav: Vec<PathBuf>,
    /// Loosely (single-point fixes) or tightly coupled.
    pub coupling: Coupling,
    /// Constellations used, the first being the clock reference (a second one gets an
    /// inter-system bias; tightly coupled runs use at most two). Default GPS, Galileo.
    pub constellations: Vec<Constellation>,
    /// Elevation mask, ° (default [`DEFAULT_RAW_ELEVATION_MASK_DEG`]).
    pub elevation_mask_deg: f64,
    /// RINEX band of the `gnss_raw.csv` rows used (default 1: L1/E1).
    pub band: u8,
}

/// Default elevation mask of raw observations, °.
pub const DEFAULT_RAW_ELEVATION_MASK_DEG: f64 = 10.0;
/// Default zenith 1-σ of a Doppler range rate, m/s (`range_rate_sigma_m_s`; a receiver's
/// typical Doppler velocity accuracy).
pub const DEFAULT_RANGE_RATE_SIGMA_M_S: f64 = 0.05;
/// 1-σ per axis given to the velocity of a single-point fix, m/s (the Doppler solution
/// carries no covariance).
pub const FIX_VELOCITY_SIGMA_M_S: f64 = 0.2;

impl RawGnssInput {
    /// Raw observations with the defaults.
    pub fn new(observations: Observations, nav: Vec<PathBuf>, coupling: Coupling) -> Self {
        Self {
            observations,
            nav,
            coupling,
            constellations: vec![Constellation::Gps, Constellation::Galileo],
            elevation_mask_deg: DEFAULT_RAW_ELEVATION_MASK_DEG,
            band: 1,
        }
    }
}

/// What became of a run's raw epochs.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct RawSummary {
    /// Epochs read.
    pub epochs: u64,
    /// Single-point fixes computed (before alignment, or every epoch when loosely coupled).
    pub fixes: u64,
    /// Epochs that gave no fix (fewer than four satellites, RAIM, geometry).
    pub epochs_without_fix: u64,
    /// Epochs applied satellite by satellite (tightly coupled, after alignment).
    pub tight_epochs: u64,
    /// Pseudoranges used.
    pub pseudoranges_used: u64,
    /// Pseudoranges excluded by their gate.
    pub pseudoranges_excluded: u64,
    /// Range rates used.
    pub range_rates_used: u64,
    /// Range rates excluded by their gate.
    pub range_rates_excluded: u64,
    /// Tight epochs by the number of pseudoranges used: 0, 1, 2, 3, 4 or more.
    pub epochs_by_satellites_used: [u64; 5],
    /// Receiver-clock (re-)initializations.
    pub clock_resets: u64,
    /// Remarks on the inputs (skipped records, no ionosphere model).
    pub notes: Vec<String>,
}

impl RawSummary {
    /// Counts one tight epoch.
    pub(super) fn count(&mut self, o: &RangeEpochOutcome) {
        self.tight_epochs += 1;
        self.pseudoranges_used += u64::from(o.pseudoranges.used);
        self.pseudoranges_excluded += u64::from(o.pseudoranges.rejected);
        self.range_rates_used += u64::from(o.range_rates.used);
        self.range_rates_excluded += u64::from(o.range_rates.rejected);
        self.epochs_by_satellites_used[usize::from(o.pseudoranges.used).min(4)] += 1;
        self.clock_resets += u64::from(o.clock_reset);
    }
}

/// A stream of observation epochs.
pub trait ObservationSource {
    /// The next epoch, `None` at the end.
    fn next_epoch(&mut self) -> Result<Option<ObservationEpoch>>;
}

impl ObservationSource for GnssRawCsvReader {
    fn next_epoch(&mut self) -> Result<Option<ObservationEpoch>> {
        Ok(GnssRawCsvReader::next_epoch(self)?)
    }
}

/// GPS seconds between 1970-01-01 and the GPS epoch 1980-01-06 (calendar seconds).
const GPS_EPOCH_UNIX_S: f64 = 315_964_800.0;

/// RINEX observations or UBX RXM-RAWX epochs as epochs on the GPST-since-1970 time base.
struct RinexObservations {
    reader: ObsSource,
    systems: Vec<Constellation>,
}

impl ObservationSource for RinexObservations {
    fn next_epoch(&mut self) -> Result<Option<ObservationEpoch>> {
        let Some(e) = self.reader.next_epoch()? else {
            return Ok(None);
        };
        Ok(Some(ObservationEpoch {
            t_s: e.time.seconds_since_epoch() + GPS_EPOCH_UNIX_S,
            time: e.time,
            line: e.line,
            measurements: measurements(self.reader.header(), &e, &self.systems, false),
            cn0: signal_cn0(self.reader.header(), &e, &self.systems),
        }))
    }
}

/// Opened raw GNSS: the epochs, the ephemerides and the solver options.
pub(super) struct RawGnss {
    source: Box<dyn ObservationSource>,
    name: String,
    store: EphemerisStore,
    options: SppOptions,
    systems: Vec<Constellation>,
    range_rate_sigma_m_s: f64,
    /// The last fix (the start of the next solution).
    previous: Option<Ecef>,
    /// The receiver clock of the last fix, the start of a tightly coupled filter's clock.
    fix_clock: Option<ClockFix>,
    /// Whether the run is tightly coupled.
    pub tight: bool,
}

impl RawGnss {
    /// Reads the navigation files and opens the observations (Doppler range rates with the
    /// zenith 1-σ `range_rate_sigma_m_s`, the configuration's).
    pub fn open(
        input: &RawGnssInput,
        range_rate_sigma_m_s: f64,
        note: &mut dyn FnMut(String),
    ) -> Result<Self> {
        if !(0.0..90.0).contains(&input.elevation_mask_deg) {
            bail!(
                "elevation_mask_deg {} must be in [0, 90)",
                input.elevation_mask_deg
            );
        }
        if input.coupling == Coupling::Tight && input.constellations.len() > 2 {
            bail!(
                "tight coupling estimates one inter-system bias: give at most two constellations, not {:?}",
                input.constellations
            );
        }
        let path = input.observations.path();
        let name = path.display().to_string();
        let (source, nav): (Box<dyn ObservationSource>, _) = match &input.observations {
            Observations::Rinex(p) | Observations::Ubx(p) => {
                let reader = ObsSource::open(p)?;
                let nav = navigation(&input.nav, &[&reader])?;
                let systems = input.constellations.clone();
                (Box::new(RinexObservations { reader, systems }), nav)
            }
            Observations::SimulatedCsv(p) => {
                if input.nav.is_empty() {
                    bail!(
                        "{}: a gnss_raw.csv carries no ephemerides; give the scenario's \
                         navigation file (--nav)",
                        p.display()
                    );
                }
                (
                    Box::new(GnssRawCsvReader::open(p, input.band)?),
                    navigation(&input.nav, &[])?,
                )
            }
        };
        let Navigation {
            store, klobuchar, ..
        } = collect_navigation(nav, note)?;
        let iono = match klobuchar {
            Some(k) if k.is_set() => IonoModel::Klobuchar(k),
            _ => {
                note("no Klobuchar coefficients in the navigation file(s); ionosphere off".into());
                IonoModel::Off
            }
        };
        let options = SppOptions {
            elevation_mask_rad: input.elevation_mask_deg.to_radians(),
            iono,
            raim: Some(RaimOptions::default()),
            ..SppOptions::default()
        };
        Ok(Self {
            source,
            name,
            store,
            options,
            systems: input.constellations.clone(),
            range_rate_sigma_m_s,
            previous: None,
            fix_clock: None,
            tight: input.coupling == Coupling::Tight,
        })
    }

    /// The next epoch of the wanted constellations.
    pub fn next_epoch(&mut self) -> Result<Option<ObservationEpoch>> {
        let mut e = self.source.next_epoch()?;
        if let Some(e) = e.as_mut() {
            e.measurements
                .retain(|m| self.systems.contains(&m.sat.system));
            e.cn0.retain(|c| self.systems.contains(&c.sat.system));
        }
        Ok(e)
    }

    /// The single-point fix of `epoch` as a GNSS record (`None`: no fix, e.g. fewer than four
    /// satellites).
    pub fn fix(&mut self, epoch: &ObservationEpoch) -> Option<GnssRecord> {
        let sol = solve(
            &epoch.time,
            &epoch.measurements,
            &self.store,
            &self.options,
            self.previous,
        )
        .ok()?;
        self.previous = Some(sol.position);
        self.fix_clock = (self.systems.first() == Some(&sol.reference_system)).then(|| ClockFix {
            t_valid_s: epoch.t_s,
            bias_m: sol.clock_bias_m,
            bias_sigma_m: sol.clock_sigma_m,
            drift_m_s: sol.clock_drift_m_s,
            drift_sigma_m_s: FIX_VELOCITY_SIGMA_M_S,
            inter_system_bias_m: self.systems.get(1).and_then(|second| {
                let isb = sol.system_biases_m.iter().find(|(s, _)| s == second);
                isb.map(|(_, b)| *b)
            }),
        });
        let c = sol.covariance_ned_m2;
        Some(GnssRecord {
            t_s: epoch.t_s,
            lat_deg: sol.lla.lat_rad().to_degrees(),
            lon_deg: sol.lla.lon_rad().to_degrees(),
            alt_m: sol.lla.alt_m(),
            v_ned_m_s: sol.velocity_ned_m_s,
            sigma_ned_m: Some(Vector3::new(c[(0, 0)], c[(1, 1)], c[(2, 2)]).map(f64::sqrt)),
            sigma_v_ned_m_s: sol
                .velocity_ned_m_s
                .map(|_| Vector3::repeat(FIX_VELOCITY_SIGMA_M_S)),
            quality: GnssQuality::Single,
            n_sat: Some(sol.n_used as u32),
            line: epoch.line,
        })
    }

    /// The receiver clock of the last single-point fix, once (the start of the tightly coupled
    /// filter's clock: its drift σ is the fix velocity's, [`FIX_VELOCITY_SIGMA_M_S`], both
    /// coming from the same Doppler solution). `None` when the last fix had none of the
    /// reference constellation's satellites.
    pub fn take_fix_clock(&mut self) -> Option<ClockFix> {
        self.fix_clock.take()
    }

    /// The corrected satellite ranges of `epoch` for a receiver predicted at `rx`.
    pub fn ranges(&self, epoch: &ObservationEpoch, rx: &Ecef) -> Result<Vec<SatelliteRange>> {
        let (_, ranges) = satellite_ranges(
            &epoch.time,
            &epoch.measurements,
            &self.store,
            &self.options,
            rx,
            &self.systems,
            self.range_rate_sigma_m_s,
        )
        .with_context(|| format!("{}: epoch at line {}", self.name, epoch.line))?;
        Ok(ranges)
    }
}
