//! GNSS spoofing detection against the INS (primer sections 5.1–5.2): a spoofer leads the
//! receiver off the truth smoothly enough to pass a per-epoch χ² gate, but the IMU did not
//! feel the acceleration the false track implies, so the innovations of the INS prediction
//! against GNSS stay biased for as long as the pull-off lasts.
//!
//! * A one-sided CUSUM (Page, "Continuous inspection schemes", Biometrika 41, 1954) of the
//!   normalized innovations squared of each fix (position and velocity parts together, `d`
//!   degrees of freedom): `g_k = max(0, g_{k−1} + min(NIS_k, c·d) − (1 + κ)·d)`. The expected
//!   NIS of a consistent filter is `d`; `κ` is the slack per degree of freedom and the cap `c`
//!   keeps one multipath outlier from raising the alarm alone. Spoofing is suspected from
//!   when `g` exceeds `h` until it has fallen back to zero.
//! * The CUSUM sums independent samples, but a receiver's position errors are correlated from
//!   fix to fix (its Table 3.3 terms vary over seconds to hours, and a multipath burst holds
//!   for seconds), so at 10 Hz one position error counted ten times per second would look
//!   like a spoof. The excess of a fix's position part over its slack therefore enters with
//!   the weight `min(1, Δt / τ_p)` (`Δt` since the previous fix, `τ_p` =
//!   `position_decorrelation_s`): about one independent position sample per `τ_p`. A
//!   position part below its slack, and the velocity part (Doppler errors are white), enter
//!   whole, so the statistic is never above the unweighted one. A drag-off spoof, whose false
//!   track needs a false velocity, shows in the velocity at once.
//! * The CUSUM is a test against χ²-distributed innovations: it is armed only while the
//!   filter's innovations are that consistent, i.e. after `arm_fixes` fixes whose running mean
//!   NIS per degree of freedom (exponential, over about `arm_fixes` fixes) is at most
//!   `arm_nis_per_dof`. A filter whose noise model does not fit its data (NIS far above its
//!   degrees of freedom fix after fix) cannot tell spoofing from its own misfit; the detector
//!   then stays disarmed rather than raise false alarms.
//! * The NIS of each part (position, velocity) enters divided by its *scale*: the part's own
//!   running mean NIS per degree of freedom (exponential over about `arm_fixes` fixes, learnt
//!   only from the fixes that find the statistic at zero, never below 1). For a consistent filter the scale is
//!   1 and nothing changes. Fixes whose stated σ understate their errors (a receiver's assumed
//!   velocity σ, a single-point fix's Doppler velocity) have NIS a factor above χ² fix after
//!   fix; the CUSUM then tests for a change from that factor, which is what a spoofer makes,
//!   rather than for the misfit itself, whose excess would otherwise add up at every fix. The
//!   scale is frozen while evidence accumulates, so a spoof does not raise its own reference.
//! * Position jumps between consecutive fixes at most `jump_max_gap_s` apart: the change of
//!   position minus the distance the fixes' own mean velocity explains, horizontally, beyond
//!   `position_jump_m` and beyond `jump_sigmas` times the two fixes' combined horizontal σ.

use super::gating::MeasurementOutcome;
use crate::earth::{Lla, Radii};
use crate::math::{cos, hypot};
use nalgebra::Vector3;

/// The detector's tunables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpoofingParams {
    /// Slack κ per degree of freedom above the expected NIS (default 1).
    pub cusum_slack_per_dof: f64,
    /// Alarm threshold h of the CUSUM statistic (default 100).
    pub cusum_threshold: f64,
    /// Cap c of one fix's NIS per degree of freedom (default 20).
    pub nis_cap_per_dof: f64,
    /// Fixes before the CUSUM can arm (default 50).
    pub arm_fixes: u32,
    /// Largest running mean NIS per degree of freedom at which the CUSUM is armed (default 2).
    pub arm_nis_per_dof: f64,
    /// Horizontal jump between consecutive fixes beyond their velocities, m (default 30).
    pub position_jump_m: f64,
    /// Jump threshold in σ of the two fixes' horizontal position difference (default 6).
    pub jump_sigmas: f64,
    /// Largest time between two fixes compared for a jump, s (default 2).
    pub jump_max_gap_s: f64,
    /// Time over which consecutive position innovations count as one independent sample
    /// in the CUSUM, s (default 1; 0 counts every fix whole).
    pub position_decorrelation_s: f64,
}

