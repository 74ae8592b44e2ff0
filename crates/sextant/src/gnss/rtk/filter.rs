//! The RTK extended Kalman filter (primer §1.5.3 and §2.8; the formulation follows Takasu &
//! Yasuda 2009, "Development of the low-cost RTK-GPS receiver with an open source program
//! package RTKLIB", ISGNSS, §3).
//!
//! State: the rover's ECEF position (m) and one single-differenced (rover − base) float
//! ambiguity per satellite and carrier, in cycles. Measurements, per constellation and carrier:
//! double differences against the highest satellite (the pivot) of the phase (m) and of the
//! pseudorange (m),
//! ∇Δφ·λ = ∇Δρ + ∇ΔT + λ·(N_i − N_pivot) + ε and ∇ΔP = ∇Δρ + ∇ΔT + ε,
//! with ρ the Sagnac-corrected range to the satellite at its transmission time for each
//! receiver, T the hydrostatic tropospheric delay ([`super::troposphere`]) and the ionosphere neglected (short baselines). The
//! single differences have variance 2·(a² + b²/sin²E) (phase; code ×(code/phase ratio)²); the
//! double differences of one group share their pivot's, which gives the full covariance.
//!
//! Kinematic: the position restarts at every epoch from the rover's single-point fix with a
//! wide variance, the ambiguities carry the information from epoch to epoch. Static: the
//! position is a constant. Ambiguities restart on a cycle slip ([`super::slip`]) or after an
//! outage. After each update the double-differenced ambiguities are resolved by LAMBDA
//! ([`super::lambda`]); the fix is accepted when the ratio test passes, else, with partial
//! resolution, the lowest satellite is dropped and the test repeated. The fixed baseline is
//! b̌ = b̂ − Q_bâ·Q_â⁻¹·(â − ǎ) (Teunissen 1995, eq. 3). Fix-and-hold feeds an accepted fix back
//! into the float filter as a tight pseudo-measurement.

use alloc::vec::Vec;

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use super::lambda::lambda;
use super::slip::{SlipDetector, SlipThresholds};
use super::troposphere::hydrostatic_delay_m;
use super::{RawObs, RtkError, N_FREQ};
use crate::earth::{c_ne, Ecef, Lla};
use crate::gnss::ephemeris::{geometric_range, orbit_constants, transmit_state, EphemerisStore};
use crate::gnss::signals::{Constellation, SatId, SPEED_OF_LIGHT_M_S};
use crate::gnss::time::GpsTime;
use crate::math::{abs, asin, exp, sin};
use crate::stats::chi_square_quantile;

/// How the rover's position evolves between epochs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dynamics {
    /// Free motion: a new position at every epoch.
    Kinematic,
    /// A fixed antenna: one position for the whole run.
    Static,
}

/// Options of [`RtkFilter`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RtkOptions {
    /// Position dynamics.
    pub dynamics: Dynamics,
    /// Carriers used: 1 (primary band) or 2 (primary and secondary).
    pub n_freq: usize,
    /// Satellites below this elevation (at the rover) are not used, rad.
    pub elevation_mask_rad: f64,
    /// Carriers with a lower C/N₀ at either receiver are not used, dB-Hz (0: no mask).
    pub snr_mask_dbhz: f64,
    /// Ratio-test threshold (second-best over best squared norm).
    pub ratio_threshold: f64,
    /// Partial ambiguity resolution: drop the lowest satellite and retry when the test fails.
    pub partial_ar: bool,
    /// Feed accepted fixes back into the float filter.
    pub fix_and_hold: bool,
    /// Fewest double-differenced ambiguities a fix may rest on.
    pub min_fix_ambiguities: usize,
    /// Epochs an ambiguity must have been updated without a break (slip, new satellite, a
    /// missing phase) before it takes part in integer resolution.
    pub min_lock_epochs: u32,
    /// Probability of the post-fix residual test: a fix is rejected when the χ² of the fixed
    /// solution's phase residuals exceeds this quantile (0: no test).
    pub fix_validation_probability: f64,
    /// Correlation time of the code errors (multipath), s: the code variance is inflated by
    /// (1 + ρ)/(1 − ρ), ρ = exp(−Δt/τ), so that a run of correlated code errors carries no
    /// more information than it holds (0: white code errors).
    pub code_correlation_s: f64,
    /// Phase noise: elevation-independent term a, m.
    pub phase_sigma_a_m: f64,
    /// Phase noise: elevation-dependent term b, m (σ² = a² + b²/sin²E).
    pub phase_sigma_b_m: f64,
    /// Code noise over phase noise.
    pub code_phase_ratio: f64,
    /// Random walk of the float ambiguities, cycles/√s.
    pub ambiguity_noise_cycles_per_sqrt_s: f64,
    /// 1-σ of a (re)started position, m.
    pub initial_position_sigma_m: f64,
    /// 1-σ of a (re)started ambiguity, cycles.
    pub initial_ambiguity_sigma_cycles: f64,
    /// 1-σ of the fix-and-hold pseudo-measurement, cycles.
    pub hold_sigma_cycles: f64,
    /// Phase double differences whose innovation exceeds this are rejected, m.
    pub max_innovation_m: f64,
    /// An ambiguity unobserved for longer than this restarts, s.
    pub max_outage_s: f64,
    /// Apply the hydrostatic troposphere ([`super::troposphere`]) to both receivers.
    pub troposphere: bool,
    /// Cycle-slip detector thresholds.
    pub slips: SlipThresholds,
}

