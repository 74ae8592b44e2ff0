//! The jamming monitor in the forward pass: the C/N0 of every raw GNSS epoch goes to
//! [`sextant::fusion::ins::JammingMonitor`] before the epoch reaches the filter; its changes
//! become `gnss_jamming_suspected` / `gnss_jamming_cleared` events at the epoch's time of
//! validity, and under `jamming_policy = "exclude"` an epoch that arrives while jamming is
//! suspected is not handed to the filter (neither as a fix nor as satellite ranges).
//!
//! A source without C/N0 (a RINEX file without `S` observations, a gnss_raw.csv without the
//! `cn0_dbhz` column) never feeds the monitor, so jamming stays unmonitored rather than every
//! signal seeming lost; once C/N0 has been seen, an epoch without any measurement is fed too
//! (every signal lost).

use sextant::fusion::ins::JammingEvent;
use sextant_io::nav_input::ObservationEpoch;

use super::super::config::IntegrityPolicy;
use super::super::run::{Event, EventKind};
use super::Forward;

impl<const N: usize> Forward<'_, N> {
    /// Feeds `epoch` to the jamming monitor; whether the filter must not have it (jamming
    /// suspected and [`IntegrityPolicy::Exclude`]).
    pub(super) fn jamming_withholds(&mut self, epoch: &ObservationEpoch) -> bool {
        let lost_all = epoch.measurements.is_empty() && self.report.jamming_epochs > 0;
        if epoch.cn0.is_empty() && !lost_all {
            return false;
        }
        self.report.jamming_epochs += 1;
        let signals = epoch.cn0.iter().map(|c| (c.sat, c.band, c.cn0_dbhz));
        let change = self.jamming.epoch(epoch.t_s, signals, None);
        let (kind, value) = match change {
            None => (None, f64::NAN),
            Some(JammingEvent::Suspected { mean_drop_db, .. }) => {
                (Some(EventKind::GnssJammingSuspected), mean_drop_db)
            }
            Some(JammingEvent::Cleared) => (Some(EventKind::GnssJammingCleared), f64::NAN),
        };
        if let Some(kind) = kind {
            self.report.events.push(Event::at(epoch.t_s, kind, value));
        }
        let withhold =
            self.settings.jamming_policy == IntegrityPolicy::Exclude && self.jamming.suspected();
        self.report.jamming_excluded += u64::from(withhold);
        withhold
    }
}
