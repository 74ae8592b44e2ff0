//! Spoofing of one GNSS constellation, detected from the disagreement between constellations in
//! tightly coupled epochs (primer sections 5.1–5.2): a spoofer that takes over the signals of
//! one system (a simulator transmitting Galileo only, say) drags that system's solution off
//! while the others keep measuring the truth.
//!
//! * What the receiver clock cannot absorb. A constant offset of the spoofed system's ranges is
//!   taken up by its inter-system bias, and a constant offset of its range rates by a clock
//!   drift. A false position moving at a drag rate `v_d` away from the truth changes every
//!   satellite's range rate by `−eᵢᵀ v_d` (`eᵢ` the unit vector to satellite `i`): a different
//!   change per satellite, which is a velocity, not a clock. So each constellation `c` with at
//!   least `min_satellites` range rates gets its own least-squares velocity correction `δv_c`
//!   and clock drift `δḃ_c` from the range-rate residuals about the filter's prediction (the
//!   antenna position and velocity before the epoch's updates): rows `[gᵢᵀ 1]` with `gᵢ =
//!   ∂ρ̇ᵢ/∂v` ([`SatelliteRange::range_rate`]), weights `1/σᵢ²` (the Doppler velocity
//!   solution of single-point positioning, Groves 2013, chapter 9). Its velocity covariance
//!   `C_c` is the velocity block of the inverse normal matrix (the drift marginalized).
//! * The test of equal means, a solution-separation test between subsets of satellites as in
//!   advanced RAIM (Blanch, Walter and Enge, "RAIM with optimal integrity and continuity
//!   allocations under multiple failures", IEEE Trans. AES 46(3), 2010), here with one subset
//!   per constellation; for two systems it is the χ² of the difference of their solutions. With
//!   `I_c = C_c⁻¹` and the weighted mean `v̄ = (Σ I_c)⁻¹ Σ I_c δv_c`,
//!   `T = Σ_c (δv_c − v̄)ᵀ I_c (δv_c − v̄)` is χ² with `3 (m − 1)` degrees of freedom for `m`
//!   consistent constellations. The filter's own velocity error is common to all of them and
//!   cancels, so the statistic does not depend on how well the filter knows its velocity.
//!   Pseudoranges are left out: their multipath is correlated over tens of seconds and differs
//!   by constellation, while the drag is in the range rates from its first second.
//! * Accumulation: each epoch's `T` goes as one measurement of `3 (m − 1)` degrees of freedom
//!   into a [`SpoofingMonitor`] (its CUSUM with slack, cap, arming on consistent statistics,
//!   per-part scale and the weight of epochs closer than a second; [`ConsistencyParams`]).
//!   The alarm is
//!   [`ConsistencyEvent::Inconsistent`], the clearing [`ConsistencyEvent::Consistent`].
//! * Which constellation. With two systems the test is symmetric, so the culprit is the one
//!   that departs from the INS: from the epoch the CUSUM leaves zero, each constellation sums
//!   `δv_cᵀ (C_c + P_v)⁻¹ δv_c` (`P_v` the filter's velocity covariance), and the alarm names
//!   the largest sum. The spoofed system departs from the first spoofed epoch on, when the
//!   filter still follows the truth; the others depart only as far as the spoof pulls the
//!   filter, which its gates resist.
//!
//! An epoch without two constellations of at least `min_satellites` range rates tests nothing
//! and leaves the state as it is (a suspicion holds until the systems can be compared again).
//! Up to [`MAX_CONSTELLATIONS`] systems are compared (no heap); further ones are ignored.

use super::gating::{MeasurementKind, MeasurementOutcome, PartOutcome, Verdict};
use super::integrity::{IntegrityEvent, SpoofingMonitor, SpoofingParams};
use crate::earth::Ecef;
use crate::gnss::ranging::SatelliteRange;
use crate::gnss::Constellation;
use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};

