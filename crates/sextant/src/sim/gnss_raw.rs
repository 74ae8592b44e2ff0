//! GNSS raw measurements from broadcast ephemerides: per satellite and band, pseudorange,
//! carrier phase, Doppler and C/N0 for a receiver on a truth trajectory, for single-point and
//! tightly coupled positioning.
//!
//! # Model
//! The receiver clock is a two-state random walk (bias b, drift d): over a step Δt,
//! b ← b + d·Δt + w_b, d ← d + w_d with the process covariance
//! Q = [[q₁Δt + q₂Δt³/3, q₂Δt²/2], [q₂Δt²/2, q₂Δt]] (Brown & Hwang, *Introduction to Random
//! Signals and Applied Kalman Filtering*, §9.3; Allan coefficients h₀ = 2q₁, h₋₂ = q₂/(2π²)).
//! An epoch at true GPS time t is stamped with receiver time t_r = t + b.
//!
//! For each satellite with a usable ephemeris, the transmission time t_s = t − τ solves the
//! light-time equation c·τ = ρ(t − τ) + I + T by fixed-point iteration, ρ the Sagnac-corrected
//! range of [`geometric_range`] from the truth position at t to the satellite at t_s — the
//! model [`crate::gnss::spp`] inverts. Then, with δt_s the satellite clock (with the relativistic
//! term), TGD the broadcast group delay of the band, λ its wavelength:
//! * pseudorange P = ρ + c(b − δt_s) + c·TGD + I + T + M + ε_P,
//! * carrier phase Φ = (ρ + c(b − δt_s) − I + T + N·λ + m + ε_Φ)/λ cycles, N an integer
//!   constant over an arc (a new arc, with a new N and the loss-of-lock flag, starts when a
//!   satellite rises above the mask again),
//! * Doppler D = −(ρ̇ + c(d − δṫ_s))/λ + ε_D Hz, ρ̇ the rate of the Sagnac-corrected range
//!   (the ionosphere rate is neglected),
//! * C/N0 = C/N0₉₀ − (C/N0₉₀ − C/N0₀)(1 − sin E) dB-Hz.
//!
//! I is the Klobuchar delay at the receiver-time seconds of week scaled by (f_L1/f)², T the
//! Saastamoinen delay, both at the elevation of the satellite at t_s seen from the truth
//! position. Code multipath M is a per-arc first-order Gauss–Markov process of stationary
//! σ_M/sin E; carrier multipath m is that times a ratio. The white noises have σ/sin E
//! (σ the zenith value). Satellites below the elevation mask are not output.
//!
//! # Several receivers, slips and half cycles ([`CarrierConfig`])
//! A base station or a second antenna is a second generator over the same ephemerides and
//! seed with another receiver index ([`RawGnssSimulator::new_receiver`]): its clock, noise,
//! multipath and ambiguities are its own, while satellite orbits and clocks are the same
//! functions of time for every receiver, so double differences cancel them exactly (the
//! broadcast orbit is the truth here: orbit errors, whose double-differenced effect is about
//! baseline/range × orbit error, 0.25 mm at 5 km for 1 m, are not modelled). Klobuchar and
//! Saastamoinen delays are evaluated at each receiver's own position and elevation; on top of
//! them a per-satellite horizontal gradient of the vertical ionospheric delay,
//! g ~ N(0, σ_g²) per axis (σ_g in ppm: mm of delay per km), drawn from the seed alone and
//! therefore shared by every receiver, adds g·Δ_EN, Δ_EN the horizontal displacement from a
//! common origin, mapped to the slant by the single-layer mapping function
//! 1/√(1 − (R cos E/(R + 350 km))²): the between-receiver ionosphere decorrelates linearly with
//! their distance.
//!
//! Cycle slips happen at a mean rate per receiver (a Bernoulli trial per epoch): one arc of a
//! random satellite and band gains a random integer of ±1…±5 cycles, flagged with loss of
//! lock unless configured otherwise. A new arc's phase carries an extra half cycle for its
//! first seconds (a tracking loop locked before the navigation-data polarity is known), flagged
//! as [`RawObservation::half_cycle`] (RINEX LLI bit 1), then the half cycle is removed.

