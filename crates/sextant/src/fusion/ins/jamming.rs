//! GNSS jamming detection from the signals' carrier-to-noise density (primer sections 5.1–5.2):
//! a jammer raises the noise floor of the whole band, so the C/N0 of every tracked satellite
//! falls at once, while a blocked or shadowed satellite loses its own signal alone and a setting
//! one loses a few tenths of a dB-Hz per minute.
//!
//! * Each signal (satellite and RINEX band) keeps its own running C/N0 level, an exponential
//!   mean with time constant `level_time_constant_s` (weight `min(1, Δt/τ)` per epoch), so the
//!   slow change with elevation is followed and is never taken for jamming. The level counts
//!   after `level_samples` epochs; it is frozen while the signal is dropped or jamming is
//!   suspected, so a jammer does not become the new normal.
//! * At each epoch a monitored signal (one with a level) is *dropped* when its C/N0 is
//!   `drop_db` or more below its level, or when it is missing from the epoch (lock lost) within
//!   `lost_hold_s` of its last measurement (while jamming is suspected, within `forget_s`).
//!   The epoch shows a common drop when at least `min_signals` are monitored and at least
//!   `drop_fraction` of them are dropped.
//! * The receiver's own RF monitors (u-blox MON-HW/MON-RF: noise level, AGC count, CW jamming
//!   indicator, jamming state), when an epoch carries them, must agree: under broadband
//!   jamming the noise level rises and the AGC turns its gain down. Each indicator has a running
//!   level like the signals'; the receiver agrees when it flags jamming itself, or its noise is
//!   `noise_rise_db` above its level, or its AGC count `agc_drop_fraction` below its level, or
//!   its CW indicator `jam_ind_rise` above its level. Without RF monitors the common drop alone
//!   decides.
//! * Jamming is suspected after `onset_epochs` consecutive epochs that satisfy this, and cleared
//!   after `clear_epochs` that do not.
//!
//! Up to [`MAX_SIGNALS`] signals are followed (no heap); further ones are ignored.

use crate::gnss::SatId;
use crate::math::powf;

/// Signals followed at once (satellites × bands).
pub const MAX_SIGNALS: usize = 96;

/// The detector's tunables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JammingParams {
    /// C/N0 below a signal's running level that counts as a drop, dB (default 6).
    pub drop_db: f64,
    /// Fraction of the monitored signals that must be dropped at once (default 0.75).
    pub drop_fraction: f64,
    /// Fewest monitored signals for a common drop (default 4).
    pub min_signals: u32,
    /// Time constant of the running levels, s (default 20).
    pub level_time_constant_s: f64,
    /// Epochs before a signal's (or an RF indicator's) level counts (default 10).
    pub level_samples: u32,
    /// A monitored signal missing from an epoch counts as dropped this long after its last
    /// measurement, s (default 5).
    pub lost_hold_s: f64,
    /// A signal not measured for this long is forgotten, s (default 60).
    pub forget_s: f64,
    /// Consecutive epochs with a common drop before jamming is suspected (default 2).
    pub onset_epochs: u32,
    /// Consecutive epochs without one before the suspicion clears (default 3).
    pub clear_epochs: u32,
    /// Rise of the receiver's noise level above its running level that agrees, dB (default 1).
    pub noise_rise_db: f64,
    /// Fall of the AGC count below its running level that agrees, fraction (default 0.1).
    pub agc_drop_fraction: f64,
    /// Rise of the CW jamming indicator (0 … 255) above its running level that agrees
    /// (default 30).
    pub jam_ind_rise: f64,
}

impl Default for JammingParams {
    fn default() -> Self {
        Self {
            drop_db: 6.0,
            drop_fraction: 0.75,
            min_signals: 4,
            level_time_constant_s: 20.0,
            level_samples: 10,
            lost_hold_s: 5.0,
            forget_s: 60.0,
            onset_epochs: 2,
            clear_epochs: 3,
            noise_rise_db: 1.0,
            agc_drop_fraction: 0.1,
            jam_ind_rise: 30.0,
        }
    }
}