/// Constellations compared at once.
pub const MAX_CONSTELLATIONS: usize = 4;

/// The detector's tunables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConsistencyParams {
    /// The CUSUM of the epochs' statistics (default: [`SpoofingParams::default`] with the
    /// threshold 30 and the cap 8 per degree of freedom). Its running mean disarms the CUSUM
    /// within a few epochs of a sustained misfit, so the threshold is low enough for two epochs
    /// of a drag to cross it (2 × (24 − 6)); the cap keeps one epoch with a multipath Doppler
    /// from crossing it alone. Against χ²(3) epochs (mean 3, slack 6) an epoch above the cap
    /// has a probability of 2.5·10⁻⁵. Above 1 Hz an epoch's excess counts with the weight
    /// `Δt / 1 s` (`position_decorrelation_s`): a multipath Doppler error holds for about a
    /// second.
    pub cusum: SpoofingParams,
    /// Fewest range rates of a constellation for its own velocity solution (default 4: three
    /// velocity components and a clock drift).
    pub min_satellites: usize,
}

impl Default for ConsistencyParams {
    fn default() -> Self {
        Self {
            cusum: SpoofingParams {
                cusum_threshold: 30.0,
                nis_cap_per_dof: 8.0,
                ..SpoofingParams::default()
            },
            min_satellites: 4,
        }
    }
}

/// A change of the consistency state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ConsistencyEvent {
    /// The CUSUM crossed its threshold; `constellation` departs most from the INS.
    Inconsistent {
        /// The constellation suspected of being spoofed.
        constellation: Constellation,
        /// The CUSUM statistic, dimensionless.
        statistic: f64,
    },
    /// The CUSUM came back to zero.
    Consistent,
}

/// One constellation's velocity solution from its range-rate residuals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstellationVelocity {
    /// The constellation.
    pub constellation: Constellation,
    /// Range rates used.
    pub satellites: usize,
    /// Velocity correction to the prediction, ECEF, m/s.
    pub dv_ecef_m_s: Vector3<f64>,
    /// Its covariance (the clock drift marginalized), m²/s².
    pub cov_ecef_m2_s2: Matrix3<f64>,
}

/// One epoch's test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpochTest {
    /// The solutions, the first `dof / 3 + 1` of them filled.
    pub solutions: [Option<ConstellationVelocity>; MAX_CONSTELLATIONS],
    /// The statistic `T` (module docs).
    pub statistic: f64,
    /// Its degrees of freedom, `3 (m − 1)`.
    pub dof: u8,
}

/// Normal equations of one constellation.
#[derive(Debug, Clone, Copy)]
struct Normal {
    constellation: Constellation,
    n: Matrix4<f64>,
    b: Vector4<f64>,
    count: usize,
}

