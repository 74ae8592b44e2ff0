//! Cycle-slip detection on one receiver's carrier phases, epoch by epoch (primer §1.5.3; the
//! detectors are those of Blewitt 1990, "An automatic editing algorithm for GPS data", GRL 17):
//!
//! * the receiver's loss-of-lock indicator;
//! * the geometry-free combination λ₁φ₁ − λ₂φ₂ (m), which only the ionosphere changes slowly:
//!   a jump between epochs above a threshold is a slip on one of the two carriers;
//! * the Melbourne–Wübbena combination (φ₁ − φ₂) − (f₁P₁ + f₂P₂)/((f₁ + f₂)·λ_WL) in wide-lane
//!   cycles, constant but for code noise: a departure from its running mean above a threshold
//!   is a slip;
//! * Doppler: the phase change over the interval against −D̄·Δt (D̄ the mean Doppler of the two
//!   epochs, RINEX signs), after removing the median over the satellites, which is the
//!   receiver clock's drift.
//!
//! A slip on either carrier of a dual-frequency combination flags both.

use alloc::collections::BTreeMap;
use alloc::vec::Vec;

use super::{RawObs, N_FREQ};
use crate::gnss::signals::{SatId, SPEED_OF_LIGHT_M_S};
use crate::gnss::time::GpsTime;
use crate::math::abs;

/// Thresholds of the detectors (a non-positive value switches that detector off).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlipThresholds {
    /// Geometry-free jump between epochs, m.
    pub geometry_free_m: f64,
    /// Melbourne–Wübbena departure from its running mean, wide-lane cycles.
    pub melbourne_wubbena_cycles: f64,
    /// Phase change against the Doppler prediction, cycles.
    pub doppler_cycles: f64,
    /// A satellite unseen for longer than this starts a new track (no comparison), s.
    pub max_gap_s: f64,
}

impl Default for SlipThresholds {
    /// 0.05 m geometry-free (RTKLIB's default), 4 wide-lane cycles MW, 5 cycles Doppler, 120 s.
    fn default() -> Self {
        Self {
            geometry_free_m: 0.05,
            melbourne_wubbena_cycles: 4.0,
            doppler_cycles: 5.0,
            max_gap_s: 120.0,
        }
    }
}

/// What the detectors remember of one satellite.
#[derive(Debug, Clone, Copy)]
struct Track {
    t: GpsTime,
    gf_m: Option<f64>,
    mw_mean_cycles: f64,
    mw_count: u32,
    phase_cycles: [Option<f64>; N_FREQ],
    doppler_hz: [Option<f64>; N_FREQ],
}

/// Which detector fired, per carrier, at one epoch.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Slips {
    /// Loss-of-lock indicator.
    pub lli: [bool; N_FREQ],
    /// Geometry-free jump (both carriers).
    pub geometry_free: bool,
    /// Melbourne–Wübbena departure (both carriers).
    pub melbourne_wubbena: bool,
    /// Doppler mismatch.
    pub doppler: [bool; N_FREQ],
}

impl Slips {
    /// Whether carrier `f` slipped by any detector.
    pub fn any(&self, f: usize) -> bool {
        self.lli[f] || self.geometry_free || self.melbourne_wubbena || self.doppler[f]
    }
}

/// The slip detectors of one receiver.
#[derive(Debug, Clone, Default)]
pub struct SlipDetector {
    tracks: BTreeMap<SatId, Track>,
}

fn wavelength_m(o: &RawObs, f: usize) -> Option<f64> {
    (o.frequency_hz[f] > 0.0).then(|| SPEED_OF_LIGHT_M_S / o.frequency_hz[f])
}

/// Geometry-free phase combination λ₁φ₁ − λ₂φ₂, m.
fn geometry_free_m(o: &RawObs) -> Option<f64> {
    Some(o.phase_cycles[0]? * wavelength_m(o, 0)? - o.phase_cycles[1]? * wavelength_m(o, 1)?)
}

