//! Pseudorange and range rate (from the Doppler) of one satellite as scalar measurements of the
//! error-state filter: tight coupling (primer section 5.4.1; Groves 2013, section 14.3.1,
//! eq. 14.126–14.128).
//!
//! With the antenna at `r_a = r + C_nb l` moving at `v_a = v + C_nb (ω_nb × l)` (the
//! loosely coupled models of [`super::gnss`], whose rows give `δr_a` and `δv_a` in terms of
//! the error state) and `u` the NED unit vector from the antenna to the satellite:
//!
//! * `ρ = |r_s − r_a| + Sagnac + b + b_isb`, so `δρ = −uᵀ δr_a + δb (+ δb_isb)`;
//! * `ρ̇ = uᵀ (v_s − v_a) + Sagnac rate + ḃ`, so `δρ̇ = gᵀ δv_a + δḃ`, `g = ∂ρ̇/∂v_a`.
//!
//! The receiver clock error states are `b = c·δt_r` (m), `ḃ = c·δṫ_r` (m/s) and one
//! inter-system bias (m) for satellites of a second constellation ([`SatelliteRange::clock_slot`]).

use super::super::gating::Linearized;
use super::super::history::Snapshot;
use super::super::params::StateLayout;
use super::gnss::{position, velocity, GnssMeasurement};
use crate::earth::{c_ne, Ecef};
use crate::gnss::ranging::SatelliteRange;
use nalgebra::{SVector, Vector3};

/// Offset of the clock bias in the clock block.
pub const CLOCK_BIAS: usize = 0;
/// Offset of the clock drift in the clock block.
pub const CLOCK_DRIFT: usize = 1;
/// Offset of the inter-system bias in the clock block.
pub const CLOCK_ISB: usize = 2;

/// The receiver clock of the nominal state (tight coupling).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReceiverClock {
    /// Clock bias × c, m.
    pub bias_m: f64,
    /// Clock drift × c, m/s.
    pub drift_m_s: f64,
    /// Bias of the second constellation's clock relative to the reference one, m.
    pub inter_system_bias_m: f64,
}

impl ReceiverClock {
    /// Adds the correction `[δb, δḃ, δb_isb]`.
    pub fn correct(&mut self, d: &[f64]) {
        self.bias_m += d[CLOCK_BIAS];
        self.drift_m_s += d[CLOCK_DRIFT];
        self.inter_system_bias_m += d[CLOCK_ISB];
    }

    /// The clock offset (m) that satellites of `slot` see, `delay_s` before the state's time.
    pub fn offset_m(&self, slot: u8, delay_s: f64) -> f64 {
        let isb = if slot == 1 {
            self.inter_system_bias_m
        } else {
            0.0
        };
        self.bias_m - self.drift_m_s * delay_s + isb
    }
}

/// The antenna position (ECEF) at the snapshot and the rows of `δr_a` (NED).
fn antenna<const N: usize>(
    layout: &StateLayout,
    s: &Snapshot,
    lever_b: &Vector3<f64>,
) -> (Ecef, Linearized<N, 3>) {
    let here = GnssMeasurement {
        t_s: s.t_s,
        lat_rad: s.lla.lat_rad(),
        lon_rad: s.lla.lon_rad(),
        alt_m: s.lla.alt_m(),
        sigma_ned_m: Vector3::repeat(1.0),
        v_ned_m_s: None,
        sigma_v_ned_m_s: Vector3::repeat(1.0),
    };
    // With the measurement at the IMU itself, the innovation is −C_nb l.
    let rows = position::<N>(layout, s, lever_b, &here);
    let d_ned = -rows.y;
    let r_a = Ecef::from(s.lla.to_ecef().vector() + c_ne(&s.lla).transpose() * d_ned);
    (r_a, rows)
}

/// Pseudorange innovation, Jacobian row and variance of `m` (clock block at `clock_index`,
/// clock state `clock` at `delay_s` before it was last propagated).
pub(crate) fn pseudorange<const N: usize>(
    layout: &StateLayout,
    s: &Snapshot,
    lever_b: &Vector3<f64>,
    clock: (usize, &ReceiverClock, f64),
    m: &SatelliteRange,
) -> Linearized<N, 1> {
    let (k, clk, delay_s) = clock;
    let (r_a, rows) = antenna::<N>(layout, s, lever_b);
    let (rho, e) = m.range(&r_a);
    let u = c_ne(&s.lla) * e;
    let mut h = SVector::<f64, N>::zeros();
    for i in 0..3 {
        h -= rows.h[i] * u[i];
    }
    h[k + CLOCK_BIAS] = 1.0;
    if m.clock_slot == 1 {
        h[k + CLOCK_ISB] = 1.0;
    }
    Linearized {
        y: SVector::<f64, 1>::new(m.pseudorange_m - rho - clk.offset_m(m.clock_slot, delay_s)),
        h: [h],
        r: SVector::<f64, 1>::new(m.sigma_pseudorange_m * m.sigma_pseudorange_m),
    }
}

/// Range-rate innovation, Jacobian row and variance of `m` (`None` without a valid Doppler).
pub(crate) fn range_rate<const N: usize>(
    layout: &StateLayout,
    s: &Snapshot,
    lever_b: &Vector3<f64>,
    clock: (usize, &ReceiverClock),
    m: &SatelliteRange,
) -> Option<Linearized<N, 1>> {
    let rr = m.range_rate_m_s.filter(|_| m.range_rate_valid())?;
    let (k, clk) = clock;
    let (r_a, _) = antenna::<N>(layout, s, lever_b);
    // With a zero measured velocity, the innovation is −v_a.
    let rows = velocity::<N>(layout, s, lever_b, &Vector3::zeros(), &Vector3::repeat(1.0));
    let c_en = c_ne(&s.lla).transpose();
    let (rate, grad_ecef) = m.range_rate(&r_a, &(c_en * -rows.y));
    let g = c_ne(&s.lla) * grad_ecef;
    let mut h = SVector::<f64, N>::zeros();
    for i in 0..3 {
        h += rows.h[i] * g[i];
    }
    h[k + CLOCK_DRIFT] = 1.0;
    Some(Linearized {
        y: SVector::<f64, 1>::new(rr - rate - clk.drift_m_s),
        h: [h],
        r: SVector::<f64, 1>::new(m.sigma_range_rate_m_s * m.sigma_range_rate_m_s),
    })
}