use alloc::collections::BTreeMap;
use alloc::format;
use alloc::vec::Vec;

use nalgebra::{Matrix3, Vector3};

use super::error::{check, SimError};
use super::rng::SimRng;
use crate::earth::local::c_enu_e;
use crate::earth::{c_ne, Ecef};
use crate::gnss::atmosphere::{klobuchar_delay_m, saastamoinen_delay_m, KlobucharParams};
use crate::gnss::ephemeris::{geometric_range, orbit_constants, EphemerisStore};
use crate::gnss::spp::{Measurement, SignalKind};
use crate::gnss::{Constellation, GpsTime, SatId, SPEED_OF_LIGHT_M_S};
use crate::math::{asin, atan2, cos, exp, floor, powf, sin, sqrt};

/// Random stream of the receiver clock ([`SimRng::stream`]).
pub const STREAM_RAW_CLOCK: u64 = 6;
/// Random stream of the measurement noise, multipath and ambiguities.
pub const STREAM_RAW_NOISE: u64 = 7;
/// Random stream of the cycle slips.
pub const STREAM_RAW_SLIP: u64 = 8;
/// Random stream of the ionospheric gradients (shared by every receiver of a seed).
pub const STREAM_RAW_IONO_GRADIENT: u64 = 9;
/// Receiver `r` draws its clock, noise and slips from the streams above plus
/// `r · RECEIVER_STREAM_STEP`.
pub const RECEIVER_STREAM_STEP: u64 = 16;

/// Height of the ionosphere's single layer for the slant mapping of the gradient, m.
const IONO_LAYER_HEIGHT_M: f64 = 350e3;
/// Earth radius of the single-layer mapping function, m.
const IONO_EARTH_RADIUS_M: f64 = 6_371e3;

/// GPS L1 frequency, the reference of the Klobuchar delay, Hz.
const F_L1_HZ: f64 = 1_575.42e6;

/// Receiver clock: initial state and random-walk intensities (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClockConfig {
    /// Initial bias, s.
    pub bias_s: f64,
    /// Initial drift, s/s.
    pub drift_s_s: f64,
    /// White-frequency intensity q₁ (bias random walk), s²/s.
    pub q_bias_s2_per_s: f64,
    /// Random-walk-frequency intensity q₂ (drift random walk), s²/s³.
    pub q_drift_s2_per_s3: f64,
}

impl Default for ClockConfig {
    /// 1 ms bias, 1e-8 s/s drift; a TCXO (h₀ = 2e-19 s, h₋₂ = 2e-20 /s, Brown & Hwang
    /// Table 9.1): q₁ = 1e-19 s²/s, q₂ = 2π²·2e-20 ≈ 3.95e-19 s²/s³.
    fn default() -> Self {
        Self {
            bias_s: 1e-3,
            drift_s_s: 1e-8,
            q_bias_s2_per_s: 1e-19,
            q_drift_s2_per_s3: 2.0 * core::f64::consts::PI * core::f64::consts::PI * 2e-20,
        }
    }
}

/// Configuration of the raw-measurement generator (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct RawConfig {
    /// Constellations to simulate (GPS and Galileo Keplerian ephemerides are supported).
    pub constellations: Vec<Constellation>,
    /// RINEX band digits to output for every satellite where defined (GPS 1, 2, 5; Galileo
    /// 1, 5, 7); a band without a frequency or broadcast group delay is skipped.
    pub bands: Vec<u8>,
    /// Elevation mask, rad.
    pub elevation_mask_rad: f64,
    /// Receiver clock.
    pub clock: ClockConfig,
    /// Klobuchar ionosphere, or `None` for none.
    pub klobuchar: Option<KlobucharParams>,
    /// Saastamoinen troposphere on/off.
    pub troposphere: bool,
    /// Code white noise at zenith, m (σ/sin E).
    pub code_sigma_m: f64,
    /// Carrier white noise at zenith, m.
    pub phase_sigma_m: f64,
    /// Doppler white noise at zenith, Hz.
    pub doppler_sigma_hz: f64,
    /// Code multipath stationary σ at zenith, m.
    pub multipath_sigma_m: f64,
    /// Multipath correlation time, s (0: white).
    pub multipath_tau_s: f64,
    /// Carrier multipath as a fraction of the code multipath.
    pub phase_multipath_ratio: f64,
    /// C/N0 at zenith, dB-Hz.
    pub cn0_zenith_dbhz: f64,
    /// C/N0 at the horizon, dB-Hz.
    pub cn0_horizon_dbhz: f64,
    /// Jammers (none by default): windows of lowered C/N0 on every satellite.
    pub jamming: Vec<JammingWindow>,
}

