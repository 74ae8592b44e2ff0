//! One satellite's corrected code and Doppler measurement, ready for a navigation filter that
//! predicts them from its own receiver position and velocity (tightly coupled GNSS/INS, primer
//! section 5.4.1; Groves 2013, section 14.3.1).
//!
//! Everything on the satellite side and the atmosphere is already removed, as
//! [`super::spp`] removes it: `pseudorange_m = P̃ + c·Δt_sv − c·T_GD − I − T`, the satellite
//! state at its transmission time, `range_rate_m_s = −λ·D + c·δṫ_sv`. What remains is
//! `ρ(r) + c·δt_r (+ inter-system bias)` and `ρ̇(r, v) + c·δṫ_r`.

use super::ephemeris::geometric_range;
use super::signals::{SatId, SPEED_OF_LIGHT_M_S};
use crate::earth::Ecef;
use nalgebra::Vector3;

/// A satellite's corrected pseudorange and range rate at one epoch (heap-free, `Copy`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SatelliteRange {
    /// The satellite.
    pub sat: SatId,
    /// Receiver clock it shares: 0 for the reference constellation, 1 for the second one (its
    /// inter-system bias is estimated on top of the reference clock).
    pub clock_slot: u8,
    /// Satellite position at transmission time, in the ECEF frame of that time.
    pub sat_pos: Ecef,
    /// Satellite velocity, ECEF, m/s.
    pub sat_vel_ecef_m_s: Vector3<f64>,
    /// Earth rotation rate of the system's orbit definition, rad/s (for the Sagnac terms).
    pub omega_e_rad_s: f64,
    /// Corrected pseudorange, m.
    pub pseudorange_m: f64,
    /// Its 1-σ, m.
    pub sigma_pseudorange_m: f64,
    /// Corrected range rate from the Doppler, m/s, if measured.
    pub range_rate_m_s: Option<f64>,
    /// Its 1-σ, m/s.
    pub sigma_range_rate_m_s: f64,
    /// Elevation at the receiver position the corrections were computed for, rad.
    pub elevation_rad: f64,
}

impl SatelliteRange {
    /// The Sagnac-corrected geometric range from `rx` and the unit vector receiver →
    /// satellite (ECEF), [`geometric_range`].
    pub fn range(&self, rx: &Ecef) -> (f64, Vector3<f64>) {
        geometric_range(&self.sat_pos, rx, self.omega_e_rad_s)
    }

    /// The geometric range rate seen by a receiver at `rx` moving at `v_rx_ecef_m_s`, and its
    /// gradient w.r.t. the receiver velocity (ECEF): `ρ̇ = eᵀ(v_s − v_r) + (Ω_e/c)(ẋ_s y_r +
    /// x_s ẏ_r − ẏ_s x_r − y_s ẋ_r)`, the time derivative of [`geometric_range`].
    pub fn range_rate(&self, rx: &Ecef, v_rx_ecef_m_s: &Vector3<f64>) -> (f64, Vector3<f64>) {
        let (_, e) = self.range(rx);
        let w = self.omega_e_rad_s / SPEED_OF_LIGHT_M_S;
        let (xs, ys) = (self.sat_pos.x(), self.sat_pos.y());
        let (vxs, vys) = (self.sat_vel_ecef_m_s.x, self.sat_vel_ecef_m_s.y);
        let v = v_rx_ecef_m_s;
        let rate = e.dot(&(self.sat_vel_ecef_m_s - v))
            + w * (vxs * rx.y() + xs * v.y - vys * rx.x() - ys * v.x);
        (rate, -e + w * Vector3::new(-ys, xs, 0.0))
    }

    /// Whether every value is finite and the σ positive.
    pub fn valid(&self) -> bool {
        self.sat_pos.is_finite()
            && self.sat_vel_ecef_m_s.iter().all(|c| c.is_finite())
            && self.pseudorange_m.is_finite()
            && self.sigma_pseudorange_m.is_finite()
            && self.sigma_pseudorange_m > 0.0
            && self.clock_slot < 2
    }

    /// Whether the range rate is present, finite and with a positive σ.
    pub fn range_rate_valid(&self) -> bool {
        self.range_rate_m_s.is_some_and(f64::is_finite)
            && self.sigma_range_rate_m_s.is_finite()
            && self.sigma_range_rate_m_s > 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gnss::Constellation;

    fn sat() -> SatelliteRange {
        SatelliteRange {
            sat: SatId {
                system: Constellation::Gps,
                prn: 5,
            },
            clock_slot: 0,
            sat_pos: Ecef::new(15.6e6, 10.2e6, 19.1e6),
            sat_vel_ecef_m_s: Vector3::new(-1200.0, 2500.0, 300.0),
            omega_e_rad_s: 7.292_115_146_7e-5,
            pseudorange_m: 2.2e7,
            sigma_pseudorange_m: 3.0,
            range_rate_m_s: Some(-300.0),
            sigma_range_rate_m_s: 0.1,
            elevation_rad: 0.8,
        }
    }

    /// The range rate is the derivative of the range along a straight receiver and satellite
    /// motion (central difference over ±10 ms), and its gradient matches a perturbation.
    #[test]
    fn range_rate_is_the_derivative_of_the_range() {
        let s = sat();
        let rx = Vector3::new(-3.96e6, 3.35e6, 3.70e6);
        let v_rx = Vector3::new(12.0, -7.0, 3.0);
        let h = 1e-2;
        let at = |dt: f64| {
            let mut m = s;
            m.sat_pos = Ecef::from(s.sat_pos.vector() + s.sat_vel_ecef_m_s * dt);
            m.range(&Ecef::from(rx + v_rx * dt)).0
        };
        let numeric = (at(h) - at(-h)) / (2.0 * h);
        let (rate, grad) = s.range_rate(&Ecef::from(rx), &v_rx);
        assert!((rate - numeric).abs() < 1e-5, "{rate} vs {numeric}");
        let dv = Vector3::new(0.3, -0.2, 0.1);
        let (rate2, _) = s.range_rate(&Ecef::from(rx), &(v_rx + dv));
        assert!((rate2 - rate - grad.dot(&dv)).abs() < 1e-9);
        assert!(s.valid() && s.range_rate_valid());
    }
}