/// Fewest satellites (besides the pivots) whose double-differenced ambiguities a fix rests on.
pub const MIN_FIX_SATELLITES: usize = 4;
/// Default [`RtkOptions::min_lock_epochs`].
pub const DEFAULT_MIN_LOCK_EPOCHS: u32 = 5;
/// Default [`RtkOptions::fix_validation_probability`].
pub const DEFAULT_FIX_VALIDATION_PROBABILITY: f64 = 0.999;

impl Default for RtkOptions {
    /// Kinematic, dual frequency, 15° mask, no SNR mask, ratio 3, partial resolution on,
    /// fix-and-hold off, a = b = 3 mm, code/phase 100, 10⁻⁴ cycles/√s, 30 m and 30 cycles
    /// initial σ, hold σ 0.001 cycles, 30 m innovation gate, 150 s outage (the defaults of
    /// RTKLIB 2.4.3 where it has the option).
    fn default() -> Self {
        Self {
            dynamics: Dynamics::Kinematic,
            n_freq: 2,
            elevation_mask_rad: 15f64.to_radians(),
            snr_mask_dbhz: 0.0,
            ratio_threshold: 3.0,
            partial_ar: true,
            fix_and_hold: false,
            min_fix_ambiguities: 3,
            min_lock_epochs: DEFAULT_MIN_LOCK_EPOCHS,
            fix_validation_probability: DEFAULT_FIX_VALIDATION_PROBABILITY,
            code_correlation_s: 0.0,
            phase_sigma_a_m: 0.003,
            phase_sigma_b_m: 0.003,
            code_phase_ratio: 100.0,
            ambiguity_noise_cycles_per_sqrt_s: 1e-4,
            initial_position_sigma_m: 30.0,
            initial_ambiguity_sigma_cycles: 30.0,
            hold_sigma_cycles: 0.001,
            max_innovation_m: 30.0,
            max_outage_s: 150.0,
            troposphere: true,
            slips: SlipThresholds::default(),
        }
    }
}

impl RtkOptions {
    /// Checks every option's range.
    pub fn validate(&self) -> Result<(), RtkError> {
        let bad = |what, value: f64, expected| {
            Err(RtkError::InvalidOption {
                what,
                value,
                expected,
            })
        };
        if !(1..=N_FREQ).contains(&self.n_freq) {
            return bad("n_freq", self.n_freq as f64, "1 or 2");
        }
        if !(0.0..core::f64::consts::FRAC_PI_2).contains(&self.elevation_mask_rad) {
            return bad("elevation_mask_rad", self.elevation_mask_rad, "in [0, π/2)");
        }
        let positive = [
            ("ratio_threshold", self.ratio_threshold),
            ("phase_sigma_a_m", self.phase_sigma_a_m),
            ("code_phase_ratio", self.code_phase_ratio),
            ("initial_position_sigma_m", self.initial_position_sigma_m),
            (
                "initial_ambiguity_sigma_cycles",
                self.initial_ambiguity_sigma_cycles,
            ),
            ("hold_sigma_cycles", self.hold_sigma_cycles),
            ("max_innovation_m", self.max_innovation_m),
            ("max_outage_s", self.max_outage_s),
        ];
        for (what, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return bad(what, v, "finite and positive");
            }
        }
        let non_negative = [
            ("snr_mask_dbhz", self.snr_mask_dbhz),
            ("code_correlation_s", self.code_correlation_s),
            ("phase_sigma_b_m", self.phase_sigma_b_m),
            ("ambiguity_noise", self.ambiguity_noise_cycles_per_sqrt_s),
        ];
        for (what, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return bad(what, v, "finite and non-negative");
            }
        }
        let p = self.fix_validation_probability;
        if !(0.0..1.0).contains(&p) {
            return bad("fix_validation_probability", p, "in [0, 1)");
        }
        if self.min_fix_ambiguities < 1 {
            return bad("min_fix_ambiguities", 0.0, "at least 1");
        }
        Ok(())
    }
}

