//! The constellation-consistency monitor in the forward pass: every tightly coupled epoch's
//! satellite ranges go to [`sextant::fusion::ins::ConstellationMonitor`] with the filter's
//! predicted antenna position, velocity and velocity covariance, before the filter uses them.
//! Its changes become events at the epoch's time of validity —
//! `gnss_constellation_inconsistent_<system>` (value: the CUSUM statistic) and
//! `gnss_constellation_consistent` —, the suspicion raises the `gnss_spoofing_suspected` flag,
//! and under `spoofing_policy = "exclude"` the suspected constellation's satellites are left out
//! of the filter's update while it lasts (the monitor still sees them, so the suspicion can
//! clear); each such epoch counts in `spoofing_excluded`.

use nalgebra::{Matrix3, Vector3};
use sextant::earth::Ecef;
use sextant::fusion::ins::{ConsistencyEvent, VEL};
use sextant::gnss::ranging::SatelliteRange;

use super::super::config::IntegrityPolicy;
use super::super::run::{Event, EventKind};
use super::Forward;

impl<const N: usize> Forward<'_, N> {
    /// Tests the epoch valid at `t_valid_s` (`ranges`, predicted from antenna `rx` moving at
    /// `v_ecef_m_s`, with `c_en` the NED → ECEF rotation there) and, under
    /// [`IntegrityPolicy::Exclude`], removes the suspected constellation's satellites.
    pub(super) fn constellation_check(
        &mut self,
        t_valid_s: f64,
        ranges: &mut Vec<SatelliteRange>,
        rx: &Ecef,
        v_ecef_m_s: &Vector3<f64>,
        c_en: &Matrix3<f64>,
    ) {
        let p_v_ned: Matrix3<f64> = self.ekf.covariance().fixed_view::<3, 3>(VEL, VEL).into();
        let p_v = c_en * p_v_ned * c_en.transpose();
        let change = self
            .constellations
            .epoch(t_valid_s, ranges, rx, v_ecef_m_s, &p_v);
        let kind = match change {
            None => None,
            Some(ConsistencyEvent::Inconsistent {
                constellation,
                statistic,
            }) => Some((
                EventKind::GnssConstellationInconsistent(constellation),
                statistic,
            )),
            Some(ConsistencyEvent::Consistent) => {
                Some((EventKind::GnssConstellationConsistent, f64::NAN))
            }
        };
        if let Some((kind, value)) = kind {
            self.report.events.push(Event::at(t_valid_s, kind, value));
        }
        let suspect = self.constellations.suspected();
        if let (Some(c), IntegrityPolicy::Exclude) = (suspect, self.settings.spoofing_policy) {
            ranges.retain(|r| r.sat.system != c);
            self.report.spoofing_excluded += 1;
        }
    }
}