impl Default for SpoofingParams {
    fn default() -> Self {
        Self {
            cusum_slack_per_dof: 1.0,
            cusum_threshold: 100.0,
            nis_cap_per_dof: 20.0,
            arm_fixes: 50,
            arm_nis_per_dof: 2.0,
            position_jump_m: 30.0,
            jump_sigmas: 6.0,
            jump_max_gap_s: 2.0,
            position_decorrelation_s: 1.0,
        }
    }
}

/// A change of the integrity state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntegrityEvent {
    /// The CUSUM crossed its threshold (value: the statistic).
    SpoofingSuspected {
        /// The CUSUM statistic, dimensionless.
        statistic: f64,
    },
    /// The CUSUM came back to zero.
    SpoofingCleared,
    /// A fix jumped from the previous one.
    PositionJump {
        /// The horizontal jump beyond the velocities, m.
        jump_m: f64,
    },
}

/// A fix as the jump test keeps it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Fix {
    t_s: f64,
    /// Offset from the first fix, north, east, down, m.
    p_ned_m: Vector3<f64>,
    v_ned_m_s: Option<Vector3<f64>>,
    /// Horizontal 1-σ per axis, m.
    sigma_h_m: f64,
}

/// The spoofing detector: feed it every GNSS fix's outcome and position in time order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpoofingMonitor {
    params: SpoofingParams,
    statistic: f64,
    suspected: bool,
    /// Fixes with a computed NIS so far.
    fixes: u32,
    /// Running mean of the (capped) NIS per degree of freedom.
    mean_nis_per_dof: f64,
    /// Running mean NIS per degree of freedom of the main and the second part (their scales),
    /// and the fixes each has had while the statistic was at zero.
    part_mean_nis_per_dof: [f64; 2],
    part_fixes: [u32; 2],
    /// Time of validity of the previous fix with a computed NIS, s.
    last_nis_t_s: Option<f64>,
    /// The previous fix.
    last_fix: Option<Fix>,
    /// Latitude, longitude, and the metres per radian north and east at the first fix.
    origin: Option<(f64, f64, f64, f64)>,
}

impl SpoofingMonitor {
    /// A detector with `params`; not suspecting.
    pub fn new(params: SpoofingParams) -> Self {
        Self {
            params,
            statistic: 0.0,
            suspected: false,
            fixes: 0,
            mean_nis_per_dof: 0.0,
            part_mean_nis_per_dof: [0.0; 2],
            part_fixes: [0; 2],
            last_nis_t_s: None,
            last_fix: None,
            origin: None,
        }
    }

    /// Whether spoofing is suspected now.
    pub fn suspected(&self) -> bool {
        self.suspected
    }

    /// The CUSUM statistic.
    pub fn statistic(&self) -> f64 {
        self.statistic
    }

    /// Whether the CUSUM is armed (the innovations have been consistent enough).
    pub fn armed(&self) -> bool {
        self.fixes >= self.params.arm_fixes && self.mean_nis_per_dof <= self.params.arm_nis_per_dof
    }

    /// One fix's innovation test `o` (the parts whose NIS was computed count, whatever
    /// became of them): the CUSUM step, and the event if the state changed. Each part's NIS is
    /// divided by its scale (module docs); the main (position) part's excess over its slack is
    /// weighted by `min(1, Δt / position_decorrelation_s)`.
    pub fn innovation(&mut self, o: &MeasurementOutcome) -> Option<IntegrityEvent> {
        let p = self.params;
        let (mut nis, mut dof, mut excess) = (0.0, 0.0, 0.0);
        let position_weight = match self.last_nis_t_s {
            Some(t) if p.position_decorrelation_s > 0.0 => {
                ((o.t_valid_s - t) / p.position_decorrelation_s).clamp(0.0, 1.0)
            }
            _ => 1.0,
        };
        let weights = [position_weight, 1.0];
        let w_mean = 1.0 / f64::from(p.arm_fixes.max(1));
        let learn = self.statistic == 0.0 && !self.suspected;
        let mut per_dof = [f64::NAN; 2];
        for (k, (part, w)) in core::iter::once(&o.main)
            .chain(o.second.as_ref())
            .zip(weights)
            .enumerate()
        {
            if part.nis.is_finite() {
                let d = f64::from(part.dof);
                let capped = part.nis.min(p.nis_cap_per_dof * d);
                nis += capped;
                dof += d;
                let scale = self.part_mean_nis_per_dof[k].max(1.0);
                let e = capped / scale - (1.0 + p.cusum_slack_per_dof) * d;
                excess += if e > 0.0 { w * e } else { e };
                per_dof[k] = capped / d;
            }
        }
        if dof == 0.0 {
            return None;
        }
        self.last_nis_t_s = Some(o.t_valid_s);
        self.mean_nis_per_dof +=
            (nis / dof - self.mean_nis_per_dof) * w_mean.max(1.0 / f64::from(self.fixes + 1));
        self.fixes = self.fixes.saturating_add(1);
        if !self.suspected && !self.armed() {
            self.statistic = 0.0;
            self.learn_scales(&per_dof, w_mean);
            return None;
        }
        if learn {
            self.learn_scales(&per_dof, w_mean);
        }
        self.statistic = (self.statistic + excess).max(0.0);
        if !self.suspected && self.statistic > p.cusum_threshold {
            self.suspected = true;
            return Some(IntegrityEvent::SpoofingSuspected {
                statistic: self.statistic,
            });
        }
        if self.suspected && self.statistic == 0.0 {
            self.suspected = false;
            return Some(IntegrityEvent::SpoofingCleared);
        }
        None
    }