/// The velocity solution of each constellation with at least `min_satellites` valid range
/// rates at receiver `rx` predicted to move at `v_rx_ecef_m_s`, and the test of their
/// agreement (module docs); `None` with fewer than two such constellations.
pub fn epoch_test(
    sats: &[SatelliteRange],
    rx: &Ecef,
    v_rx_ecef_m_s: &Vector3<f64>,
    min_satellites: usize,
) -> Option<EpochTest> {
    let mut groups: [Option<Normal>; MAX_CONSTELLATIONS] = [None; MAX_CONSTELLATIONS];
    for s in sats.iter().filter(|s| s.valid() && s.range_rate_valid()) {
        let Some(rate) = s.range_rate_m_s else {
            continue;
        };
        let system = s.sat.system;
        let slot = groups
            .iter()
            .position(|g| g.is_none_or(|g| g.constellation == system));
        let Some(g) = slot.map(|k| &mut groups[k]) else {
            continue;
        };
        let g = g.get_or_insert(Normal {
            constellation: system,
            n: Matrix4::zeros(),
            b: Vector4::zeros(),
            count: 0,
        });
        let (predicted, grad) = s.range_rate(rx, v_rx_ecef_m_s);
        let h = Vector4::new(grad.x, grad.y, grad.z, 1.0);
        let w = 1.0 / (s.sigma_range_rate_m_s * s.sigma_range_rate_m_s);
        g.n += h * h.transpose() * w;
        g.b += h * ((rate - predicted) * w);
        g.count += 1;
    }
    let mut solutions = [None; MAX_CONSTELLATIONS];
    let mut m = 0;
    for g in groups
        .iter()
        .flatten()
        .filter(|g| g.count >= min_satellites.max(4))
    {
        let Some(inv) = g.n.try_inverse() else {
            continue;
        };
        let x = inv * g.b;
        solutions[m] = Some(ConstellationVelocity {
            constellation: g.constellation,
            satellites: g.count,
            dv_ecef_m_s: x.fixed_rows::<3>(0).into_owned(),
            cov_ecef_m2_s2: inv.fixed_view::<3, 3>(0, 0).into_owned(),
        });
        m += 1;
    }
    if m < 2 {
        return None;
    }
    let info = |c: &ConstellationVelocity| c.cov_ecef_m2_s2.try_inverse();
    let (mut sum_info, mut sum_weighted) = (Matrix3::zeros(), Vector3::zeros());
    for c in solutions.iter().flatten() {
        let i = info(c)?;
        sum_info += i;
        sum_weighted += i * c.dv_ecef_m_s;
    }
    let mean = sum_info.try_inverse()? * sum_weighted;
    let mut statistic = 0.0;
    for c in solutions.iter().flatten() {
        let d = c.dv_ecef_m_s - mean;
        statistic += d.dot(&(info(c)? * d));
    }
    Some(EpochTest {
        solutions,
        statistic,
        dof: 3 * (m as u8 - 1),
    })
}

/// The detector: feed it every tightly coupled epoch before the filter uses it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstellationMonitor {
    params: ConsistencyParams,
    cusum: SpoofingMonitor,
    /// Each constellation's departure from the INS since the CUSUM left zero.
    departure: [Option<(Constellation, f64)>; MAX_CONSTELLATIONS],
    suspect: Option<Constellation>,
}

impl ConstellationMonitor {
    /// A detector with `params`; not suspecting.
    pub fn new(params: ConsistencyParams) -> Self {
        Self {
            params,
            cusum: SpoofingMonitor::new(params.cusum),
            departure: [None; MAX_CONSTELLATIONS],
            suspect: None,
        }
    }

    /// The constellation suspected of being spoofed now.
    pub fn suspected(&self) -> Option<Constellation> {
        self.suspect
    }

    /// The CUSUM statistic.
    pub fn statistic(&self) -> f64 {
        self.cusum.statistic()
    }

    /// Whether the CUSUM is armed ([`SpoofingMonitor::armed`]).
    pub fn armed(&self) -> bool {
        self.cusum.armed()
    }

    /// One epoch at time of validity `t_valid_s`: its satellites, the filter's predicted
    /// antenna position and velocity (ECEF) and velocity covariance (ECEF, m²/s²) before the
    /// epoch's updates. The event when the state changed.
    pub fn epoch(
        &mut self,
        t_valid_s: f64,
        sats: &[SatelliteRange],
        rx: &Ecef,
        v_rx_ecef_m_s: &Vector3<f64>,
        p_v_ecef_m2_s2: &Matrix3<f64>,
    ) -> Option<ConsistencyEvent> {
        let test = epoch_test(sats, rx, v_rx_ecef_m_s, self.params.min_satellites)?;
        let outcome = MeasurementOutcome {
            kind: MeasurementKind::Gnss,
            t_valid_s,
            main: PartOutcome {
                nis: test.statistic,
                ..PartOutcome::skipped(Verdict::Accepted, test.dof)
            },
            second: None,
        };
        let change = self.cusum.innovation(&outcome);
        if self.cusum.statistic() == 0.0 && !self.cusum.suspected() {
            self.departure = [None; MAX_CONSTELLATIONS];
        } else {
            self.add_departures(&test, p_v_ecef_m2_s2);
        }
        match change {
            Some(IntegrityEvent::SpoofingSuspected { statistic }) => {
                let worst = self
                    .departure
                    .iter()
                    .flatten()
                    .max_by(|a, b| a.1.total_cmp(&b.1))?;
                self.suspect = Some(worst.0);
                Some(ConsistencyEvent::Inconsistent {
                    constellation: worst.0,
                    statistic,
                })
            }
            Some(IntegrityEvent::SpoofingCleared) => {
                self.suspect = None;
                self.departure = [None; MAX_CONSTELLATIONS];
                Some(ConsistencyEvent::Consistent)
            }
            _ => None,
        }
    }