/// A broadband jammer: from `from` until `to` (true GPS time) the C/N0 of every satellite and
/// band falls by `cn0_drop_db`, and the code, carrier and Doppler white noise grow by
/// 10^(drop/20), the thermal-noise σ of a tracking loop scaling as 1/√(C/N0) (primer section
/// 5.2; Kaplan & Hegarty 2017, section 8.3.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JammingWindow {
    /// Start.
    pub from: GpsTime,
    /// End (exclusive).
    pub to: GpsTime,
    /// C/N0 drop, dB (≥ 0).
    pub cn0_drop_db: f64,
}

impl Default for RawConfig {
    /// GPS L1, 10° mask, default clock, no atmosphere, code 0.3 m, carrier 2 mm, Doppler
    /// 0.05 Hz, multipath 0.5 m with τ = 30 s and 1 % on the carrier, C/N0 48…35 dB-Hz.
    fn default() -> Self {
        Self {
            constellations: alloc::vec![Constellation::Gps],
            bands: alloc::vec![1],
            elevation_mask_rad: 10f64.to_radians(),
            clock: ClockConfig::default(),
            klobuchar: None,
            troposphere: false,
            code_sigma_m: 0.3,
            phase_sigma_m: 0.002,
            doppler_sigma_hz: 0.05,
            multipath_sigma_m: 0.5,
            multipath_tau_s: 30.0,
            phase_multipath_ratio: 0.01,
            cn0_zenith_dbhz: 48.0,
            cn0_horizon_dbhz: 35.0,
            jamming: Vec::new(),
        }
    }
}

/// A horizontal gradient field of the vertical ionospheric delay (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IonoGradient {
    /// 1-σ of each horizontal gradient component, ppm (mm of vertical L1 delay per km).
    pub sigma_ppm: f64,
    /// The common origin of the displacement, ECEF.
    pub origin: Ecef,
}

/// Carrier-phase events of one receiver and the shared ionospheric gradient (module docs);
/// the default has none of them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarrierConfig {
    /// Mean cycle slips per second of this receiver (0: none).
    pub cycle_slip_rate_hz: f64,
    /// Flag each slip with loss of lock (false: only the phase jump tells).
    pub cycle_slip_lli: bool,
    /// Seconds from the start of an arc during which its phase carries a half cycle (0: none).
    pub half_cycle_s: f64,
    /// The ionospheric gradient field, or `None`.
    pub iono_gradient: Option<IonoGradient>,
}

impl Default for CarrierConfig {
    fn default() -> Self {
        Self {
            cycle_slip_rate_hz: 0.0,
            cycle_slip_lli: true,
            half_cycle_s: 0.0,
            iono_gradient: None,
        }
    }
}