/// One epoch's inputs.
#[derive(Debug, Clone, Copy)]
pub struct EpochInput<'a> {
    /// Receiver time of the epoch (rover and base epochs matched to it).
    pub time: GpsTime,
    /// The rover's observations.
    pub rover: &'a [RawObs],
    /// The base's observations at its epoch nearest `time`.
    pub base: &'a [RawObs],
    /// Receiver time of the base epoch (its tag may differ from the rover's by milliseconds:
    /// each receiver's ranges are computed at its own tag).
    pub base_time: GpsTime,
    /// The base antenna's position, ECEF.
    pub base_position: Ecef,
    /// A rover position within some metres (its single-point fix): the linearization point
    /// and, in kinematic mode, the position the epoch starts from.
    pub rover_approx: Ecef,
}

/// Whether the ambiguities of an epoch are integers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FixStatus {
    /// Ambiguities fixed (ratio test passed).
    Fixed,
    /// Float ambiguities.
    Float,
}

/// One epoch's relative position.
#[derive(Debug, Clone, PartialEq)]
pub struct RtkSolution {
    /// The epoch.
    pub time: GpsTime,
    /// Rover position (fixed when [`FixStatus::Fixed`], else float), ECEF.
    pub position: Ecef,
    /// Its covariance, ECEF, m².
    pub covariance_ecef_m2: Matrix3<f64>,
    /// The float solution, ECEF.
    pub float_position: Ecef,
    /// Fixed or float.
    pub status: FixStatus,
    /// Ratio-test statistic of the last resolution attempt (0 if none).
    pub ratio: f64,
    /// Satellites in the double differences.
    pub n_sat: usize,
    /// Double-differenced ambiguities fixed (0 for float).
    pub n_fixed: usize,
    /// Ambiguities restarted at this epoch (cycle slips, new satellites).
    pub n_restarted: usize,
}

/// A satellite seen by both receivers above the masks, with its geometry.
struct Common {
    sat: SatId,
    elevation_rad: f64,
    rover_sat_pos: Ecef,
    omega_e: f64,
    /// Base range and troposphere, m.
    base_range_m: f64,
    /// Per carrier: SD phase (cycles), SD code (m), wavelength (m), when usable.
    carriers: [Option<(f64, f64, f64)>; N_FREQ],
    /// Slips of either receiver, per carrier.
    slipped: [bool; N_FREQ],
}

/// A double-difference group: one constellation and carrier, its pivot and the others.
struct Group {
    pivot: usize,
    others: Vec<usize>,
    freq: usize,
}

/// The state slot of one float ambiguity.
#[derive(Debug, Clone, Copy)]
struct Slot {
    sat: SatId,
    freq: usize,
    last_seen: GpsTime,
    /// Epochs updated since the ambiguity (re)started.
    lock_epochs: u32,
}

/// The RTK filter: state, covariance, ambiguity slots and the two receivers' slip detectors.
pub struct RtkFilter {
    options: RtkOptions,
    store_x: DVector<f64>,
    store_p: DMatrix<f64>,
    slots: Vec<Option<Slot>>,
    rover_slips: SlipDetector,
    base_slips: SlipDetector,
    previous: Option<GpsTime>,
    position_started: bool,
}

fn az_el(rx: &Ecef, rx_lla: &Lla, sat: &Ecef) -> f64 {
    let d = sat.vector() - rx.vector();
    let ned = c_ne(rx_lla) * (d / d.norm());
    asin(-ned[2])
}

/// SD variance of one carrier at elevation `el`, m² (phase; code is ×ratio² and ×
/// `code_inflation`).
fn sd_variance_m2(o: &RtkOptions, el: f64, code: bool, code_inflation: f64) -> f64 {
    let s = sin(el).max(0.05);
    let f = if code { o.code_phase_ratio } else { 1.0 };
    let (a, b) = (f * o.phase_sigma_a_m, f * o.phase_sigma_b_m);
    let var = 2.0 * (a * a + b * b / (s * s));
    if code {
        var * code_inflation
    } else {
        var
    }
}

/// The factor (1 + ρ)/(1 − ρ), ρ = exp(−Δt/τ), by which a first-order Gauss–Markov error of
/// correlation time τ sampled every Δt inflates the variance of a mean over many samples
/// against white noise of the same variance (the variance of the mean of an AR(1) sequence,
/// Box & Jenkins 1976, §2.1); 1 for white errors (τ = 0) or no interval yet.
fn correlation_inflation(tau_s: f64, dt_s: f64) -> f64 {
    if tau_s <= 0.0 || dt_s <= 0.0 {
        return 1.0;
    }
    let rho = exp(-dt_s / tau_s);
    (1.0 + rho) / (1.0 - rho)
}