    /// Adds each solution's departure from the INS, `δv_cᵀ (C_c + P_v)⁻¹ δv_c`.
    fn add_departures(&mut self, test: &EpochTest, p_v: &Matrix3<f64>) {
        for c in test.solutions.iter().flatten() {
            let Some(inv) = (c.cov_ecef_m2_s2 + p_v).try_inverse() else {
                continue;
            };
            let d = c.dv_ecef_m_s.dot(&(inv * c.dv_ecef_m_s));
            let slot = self
                .departure
                .iter()
                .position(|e| e.is_none_or(|e| e.0 == c.constellation));
            if let Some(e) = slot.map(|k| &mut self.departure[k]) {
                e.get_or_insert((c.constellation, 0.0)).1 += d;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::earth::{c_ne, Lla};
    use crate::gnss::SatId;

    const OMEGA_E: f64 = 7.292_115_146_7e-5;

    /// A receiver at 40° N moving north-east at 15 m/s.
    fn receiver() -> (Ecef, Vector3<f64>, Matrix3<f64>) {
        let lla = Lla::from_degrees(40.1, -105.1, 1600.0).unwrap();
        let c_en = c_ne(&lla).transpose();
        (lla.to_ecef(), c_en * Vector3::new(10.0, 11.0, 0.0), c_en)
    }

    /// Six satellites of `system` spread over the sky (azimuths offset by `az0_deg`), their
    /// range rates measured by a receiver moving at `v_true` (ECEF) with clock drift
    /// `drift_m_s`, plus the deterministic noise `noise(i)` (m/s).
    fn sky(
        system: Constellation,
        az0_deg: f64,
        v_true: &Vector3<f64>,
        drift_m_s: f64,
        noise: impl Fn(usize) -> f64,
    ) -> [SatelliteRange; 6] {
        let (rx, _, c_en) = receiver();
        let els = [75.0, 50.0, 35.0, 20.0, 60.0, 15.0f64];
        core::array::from_fn(|i| {
            let (el, az) = (
                els[i].to_radians(),
                (az0_deg + 60.0 * i as f64).to_radians(),
            );
            let e_ned = Vector3::new(el.cos() * az.cos(), el.cos() * az.sin(), -el.sin());
            let sat_pos = Ecef::from(rx.vector() + c_en * e_ned * 2.2e7);
            let mut s = SatelliteRange {
                sat: SatId {
                    system,
                    prn: i as u8 + 1,
                },
                clock_slot: u8::from(system != Constellation::Gps),
                sat_pos,
                sat_vel_ecef_m_s: Vector3::new(-1200.0, 2500.0 - 300.0 * i as f64, 300.0),
                omega_e_rad_s: OMEGA_E,
                pseudorange_m: 2.2e7,
                sigma_pseudorange_m: 3.0,
                range_rate_m_s: None,
                sigma_range_rate_m_s: 0.05,
                elevation_rad: el,
            };
            s.range_rate_m_s = Some(s.range_rate(&rx, v_true).0 + drift_m_s + noise(i));
            s
        })
    }

    /// Noise of about 0.05 m/s, different per satellite and epoch `k`.
    fn noise(k: usize, salt: usize) -> impl Fn(usize) -> f64 {
        move |i| {
            let x = ((k * 7919 + i * 104_729 + salt * 15_485_863) % 1000) as f64 / 1000.0;
            0.087 * (x - 0.5) * 2.0
        }
    }

    fn epoch(k: usize, drag_ned_m_s: Vector3<f64>) -> ([SatelliteRange; 12], Vector3<f64>) {
        let (_, v, c_en) = receiver();
        let gps = sky(Constellation::Gps, 10.0, &v, 3.0, noise(k, 1));
        let gal = sky(
            Constellation::Galileo,
            40.0,
            &(v + c_en * drag_ned_m_s),
            3.0 + 2.0,
            noise(k, 2),
        );
        let mut all = [gps[0]; 12];
        all[..6].copy_from_slice(&gps);
        all[6..].copy_from_slice(&gal);
        (all, v)
    }

    #[test]
    fn a_common_clock_drift_and_inter_system_drift_are_not_a_disagreement() {
        // Galileo's range rates carry 2 m/s more clock drift than GPS's: absorbed by its own
        // drift unknown, the statistic stays at the noise's (χ²(3) mean 3).
        let (rx, _, _) = receiver();
        let mut sum = 0.0;
        for k in 0..50 {
            let (sats, v) = epoch(k, Vector3::zeros());
            let t = epoch_test(&sats, &rx, &v, 4).unwrap();
            assert_eq!(t.dof, 3);
            sum += t.statistic;
        }
        assert!(sum / 50.0 < 6.0, "{}", sum / 50.0);
    }

    #[test]
    fn a_dragged_constellation_is_named_within_a_few_epochs_and_a_clean_sky_never_alarms() {
        let (rx, _, c_en) = receiver();
        let p_v = c_en * Matrix3::from_diagonal_element(0.05 * 0.05) * c_en.transpose();
        let mut m = ConstellationMonitor::new(ConsistencyParams::default());
        for k in 0..300 {
            let (sats, v) = epoch(k, Vector3::zeros());
            assert_eq!(m.epoch(k as f64, &sats, &rx, &v, &p_v), None, "epoch {k}");
        }
        assert!(m.armed() && m.suspected().is_none());
        // 0.5 m/s drag east on Galileo only.
        let drag = Vector3::new(0.0, 0.5, 0.0);
        let first = (300..320).find_map(|k| {
            let (sats, v) = epoch(k, drag);

            m.epoch(k as f64, &sats, &rx, &v, &p_v).map(|e| (k, e))
        });
        let Some((k, ConsistencyEvent::Inconsistent { constellation, .. })) = first else {
            panic!("{first:?}");
        };
        assert!(k <= 303, "detected at epoch {k}");
        assert_eq!(constellation, Constellation::Galileo);
        assert_eq!(m.suspected(), Some(Constellation::Galileo));
        // The spoof ends: the statistic falls back to zero and the suspicion clears.
        let cleared = (320..400).find_map(|k| {
            let (sats, v) = epoch(k, Vector3::zeros());
            m.epoch(k as f64, &sats, &rx, &v, &p_v)
        });
        assert_eq!(cleared, Some(ConsistencyEvent::Consistent));
        assert_eq!(m.suspected(), None);
    }

    #[test]
    fn one_constellation_or_too_few_satellites_give_no_test() {
        let (rx, _, _) = receiver();
        let (sats, v) = epoch(0, Vector3::zeros());
        assert_eq!(epoch_test(&sats[..6], &rx, &v, 4), None);
        // GPS with 3 range rates: no solution of its own.
        assert_eq!(epoch_test(&sats[3..], &rx, &v, 4), None);
        assert!(epoch_test(&sats[2..], &rx, &v, 4).is_some());
    }
}
