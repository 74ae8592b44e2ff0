//! Raw GNSS epochs in the forward pass: a single-point fix for the alignment and for loosely
//! coupled runs, the satellites' pseudoranges and Doppler once a tightly coupled filter is
//! aligned (each epoch applied after its arrival, as the fixes are).

use sextant::earth::{c_ne, Ecef};
use sextant::fusion::ins::{clock_free_drift_m_s, RangeEpochOutcome, Verdict};
use sextant_io::nav_input::ObservationEpoch;

use super::super::innovations::SatelliteUpdate;
use super::super::raw::{RawGnss, RawSummary};
use super::clock_time::ClockTimeChecks;
use super::Forward;

/// The raw observations of a run and the next epoch.
pub(in crate::ins) struct RawFeed {
    gnss: RawGnss,
    next: Option<ObservationEpoch>,
    done: bool,
    /// The clock and time-tag checks.
    pub(super) checks: ClockTimeChecks,
}

impl RawFeed {
    pub(in crate::ins) fn new(gnss: RawGnss) -> Self {
        Self {
            gnss,
            next: None,
            done: false,
            checks: ClockTimeChecks::default(),
        }
    }

    /// The next epoch that has arrived by `t_s` (`latency` after its time of validity).
    fn arrived(&mut self, t_s: f64, latency: f64) -> anyhow::Result<Option<ObservationEpoch>> {
        if self.next.is_none() && !self.done {
            self.next = self.gnss.next_epoch()?;
            self.done = self.next.is_none();
        }
        Ok(match &self.next {
            Some(e) if e.t_s + latency <= t_s => self.next.take(),
            _ => None,
        })
    }
}

/// The epoch's verdict as the GNSS position counts take it: used if any pseudorange was.
fn epoch_verdict(o: &RangeEpochOutcome) -> Verdict {
    let p = &o.pseudoranges;
    if p.used > 0 {
        if p.down_weighted > 0 {
            Verdict::DownWeighted
        } else {
            Verdict::Accepted
        }
    } else if p.rejected > 0 {
        Verdict::RejectedGate
    } else {
        o.verdict
    }
}

impl<const N: usize> Forward<'_, N> {
    /// Hands the filter every raw epoch that has arrived by `t_s`.
    pub(super) fn deliver_raw(&mut self, t_s: f64) -> anyhow::Result<()> {
        let latency = self.latency_s;
        loop {
            let Some(feed) = self.raw.as_mut() else {
                return Ok(());
            };
            let Some(epoch) = feed.arrived(t_s, latency)? else {
                return Ok(());
            };
            let tight = feed.gnss.tight && self.ekf.is_aligned();
            self.report
                .raw
                .get_or_insert_with(RawSummary::default)
                .epochs += 1;
            self.report.gnss.read += 1;
            if self.time_tag_rejects(&epoch) {
                continue;
            }
            if self.job.drop_gnss.iter().any(|w| w.contains(epoch.t_s)) {
                self.report.gnss.dropped += 1;
                continue;
            }
            if self.jamming_withholds(&epoch) {
                continue;
            }
            if tight {
                let clock = self.raw.as_mut().and_then(|f| f.gnss.take_fix_clock());
                if let (Some(clock), Some(feed)) = (clock, self.raw.as_mut()) {
                    let started = self.ekf.start_receiver_clock(&clock);
                    feed.checks.clock_started |= started;
                    if let Some(summary) = self.report.raw.as_mut() {
                        summary.clock_resets += u64::from(started);
                    }
                }
                self.apply_ranges(&epoch, latency)?;
                continue;
            }
            let Some(feed) = self.raw.as_mut() else {
                return Ok(());
            };
            match feed.gnss.fix(&epoch) {
                Some(g) => {
                    if let Some(v) = g.v_ned_m_s {
                        let speed = v.x.hypot(v.y);
                        let max = self.report.gnss_max_speed_m_s.get_or_insert(speed);
                        *max = max.max(speed);
                    }
                    if let Some(s) = self.report.raw.as_mut() {
                        s.fixes += 1;
                    }
                    let drift = self.raw.as_ref().and_then(|f| f.gnss.fix_drift_m_s());
                    self.clock_drift_check(epoch.t_s, drift);
                    self.apply_fix(t_s, &g, latency);
                }
                None => {
                    if let Some(s) = self.report.raw.as_mut() {
                        s.epochs_without_fix += 1;
                    }
                }
            }
        }
    }

    /// One epoch's satellite ranges, predicted from the filter's antenna position now.
    fn apply_ranges(&mut self, epoch: &ObservationEpoch, latency: f64) -> anyhow::Result<()> {
        let sol = self.ekf.solution();
        let st = &sol.state;
        let lever_ned = st.q_nb * st.lever_arm_b_m;
        let rx = Ecef::from(st.lla.to_ecef().vector() + c_ne(&st.lla).transpose() * lever_ned);
        let Some(feed) = self.raw.as_ref() else {
            return Ok(());
        };
        let mut ranges = feed.gnss.ranges(epoch, &rx)?;
        let c_en = c_ne(&st.lla).transpose();
        let v_ecef_m_s = c_en * st.v_ned_m_s;
        self.clock_drift_check(epoch.t_s, clock_free_drift_m_s(&ranges, &rx, &v_ecef_m_s));
        self.constellation_check(epoch.t_s, &mut ranges, &rx, &v_ecef_m_s, &c_en);
        let bias_before_m = st.clock.bias_m;
        let (records, gates) = (&mut self.report.satellite_updates, &self.gates);
        let o = self
            .ekf
            .satellite_ranges(epoch.t_s + latency, &ranges, |u| {
                records.push(SatelliteUpdate::new(ranges[u.satellite].sat, u, gates));
            });
        self.clock_jump_check(&o, bias_before_m);
        let verdict = epoch_verdict(&o);
        self.report
            .gnss_position
            .count(verdict, &mut self.pending.gnss_pos);
        if o.range_rates.used + o.range_rates.rejected > 0 {
            let v = if o.range_rates.used > 0 {
                Verdict::Accepted
            } else {
                Verdict::RejectedGate
            };
            self.report
                .gnss_velocity
                .count(v, &mut self.pending.gnss_vel);
        }
        let counts = &mut self.report.gnss;
        if verdict.used() {
            counts.used += 1;
            self.pending.gnss_used = true;
        } else if verdict.rejected() {
            counts.rejected += 1;
            self.pending.gnss_rejected = true;
        }
        if let Some(s) = self.report.raw.as_mut() {
            s.count(&o);
        }
        Ok(())
    }
}