/// The receiver's RF monitors at an epoch (u-blox MON-HW or MON-RF); `None` where not
/// reported.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RfIndicators {
    /// Noise level of the GNSS core (MON-HW `noisePerMS`).
    pub noise_per_ms: Option<f64>,
    /// AGC monitor count (0 … 8191).
    pub agc_cnt: Option<f64>,
    /// CW jamming indicator (0 … 255).
    pub jam_ind: Option<f64>,
    /// The receiver reports interference itself (jamming state warning or critical).
    pub receiver_jammed: bool,
}

/// A change of the jamming state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JammingEvent {
    /// Jamming became suspected.
    Suspected {
        /// Mean C/N0 drop of the measured monitored signals below their levels, dB (NaN when
        /// every one was lost).
        mean_drop_db: f64,
        /// Monitored signals dropped.
        dropped: u32,
        /// Signals monitored.
        monitored: u32,
    },
    /// The suspicion cleared.
    Cleared,
}

/// A running mean that counts after `level_samples` updates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Level {
    value: f64,
    samples: u32,
    t_s: f64,
}

impl Level {
    fn update(&mut self, t_s: f64, x: f64, tau_s: f64) {
        let w = if self.samples == 0 {
            1.0
        } else {
            ((t_s - self.t_s) / tau_s).clamp(0.0, 1.0)
        };
        self.value += w * (x - self.value);
        self.samples = self.samples.saturating_add(1);
        self.t_s = t_s;
    }

    fn counts(&self, p: &JammingParams) -> bool {
        self.samples >= p.level_samples
    }
}

/// One followed signal.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Track {
    sat: SatId,
    band: u8,
    level: Level,
    /// When it was last measured, s.
    last_s: f64,
    /// The epoch counter at its last measurement.
    seen: u64,
}

/// The jamming detector (module docs).
#[derive(Debug, Clone)]
pub struct JammingMonitor {
    params: JammingParams,
    tracks: [Option<Track>; MAX_SIGNALS],
    noise: Level,
    agc: Level,
    jam_ind: Level,
    epoch: u64,
    run_true: u32,
    run_false: u32,
    suspected: bool,
}

/// The C/N0 of the signals of one epoch against their levels.
#[derive(Debug, Clone, Copy, Default)]
struct Tally {
    monitored: u32,
    dropped: u32,
    drop_sum_db: f64,
    measured: u32,
}

impl JammingMonitor {
    /// A detector with `params`, nothing followed yet.
    pub fn new(params: JammingParams) -> Self {
        Self {
            params,
            tracks: [None; MAX_SIGNALS],
            noise: Level::default(),
            agc: Level::default(),
            jam_ind: Level::default(),
            epoch: 0,
            run_true: 0,
            run_false: 0,
            suspected: false,
        }
    }

    /// Whether jamming is suspected.
    pub fn suspected(&self) -> bool {
        self.suspected
    }

    /// One epoch at `t_s`: the C/N0 (dB-Hz) of each signal measured, as (satellite, RINEX
    /// band, C/N0), and the receiver's RF monitors if the epoch has them. Non-finite C/N0
    /// values are ignored. Returns the change of state, if any.
    pub fn epoch(
        &mut self,
        t_s: f64,
        signals: impl IntoIterator<Item = (SatId, u8, f64)>,
        rf: Option<&RfIndicators>,
    ) -> Option<JammingEvent> {
        self.epoch += 1;
        let p = self.params;
        let mut tally = Tally::default();
        for (sat, band, cn0) in signals {
            if cn0.is_finite() {
                self.signal(t_s, sat, band, cn0, &mut tally);
            }
        }
        let hold_s = if self.suspected {
            p.forget_s
        } else {
            p.lost_hold_s
        };
        for slot in &mut self.tracks {
            let Some(tr) = slot else { continue };
            if tr.seen == self.epoch {
                continue;
            }
            if t_s - tr.last_s > p.forget_s {
                *slot = None;
            } else if tr.level.counts(&p) && t_s - tr.last_s <= hold_s {
                tally.monitored += 1;
                tally.dropped += 1;
            }
        }
        let common = tally.monitored >= p.min_signals
            && f64::from(tally.dropped) >= p.drop_fraction * f64::from(tally.monitored);
        let agrees = rf.is_none_or(|rf| self.rf_agrees(t_s, rf, common));
        if common && agrees {
            self.run_true += 1;
            self.run_false = 0;
        } else {
            self.run_false += 1;
            self.run_true = 0;
        }
        if !self.suspected && self.run_true >= p.onset_epochs {
            self.suspected = true;
            let mean_drop_db = if tally.measured > 0 {
                tally.drop_sum_db / f64::from(tally.measured)
            } else {
                f64::NAN
            };
            return Some(JammingEvent::Suspected {
                mean_drop_db,
                dropped: tally.dropped,
                monitored: tally.monitored,
            });
        }
        if self.suspected && self.run_false >= p.clear_epochs {
            self.suspected = false;
            return Some(JammingEvent::Cleared);
        }
        None
    }