impl RtkFilter {
    /// A filter with no state; errors if an option is out of range.
    pub fn new(options: RtkOptions) -> Result<Self, RtkError> {
        options.validate()?;
        Ok(Self {
            options,
            store_x: DVector::zeros(3),
            store_p: DMatrix::zeros(3, 3),
            slots: Vec::new(),
            rover_slips: SlipDetector::new(),
            base_slips: SlipDetector::new(),
            previous: None,
            position_started: false,
        })
    }

    /// The options.
    pub fn options(&self) -> &RtkOptions {
        &self.options
    }

    fn slot_of(&self, sat: SatId, freq: usize) -> Option<usize> {
        self.slots
            .iter()
            .position(|s| s.is_some_and(|s| s.sat == sat && s.freq == freq))
    }

    /// Frees state `i` (3 + slot): zero value and covariance.
    fn clear_state(&mut self, i: usize) {
        self.store_x[i] = 0.0;
        self.store_p.row_mut(i).fill(0.0);
        self.store_p.column_mut(i).fill(0.0);
    }

    /// (Re)starts state `i` at `value` with variance `var`, uncorrelated.
    fn start_state(&mut self, i: usize, value: f64, var: f64) {
        self.clear_state(i);
        self.store_x[i] = value;
        self.store_p[(i, i)] = var;
    }

    /// A free slot (growing the state when none is), returning its state index.
    fn allocate(&mut self, slot: Slot) -> usize {
        if let Some(k) = self.slots.iter().position(Option::is_none) {
            self.slots[k] = Some(slot);
            return 3 + k;
        }
        self.slots.push(Some(slot));
        let n = 3 + self.slots.len();
        self.store_x =
            core::mem::replace(&mut self.store_x, DVector::zeros(0)).resize_vertically(n, 0.0);
        self.store_p =
            core::mem::replace(&mut self.store_p, DMatrix::zeros(0, 0)).resize(n, n, 0.0);
        n - 1
    }

    /// The satellites common to both receivers above the masks, with slips and geometry.
    fn common(&mut self, input: &EpochInput<'_>, store: &EphemerisStore) -> Vec<Common> {
        let o = self.options;
        let rover_slips = self.rover_slips.check(&input.time, input.rover, &o.slips);
        let base_slips = self.base_slips.check(&input.time, input.base, &o.slips);
        let rover_lla = input.rover_approx.to_lla().ok();
        let base_lla = input.base_position.to_lla().ok();
        let mut out = Vec::with_capacity(input.rover.len());
        let (Some(rover_lla), Some(base_lla)) = (rover_lla, base_lla) else {
            return out;
        };
        for (ri, r) in input.rover.iter().enumerate() {
            if r.sat.system == Constellation::Glonass {
                continue;
            }
            let Some((bi, b)) = input.base.iter().enumerate().find(|(_, b)| b.sat == r.sat) else {
                continue;
            };
            let Ok(eph) = store.select(r.sat, &input.time) else {
                continue;
            };
            let code = |x: &RawObs| x.code_m[0].or(x.code_m[1]).filter(|c| *c > 1e6);
            let (Some(code_r), Some(code_b)) = (code(r), code(b)) else {
                continue;
            };
            let (_, sr) = transmit_state(eph, &input.time, code_r);
            let (_, sb) = transmit_state(eph, &input.base_time, code_b);
            let (_, omega_e) = orbit_constants(r.sat.system);
            let el = az_el(&input.rover_approx, &rover_lla, &sr.pos);
            if el < o.elevation_mask_rad {
                continue;
            }
            let el_b = az_el(&input.base_position, &base_lla, &sb.pos);
            let (rho_b, _) = geometric_range(&sb.pos, &input.base_position, omega_e);
            let tropo_b = if o.troposphere {
                hydrostatic_delay_m(&base_lla, el_b, &input.base_time)
            } else {
                0.0
            };
            let mut carriers = [None; N_FREQ];
            let mut slipped = [false; N_FREQ];
            for f in 0..o.n_freq {
                let snr_ok = |x: &RawObs| x.snr_dbhz[f].is_none_or(|s| s >= o.snr_mask_dbhz);
                if !(snr_ok(r) && snr_ok(b)) || r.frequency_hz[f] <= 0.0 {
                    continue;
                }
                if let (Some(pr), Some(pb), Some(cr), Some(cb)) = (
                    r.phase_cycles[f],
                    b.phase_cycles[f],
                    r.code_m[f],
                    b.code_m[f],
                ) {
                    let lambda_m = SPEED_OF_LIGHT_M_S / r.frequency_hz[f];
                    carriers[f] = Some((pr - pb, cr - cb, lambda_m));
                }
                slipped[f] = rover_slips[ri].any(f) || base_slips[bi].any(f);
            }
            out.push(Common {
                sat: r.sat,
                elevation_rad: el,
                rover_sat_pos: sr.pos,
                omega_e,
                base_range_m: rho_b + tropo_b,
                carriers,
                slipped,
            });
        }
        out
    }

