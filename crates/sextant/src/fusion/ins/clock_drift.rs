//! Steps of the receiver clock drift (primer section 5.2: a spoofer taking over the receiver's
//! tracking, or a faulty oscillator, shows as a clock jump). A step in the drift that keeps the
//! clock bias under the filter's bias-jump threshold for minutes is seen at once in the drift
//! itself: an oscillator's drift is a random walk (a TCXO's, h₋₂ = 2e-20 (Brown & Hwang
//! Table 9.1): `c·√(2π²h₋₂)` ≈ 0.19 m/s per √s), while a step moves it by metres per second from
//! one epoch to the next.
//!
//! The monitor takes one clock-drift observation per epoch (m/s: a single-point fix's Doppler
//! solution, or the median of a tightly coupled epoch's clock-free range-rate residuals). A
//! random walk is best predicted by its last value, so each observation is compared with the
//! last one that was not off (the reference):
//!
//! * a running mean square of the changes from the reference (exponential, time constant
//!   `scatter_time_constant_s`, weight `min(1, Δt/τ)`; the first ones averaged evenly) gives
//!   their scatter σ̂, the random walk's and the observations' noise together;
//! * an observation is *off* when it differs from the reference by more than
//!   `max(min_step_m_s, step_sigmas · σ̂)`, once `warmup_epochs` changes have been seen; the
//!   reference and σ̂ stay while observations are off, so that the step does not become its
//!   own reference;
//! * `onset_epochs` consecutive off observations are a step: the event's value is their mean
//!   difference from the reference, which then moves to the last one, σ̂ kept. An off
//!   observation followed by one that is not (one faulty Doppler) is forgotten;
//! * a gap of more than `max_gap_s` between observations restarts the monitor (the drift may
//!   have walked far while the receiver was off).

use super::filter::median;
use crate::earth::Ecef;
use crate::gnss::ranging::SatelliteRange;
use crate::math::sqrt;
use nalgebra::Vector3;

/// Most range rates [`clock_free_drift_m_s`] takes from one epoch.
const MAX_RANGE_RATES: usize = 64;

/// The clock drift one epoch of satellite ranges shows by itself, m/s: the median over the
/// satellites of the measured range rate minus the geometric one of a receiver at `rx` moving
/// at `v_rx_ecef_m_s` ([`SatelliteRange::range_rate`]); `None` without range rates. Each
/// difference is the receiver clock drift plus the Doppler noise and the receiver velocity
/// error along the line of sight, which the median over the sky keeps small.
pub fn clock_free_drift_m_s(
    ranges: &[SatelliteRange],
    rx: &Ecef,
    v_rx_ecef_m_s: &Vector3<f64>,
) -> Option<f64> {
    let mut d = [0.0; MAX_RANGE_RATES];
    let mut n = 0;
    for r in ranges.iter().filter(|r| r.valid()) {
        if let (Some(rate), true) = (r.range_rate_m_s, n < MAX_RANGE_RATES) {
            d[n] = rate - r.range_rate(rx, v_rx_ecef_m_s).0;
            n += 1;
        }
    }
    median(&mut d[..n])
}

/// The detector's tunables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClockDriftParams {
    /// Time constant of the scatter's running mean square, s (default 10).
    pub scatter_time_constant_s: f64,
    /// Changes seen before observations are tested (default 10).
    pub warmup_epochs: u32,
    /// Smallest difference from the reference that counts as off, m/s (default 0.5: ten times
    /// a receiver's Doppler velocity accuracy).
    pub min_step_m_s: f64,
    /// Difference from the reference that counts as off, in σ̂ (default 6).
    pub step_sigmas: f64,
    /// Consecutive off observations that make a step (default 2).
    pub onset_epochs: u32,
    /// Largest gap between observations that keeps the reference, s (default 5).
    pub max_gap_s: f64,
}

impl Default for ClockDriftParams {
    fn default() -> Self {
        Self {
            scatter_time_constant_s: 10.0,
            warmup_epochs: 10,
            min_step_m_s: 0.5,
            step_sigmas: 6.0,
            onset_epochs: 2,
            max_gap_s: 5.0,
        }
    }
}

/// The clock-drift step detector (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClockDriftMonitor {
    params: ClockDriftParams,
    /// The last observation that was not off, m/s.
    reference_m_s: f64,
    /// Running mean square of the changes from the reference, (m/s)².
    mean_square: f64,
    /// Changes in the mean square since the (re)start.
    samples: u32,
    /// Time of the last observation, s.
    last_t_s: Option<f64>,
    /// Consecutive off observations and the sum of their differences from the reference.
    off: u32,
    off_sum_m_s: f64,
}