/// Melbourne–Wübbena combination, wide-lane cycles.
fn melbourne_wubbena_cycles(o: &RawObs) -> Option<f64> {
    let (f1, f2) = (o.frequency_hz[0], o.frequency_hz[1]);
    if !(f1 > 0.0 && f2 > 0.0) || f1 == f2 {
        return None;
    }
    let lambda_wl = SPEED_OF_LIGHT_M_S / (f1 - f2);
    let narrow_code_m = (f1 * o.code_m[0]? + f2 * o.code_m[1]?) / (f1 + f2);
    Some(o.phase_cycles[0]? - o.phase_cycles[1]? - narrow_code_m / lambda_wl)
}

/// Median of a non-empty slice (sorted in place).
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

impl SlipDetector {
    /// A detector with no history.
    pub fn new() -> Self {
        Self::default()
    }

    /// Checks every satellite of the epoch at `t` against its history and updates it; returns
    /// one [`Slips`] per entry of `obs`, in order. Satellites absent from `obs` keep their
    /// history until it is older than the gap limit.
    pub fn check(&mut self, t: &GpsTime, obs: &[RawObs], th: &SlipThresholds) -> Vec<Slips> {
        let mut out: Vec<Slips> = Vec::with_capacity(obs.len());
        // (entry, carrier, phase change minus Doppler prediction) for the clock-drift median.
        let mut doppler_residuals: Vec<(usize, usize, f64)> = Vec::new();
        for (index, o) in obs.iter().enumerate() {
            let mut s = Slips {
                lli: o.lli,
                ..Slips::default()
            };
            let previous = self
                .tracks
                .get(&o.sat)
                .filter(|tr| abs(t.diff(&tr.t)) <= th.max_gap_s);
            let gf = geometry_free_m(o);
            let mw = melbourne_wubbena_cycles(o);
            let mut mw_state = (mw.unwrap_or(0.0), u32::from(mw.is_some()));
            if let Some(tr) = previous {
                if let (Some(now), Some(before)) = (gf, tr.gf_m) {
                    s.geometry_free =
                        th.geometry_free_m > 0.0 && abs(now - before) > th.geometry_free_m;
                }
                if let Some(now) = mw {
                    if tr.mw_count > 0 && th.melbourne_wubbena_cycles > 0.0 {
                        s.melbourne_wubbena =
                            abs(now - tr.mw_mean_cycles) > th.melbourne_wubbena_cycles;
                    }
                    if !s.melbourne_wubbena && tr.mw_count > 0 {
                        let n = tr.mw_count + 1;
                        mw_state = (
                            tr.mw_mean_cycles + (now - tr.mw_mean_cycles) / f64::from(n),
                            n,
                        );
                    }
                }
                let dt = t.diff(&tr.t);
                for f in 0..N_FREQ {
                    if let (Some(p), Some(pp), Some(d), Some(dp)) = (
                        o.phase_cycles[f],
                        tr.phase_cycles[f],
                        o.doppler_hz[f],
                        tr.doppler_hz[f],
                    ) {
                        doppler_residuals.push((index, f, (p - pp) + 0.5 * (d + dp) * dt));
                    }
                }
            }
            if s.geometry_free || s.melbourne_wubbena || s.lli.iter().any(|&l| l) {
                mw_state = (mw.unwrap_or(0.0), u32::from(mw.is_some()));
            }
            self.tracks.insert(
                o.sat,
                Track {
                    t: *t,
                    gf_m: gf,
                    mw_mean_cycles: mw_state.0,
                    mw_count: mw_state.1,
                    phase_cycles: o.phase_cycles,
                    doppler_hz: o.doppler_hz,
                },
            );
            out.push(s);
        }
        if th.doppler_cycles > 0.0 && doppler_residuals.len() >= 3 {
            let mut values: Vec<f64> = doppler_residuals.iter().map(|r| r.2).collect();
            let clock = median(&mut values);
            for (index, f, r) in doppler_residuals {
                if abs(r - clock) > th.doppler_cycles {
                    out[index].doppler[f] = true;
                }
            }
        }
        let horizon = th.max_gap_s;
        self.tracks.retain(|_, tr| abs(t.diff(&tr.t)) <= horizon);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gnss::signals::Constellation;

    const F1: f64 = 1_575.42e6;
    const F2: f64 = 1_227.60e6;

    /// A satellite at range `range_m` with ionospheric delay `iono_m` on L1, receiver clock
    /// `clock_m`, range rate `rate_m_s`; phases in cycles with the given integer offsets.
    fn obs(prn: u8, range_m: f64, iono_m: f64, rate_m_s: f64, offsets: [f64; 2]) -> RawObs {
        let l = [SPEED_OF_LIGHT_M_S / F1, SPEED_OF_LIGHT_M_S / F2];
        let iono = [iono_m, iono_m * (F1 / F2) * (F1 / F2)];
        let mut o = RawObs::empty(SatId::new(Constellation::Gps, prn).unwrap());
        o.frequency_hz = [F1, F2];
        for f in 0..2 {
            o.code_m[f] = Some(range_m + iono[f]);
            o.phase_cycles[f] = Some((range_m - iono[f]) / l[f] + offsets[f]);
            o.doppler_hz[f] = Some(-rate_m_s / l[f]);
        }
        o
    }

    fn epochs(slip_at: Option<(usize, [f64; 2])>, th: SlipThresholds) -> Vec<Vec<Slips>> {
        let mut det = SlipDetector::new();
        let t0 = GpsTime::new(1316, 518_400.0).unwrap();
        (0..10)
            .map(|k| {
                let t = t0.add_seconds(k as f64);
                let o: Vec<RawObs> = (1..=5u8)
                    .map(|prn| {
                        let rate = 100.0 * f64::from(prn);
                        let range = 2.0e7 + rate * k as f64;
                        let mut off = [10.0 * f64::from(prn), -3.0];
                        if let Some((at, jump)) = slip_at {
                            if prn == 3 && k >= at {
                                off = [off[0] + jump[0], off[1] + jump[1]];
                            }
                        }
                        obs(prn, range, 5.0 + 0.001 * k as f64, rate, off)
                    })
                    .collect();
                det.check(&t, &o, &th)
            })
            .collect()
    }

    #[test]
    fn clean_data_has_no_slips() {
        let all = epochs(None, SlipThresholds::default());
        assert!(all.iter().flatten().all(|s| !s.any(0) && !s.any(1)));
    }

    #[test]
    fn injected_slips_are_found_by_the_expected_detectors() {
        // One cycle on L1 only: geometry-free (0.19 m) sees it, and Doppler with a 0.5-cycle
        // threshold; Melbourne–Wübbena sees 1 cycle, below its threshold.
        let tight = SlipThresholds {
            doppler_cycles: 0.5,
            ..SlipThresholds::default()
        };
        let all = epochs(Some((6, [1.0, 0.0])), tight);
        let s = all[6][2];
        assert!(s.geometry_free && !s.melbourne_wubbena, "{s:?}");
        assert!(s.doppler[0] && !s.doppler[1], "{s:?}");
        assert!(all[6].iter().enumerate().all(|(i, s)| i == 2 || !s.any(0)));
        assert!(!all[7][2].any(0), "only the slip epoch is flagged");
        // Slips of 9 and 7 cycles: the geometry-free change is 9λ₁ − 7λ₂ = 3.2 mm, under
        // 0.05 m, and the wide-lane jump of 2 cycles under 4; Doppler sees both carriers.
        let all = epochs(Some((4, [9.0, 7.0])), SlipThresholds::default());
        let s = all[4][2];
        assert!(!s.geometry_free && !s.melbourne_wubbena, "{s:?}");
        assert!(s.doppler[0] && s.doppler[1], "{s:?}");
        // A wide-lane jump of 5 cycles is caught by Melbourne–Wübbena.
        let all = epochs(Some((5, [5.0, 0.0])), SlipThresholds::default());
        assert!(all[5][2].melbourne_wubbena);
    }

    #[test]
    fn loss_of_lock_is_passed_through() {
        let mut det = SlipDetector::new();
        let t = GpsTime::new(1316, 0.0).unwrap();
        let mut o = obs(1, 2.0e7, 3.0, 0.0, [0.0, 0.0]);
        o.lli = [false, true];
        let s = det.check(&t, &[o], &SlipThresholds::default())[0];
        assert!(!s.any(0) && s.any(1));
    }
}