    /// Time update: position restart or hold, ambiguity random walk, outages, slips and new
    /// ambiguities. Returns the number of ambiguities (re)started.
    fn predict(&mut self, input: &EpochInput<'_>, sats: &[Common]) -> usize {
        let o = self.options;
        let dt = self.previous.map_or(0.0, |t| abs(input.time.diff(&t)));
        if o.dynamics == Dynamics::Kinematic || !self.position_started {
            let var = o.initial_position_sigma_m * o.initial_position_sigma_m;
            let p = input.rover_approx.vector();
            for i in 0..3 {
                self.start_state(i, p[i], var);
            }
            self.position_started = true;
        }
        let q = o.ambiguity_noise_cycles_per_sqrt_s * o.ambiguity_noise_cycles_per_sqrt_s * dt;
        for k in 0..self.slots.len() {
            let Some(slot) = self.slots[k] else { continue };
            if abs(input.time.diff(&slot.last_seen)) > o.max_outage_s {
                self.slots[k] = None;
                self.clear_state(3 + k);
            } else {
                self.store_p[(3 + k, 3 + k)] += q;
            }
        }
        let mut restarted = 0;
        let var0 = o.initial_ambiguity_sigma_cycles * o.initial_ambiguity_sigma_cycles;
        let previous = self.previous;
        for s in sats {
            for f in 0..N_FREQ {
                let Some((sd_phase, sd_code, lambda_m)) = s.carriers[f] else {
                    continue;
                };
                // The slip detectors compare consecutive epochs, so a phase missing at the
                // previous epoch (a half-cycle arc start whose loss-of-lock flag went with
                // it, a short loss of track) may hide a slip: the ambiguity starts anew.
                let continuous =
                    |slot: &Slot| previous.is_some_and(|t| abs(slot.last_seen.diff(&t)) < 1e-6);
                let existing = self.slot_of(s.sat, f);
                let index = match existing {
                    Some(k) if !s.slipped[f] && self.slots[k].is_some_and(|s| continuous(&s)) => {
                        if let Some(slot) = self.slots[k].as_mut() {
                            slot.last_seen = input.time;
                            slot.lock_epochs = slot.lock_epochs.saturating_add(1);
                        }
                        continue;
                    }
                    Some(k) => 3 + k,
                    None => self.allocate(Slot {
                        sat: s.sat,
                        freq: f,
                        last_seen: input.time,
                        lock_epochs: 0,
                    }),
                };
                // At the first epoch every ambiguity is equally young: there is no established
                // set for a young one to ride on, and the ratio test judges them together. The
                // lock count guards an ambiguity that joins later.
                let lock_epochs = if previous.is_none() {
                    o.min_lock_epochs
                } else {
                    0
                };
                if let Some(slot) = self.slots[index - 3].as_mut() {
                    slot.last_seen = input.time;
                    slot.lock_epochs = lock_epochs;
                }
                self.start_state(index, sd_phase - sd_code / lambda_m, var0);
                restarted += 1;
            }
        }
        restarted
    }

    /// Whether the ambiguity of `sat` on carrier `freq` has been locked long enough to be
    /// resolved ([`RtkOptions::min_lock_epochs`]).
    fn locked(&self, sat: SatId, freq: usize) -> bool {
        self.slot_of(sat, freq)
            .and_then(|k| self.slots[k])
            .is_some_and(|s| s.lock_epochs >= self.options.min_lock_epochs)
    }

    /// The double-difference groups of the epoch: per constellation and carrier with at least
    /// two satellites, the highest satellite whose ambiguity is locked long enough as pivot
    /// (the highest of all when none is), so that a young pivot does not keep the group's
    /// ambiguities out of resolution.
    fn groups(&self, sats: &[Common]) -> Vec<Group> {
        let mut groups: Vec<Group> = Vec::new();
        let mut systems: Vec<Constellation> = sats.iter().map(|s| s.sat.system).collect();
        systems.sort();
        systems.dedup();
        for system in systems {
            for f in 0..self.options.n_freq {
                let members: Vec<usize> = (0..sats.len())
                    .filter(|&i| {
                        sats[i].sat.system == system
                            && sats[i].carriers[f].is_some()
                            && self.slot_of(sats[i].sat, f).is_some()
                    })
                    .collect();
                if members.len() < 2 {
                    continue;
                }
                let rank = |i: usize| (self.locked(sats[i].sat, f), sats[i].elevation_rad);
                let Some(&pivot) = members.iter().max_by(|&&a, &&b| {
                    let (la, ea) = rank(a);
                    let (lb, eb) = rank(b);
                    la.cmp(&lb).then(ea.total_cmp(&eb))
                }) else {
                    continue;
                };
                let others = members.into_iter().filter(|&i| i != pivot).collect();
                groups.push(Group {
                    pivot,
                    others,
                    freq: f,
                });
            }
        }
        groups
    }