#[cfg(test)]
mod tests {
    use super::super::super::params::InsParams;
    use super::super::super::state::NominalState;
    use super::*;
    use crate::earth::Lla;
    use crate::gnss::{Constellation, SatId};
    use nalgebra::UnitQuaternion;

    /// 15 states, lever arm (15–17), receiver clock (18–20).
    const N: usize = 21;

    fn layout() -> StateLayout {
        StateLayout::from_params(&InsParams {
            estimate_lever_arm: true,
            estimate_receiver_clock: true,
            ..InsParams::default()
        })
    }

    fn nominal() -> NominalState {
        let mut s = NominalState::new(
            0.0,
            Lla::from_degrees(35.17, 139.61, 70.0).unwrap(),
            Vector3::new(12.0, -7.0, 0.8),
            UnitQuaternion::from_euler_angles(0.1, -0.2, 2.2),
            layout(),
        );
        s.gyro_bias_rad_s = Vector3::new(1e-4, -2e-4, 5e-5);
        s.lever_arm_b_m = Vector3::new(1.2, -0.4, -1.5);
        s.clock = ReceiverClock {
            bias_m: 3.0e4,
            drift_m_s: 15.0,
            inter_system_bias_m: 7.0,
        };
        s
    }

    fn snap(s: &NominalState) -> Snapshot {
        Snapshot {
            t_s: 0.0,
            lla: s.lla,
            v: s.v_ned_m_s,
            q_nb: s.q_nb,
            omega_ib_b: Vector3::new(0.05, -0.1, 0.3) - s.gyro_bias_rad_s,
        }
    }

    fn sat(slot: u8) -> SatelliteRange {
        let rx = nominal().lla.to_ecef().vector();
        let up = rx.normalize();
        let east = Vector3::z().cross(&up).normalize();
        let pos = rx + (up * 0.8 + east * 0.6) * 2.1e7;
        SatelliteRange {
            sat: SatId {
                system: Constellation::Gps,
                prn: 9,
            },
            clock_slot: slot,
            sat_pos: Ecef::from(pos),
            sat_vel_ecef_m_s: Vector3::new(-1500.0, 2600.0, 900.0),
            omega_e_rad_s: 7.292_115_146_7e-5,
            pseudorange_m: 2.1e7,
            sigma_pseudorange_m: 3.0,
            range_rate_m_s: Some(-250.0),
            sigma_range_rate_m_s: 0.05,
            elevation_rad: 0.9,
        }
    }

    /// Each Jacobian column against central differences of the innovation through ⊕ (the
    /// innovation is z − h, so its derivative is −h's); steps large enough that the rounding
    /// of a 2·10⁷ m range (4 nm) stays below 1e-5 of the column.
    fn check(name: &str, model: &dyn Fn(&NominalState) -> f64, h: &SVector<f64, N>, tol: f64) {
        let x0 = nominal();
        let eps = [
            1.0, 1.0, 1.0, 0.01, 0.01, 0.01, 1e-3, 1e-3, 1e-3, 1e-5, 1e-5, 1e-5,
        ];
        for j in 0..N {
            let e = if j < 12 { eps[j] } else { 1e-2 };
            let mut d = SVector::<f64, N>::zeros();
            d[j] = e;
            let num = (model(&x0.inject(&(-d))) - model(&x0.inject(&d))) / (2.0 * e);
            assert!(
                (num - h[j]).abs() <= tol * h.amax(),
                "{name}: column {j}: numerical {num:.6e} vs model {:.6e}",
                h[j]
            );
        }
    }

    #[test]
    fn pseudorange_and_range_rate_jacobians_match_central_differences() {
        let l = layout();
        let k = l.clock.unwrap();
        for slot in [0, 1] {
            let m = sat(slot);
            let pr = |x: &NominalState| {
                pseudorange::<N>(&l, &snap(x), &x.lever_arm_b_m, (k, &x.clock, 0.0), &m).y[0]
            };
            let lin = pseudorange::<N>(
                &l,
                &snap(&nominal()),
                &nominal().lever_arm_b_m,
                (k, &nominal().clock, 0.0),
                &m,
            );
            // The Sagnac term's gradient (Ω_e/c · |r_s| ≈ 6e-6 per metre) is left out, as in SPP.
            check("pseudorange", &pr, &lin.h[0], 1e-5);
            assert_eq!(lin.h[0][k + CLOCK_ISB], f64::from(slot));
            let rr = |x: &NominalState| {
                range_rate::<N>(&l, &snap(x), &x.lever_arm_b_m, (k, &x.clock), &m)
                    .unwrap()
                    .y[0]
            };
            let lin = range_rate::<N>(
                &l,
                &snap(&nominal()),
                &nominal().lever_arm_b_m,
                (k, &nominal().clock),
                &m,
            )
            .unwrap();
            // The range rate's dependence on position (through the line of sight) is left out
            // of the model: 1.5e-4 relative (v / ρ per metre).
            check("range rate", &rr, &lin.h[0], 3e-4);
        }
    }
}