    /// Takes one fix's NIS per degree of freedom of each part (NaN: not computed) into the
    /// parts' scales (exponential means with weight `w_mean`, the first ones even).
    fn learn_scales(&mut self, per_dof: &[f64; 2], w_mean: f64) {
        for (k, x) in per_dof.iter().enumerate().filter(|(_, x)| x.is_finite()) {
            let (m, n) = (&mut self.part_mean_nis_per_dof[k], &mut self.part_fixes[k]);
            *m += (x - *m) * w_mean.max(1.0 / f64::from(*n + 1));
            *n = n.saturating_add(1);
        }
    }

    /// One fix's position, velocity (NED, m/s) and horizontal 1-σ per axis (m) at `t_s`: a
    /// [`IntegrityEvent::PositionJump`] when it jumped from the previous one.
    pub fn position(
        &mut self,
        t_s: f64,
        lla: &Lla,
        v_ned_m_s: Option<Vector3<f64>>,
        sigma_h_m: f64,
    ) -> Option<IntegrityEvent> {
        let (lat0, lon0, m_n, m_e) = *self.origin.get_or_insert_with(|| {
            let r = Radii::at(lla);
            (
                lla.lat_rad(),
                lla.lon_rad(),
                r.meridian_m,
                r.transverse_m * cos(lla.lat_rad()),
            )
        });
        let p = Vector3::new(
            (lla.lat_rad() - lat0) * m_n,
            (lla.lon_rad() - lon0) * m_e,
            -lla.alt_m(),
        );
        let previous = self.last_fix.replace(Fix {
            t_s,
            p_ned_m: p,
            v_ned_m_s,
            sigma_h_m,
        })?;
        let dt = t_s - previous.t_s;
        if !(dt > 0.0 && dt <= self.params.jump_max_gap_s) {
            return None;
        }
        let expected = match (previous.v_ned_m_s, v_ned_m_s) {
            (Some(a), Some(b)) => (a + b) * (0.5 * dt),
            _ => return None,
        };
        let d = p - previous.p_ned_m - expected;
        let jump_m = hypot(d.x, d.y);
        let limit_m = self
            .params
            .position_jump_m
            .max(self.params.jump_sigmas * hypot(previous.sigma_h_m, sigma_h_m));
        (jump_m > limit_m).then_some(IntegrityEvent::PositionJump { jump_m })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fusion::ins::gating::{MeasurementKind, PartOutcome, Verdict};

    /// A 10 Hz fix numbered `k` with these position and velocity NIS.
    fn fix_at(k: u32, nis_pos: f64, nis_vel: f64) -> MeasurementOutcome {
        let part = |nis| PartOutcome {
            nis,
            ..PartOutcome::skipped(Verdict::Accepted, 3)
        };
        MeasurementOutcome {
            kind: MeasurementKind::Gnss,
            t_valid_s: f64::from(k) * 0.1,
            main: part(nis_pos),
            second: Some(part(nis_vel)),
        }
    }

    #[test]
    fn a_step_in_the_innovations_raises_the_alarm_and_its_end_clears_it() {
        let mut m = SpoofingMonitor::new(SpoofingParams::default());
        // Consistent innovations (NIS = its 6 degrees of freedom): armed after 50, no alarm.
        for k in 0..200 {
            assert_eq!(m.innovation(&fix_at(k, 3.0, 3.0)), None);
        }
        assert!(m.armed() && !m.suspected());
        // A velocity innovation of NIS 30: 24 over the slack per fix, less the position
        // part's 3 below its slack, over 100 at the sixth (the first one, finding the
        // statistic at zero, raised the velocity's scale to 1.18).
        let first = (200..210)
            .find(|&k| m.innovation(&fix_at(k, 3.0, 30.0)).is_some())
            .unwrap();
        assert_eq!(first, 205);
        assert!(m.suspected());
        let cleared = (210..260).find(|&k| m.innovation(&fix_at(k, 1.0, 1.0)).is_some());
        assert!(cleared.is_some() && !m.suspected());
    }

    #[test]
    fn a_position_burst_at_10_hz_counts_once_per_second() {
        let mut m = SpoofingMonitor::new(SpoofingParams::default());
        for k in 0..200 {
            m.innovation(&fix_at(k, 3.0, 3.0));
        }
        // A 5 s multipath burst (position NIS 40 per fix, velocity consistent): 50 fixes of
        // 34 over the slack each would reach 1700; weighted by 0.1 they add 3.4 per fix, of
        // which the velocity's 3 below its slack takes back all but 0.4 (at most 20 in all;
        // the burst's running mean NIS disarms the detector before its end).
        let mut peak: f64 = 0.0;
        for k in 200..250 {
            assert_eq!(m.innovation(&fix_at(k, 40.0, 3.0)), None);
            peak = peak.max(m.statistic());
        }
        assert!(peak > 0.0 && peak <= 20.0 + 1e-9, "{peak}");
        // The same position innovations at 1 Hz are independent samples: 31 each, the
        // fourth is over 100.
        let mut slow = SpoofingMonitor::new(SpoofingParams::default());
        let at_1_hz = |k: u32, nis_pos| MeasurementOutcome {
            t_valid_s: f64::from(k),
            ..fix_at(k, nis_pos, 3.0)
        };
        for k in 0..200 {
            slow.innovation(&at_1_hz(k, 3.0));
        }
        let first = (200..210).find(|&k| slow.innovation(&at_1_hz(k, 40.0)).is_some());
        assert_eq!(first, Some(203));
    }

    #[test]
    fn a_part_whose_sigma_understates_its_errors_is_judged_against_its_own_scale() {
        // Position NIS 0.3, velocity NIS 1.5 with bursts of four fixes at 40 every 20 fixes
        // (velocity NIS per degree of freedom 3.1 on average, pooled 1.6: armed). Against χ²
        // a burst adds 4 × (40 − 6 + 0.3 − 6) = 113 and would raise the alarm; against the
        // velocity's scale (about 1.3, learnt from the fixes that find the statistic at zero)
        // it adds about 76, which the quiet fixes take back.
        let vel = |k: u32| if k % 20 < 4 { 40.0 } else { 1.5 };
        let mut m = SpoofingMonitor::new(SpoofingParams::default());
        let mut peak: f64 = 0.0;
        for k in 0..2000 {
            assert_eq!(m.innovation(&fix_at(k, 0.3, vel(k))), None, "fix {k}");
            peak = peak.max(m.statistic());
        }
        assert!(m.armed());
        assert!(peak > 50.0 && peak < 100.0, "{peak}");
    }

    #[test]
    fn a_misfit_filter_leaves_the_detector_disarmed() {
        let mut m = SpoofingMonitor::new(SpoofingParams::default());
        for k in 0..500 {
            assert_eq!(m.innovation(&fix_at(k, 20.0, 20.0)), None);
        }
        assert!(!m.armed());
    }

    #[test]
    fn a_jump_beyond_the_velocity_is_an_event_and_a_gap_is_not() {
        let mut m = SpoofingMonitor::new(SpoofingParams::default());
        let v = Some(Vector3::new(10.0, 0.0, 0.0));
        let at = |north_m: f64| Lla::new(0.8 + north_m / 6.37e6, 0.1, 100.0).unwrap();
        assert_eq!(m.position(0.0, &at(0.0), v, 1.0), None);
        assert_eq!(m.position(1.0, &at(10.0), v, 1.0), None);
        let e = m.position(2.0, &at(60.0), v, 1.0);
        assert!(
            matches!(e, Some(IntegrityEvent::PositionJump { jump_m }) if (jump_m - 40.0).abs() < 0.5)
        );
        // 60 s later (an outage): not compared.
        assert_eq!(m.position(62.0, &at(2000.0), v, 1.0), None);
    }
}