    /// Processes one epoch: slips, time update, double-difference update, ambiguity
    /// resolution.
    pub fn update(
        &mut self,
        input: &EpochInput<'_>,
        store: &EphemerisStore,
    ) -> Result<RtkSolution, RtkError> {
        let sats = self.common(input, store);
        let dt_s = self.previous.map_or(0.0, |t| abs(input.time.diff(&t)));
        let code_inflation = correlation_inflation(self.options.code_correlation_s, dt_s);
        let n_restarted = self.predict(input, &sats);
        self.previous = Some(input.time);
        let groups = self.groups(&sats);
        let used: Vec<usize> = {
            let mut v: Vec<usize> = groups
                .iter()
                .flat_map(|g| core::iter::once(g.pivot).chain(g.others.iter().copied()))
                .collect();
            v.sort_unstable();
            v.dedup();
            v
        };
        if used.len() < 4 {
            return Err(RtkError::TooFewSatellites { usable: used.len() });
        }
        // Active states: position, then every ambiguity in the groups.
        let mut active: Vec<usize> = (0..3).collect();
        for g in &groups {
            for &i in core::iter::once(&g.pivot).chain(&g.others) {
                if let Some(k) = self.slot_of(sats[i].sat, g.freq) {
                    if !active.contains(&(3 + k)) {
                        active.push(3 + k);
                    }
                }
            }
        }
        let col = |state: usize| active.iter().position(|&a| a == state);
        let na = active.len();
        let mut x = DVector::from_iterator(na, active.iter().map(|&i| self.store_x[i]));
        let mut p = DMatrix::from_fn(na, na, |r, c| self.store_p[(active[r], active[c])]);
        let rx = Ecef::new(x[0], x[1], x[2]);
        let rx_lla = rx.to_lla().ok();
        // Single-differenced predicted range per satellite and the rover's line of sight.
        let geometry: Vec<(f64, Vector3<f64>)> = sats
            .iter()
            .map(|s| {
                let (rho, e) = geometric_range(&s.rover_sat_pos, &rx, s.omega_e);
                let tropo = match (&rx_lla, self.options.troposphere) {
                    (Some(lla), true) => {
                        hydrostatic_delay_m(lla, az_el(&rx, lla, &s.rover_sat_pos), &input.time)
                    }
                    _ => 0.0,
                };
                (rho + tropo - s.base_range_m, e)
            })
            .collect();
        let mut rows: Vec<Row> = Vec::new();
        for (gi, g) in groups.iter().enumerate() {
            let f = g.freq;
            let Some((phase_p, code_p, lambda_m)) = sats[g.pivot].carriers[f] else {
                continue;
            };
            let Some(np) = self.slot_of(sats[g.pivot].sat, f).and_then(|k| col(3 + k)) else {
                continue;
            };
            for &i in &g.others {
                let Some((phase_i, code_i, _)) = sats[i].carriers[f] else {
                    continue;
                };
                let Some(ni) = self.slot_of(sats[i].sat, f).and_then(|k| col(3 + k)) else {
                    continue;
                };
                let los = geometry[g.pivot].1 - geometry[i].1;
                let dd_range = geometry[i].0 - geometry[g.pivot].0;
                let mut h = DVector::zeros(na);
                for k in 0..3 {
                    h[k] = los[k];
                }
                let code_v = (code_i - code_p) - dd_range;
                let mut hp = h.clone();
                hp[ni] = lambda_m;
                hp[np] = -lambda_m;
                let phase_v =
                    (phase_i - phase_p) * lambda_m - dd_range - lambda_m * (x[ni] - x[np]);
                if abs(phase_v) <= self.options.max_innovation_m {
                    rows.push((phase_v, hp, gi, i, false, (ni, np)));
                }
                rows.push((code_v, h, gi, i, true, (ni, np)));
            }
        }
        let m = rows.len();
        if m == 0 {
            return Err(RtkError::TooFewSatellites { usable: used.len() });
        }
        let mut h = DMatrix::zeros(m, na);
        let mut v = DVector::zeros(m);
        let mut r = DMatrix::zeros(m, m);
        for (a, row) in rows.iter().enumerate() {
            h.row_mut(a).copy_from(&row.1.transpose());
            v[a] = row.0;
            for (b, other) in rows.iter().enumerate() {
                if row.2 != other.2 || row.4 != other.4 {
                    continue;
                }
                let pivot = groups[row.2].pivot;
                let sd = |i: usize| {
                    sd_variance_m2(&self.options, sats[i].elevation_rad, row.4, code_inflation)
                };
                let mut var = sd(pivot);
                if row.3 == other.3 {
                    var += sd(row.3);
                }
                r[(a, b)] = var;
            }
        }
        let x_prior = x.clone();
        kalman_update(&mut x, &mut p, &h, &v, &r)?;
        let float_position = Ecef::new(x[0], x[1], x[2]);
        let float_cov = p.fixed_view::<3, 3>(0, 0).into_owned();
        let (mut position, mut covariance, mut status, mut ratio, mut n_fixed) =
            (float_position, float_cov, FixStatus::Float, 0.0, 0);
        // Double-differenced ambiguities: (D row in active columns, satellite elevation).
        let mut dd: Vec<(usize, usize, f64)> = Vec::new();
        for g in &groups {
            let Some(np) = self
                .slot_of(sats[g.pivot].sat, g.freq)
                .and_then(|k| col(3 + k))
            else {
                continue;
            };
            if !self.locked(sats[g.pivot].sat, g.freq) {
                continue;
            }
            for &i in &g.others {
                if !self.locked(sats[i].sat, g.freq) {
                    continue;
                }
                if let Some(ni) = self.slot_of(sats[i].sat, g.freq).and_then(|k| col(3 + k)) {
                    dd.push((ni, np, sats[i].elevation_rad));
                }
            }
        }
        // A partial fix must pin the baseline by itself: its double differences span at least
        // MIN_FIX_SATELLITES satellites besides the pivots, so that the fixed phases alone
        // over-determine the three baseline coordinates (and the residual test has a degree
        // of freedom). Fewer leave the position to the float ambiguities, whose errors a
        // correct subset does not remove.
        let n_satellites = |dd: &[(usize, usize, f64)]| {
            let mut el: Vec<f64> = dd.iter().map(|e| e.2).collect();
            el.sort_by(f64::total_cmp);
            el.dedup();
            el.len()
        };
        while dd.len() >= self.options.min_fix_ambiguities
            && n_satellites(&dd) >= MIN_FIX_SATELLITES
        {
            let nd = dd.len();
            let mut d = DMatrix::zeros(nd, na);
            for (k, &(ni, np, _)) in dd.iter().enumerate() {
                d[(k, ni)] = 1.0;
                d[(k, np)] = -1.0;
            }
            let a_float = &d * &x;
            let dp = &d * &p;
            let q_a = &dp * d.transpose();
            let q_ab = dp.columns(0, 3).into_owned();
            let candidates = lambda(&a_float, &q_a, 2)?;
            ratio = candidates.ratio();
            if ratio >= self.options.ratio_threshold {
                let q_a_inv = q_a
                    .clone()
                    .cholesky()
                    .ok_or(RtkError::Update(
                        "ambiguity covariance not positive definite",
                    ))?
                    .inverse();
                let fix = &candidates.fixes[0];
                // The whole state conditioned on the fixed ambiguities (Teunissen 1995,
                // eq. 3); its first three entries are the fixed baseline.
                let x_fixed = &x - dp.transpose() * (&q_a_inv * (&a_float - fix));
                let fixed: Vec<(usize, usize)> = dd.iter().map(|e| (e.0, e.1)).collect();
                let consistent = fixed_residuals_consistent(
                    &rows,
                    &r,
                    &fixed,
                    &(&x_fixed - &x_prior),
                    self.options.fix_validation_probability,
                );
                if !consistent {
                    if !self.options.partial_ar {
                        break;
                    }
                    let lowest = dd.iter().map(|e| e.2).fold(f64::INFINITY, f64::min);
                    dd.retain(|e| e.2 != lowest);
                    continue;
                }
                let gain = q_ab.transpose() * &q_a_inv;
                position = Ecef::new(x_fixed[0], x_fixed[1], x_fixed[2]);
                let cov = float_cov - &gain * &q_ab;
                covariance = Matrix3::from_fn(|i, j| cov[(i, j)]);
                status = FixStatus::Fixed;
                n_fixed = nd;
                if self.options.fix_and_hold {
                    let hold = self.options.hold_sigma_cycles * self.options.hold_sigma_cycles;
                    let residual = fix - &a_float;
                    let r_hold = DMatrix::from_diagonal_element(nd, nd, hold);
                    kalman_update(&mut x, &mut p, &d, &residual, &r_hold)?;
                }
                break;
            }
            if !self.options.partial_ar {
                break;
            }
            // Drop every ambiguity of the lowest satellite and try again.
            let lowest = dd.iter().map(|e| e.2).fold(f64::INFINITY, f64::min);
            dd.retain(|e| e.2 != lowest);
        }
        for (a, &i) in active.iter().enumerate() {
            self.store_x[i] = x[a];
            for (b, &j) in active.iter().enumerate() {
                self.store_p[(i, j)] = p[(a, b)];
            }
        }
        Ok(RtkSolution {
            time: input.time,
            position,
            covariance_ecef_m2: covariance,
            float_position,
            status,
            ratio,
            n_sat: used.len(),
            n_fixed,
            n_restarted,
        })
    }
}