impl Default for ClockDriftMonitor {
    fn default() -> Self {
        Self::new(ClockDriftParams::default())
    }
}

impl ClockDriftMonitor {
    /// A detector with `params`, no observation yet.
    pub fn new(params: ClockDriftParams) -> Self {
        Self {
            params,
            reference_m_s: 0.0,
            mean_square: 0.0,
            samples: 0,
            last_t_s: None,
            off: 0,
            off_sum_m_s: 0.0,
        }
    }

    /// One clock-drift observation `drift_m_s` at `t_s` (non-finite ones are ignored): the
    /// step, m/s, when it completes one.
    pub fn observe(&mut self, t_s: f64, drift_m_s: f64) -> Option<f64> {
        if !drift_m_s.is_finite() {
            return None;
        }
        let p = self.params;
        let dt = self.last_t_s.map_or(f64::INFINITY, |t| t_s - t);
        self.last_t_s = Some(t_s);
        if !dt.is_finite() || dt > p.max_gap_s {
            self.restart(drift_m_s);
            return None;
        }
        let r = drift_m_s - self.reference_m_s;
        let limit = p.min_step_m_s.max(p.step_sigmas * sqrt(self.mean_square));
        if self.samples >= p.warmup_epochs && r.abs() > limit {
            self.off += 1;
            self.off_sum_m_s += r;
            if self.off < p.onset_epochs {
                return None;
            }
            let step_m_s = self.off_sum_m_s / f64::from(self.off);
            self.reference_m_s = drift_m_s;
            self.off = 0;
            self.off_sum_m_s = 0.0;
            return Some(step_m_s);
        }
        self.off = 0;
        self.off_sum_m_s = 0.0;
        let even = 1.0 / f64::from(self.samples + 1);
        let w = (dt / p.scatter_time_constant_s).clamp(0.0, 1.0).max(even);
        self.mean_square += w * (r * r - self.mean_square);
        self.samples = self.samples.saturating_add(1);
        self.reference_m_s = drift_m_s;
        None
    }

    /// Restarts from `drift_m_s`: the reference, no scatter yet; tested again after
    /// `warmup_epochs` changes.
    fn restart(&mut self, drift_m_s: f64) {
        self.reference_m_s = drift_m_s;
        self.mean_square = 0.0;
        self.samples = 0;
        self.off = 0;
        self.off_sum_m_s = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A drift of 15 m/s ramping 2 mm/s per second with ±0.05 m/s alternating noise at 1 Hz,
    /// plus `step(k)`; the epochs at which a step is reported, with its size.
    fn run(
        m: &mut ClockDriftMonitor,
        k: core::ops::Range<u32>,
        step: impl Fn(u32) -> f64,
    ) -> [Option<(u32, f64)>; 2] {
        let mut found = [None; 2];
        let mut n = 0;
        for k in k {
            let noise = if k % 2 == 0 { 0.05 } else { -0.05 };
            let x = 15.0 + 0.002 * f64::from(k) + noise + step(k);
            if let Some(s) = m.observe(f64::from(k), x) {
                if n < 2 {
                    found[n] = Some((k, s));
                }
                n += 1;
            }
        }
        found
    }

    #[test]
    fn a_drift_step_of_a_few_metres_per_second_is_found_at_its_second_epoch() {
        let mut m = ClockDriftMonitor::new(ClockDriftParams::default());
        let [first, second] = run(&mut m, 0..300, |k| if k >= 120 { 3.0 } else { 0.0 });
        let (k, s) = first.expect("found");
        assert_eq!(k, 121, "onset_epochs = 2");
        assert!((s - 3.0).abs() < 0.1, "{s}");
        assert_eq!(second, None, "the reference restarted at the new drift");
    }

    #[test]
    fn wander_noise_and_one_faulty_epoch_are_no_step() {
        let mut m = ClockDriftMonitor::new(ClockDriftParams::default());
        let spike = |k| if k == 150 { 5.0 } else { 0.0 };
        assert_eq!(run(&mut m, 0..300, spike), [None, None]);
        // A step below 0.5 m/s is not one; nor is one after a gap (the monitor restarts).
        let mut m = ClockDriftMonitor::new(ClockDriftParams::default());
        assert_eq!(
            run(&mut m, 0..300, |k| if k >= 100 { 0.3 } else { 0.0 }),
            [None, None]
        );
        let mut m = ClockDriftMonitor::new(ClockDriftParams::default());
        run(&mut m, 0..100, |_| 0.0);
        assert_eq!(run(&mut m, 110..200, |_| 3.0), [None, None]);
    }
}
