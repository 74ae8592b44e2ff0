//! Tight coupling: per-satellite pseudorange and range-rate updates
//! ([`GnssIns::satellite_ranges`]) and the receiver-clock part of the covariance propagation.
//!
//! * Clock model: bias `b` and drift `ḃ` (m, m/s) as a two-state random walk, `ḃ` driving `b`,
//!   with `q₁ = c²h₀/2`, `q₂ = 2π²c²h₋₂` (Brown & Hwang 2012, section 9.3); the inter-system
//!   bias is a slow random walk. Its transition acts on the clock block only, so it is applied
//!   after the navigation block's propagation, to the covariance, the smoother's `Φ` and `F`.
//! * The clock starts from the receiver clock of the last single-point fix before the first
//!   epoch, when there is one ([`GnssIns::start_receiver_clock`]: bias, drift and inter-system
//!   bias solved with every satellite, so that an epoch of few satellites after the alignment
//!   does not have to solve them again); otherwise at the first epoch (after alignment) from the
//!   median of the satellites' clock-free innovations. It is re-initialized when that median
//!   jumps by more than [`CLOCK_JUMP_M`] (receivers that steer their clock in millisecond
//!   steps).
//! * Fault detection and exclusion per satellite: every pseudorange is gated on its own χ²(1)
//!   NIS, the satellites processed in increasing order of their NIS against the epoch's prior
//!   covariance, so that a faulty satellite meets the covariance already tightened by the
//!   consistent ones and is excluded alone. Any number of satellites (1, 2, 3, …) updates the
//!   filter; between updates the clock drift carries the bias.

use super::super::gating::{PartOutcome, Verdict};
use super::super::history::Snapshot;
use super::super::measurement::pseudorange::{
    pseudorange, range_rate, ReceiverClock, CLOCK_BIAS, CLOCK_DRIFT, CLOCK_ISB,
};
use super::super::range_update::{RangeKind, RangeUpdate};
use super::GnssIns;
use crate::gnss::ranging::SatelliteRange;
use crate::gnss::SPEED_OF_LIGHT_M_S;
use core::f64::consts::PI;
use nalgebra::SMatrix;

/// Most satellites of one epoch the filter uses (later ones are ignored).
pub const MAX_SATELLITES: usize = 64;

/// A change of the median clock innovation beyond this re-initializes the clock bias, m.
pub const CLOCK_JUMP_M: f64 = 1000.0;

/// 1-σ of the clock bias and inter-system bias after (re-)initialization, m.
const CLOCK_INIT_SIGMA_M: f64 = 30.0;
/// 1-σ of the clock drift after initialization, m/s.
const DRIFT_INIT_SIGMA_M_S: f64 = 1.0;
/// Random-walk spectral density of the inter-system bias, m²/s (0.1 m/√h).
const ISB_PSD_M2_S: f64 = 0.01 / 3600.0;

/// The receiver clock of a single-point fix (least squares over all its satellites), the start
/// of a tightly coupled filter's clock states ([`GnssIns::start_receiver_clock`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClockFix {
    /// Time of validity of the fix, s (the filter's time base).
    pub t_valid_s: f64,
    /// Clock bias × c in the reference (first) constellation's time, m.
    pub bias_m: f64,
    /// 1-σ of the bias, m; also taken for the inter-system bias.
    pub bias_sigma_m: f64,
    /// Clock drift × c from the fix's Doppler solution, m/s.
    pub drift_m_s: Option<f64>,
    /// 1-σ of the drift, m/s.
    pub drift_sigma_m_s: f64,
    /// Clock of the second constellation − reference clock, × c, m (when the fix had both).
    pub inter_system_bias_m: Option<f64>,
}

/// Counts of one kind of measurement at an epoch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RangeCounts {
    /// Used (accepted or down-weighted).
    pub used: u8,
    /// Of those, down-weighted.
    pub down_weighted: u8,
    /// Rejected by the χ² gate (excluded).
    pub rejected: u8,
}

impl RangeCounts {
    fn count(&mut self, out: &PartOutcome) {
        if out.verdict.used() {
            self.used += 1;
            self.down_weighted += u8::from(out.verdict == Verdict::DownWeighted);
        } else if out.verdict == Verdict::RejectedGate {
            self.rejected += 1;
        }
    }
}

