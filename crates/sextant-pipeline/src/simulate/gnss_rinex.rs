//! RINEX 3.04 output of `[gnss_raw]` for carrier-phase positioning: with a base station
//! (`[gnss_raw.base]`) or a second antenna (`[gnss_raw.second_antenna]`), a run writes
//! `rover.obs` (the vehicle's antenna, the receiver of `gnss_raw.csv`), `base.obs` and/or
//! `antenna2.obs`, and `nav.rnx` (the ephemerides the satellites follow), so that
//! `sextant rtk` runs on the folder directly (docs/simulate.md).
//!
//! The base stands still at the vehicle's initial position plus an offset (north, east,
//! down); the second antenna sits at a body-frame offset from the first, its velocity the
//! vehicle's plus the lever's change over the epoch. Each is its own receiver of
//! [`RawGnssSimulator::new_receiver`]: own clock, noise, multipath, ambiguities and slips, the
//! same satellites and ionospheric gradients. Phase LLI: bit 0 for loss of lock or a flagged
//! slip, bit 1 while the half cycle is unresolved.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Write as _};
use std::path::Path;

use anyhow::Context;
use nalgebra::Vector3;
use sextant::earth::{c_ne, Ecef};
use sextant::gnss::{Constellation, GpsTime, ObsCode, ObsKind, TimeSystem};
use sextant::sim::gnss_raw::{RawEpoch, RawGnssSimulator};
use sextant::sim::truth::TruthState;
use sextant_io::rinex::{
    write_nav, write_obs_epoch, write_obs_header, ObsEpoch, ObsHeader, SatObs,
};

use super::gnss_raw::RawPlan;
use crate::atomic::Outputs;

/// The files of the RINEX output (those of the receivers present are written).
pub(super) const RINEX_FILES: [&str; 4] = ["rover.obs", "base.obs", "antenna2.obs", "nav.rnx"];

/// Where a receiver's antenna is.
#[derive(Debug, Clone, Copy)]
enum Antenna {
    /// The vehicle's antenna (the truth position).
    Vehicle,
    /// A fixed base at the initial position plus this NED offset, m.
    Base(Vector3<f64>),
    /// A second antenna at this body-frame offset from the first, m.
    Second(Vector3<f64>),
}

/// One receiver's RINEX file and, for the extra receivers, its generator.
struct Receiver<'a> {
    antenna: Antenna,
    /// The generator (none for the vehicle's antenna: its epochs come from `gnss_raw.csv`'s).
    sim: Option<RawGnssSimulator<'a>>,
    out: BufWriter<File>,
    name: String,
    /// The antenna's lever arm in ECEF at the previous epoch (second antenna), m.
    previous_lever_ecef_m: Option<(f64, Vector3<f64>)>,
    /// The base position, ECEF (fixed at the first epoch).
    base_ecef: Option<Ecef>,
}

/// The RINEX files of a run.
pub(super) struct RinexOutput<'a> {
    plan: &'a RawPlan,
    seed: u64,
    receivers: Vec<Receiver<'a>>,
    nav: Option<(BufWriter<File>, String)>,
    codes: Codes,
    started: bool,
}

/// The observation codes of `system` for `bands`: pseudorange, phase, Doppler and C/N₀ per
/// band with the civil attribute (GPS L1 C/A `C`, L2C `L`, L5 `Q`; Galileo E1 `C`, E5a/E5b
/// `Q`).
fn codes(system: Constellation, bands: &[u8]) -> Vec<ObsCode> {
    let mut out = Vec::new();
    for &band in bands {
        if system.band_frequency_hz(band, None).is_none() {
            continue;
        }
        let attribute = match (system, band) {
            (_, 1) => 'C',
            (Constellation::Gps, 2) => 'L',
            _ => 'Q',
        };
        for kind in [
            ObsKind::Pseudorange,
            ObsKind::Phase,
            ObsKind::Doppler,
            ObsKind::Snr,
        ] {
            out.push(ObsCode {
                kind,
                band,
                attribute,
            });
        }
    }
    out
}

/// Observation codes per constellation.
type Codes = BTreeMap<Constellation, Vec<ObsCode>>;

/// The RINEX epoch of a simulated epoch, in the order of `codes`.
fn obs_epoch(codes: &Codes, e: &RawEpoch) -> ObsEpoch {
    let mut sats: Vec<SatObs> = Vec::new();
    for o in &e.observations {
        let codes = codes.get(&o.sat.system).map_or(&[][..], Vec::as_slice);
        if sats.last().is_none_or(|s| s.sat != o.sat) {
            sats.push(SatObs {
                sat: o.sat,
                values: vec![None; codes.len()],
                lli: vec![0; codes.len()],
            });
        }
        let Some(s) = sats.last_mut() else { continue };
        for (i, c) in codes.iter().enumerate().filter(|(_, c)| c.band == o.band) {
            s.values[i] = Some(match c.kind {
                ObsKind::Pseudorange => o.pseudorange_m,
                ObsKind::Phase => {
                    s.lli[i] = u8::from(o.loss_of_lock) | (u8::from(o.half_cycle) << 1);
                    o.carrier_cycles
                }
                ObsKind::Doppler => o.doppler_hz,
                _ => o.cn0_dbhz,
            });
        }
    }
    ObsEpoch {
        time: e.t_rx,
        flag: 0,
        clock_offset_s: None,
        sats,
        line: 0,
    }
}