    /// One measured signal: compared with its level, which it then updates unless dropped or
    /// jamming is suspected.
    fn signal(&mut self, t_s: f64, sat: SatId, band: u8, cn0: f64, tally: &mut Tally) {
        let p = self.params;
        let found = self
            .tracks
            .iter()
            .position(|t| t.is_some_and(|t| t.sat == sat && t.band == band));
        let Some(i) = found.or_else(|| self.tracks.iter().position(Option::is_none)) else {
            return;
        };
        let tr = self.tracks[i].get_or_insert(Track {
            sat,
            band,
            level: Level::default(),
            last_s: t_s,
            seen: 0,
        });
        let mut dropped = false;
        if tr.level.counts(&p) {
            let drop_db = tr.level.value - cn0;
            dropped = drop_db >= p.drop_db;
            tally.monitored += 1;
            tally.dropped += u32::from(dropped);
            tally.measured += 1;
            tally.drop_sum_db += drop_db;
        }
        if !dropped && !self.suspected {
            tr.level.update(t_s, cn0, p.level_time_constant_s);
        }
        tr.last_s = t_s;
        tr.seen = self.epoch;
    }

    /// Whether the RF monitors show interference; their levels follow while they do not and
    /// the signals show no common drop.
    fn rf_agrees(&mut self, t_s: f64, rf: &RfIndicators, common: bool) -> bool {
        let p = self.params;
        let rise = |l: &Level, x: Option<f64>, test: &dyn Fn(f64, f64) -> bool| {
            x.is_some_and(|x| l.counts(&p) && test(x, l.value))
        };
        let noise_factor = powf(10.0, p.noise_rise_db / 10.0);
        let agrees = rf.receiver_jammed
            || rise(&self.noise, rf.noise_per_ms, &|x, l| x >= l * noise_factor)
            || rise(&self.agc, rf.agc_cnt, &|x, l| {
                x <= l * (1.0 - p.agc_drop_fraction)
            })
            || rise(&self.jam_ind, rf.jam_ind, &|x, l| x >= l + p.jam_ind_rise);
        if !agrees && !common && !self.suspected {
            let tau = p.level_time_constant_s;
            let levels = [
                (&mut self.noise, rf.noise_per_ms),
                (&mut self.agc, rf.agc_cnt),
                (&mut self.jam_ind, rf.jam_ind),
            ];
            for (level, x) in levels {
                if let Some(x) = x.filter(|x| x.is_finite()) {
                    level.update(t_s, x, tau);
                }
            }
        }
        agrees
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gnss::Constellation;

    fn sats(n: u8) -> impl Iterator<Item = SatId> {
        (1..=n).map(|prn| SatId {
            system: Constellation::Gps,
            prn,
        })
    }

    /// Eight satellites at 40 … 47 dB-Hz, 1 Hz, each lowered by `drop(t, index)` dB.
    fn run(
        m: &mut JammingMonitor,
        t: core::ops::Range<u32>,
        drop: impl Fn(u32, u8) -> f64,
        rf: impl Fn(u32) -> Option<RfIndicators>,
    ) -> Option<(u32, JammingEvent)> {
        let mut first = None;
        for k in t {
            let signals = sats(8).map(|s| (s, 1, 40.0 + f64::from(s.prn) - drop(k, s.prn)));
            if let Some(e) = m.epoch(f64::from(k), signals, rf(k).as_ref()) {
                first.get_or_insert((k, e));
            }
        }
        first
    }

    #[test]
    fn a_drop_on_every_satellite_is_jamming_and_clears_after_it() {
        let mut m = JammingMonitor::new(JammingParams::default());
        let jam = |k: u32, _| if (60..90).contains(&k) { 12.0 } else { 0.0 };
        let e = run(&mut m, 0..60, jam, |_| None);
        assert_eq!(e, None);
        let (k, e) = run(&mut m, 60..90, jam, |_| None).expect("detected");
        assert_eq!(k, 61, "after onset_epochs = 2 epochs");
        let JammingEvent::Suspected {
            mean_drop_db,
            dropped,
            monitored,
        } = e
        else {
            panic!("{e:?}")
        };
        assert!((mean_drop_db - 12.0).abs() < 1e-9 && dropped == 8 && monitored == 8);
        assert!(m.suspected());
        let (k, e) = run(&mut m, 90..120, jam, |_| None).expect("cleared");
        assert_eq!((k, e), (92, JammingEvent::Cleared));
    }

    #[test]
    fn one_satellite_blocked_or_a_slow_fade_is_not_jamming() {
        let mut m = JammingMonitor::new(JammingParams::default());
        // Satellite 3 blocked (−20 dB) for 30 s, everyone fading 0.05 dB/s (elevation).
        let drop = |k: u32, prn| {
            let blocked = prn == 3 && (60..90).contains(&k);
            0.05 * f64::from(k) + if blocked { 20.0 } else { 0.0 }
        };
        assert_eq!(run(&mut m, 0..300, drop, |_| None), None);
        // Three of eight lost altogether: still below 75 %.
        let mut m = JammingMonitor::new(JammingParams::default());
        run(&mut m, 0..60, |_, _| 0.0, |_| None);
        for k in 60..80 {
            let signals = sats(8)
                .filter(|s| s.prn > 3)
                .map(|s| (s, 1, 40.0 + f64::from(s.prn)));
            assert_eq!(m.epoch(f64::from(k), signals, None), None);
        }
    }

    #[test]
    fn losing_every_signal_at_once_is_jamming() {
        let mut m = JammingMonitor::new(JammingParams::default());
        run(&mut m, 0..60, |_, _| 0.0, |_| None);
        assert_eq!(m.epoch(60.0, core::iter::empty(), None), None);
        let e = m.epoch(61.0, core::iter::empty(), None);
        assert!(
            matches!(e, Some(JammingEvent::Suspected { dropped: 8, monitored: 8, mean_drop_db }) if mean_drop_db.is_nan()),
            "{e:?}"
        );
    }

    #[test]
    fn the_receivers_rf_monitors_must_agree_when_present() {
        let quiet = |_| {
            Some(RfIndicators {
                noise_per_ms: Some(80.0),
                agc_cnt: Some(5000.0),
                jam_ind: Some(5.0),
                receiver_jammed: false,
            })
        };
        let jam = |k: u32, _| if k >= 60 { 12.0 } else { 0.0 };
        // C/N0 drops but the receiver's noise and AGC stay: not jamming.
        let mut m = JammingMonitor::new(JammingParams::default());
        assert_eq!(run(&mut m, 0..90, jam, quiet), None);
        // The noise level rises 3 dB with the drop: jamming.
        let noisy = |k: u32| {
            Some(RfIndicators {
                noise_per_ms: Some(if k >= 60 { 160.0 } else { 80.0 }),
                ..quiet(k).expect("some")
            })
        };
        let mut m = JammingMonitor::new(JammingParams::default());
        let (k, _) = run(&mut m, 0..90, jam, noisy).expect("detected");
        assert_eq!(k, 61);
        // The AGC turning down agrees as well; the receiver's own flag too.
        let agc = |k: u32| {
            Some(RfIndicators {
                agc_cnt: Some(if k >= 60 { 3000.0 } else { 5000.0 }),
                ..quiet(k).expect("some")
            })
        };
        let mut m = JammingMonitor::new(JammingParams::default());
        assert!(run(&mut m, 0..90, jam, agc).is_some());
        let flagged = |k: u32| {
            Some(RfIndicators {
                receiver_jammed: k >= 60,
                ..quiet(k).expect("some")
            })
        };
        let mut m = JammingMonitor::new(JammingParams::default());
        assert!(run(&mut m, 0..90, jam, flagged).is_some());
    }
}