/// What became of one epoch of satellite ranges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeEpochOutcome {
    /// Time of validity, s.
    pub t_valid_s: f64,
    /// [`Verdict::Accepted`] when the epoch was processed (see the counts for each
    /// satellite), else why not (not aligned, too old, no valid satellite: invalid).
    pub verdict: Verdict,
    /// Pseudoranges.
    pub pseudoranges: RangeCounts,
    /// Range rates (Doppler).
    pub range_rates: RangeCounts,
    /// Bit `i` set: satellite `i` of the epoch had its pseudorange excluded by the gate.
    pub excluded: u64,
    /// The clock bias was (re-)initialized at this epoch.
    pub clock_reset: bool,
}

impl RangeEpochOutcome {
    fn skipped(t_valid_s: f64, verdict: Verdict) -> Self {
        Self {
            t_valid_s,
            verdict,
            pseudoranges: RangeCounts::default(),
            range_rates: RangeCounts::default(),
            excluded: 0,
            clock_reset: false,
        }
    }
}

/// The median of `v` (sorted in place), `None` when empty.
fn median(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_unstable_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    })
}

impl<const N: usize> GnssIns<N> {
    /// One epoch of corrected pseudoranges and range rates ([`SatelliteRange`]) at receiver
    /// time tag `t_s` (time of validity `t_s − gnss_latency_s`), applied satellite by
    /// satellite with exclusion of the ones that fail their gate (module docs). Needs
    /// [`super::super::InsParams::estimate_receiver_clock`] and an aligned filter; the
    /// alignment takes position fixes ([`GnssIns::gnss`]). Every satellite's pseudorange and
    /// range-rate update is handed to `record` as it is made (for reports; nothing is stored
    /// or allocated; `|_| {}` to ignore them).
    pub fn satellite_ranges(
        &mut self,
        t_s: f64,
        sats: &[SatelliteRange],
        mut record: impl FnMut(&RangeUpdate<'_>),
    ) -> RangeEpochOutcome {
        let t_valid = t_s - self.params.gnss_latency_s;
        let Some(k) = self.layout.clock else {
            return RangeEpochOutcome::skipped(t_valid, Verdict::Unused);
        };
        let sats = &sats[..sats.len().min(MAX_SATELLITES)];
        if !sats.iter().any(SatelliteRange::valid) {
            return RangeEpochOutcome::skipped(t_valid, Verdict::RejectedInvalid);
        }
        let (snap, delay) = match self.prepare(t_valid) {
            Ok(x) => x,
            Err(v) => return RangeEpochOutcome::skipped(t_valid, v),
        };
        let mut out = RangeEpochOutcome::skipped(t_valid, Verdict::Accepted);
        out.clock_reset = self.check_clock(k, &snap, delay, sats);
        let lever = self.state.lever_arm_b_m;

        // Process in increasing order of the prior NIS.
        let mut order = [0usize; MAX_SATELLITES];
        let mut nis = [f64::INFINITY; MAX_SATELLITES];
        let mut n = 0;
        for (i, m) in sats.iter().enumerate().filter(|(_, m)| m.valid()) {
            let lin = pseudorange::<N>(
                &self.layout,
                &snap,
                &lever,
                (k, &self.state.clock, delay),
                m,
            );
            let s = lin.h[0].dot(&(self.p * lin.h[0])) + lin.r[0];
            nis[i] = lin.y[0] * lin.y[0] / s;
            order[n] = i;
            n += 1;
        }
        let order = &mut order[..n];
        order.sort_unstable_by(|a, b| nis[*a].total_cmp(&nis[*b]));

        let force = self.rejections.gnss_pos >= self.params.max_consecutive_rejections;
        for &i in order.iter() {
            let s = self.snapshot_at(t_valid, delay, &snap);
            let lin = pseudorange::<N>(
                &self.layout,
                &s,
                &lever,
                (k, &self.state.clock, delay),
                &sats[i],
            );
            let o = self.update(lin, delay, force);
            record(&RangeUpdate {
                t_valid_s: t_valid,
                satellite: i,
                kind: RangeKind::Pseudorange,
                outcome: &o,
            });
            out.pseudoranges.count(&o);
            if o.verdict == Verdict::RejectedGate {
                out.excluded |= 1 << i;
            }
        }
        let force = self.rejections.gnss_vel >= self.params.max_consecutive_rejections;
        for &i in order.iter() {
            let s = self.snapshot_at(t_valid, delay, &snap);
            let clock = (k, &self.state.clock);
            if let Some(lin) = range_rate::<N>(&self.layout, &s, &lever, clock, &sats[i]) {
                let o = self.update(lin, delay, force);
                record(&RangeUpdate {
                    t_valid_s: t_valid,
                    satellite: i,
                    kind: RangeKind::RangeRate,
                    outcome: &o,
                });
                out.range_rates.count(&o);
            }
        }
        for (counter, c) in [
            (&mut self.rejections.gnss_pos, &out.pseudoranges),
            (&mut self.rejections.gnss_vel, &out.range_rates),
        ] {
            if c.used > 0 {
                *counter = 0;
            } else if c.rejected > 0 {
                *counter += 1;
            }
        }
        if out.pseudoranges.used + out.range_rates.used > 0 {
            self.last_gnss_used_t = t_valid;
        }
        if out.range_rates.used > 0 && self.state.t_s - self.last_excitation_t < 1.0 {
            self.last_heading_info_t = self.state.t_s;
        }
        out
    }

    /// The nominal state at `t_valid` after the updates so far.
    fn snapshot_at(&self, t_valid: f64, delay: f64, fallback: &Snapshot) -> Snapshot {
        if delay <= 1e-9 {
            self.snapshot()
        } else {
            self.history.at(t_valid).unwrap_or(*fallback)
        }
    }

    /// Starts the clock block from a single-point fix's receiver clock, unless it has started
    /// already or the filter has no clock states; whether it did. The fix's bias and drift
    /// are carried from its time of validity to the filter's time by the clock model, their
    /// variances grown by the drift's and the model's (`P ← Φ_c P Φ_cᵀ + Q_c`). A missing
    /// drift or inter-system bias starts as at the first epoch (zero, wide).
    pub fn start_receiver_clock(&mut self, fix: &ClockFix) -> bool {
        let Some(k) = self.layout.clock else {
            return false;
        };
        if self.p[(k + CLOCK_BIAS, k + CLOCK_BIAS)] > 0.0 {
            return false;
        }
        let t = (self.state.t_s - fix.t_valid_s).max(0.0);
        let (drift, sd) = fix
            .drift_m_s
            .map_or((0.0, DRIFT_INIT_SIGMA_M_S), |d| (d, fix.drift_sigma_m_s));
        let (isb, si) = fix
            .inter_system_bias_m
            .map_or((0.0, CLOCK_INIT_SIGMA_M), |i| (i, fix.bias_sigma_m));
        self.state.clock = ReceiverClock {
            bias_m: fix.bias_m + drift * t,
            drift_m_s: drift,
            inter_system_bias_m: isb,
        };
        let (q1, q2) = self.clock_psd();
        let (b, d, i) = (k + CLOCK_BIAS, k + CLOCK_DRIFT, k + CLOCK_ISB);
        for j in [b, d, i] {
            self.p.row_mut(j).fill(0.0);
            self.p.column_mut(j).fill(0.0);
        }
        let vd = sd * sd;
        self.p[(b, b)] =
            fix.bias_sigma_m * fix.bias_sigma_m + vd * t * t + q1 * t + q2 * t * t * t / 3.0;
        self.p[(b, d)] = vd * t + q2 * t * t / 2.0;
        self.p[(d, b)] = self.p[(b, d)];
        self.p[(d, d)] = vd + q2 * t;
        self.p[(i, i)] = si * si + ISB_PSD_M2_S * t;
        true
    }

    /// The clock model's spectral densities `(q₁, q₂)` (module docs).
    fn clock_psd(&self) -> (f64, f64) {
        let c2 = SPEED_OF_LIGHT_M_S * SPEED_OF_LIGHT_M_S;
        (
            0.5 * self.params.clock_h0_s * c2,
            2.0 * PI * PI * self.params.clock_h_minus2_per_s * c2,
        )
    }

    /// Initializes the clock block at the first epoch, or re-initializes the bias after a
    /// clock jump, from the median clock-free innovations; whether it did.
    fn check_clock(&mut self, k: usize, s: &Snapshot, delay: f64, sats: &[SatelliteRange]) -> bool {
        let lever = self.state.lever_arm_b_m;
        let zero = super::super::measurement::pseudorange::ReceiverClock::default();
        let mut res = [[0.0; MAX_SATELLITES]; 3];
        let mut len = [0usize; 3];
        for m in sats.iter().filter(|m| m.valid()) {
            let lin = pseudorange::<N>(&self.layout, s, &lever, (k, &zero, 0.0), m);
            let slot = usize::from(m.clock_slot);
            res[slot][len[slot]] = lin.y[0];
            len[slot] += 1;
            if let Some(rr) = range_rate::<N>(&self.layout, s, &lever, (k, &zero), m) {
                res[2][len[2]] = rr.y[0];
                len[2] += 1;
            }
        }
        let [r0, r1, r2] = &mut res;
        let bias = median(&mut r0[..len[0]]);
        let isb = median(&mut r1[..len[1]]);
        let drift = median(&mut r2[..len[2]]);
        let clock = &mut self.state.clock;
        let initialized = self.p[(k + CLOCK_BIAS, k + CLOCK_BIAS)] > 0.0;
        let current = clock.offset_m(0, delay);
        let jump = bias.is_some_and(|b| (b - current).abs() > CLOCK_JUMP_M);
        if initialized && !jump {
            return false;
        }
        let reference = bias.or(isb.map(|i| i - clock.inter_system_bias_m));
        let Some(b) = reference else {
            return false;
        };
        clock.bias_m = b + clock.drift_m_s * delay;
        let mut reset = |i: usize, sigma: f64| {
            self.p.row_mut(i).fill(0.0);
            self.p.column_mut(i).fill(0.0);
            self.p[(i, i)] = sigma * sigma;
        };
        reset(k + CLOCK_BIAS, CLOCK_INIT_SIGMA_M);
        if !initialized {
            let clock = &mut self.state.clock;
            clock.drift_m_s = drift.unwrap_or(0.0);
            clock.inter_system_bias_m = isb.map_or(0.0, |i| i - b);
            clock.bias_m = b + clock.drift_m_s * delay;
            reset(k + CLOCK_DRIFT, DRIFT_INIT_SIGMA_M_S);
            reset(k + CLOCK_ISB, CLOCK_INIT_SIGMA_M);
        }
        true
    }

    /// The clock block's share of one covariance interval of `t` s: the nominal bias advanced
    /// by the drift, `P ← Φ_c P Φ_cᵀ + Q_c` and the entry `∂ḃ/∂ḃ`-coupling of `Φ` and `F`
    /// (module docs). Nothing before the clock is initialized.
    pub(super) fn propagate_clock(&mut self, phi: &mut SMatrix<f64, N, N>, t: f64) {
        let Some(k) = self.layout.clock else {
            return;
        };
        let (b, d, isb) = (k + CLOCK_BIAS, k + CLOCK_DRIFT, k + CLOCK_ISB);
        if self.p[(b, b)] <= 0.0 {
            return;
        }
        self.state.clock.bias_m += self.state.clock.drift_m_s * t;
        for j in 0..N {
            let v = self.p[(d, j)];
            self.p[(b, j)] += t * v;
        }
        for i in 0..N {
            let v = self.p[(i, d)];
            self.p[(i, b)] += t * v;
        }
        let (q1, q2) = self.clock_psd();
        self.p[(b, b)] += q1 * t + q2 * t * t * t / 3.0;
        self.p[(b, d)] += q2 * t * t / 2.0;
        self.p[(d, b)] += q2 * t * t / 2.0;
        self.p[(d, d)] += q2 * t;
        self.p[(isb, isb)] += ISB_PSD_M2_S * t;
        phi[(b, d)] = t;
        self.f_last[(b, d)] = 1.0;
    }
}