/// One double-difference measurement row: innovation (m), H row over the active states,
/// group, index of the non-pivot satellite, whether code, and the state columns of the
/// satellite's and the pivot's ambiguities.
type Row = (f64, DVector<f64>, usize, usize, bool, (usize, usize));

/// The post-fix residual test: the phase rows whose two ambiguities are among the `fixed`
/// pairs of state columns, evaluated at the fixed state (`dx_fixed`, from the prior the
/// innovations were taken at), must have χ² = vᵀ·R⁻¹·v within the `probability` quantile of
/// χ² with (rows − 3) degrees of freedom, the three of the baseline (the test of the fixed
/// solution of Teunissen 1998, "GPS carrier phase ambiguity fixing concepts", §8.5). A wrong
/// integer set leaves whole-cycle misfits that phase noise cannot explain, where the ratio
/// test only compares two candidates. A fix with too few rows to test is not accepted;
/// `probability` 0 switches the test off.
fn fixed_residuals_consistent(
    rows: &[Row],
    r: &DMatrix<f64>,
    fixed: &[(usize, usize)],
    dx_fixed: &DVector<f64>,
    probability: f64,
) -> bool {
    if probability <= 0.0 {
        return true;
    }
    let selected: Vec<usize> = (0..rows.len())
        .filter(|&a| !rows[a].4 && fixed.contains(&rows[a].5))
        .collect();
    let n = selected.len();
    let Some(threshold) = chi_square_quantile(probability, n.saturating_sub(3) as f64) else {
        return false;
    };
    let v = DVector::from_iterator(
        n,
        selected
            .iter()
            .map(|&a| rows[a].0 - rows[a].1.dot(dx_fixed)),
    );
    let r_sel = DMatrix::from_fn(n, n, |i, j| r[(selected[i], selected[j])]);
    r_sel
        .cholesky()
        .is_some_and(|c| v.dot(&c.solve(&v)) <= threshold)
}

