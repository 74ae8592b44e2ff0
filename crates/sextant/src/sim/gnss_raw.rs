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

use alloc::collections::BTreeMap;
use alloc::format;
use alloc::vec::Vec;

use nalgebra::{Matrix3, Vector3};

use super::error::{check, SimError};
use super::rng::SimRng;
use crate::earth::{c_ne, Ecef};
use crate::gnss::atmosphere::{klobuchar_delay_m, saastamoinen_delay_m, KlobucharParams};
use crate::gnss::ephemeris::{geometric_range, orbit_constants, EphemerisStore};
use crate::gnss::spp::{Measurement, SignalKind};
use crate::gnss::{Constellation, GpsTime, SatId, SPEED_OF_LIGHT_M_S};
use crate::math::{asin, atan2, exp, floor, sin, sqrt};

/// Random stream of the receiver clock ([`SimRng::stream`]).
pub const STREAM_RAW_CLOCK: u64 = 6;
/// Random stream of the measurement noise, multipath and ambiguities.
pub const STREAM_RAW_NOISE: u64 = 7;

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
    /// A new carrier arc starts at this epoch (new ambiguity).
    pub loss_of_lock: bool,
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
    /// Truth: integer ambiguity, cycles.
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
        Ok(Self {
            eph,
            clock_rng: SimRng::stream(seed, STREAM_RAW_CLOCK),
            noise_rng: SimRng::stream(seed, STREAM_RAW_NOISE),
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
        let t_rx = t.add_seconds(self.bias_s);
        let cfg = self.config.clone();
        let c = SPEED_OF_LIGHT_M_S;
        let cne = c_ne(&lla);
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
                .map_or(0.0, |k| klobuchar_delay_m(&k, &lla, az, el, t_rx.sow()));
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
                let mp = cfg.multipath_sigma_m * arc.multipath_unit / sin_el;
                let clock_m = c * (self.bias_s - st.clock_s);
                let rng = &mut self.noise_rng;
                let pseudorange_m = rho_b
                    + clock_m
                    + c * tgd
                    + iono
                    + tropo
                    + mp
                    + cfg.code_sigma_m / sin_el * rng.normal();
                let carrier_cycles = (rho_b + clock_m - iono
                    + tropo
                    + arc.ambiguity_cycles * lambda
                    + cfg.phase_multipath_ratio * mp
                    + cfg.phase_sigma_m / sin_el * rng.normal())
                    / lambda;
                let doppler_hz = -(range_rate + c * (self.drift_s_s - st.clock_drift_s_s)) / lambda
                    + cfg.doppler_sigma_hz / sin_el * rng.normal();
                observations.push(RawObservation {
                    sat,
                    band,
                    frequency_hz: f,
                    pseudorange_m,
                    carrier_cycles,
                    doppler_hz,
                    cn0_dbhz: cfg.cn0_zenith_dbhz
                        - (cfg.cn0_zenith_dbhz - cfg.cn0_horizon_dbhz) * (1.0 - sin_el),
                    elevation_rad: el,
                    azimuth_rad: az,
                    loss_of_lock: new_arc,
                    truth_range_m: rho_b,
                    truth_range_rate_m_s: range_rate,
                    truth_sat_clock_s: st.clock_s,
                    truth_sat_clock_drift_s_s: st.clock_drift_s_s,
                    truth_group_delay_m: c * tgd,
                    truth_iono_m: iono,
                    truth_tropo_m: tropo,
                    truth_multipath_m: mp,
                    truth_ambiguity_cycles: arc.ambiguity_cycles,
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
                (*a, false)
            }
            _ => {
                let a = Arc {
                    ambiguity_cycles: floor(rng.uniform() * 2e6) - 1e6,
                    multipath_unit: rng.normal(),
                    last_epoch: epoch,
                };
                self.arcs.insert((sat, band), a);
                (a, true)
            }
        }
    }
}
