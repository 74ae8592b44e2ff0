//! Receiver clock and time-tag checks of raw GNSS epochs (primer section 5.2: a spoofer or a
//! faulty receiver shows as clock and time jumps):
//!
//! * an epoch whose time of validity is not after the previous one's (a time tag going
//!   backwards, or repeated) is an event `gnss_time_backwards` (value: the step, s) and is not
//!   used; RINEX and UBX readers take epochs in file order without checking it;
//! * a receiver time tag that advances differently from the run's time base by more than
//!   [`TIME_JUMP_S`] between two epochs is an event `gnss_time_jump` (value: the difference,
//!   s). Only gnss_raw.csv has both; for RINEX and UBX the time base is the time tag itself;
//! * a tightly coupled filter that re-initializes its receiver clock bias (its clock-free
//!   innovations jumped by more than [`sextant::fusion::ins::CLOCK_JUMP_M`] from the bias its
//!   drift predicted) after its first start is an event `gnss_clock_jump` (value: the change of
//!   the bias, m);
//! * a step of the receiver clock drift ([`sextant::fusion::ins::ClockDriftMonitor`]) is an
//!   event `gnss_clock_drift_jump` (value: the step, m/s): each epoch's drift is its
//!   single-point fix's (the Doppler solution), or, tightly coupled after the alignment, the
//!   median clock-free range-rate residual against the filter's position and velocity
//!   ([`sextant::fusion::ins::clock_free_drift_m_s`]). A step of metres per second keeps the
//!   bias under the 1 km jump threshold for minutes.

use sextant::fusion::ins::{ClockDriftMonitor, RangeEpochOutcome};
use sextant_io::nav_input::ObservationEpoch;

use super::super::run::{Event, EventKind};
use super::Forward;

/// Largest difference between the advance of a receiver time tag and that of the run's time
/// base between two epochs, s (1 ms: a receiver clock steers in millisecond steps; the drift
/// of a TCXO moves the tag microseconds per second).
pub const TIME_JUMP_S: f64 = 1e-3;

/// The previous epoch's times and whether the receiver clock has started.
#[derive(Debug, Default)]
pub(super) struct ClockTimeChecks {
    /// Time of validity and receiver time tag (GPS seconds since the GPS epoch) of the
    /// previous epoch.
    previous: Option<(f64, f64)>,
    /// The filter's receiver clock has been started.
    pub(super) clock_started: bool,
    /// The clock-drift step detector.
    drift: ClockDriftMonitor,
}

impl<const N: usize> Forward<'_, N> {
    /// Checks the time tags of `epoch` against the previous epoch's; whether it must be left
    /// out (not after the previous one).
    pub(super) fn time_tag_rejects(&mut self, epoch: &ObservationEpoch) -> bool {
        let Some(feed) = self.raw.as_mut() else {
            return false;
        };
        let tag_s = epoch.time.seconds_since_epoch();
        let event = match feed.checks.previous {
            Some((t_s, _)) if epoch.t_s <= t_s => {
                Some((EventKind::GnssTimeBackwards, epoch.t_s - t_s))
            }
            Some((t_s, tag0_s)) => {
                let jump_s = (tag_s - tag0_s) - (epoch.t_s - t_s);
                (jump_s.abs() > TIME_JUMP_S).then_some((EventKind::GnssTimeJump, jump_s))
            }
            None => None,
        };
        let backwards = matches!(event, Some((EventKind::GnssTimeBackwards, _)));
        if !backwards {
            feed.checks.previous = Some((epoch.t_s, tag_s));
        }
        if let Some((kind, value)) = event {
            self.report.events.push(Event::at(epoch.t_s, kind, value));
        }
        backwards
    }

    /// Feeds the clock drift the epoch at `t_s` shows (`None`: it shows none) to the drift-step
    /// detector; a step is an event.
    pub(super) fn clock_drift_check(&mut self, t_s: f64, drift_m_s: Option<f64>) {
        let (Some(feed), Some(drift_m_s)) = (self.raw.as_mut(), drift_m_s) else {
            return;
        };
        if let Some(step_m_s) = feed.checks.drift.observe(t_s, drift_m_s) {
            let kind = EventKind::GnssClockDriftJump;
            self.report.events.push(Event::at(t_s, kind, step_m_s));
        }
    }

    /// Records a re-initialization of the receiver clock at the epoch of `o` as a clock jump
    /// (`bias_before_m`: the bias the filter predicted), unless it is the clock's first start.
    pub(super) fn clock_jump_check(&mut self, o: &RangeEpochOutcome, bias_before_m: f64) {
        let Some(feed) = self.raw.as_mut() else {
            return;
        };
        if o.clock_reset && feed.checks.clock_started {
            let bias_m = self.ekf.state().clock.bias_m;
            self.report.events.push(Event::at(
                o.t_valid_s,
                EventKind::GnssClockJump,
                bias_m - bias_before_m,
            ));
        }
        feed.checks.clock_started |= o.clock_reset;
    }
}