/// The Kalman measurement update x += K·v, P = (I − K·H)·P (symmetrized), K = P·Hᵀ·S⁻¹,
/// S = H·P·Hᵀ + R (primer eq. 2.49–2.50).
fn kalman_update(
    x: &mut DVector<f64>,
    p: &mut DMatrix<f64>,
    h: &DMatrix<f64>,
    v: &DVector<f64>,
    r: &DMatrix<f64>,
) -> Result<(), RtkError> {
    let pht = &*p * h.transpose();
    let s = h * &pht + r;
    let s_inv = s
        .cholesky()
        .ok_or(RtkError::Update(
            "innovation covariance not positive definite",
        ))?
        .inverse();
    let k = &pht * s_inv;
    *x += &k * v;
    let kh_p = &k * pht.transpose();
    *p -= kh_p;
    let sym = (&*p + p.transpose()) * 0.5;
    *p = sym;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn correlation_inflation_is_the_ar1_mean_variance_factor() {
        assert_eq!(correlation_inflation(0.0, 1.0), 1.0);
        assert_eq!(correlation_inflation(30.0, 0.0), 1.0);
        // ρ = e^(−1/30): (1 + ρ)/(1 − ρ) ≈ 2τ/Δt = 60 for Δt ≪ τ.
        let k = correlation_inflation(30.0, 1.0);
        assert!((k - 60.0056).abs() < 1e-3, "{k}");
    }

    /// Five phase rows of σ 1 cm (independent) on a one-state problem; `misfit_m` on the last.
    fn residual_test(misfit_m: f64, fixed: &[(usize, usize)]) -> bool {
        let rows: Vec<Row> = (0..5)
            .map(|i| {
                let v = if i == 4 { misfit_m } else { 0.0 };
                (v, DVector::zeros(1), 0, i, false, (10 + i, 0))
            })
            .collect();
        let r = DMatrix::from_diagonal_element(5, 5, 1e-4);
        fixed_residuals_consistent(&rows, &r, fixed, &DVector::zeros(1), 0.999)
    }

    #[test]
    fn fixed_residual_test_rejects_a_whole_cycle_misfit() {
        let all: Vec<(usize, usize)> = (0..5).map(|i| (10 + i, 0)).collect();
        // χ²(2) at 99.9 % is 13.8: 2 cm (χ² 4) passes, one L1 cycle (19 cm, χ² 361) fails.
        assert!(residual_test(0.02, &all));
        assert!(!residual_test(0.19, &all));
        // Rows of ambiguities not in the fixed set are not tested; three rows leave no degree
        // of freedom, so such a fix is not accepted.
        assert!(!residual_test(0.19, &all[..3]));
        assert!(residual_test(0.19, &all[..4]) == residual_test(0.0, &all[..4]));
    }
}