/// One satellite's measurements on one band, with the truth terms they were built from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RawObservation {
    /// Satellite.
    pub sat: SatId,
    /// RINEX band digit.
    pub band: u8,
    /// Carrier frequency, Hz.
    pub frequency_hz: f64,
    /// Pseudorange, m.
    pub pseudorange_m: f64,
    /// Carrier phase, cycles.
    pub carrier_cycles: f64,
    /// Doppler, Hz (positive when approaching).
    pub doppler_hz: f64,
    /// Carrier-to-noise density, dB-Hz.
    pub cn0_dbhz: f64,
    /// Elevation, rad.
    pub elevation_rad: f64,
    /// Azimuth from north, rad (0…2π).
    pub azimuth_rad: f64,
    /// A new carrier arc starts at this epoch (new ambiguity), or a flagged cycle slip.
    pub loss_of_lock: bool,
    /// The phase carries an unresolved half cycle (RINEX LLI bit 1).
    pub half_cycle: bool,
    /// Truth: a cycle slip happened at this epoch (flagged or not).
    pub truth_cycle_slip: bool,
    /// Truth: Sagnac-corrected geometric range, m.
    pub truth_range_m: f64,
    /// Truth: range rate, m/s.
    pub truth_range_rate_m_s: f64,
    /// Truth: satellite clock with relativistic term, s.
    pub truth_sat_clock_s: f64,
    /// Truth: satellite clock drift, s/s.
    pub truth_sat_clock_drift_s_s: f64,
    /// Truth: broadcast group delay applied to the code (c·TGD), m.
    pub truth_group_delay_m: f64,
    /// Truth: ionospheric group delay on this band, m.
    pub truth_iono_m: f64,
    /// Truth: tropospheric delay, m.
    pub truth_tropo_m: f64,
    /// Truth: code multipath, m.
    pub truth_multipath_m: f64,
    /// Truth: ambiguity, cycles (an integer, plus ½ while [`Self::half_cycle`]).
    pub truth_ambiguity_cycles: f64,
}

impl RawObservation {
    /// The observation as an input of [`crate::gnss::spp::solve`].
    pub fn to_measurement(&self) -> Measurement {
        Measurement {
            sat: self.sat,
            pseudorange_m: self.pseudorange_m,
            signal: SignalKind::Single { band: self.band },
            frequency_hz: self.frequency_hz,
            doppler_hz: Some(self.doppler_hz),
            phase_cycles: Some(self.carrier_cycles),
            loss_of_lock: self.loss_of_lock,
        }
    }
}

/// One epoch of raw measurements.
#[derive(Debug, Clone, PartialEq)]
pub struct RawEpoch {
    /// Receiver time stamp t_r = t + b.
    pub t_rx: GpsTime,
    /// Truth: receiver clock bias b, s.
    pub truth_clock_bias_s: f64,
    /// Truth: receiver clock drift d, s/s.
    pub truth_clock_drift_s_s: f64,
    /// The satellites above the mask, by satellite then band.
    pub observations: Vec<RawObservation>,
}

/// Per-arc state of one satellite and band.
#[derive(Debug, Clone, Copy)]
struct Arc {
    ambiguity_cycles: f64,
    multipath_unit: f64,
    last_epoch: u64,
    /// Seconds since the arc started.
    age_s: f64,
    /// A cycle slip is pending for this arc's next epoch.
    slipped: bool,
}

/// Generator of raw measurements, epoch by epoch, from a broadcast-ephemeris store.
#[derive(Debug, Clone)]
pub struct RawGnssSimulator<'a> {
    eph: &'a EphemerisStore,
    config: RawConfig,
    clock_rng: SimRng,
    noise_rng: SimRng,
    bias_s: f64,
    drift_s_s: f64,
    last_t: Option<GpsTime>,
    dt_s: f64,
    epoch: u64,
    arcs: BTreeMap<(SatId, u8), Arc>,
    carrier: CarrierConfig,
    slip_rng: SimRng,
    seed: u64,
    /// East and north gradients per satellite (drawn once from the seed).
    gradients: BTreeMap<SatId, (f64, f64)>,
}

/// The number of PRNs searched per constellation.
fn max_prn(system: Constellation) -> u8 {
    match system {
        Constellation::Galileo => 36,
        _ => 32,
    }
}