impl<'a> RinexOutput<'a> {
    /// The RINEX output of `plan` into `dir`, or `None` without a base or a second antenna.
    pub(super) fn new(
        plan: &'a RawPlan,
        seed: u64,
        dir: &Path,
        outs: &mut Outputs,
    ) -> anyhow::Result<Option<Self>> {
        if plan.base_offset_ned_m.is_none() && plan.second_antenna_b_m.is_none() {
            return Ok(None);
        }
        let mut antennas = vec![(Antenna::Vehicle, RINEX_FILES[0])];
        antennas.extend(
            plan.base_offset_ned_m
                .map(|o| (Antenna::Base(o), RINEX_FILES[1])),
        );
        antennas.extend(
            plan.second_antenna_b_m
                .map(|b| (Antenna::Second(b), RINEX_FILES[2])),
        );
        let mut receivers = Vec::new();
        for (antenna, file) in antennas {
            let path = dir.join(file);
            receivers.push(Receiver {
                antenna,
                sim: None,
                out: BufWriter::new(outs.file(&path)?),
                name: path.display().to_string(),
                previous_lever_ecef_m: None,
                base_ecef: None,
            });
        }
        let nav = dir.join(RINEX_FILES[3]);
        Ok(Some(Self {
            plan,
            seed,
            receivers,
            nav: Some((BufWriter::new(outs.file(&nav)?), nav.display().to_string())),
            codes: plan
                .config
                .constellations
                .iter()
                .map(|&c| (c, codes(c, &plan.config.bands)))
                .collect(),
            started: false,
        }))
    }

    /// The headers and the extra receivers' generators, at the first epoch `s` (the base's
    /// position and the gradients' origin are the vehicle's there).
    fn start(&mut self, s: &TruthState, first: &GpsTime) -> anyhow::Result<()> {
        let plan = self.plan;
        let origin = s.lla.to_ecef();
        let program = concat!("sextant simulate ", env!("CARGO_PKG_VERSION"));
        if let Some((mut w, name)) = self.nav.take() {
            write_nav(
                &mut w,
                &plan.nav_records,
                plan.config.klobuchar.as_ref(),
                plan.leap_seconds,
                program,
            )
            .and_then(|_| w.flush())
            .with_context(|| format!("writing {name}"))?;
        }
        for (k, r) in self.receivers.iter_mut().enumerate() {
            let position = match r.antenna {
                Antenna::Vehicle | Antenna::Second(_) => origin,
                Antenna::Base(offset) => {
                    let p = origin.vector() + c_ne(&s.lla).transpose() * offset;
                    let p = Ecef::new(p[0], p[1], p[2]);
                    r.base_ecef = Some(p);
                    p
                }
            };
            if !matches!(r.antenna, Antenna::Vehicle) {
                r.sim = Some(RawGnssSimulator::new_receiver(
                    &plan.eph,
                    plan.config.clone(),
                    plan.carrier_at(origin),
                    self.seed,
                    k as u64,
                )?);
            }
            let header = ObsHeader {
                version: 3.04,
                marker_name: match r.antenna {
                    Antenna::Vehicle => "ROVER",
                    Antenna::Base(_) => "BASE",
                    Antenna::Second(_) => "ANTENNA2",
                }
                .into(),
                approx_position: Some(position),
                antenna_delta_hen_m: [0.0; 3],
                interval_s: Some(1.0 / plan.rate_hz),
                time_system: TimeSystem::Gps,
                codes: self.codes.clone(),
                glonass_channels: BTreeMap::new(),
            };
            write_obs_header(&mut r.out, &header, first, program)
                .with_context(|| format!("writing {}", r.name))?;
        }
        self.started = true;
        Ok(())
    }

    /// Writes the epoch at truth state `s`: the vehicle antenna's `vehicle` (already
    /// generated for `gnss_raw.csv`) and the extra receivers' own at true GPS time `t`.
    pub(super) fn write(
        &mut self,
        t: &GpsTime,
        s: &TruthState,
        vehicle: &RawEpoch,
    ) -> anyhow::Result<()> {
        if !self.started {
            self.start(s, &vehicle.t_rx)?;
        }
        let c_en = c_ne(&s.lla).transpose();
        let rx = s.lla.to_ecef();
        let v_ecef = c_en * s.v_ned;
        for r in &mut self.receivers {
            let own;
            let epoch = match (r.antenna, r.sim.as_mut()) {
                (Antenna::Base(_), Some(sim)) => {
                    let p = r.base_ecef.unwrap_or(rx);
                    own = sim.epoch(t, &p, &Vector3::zeros())?;
                    &own
                }
                (Antenna::Second(lever_b), Some(sim)) => {
                    let lever = c_en * (s.q_nb * lever_b);
                    let v_lever = match r.previous_lever_ecef_m {
                        Some((t0, l0)) if s.t_s > t0 => (lever - l0) / (s.t_s - t0),
                        _ => Vector3::zeros(),
                    };
                    r.previous_lever_ecef_m = Some((s.t_s, lever));
                    let p = rx.vector() + lever;
                    own = sim.epoch(t, &Ecef::new(p[0], p[1], p[2]), &(v_ecef + v_lever))?;
                    &own
                }
                _ => vehicle,
            };
            write_obs_epoch(&mut r.out, &obs_epoch(&self.codes, epoch))
                .with_context(|| format!("writing {}", r.name))?;
        }
        Ok(())
    }

    /// Flushes every file.
    pub(super) fn flush(&mut self) -> anyhow::Result<()> {
        for r in &mut self.receivers {
            r.out
                .flush()
                .with_context(|| format!("writing {}", r.name))?;
        }
        Ok(())
    }
}