/// Every satellite of `constellations` with a usable record in `eph` at `t`.
pub(crate) fn usable_satellites<'e>(
    eph: &'e EphemerisStore,
    constellations: &'e [Constellation],
    t: &'e GpsTime,
) -> impl Iterator<Item = (SatId, &'e crate::gnss::ephemeris::Ephemeris)> + 'e {
    constellations.iter().flat_map(move |&system| {
        (1..=max_prn(system)).filter_map(move |prn| {
            let sat = SatId::new(system, prn).ok()?;
            eph.select(sat, t).ok().map(|e| (sat, e))
        })
    })
}

/// Azimuth (0…2π from north) and elevation (rad) of `sat` seen from `rx`, with `cne` the
/// receiver's C_ne.
pub(crate) fn az_el(cne: &Matrix3<f64>, rx: &Ecef, sat: &Ecef) -> (f64, f64) {
    let d = sat.vector() - rx.vector();
    let los_ned = cne * (d / d.norm());
    let az = atan2(los_ned[1], los_ned[0]);
    let az = if az < 0.0 {
        az + 2.0 * core::f64::consts::PI
    } else {
        az
    };
    (az, asin(-los_ned[2]))
}

impl<'a> RawGnssSimulator<'a> {
    /// A generator over `eph` with `config`, random streams from `seed`.
    ///
    /// Errors: a non-finite or out-of-range parameter, an unsupported constellation (only
    /// GPS and Galileo), a band none of them has, or an empty store.
    pub fn new(eph: &'a EphemerisStore, config: RawConfig, seed: u64) -> Result<Self, SimError> {
        Self::new_receiver(eph, config, CarrierConfig::default(), seed, 0)
    }

    /// Receiver number `receiver` of a scenario (0 is the one of [`Self::new`]): its own clock,
    /// noise and slip streams, the gradients of `seed`, and the events of `carrier`.
    ///
    /// Errors: as [`Self::new`], and a negative or non-finite slip rate, half-cycle time or
    /// gradient σ.
    pub fn new_receiver(
        eph: &'a EphemerisStore,
        config: RawConfig,
        carrier: CarrierConfig,
        seed: u64,
        receiver: u64,
    ) -> Result<Self, SimError> {
        for (name, v) in [
            ("cycle_slip_rate_hz", carrier.cycle_slip_rate_hz),
            ("half_cycle_s", carrier.half_cycle_s),
            (
                "iono_gradient.sigma_ppm",
                carrier.iono_gradient.map_or(0.0, |g| g.sigma_ppm),
            ),
        ] {
            check(name, v, v >= 0.0, "a non-negative value")?;
        }
        let c = &config;
        check(
            "elevation_mask_rad",
            c.elevation_mask_rad,
            (0.0..1.5).contains(&c.elevation_mask_rad),
            "0 ≤ mask < 86°",
        )?;
        for (name, v) in [
            ("clock.bias_s", c.clock.bias_s),
            ("clock.drift_s_s", c.clock.drift_s_s),
        ] {
            check(name, v, true, "a finite value")?;
        }
        for (name, v) in [
            ("clock.q_bias_s2_per_s", c.clock.q_bias_s2_per_s),
            ("clock.q_drift_s2_per_s3", c.clock.q_drift_s2_per_s3),
            ("code_sigma_m", c.code_sigma_m),
            ("phase_sigma_m", c.phase_sigma_m),
            ("doppler_sigma_hz", c.doppler_sigma_hz),
            ("multipath_sigma_m", c.multipath_sigma_m),
            ("multipath_tau_s", c.multipath_tau_s),
            ("phase_multipath_ratio", c.phase_multipath_ratio),
        ] {
            check(name, v, v >= 0.0, "a non-negative value")?;
        }
        check("cn0_zenith_dbhz", c.cn0_zenith_dbhz, true, "a finite value")?;
        check(
            "cn0_horizon_dbhz",
            c.cn0_horizon_dbhz,
            true,
            "a finite value",
        )?;
        for s in &c.constellations {
            if !matches!(s, Constellation::Gps | Constellation::Galileo) {
                return Err(SimError::InvalidField {
                    item: "gnss_raw".into(),
                    field: "constellations",
                    problem: format!("{} is not supported; expected GPS or Galileo", s.name()),
                });
            }
        }
        for &band in &c.bands {
            if !c
                .constellations
                .iter()
                .any(|s| s.band_frequency_hz(band, None).is_some())
            {
                return Err(SimError::InvalidField {
                    item: "gnss_raw".into(),
                    field: "bands",
                    problem: format!(
                        "band {band} exists in none of the constellations; expected a RINEX \
                         band digit such as 1, 2, 5 (GPS) or 1, 5, 7 (Galileo)"
                    ),
                });
            }
        }
        if eph.is_empty() || c.constellations.is_empty() || c.bands.is_empty() {
            return Err(SimError::InvalidField {
                item: "gnss_raw".into(),
                field: "nav",
                problem: "no ephemerides, constellations or bands; expected at least one each"
                    .into(),
            });
        }
        let step = receiver.wrapping_mul(RECEIVER_STREAM_STEP);
        Ok(Self {
            eph,
            clock_rng: SimRng::stream(seed, STREAM_RAW_CLOCK.wrapping_add(step)),
            noise_rng: SimRng::stream(seed, STREAM_RAW_NOISE.wrapping_add(step)),
            slip_rng: SimRng::stream(seed, STREAM_RAW_SLIP.wrapping_add(step)),
            carrier,
            seed,
            gradients: BTreeMap::new(),
            bias_s: c.clock.bias_s,
            drift_s_s: c.clock.drift_s_s,
            config,
            last_t: None,
            dt_s: 0.0,
            epoch: 0,
            arcs: BTreeMap::new(),
        })
    }

    /// Advances the receiver clock to `t` (two-state random walk, exact discretisation).
    fn advance_clock(&mut self, t: &GpsTime) {
        let Some(last) = self.last_t else { return };
        let dt = t.diff(&last).max(0.0);
        self.dt_s = dt;
        let (q1, q2) = (
            self.config.clock.q_bias_s2_per_s,
            self.config.clock.q_drift_s2_per_s3,
        );
        // Cholesky factor of Q.
        let q11 = q1 * dt + q2 * dt * dt * dt / 3.0;
        let q12 = q2 * dt * dt / 2.0;
        let q22 = q2 * dt;
        let l11 = sqrt(q11.max(0.0));
        let l21 = if l11 > 0.0 { q12 / l11 } else { 0.0 };
        let l22 = sqrt((q22 - l21 * l21).max(0.0));
        let (n1, n2) = (self.clock_rng.normal(), self.clock_rng.normal());
        self.bias_s += self.drift_s_s * dt + l11 * n1;
        self.drift_s_s += l21 * n1 + l22 * n2;
    }

    /// The measurements at true GPS time `t` of a receiver at `rx` (ECEF, m) moving at
    /// `v_ecef_m_s`. Epochs must come in non-decreasing time order.
    ///
    /// Errors: no satellite of the configured constellations has a usable ephemeris at `t`
    /// (the time is outside the ephemerides' validity, ±2 h around each toe for GPS, ±4 h for
    /// Galileo), or `rx` has no geodetic position.
    pub fn epoch(
        &mut self,
        t: &GpsTime,
        rx: &Ecef,
        v_ecef_m_s: &Vector3<f64>,
    ) -> Result<RawEpoch, SimError> {
        let lla = rx.to_lla().map_err(|source| SimError::Earth {
            t_s: t.sow(),
            source,
        })?;
        self.advance_clock(t);
        self.last_t = Some(*t);
        self.epoch += 1;
        self.draw_slip();
        let t_rx = t.add_seconds(self.bias_s);
        let cfg = self.config.clone();
        let c = SPEED_OF_LIGHT_M_S;
        let cne = c_ne(&lla);
        let displacement_en_m = self.carrier.iono_gradient.and_then(|g| {
            let origin = g.origin.to_lla().ok()?;
            let d = c_enu_e(&origin) * (rx.vector() - g.origin.vector());
            Some((d[0], d[1]))
        });
        let t_s = t.seconds_since_epoch();
        let jam_db: f64 = (cfg.jamming.iter())
            .filter(|j| (j.from.seconds_since_epoch()..j.to.seconds_since_epoch()).contains(&t_s))
            .map(|j| j.cn0_drop_db)
            .sum();
        let noise = powf(10.0, jam_db / 20.0);
        let mut any_ephemeris = false;
        let mut observations = Vec::new();
        for (sat, e) in usable_satellites(self.eph, &cfg.constellations, t) {
            let (_, omega_e) = orbit_constants(sat.system);
            let system = sat.system;
            any_ephemeris = true;
            // Geometry at the transmission time without atmosphere first.
            let mut tau = 0.075;
            let mut state = e.state(&t.add_seconds(-tau));
            let mut rho = 0.0;
            for _ in 0..8 {
                rho = geometric_range(&state.pos, rx, omega_e).0;
                tau = rho / c;
                state = e.state(&t.add_seconds(-tau));
            }
            let (az, el) = az_el(&cne, rx, &state.pos);
            if el < cfg.elevation_mask_rad {
                for band in &cfg.bands {
                    self.arcs.remove(&(sat, *band));
                }
                continue;
            }
            let sin_el = sin(el);
            let tropo = if cfg.troposphere {
                saastamoinen_delay_m(&lla, el)
            } else {
                0.0
            };
            let iono_l1 = cfg
                .klobuchar
                .map_or(0.0, |k| klobuchar_delay_m(&k, &lla, az, el, t_rx.sow()))
                + displacement_en_m.map_or(0.0, |d| self.gradient_delay_m(sat, d, el));
            for &band in &cfg.bands {
                let (Some(f), Some(tgd)) =
                    (system.band_frequency_hz(band, None), e.group_delay_s(band))
                else {
                    continue;
                };
                let lambda = c / f;
                let iono = iono_l1 * (F_L1_HZ / f) * (F_L1_HZ / f);
                // Light time with the code's group delays, then the state at t_s.
                let mut st = state;
                let mut rho_b = rho;
                for _ in 0..3 {
                    st = e.state(&t.add_seconds(-(rho_b + iono + tropo) / c));
                    rho_b = geometric_range(&st.pos, rx, omega_e).0;
                }
                let (_, u) = geometric_range(&st.pos, rx, omega_e);
                let w = omega_e / c;
                let (xs, ys) = (st.pos.x(), st.pos.y());
                let (vxs, vys) = (st.vel_ecef_m_s[0], st.vel_ecef_m_s[1]);
                let range_rate = u.dot(&(st.vel_ecef_m_s - v_ecef_m_s))
                    + w * (vxs * rx.y() + xs * v_ecef_m_s[1] - vys * rx.x() - ys * v_ecef_m_s[0]);
                let (arc, new_arc) = self.arc(sat, band);
                let half_cycle = arc.age_s < self.carrier.half_cycle_s;
                let ambiguity_cycles = arc.ambiguity_cycles + if half_cycle { 0.5 } else { 0.0 };
                let mp = cfg.multipath_sigma_m * arc.multipath_unit / sin_el;
                let clock_m = c * (self.bias_s - st.clock_s);
                let rng = &mut self.noise_rng;
                let pseudorange_m = rho_b
                    + clock_m
                    + c * tgd
                    + iono
                    + tropo
                    + mp
                    + noise * cfg.code_sigma_m / sin_el * rng.normal();
                let carrier_cycles = (rho_b + clock_m - iono
                    + tropo
                    + ambiguity_cycles * lambda
                    + cfg.phase_multipath_ratio * mp
                    + noise * cfg.phase_sigma_m / sin_el * rng.normal())
                    / lambda;
                let doppler_hz = -(range_rate + c * (self.drift_s_s - st.clock_drift_s_s)) / lambda
                    + noise * cfg.doppler_sigma_hz / sin_el * rng.normal();
                observations.push(RawObservation {
                    sat,
                    band,
                    frequency_hz: f,
                    pseudorange_m,
                    carrier_cycles,
                    doppler_hz,
                    cn0_dbhz: cfg.cn0_zenith_dbhz
                        - (cfg.cn0_zenith_dbhz - cfg.cn0_horizon_dbhz) * (1.0 - sin_el)
                        - jam_db,
                    elevation_rad: el,
                    azimuth_rad: az,
                    loss_of_lock: new_arc || (arc.slipped && self.carrier.cycle_slip_lli),
                    half_cycle,
                    truth_cycle_slip: arc.slipped,
                    truth_range_m: rho_b,
                    truth_range_rate_m_s: range_rate,
                    truth_sat_clock_s: st.clock_s,
                    truth_sat_clock_drift_s_s: st.clock_drift_s_s,
                    truth_group_delay_m: c * tgd,
                    truth_iono_m: iono,
                    truth_tropo_m: tropo,
                    truth_multipath_m: mp,
                    truth_ambiguity_cycles: ambiguity_cycles,
                });
            }
        }
        if !any_ephemeris {
            let span = self.eph.toe_span().map_or_else(
                || "none".into(),
                |(a, b)| {
                    format!(
                        "week {} {:.0} s … week {} {:.0} s",
                        a.week(),
                        a.sow(),
                        b.week(),
                        b.sow()
                    )
                },
            );
            return Err(SimError::InvalidField {
                item: "gnss_raw".into(),
                field: "start_gps_week/start_gps_sow",
                problem: format!(
                    "epoch GPS week {} {:.3} s is outside the validity of every broadcast \
                     ephemeris (toe span {span}; GPS records are valid ±2 h around toe, \
                     Galileo ±4 h); expected a scenario time within the navigation file",
                    t.week(),
                    t.sow()
                ),
            });
        }
        Ok(RawEpoch {
            t_rx,
            truth_clock_bias_s: self.bias_s,
            truth_clock_drift_s_s: self.drift_s_s,
            observations,
        })
    }

    /// With probability rate·Δt, a cycle slip of ±1…±5 cycles on one random arc, applied at
    /// that arc's next measurement.
    fn draw_slip(&mut self) {
        let p = self.carrier.cycle_slip_rate_hz * self.dt_s;
        if p <= 0.0 || self.arcs.is_empty() || self.slip_rng.uniform() >= p {
            return;
        }
        let n = self.arcs.len();
        let index = ((self.slip_rng.uniform() * n as f64) as usize).min(n - 1);
        let cycles = 1.0 + floor(self.slip_rng.uniform() * 5.0);
        let sign = if self.slip_rng.uniform() < 0.5 {
            -1.0
        } else {
            1.0
        };
        if let Some(arc) = self.arcs.values_mut().nth(index) {
            arc.ambiguity_cycles += sign * cycles;
            arc.slipped = true;
        }
    }

    /// The slant L1 delay of the gradient field (module docs) of `sat` at a horizontal
    /// displacement `d_en_m` from its origin and elevation `el` (rad), m.
    fn gradient_delay_m(&mut self, sat: SatId, d_en_m: (f64, f64), el: f64) -> f64 {
        let Some(g) = self.carrier.iono_gradient else {
            return 0.0;
        };
        let seed = self.seed;
        let (g_e, g_n) = *self.gradients.entry(sat).or_insert_with(|| {
            let key = (u64::from(u32::from(sat.system.letter())) << 8) | u64::from(sat.prn);
            let mut rng = SimRng::stream(seed, STREAM_RAW_IONO_GRADIENT ^ (key << 32));
            let sigma = g.sigma_ppm * 1e-6;
            (sigma * rng.normal(), sigma * rng.normal())
        });
        let x = IONO_EARTH_RADIUS_M * cos(el) / (IONO_EARTH_RADIUS_M + IONO_LAYER_HEIGHT_M);
        (g_e * d_en_m.0 + g_n * d_en_m.1) / sqrt(1.0 - x * x)
    }

    /// The arc of `sat`/`band` at the current epoch (advancing its multipath), and whether it
    /// starts now.
    fn arc(&mut self, sat: SatId, band: u8) -> (Arc, bool) {
        let epoch = self.epoch;
        let dt = self.dt_s;
        let tau = self.config.multipath_tau_s;
        let rng = &mut self.noise_rng;
        match self.arcs.get_mut(&(sat, band)) {
            Some(a) if a.last_epoch + 1 == epoch => {
                let phi = if tau > 0.0 { exp(-dt / tau) } else { 0.0 };
                a.multipath_unit = phi * a.multipath_unit + sqrt(1.0 - phi * phi) * rng.normal();
                a.last_epoch = epoch;
                a.age_s += dt;
                let out = *a;
                a.slipped = false;
                (out, false)
            }
            _ => {
                let a = Arc {
                    ambiguity_cycles: floor(rng.uniform() * 2e6) - 1e6,
                    multipath_unit: rng.normal(),
                    last_epoch: epoch,
                    age_s: 0.0,
                    slipped: false,
                };
                self.arcs.insert((sat, band), a);
                (a, true)
            }
        }
    }
}
