//! Alignment aids for logs whose IMU mounting or GNSS velocity is unknown.
//!
//! * [`FixVelocity`]: the GNSS velocity from successive position fixes (least-squares slope of
//!   the last fixes, primer section 2.6.1), for receivers that give positions only.
//! * [`SensorAlignment`]: the sensor frame's attitude in motion without a mounting, by
//!   velocity matching — Wahba's problem between the specific force integrated in an
//!   inertially fixed copy of the initial sensor frame and the GNSS velocity change minus
//!   gravity over the same interval (optimisation-based alignment: Wu & Pan, "Velocity/position
//!   integration formula part I", IEEE TAES 49(2), 2013; Wahba's SVD solution, Markley 1988).
//!   With the vehicle's attitude from the GNSS course (body x along the velocity, z down), the
//!   product is the IMU-to-vehicle mounting: any of the 24 axis arrangements or arbitrary
//!   angles.

use crate::attitude::{Dcm, Euler321};
use crate::earth::Lla;
use crate::math::{hypot, sqrt};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use super::state::ned_to_dlla;

/// Number of position fixes kept for [`FixVelocity`].
const FIXES: usize = 32;

/// Velocity from successive position fixes: the least-squares slope of the fixes of the last
/// `window_s` (at least three).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FixVelocity {
    origin: Option<Lla>,
    /// (t, NED offset from `origin`, horizontal 1-σ) ring.
    fixes: [(f64, Vector3<f64>, f64); FIXES],
    len: usize,
    next: usize,
}

impl FixVelocity {
    pub fn new() -> Self {
        Self {
            origin: None,
            fixes: [(0.0, Vector3::zeros(), 0.0); FIXES],
            len: 0,
            next: 0,
        }
    }

    /// Records a position fix at its time of validity.
    pub fn push(&mut self, t_s: f64, lla: &Lla, sigma_h_m: f64) {
        let o = *self.origin.get_or_insert(*lla);
        let (dlat, dlon, _) = ned_to_dlla(&o, &Vector3::new(1.0, 1.0, 0.0));
        let d = Vector3::new(
            (lla.lat_rad() - o.lat_rad()) / dlat,
            (lla.lon_rad() - o.lon_rad()) / dlon,
            o.alt_m() - lla.alt_m(),
        );
        if self.len > 0 {
            let last = self.fixes[(self.next + FIXES - 1) % FIXES].0;
            if t_s <= last {
                return;
            }
        }
        self.fixes[self.next] = (t_s, d, sigma_h_m);
        self.next = (self.next + 1) % FIXES;
        self.len = (self.len + 1).min(FIXES);
    }

    /// The NED velocity (slope over the fixes of the last `window_s`, at least three) and its
    /// horizontal 1-σ per axis from the fixes' σ: `σ_v = σ_p / √Σ(t − t̄)²`.
    pub fn velocity(&self, window_s: f64) -> Option<(Vector3<f64>, f64)> {
        if self.len < 3 {
            return None;
        }
        let at = |k: usize| self.fixes[(self.next + FIXES - 1 - k) % FIXES];
        let newest = at(0).0;
        let mut n = 0;
        while n < self.len && (n < 3 || newest - at(n).0 <= window_s) {
            n += 1;
        }
        let nf = n as f64;
        let (mut st, mut sp, mut ss) = (0.0, Vector3::zeros(), 0.0);
        for k in 0..n {
            let (t, p, s) = at(k);
            st += t - newest;
            sp += p;
            ss += s * s;
        }
        let (tm, pm) = (st / nf, sp / nf);
        let (mut stt, mut stp) = (0.0, Vector3::zeros());
        for k in 0..n {
            let (t, p, _) = at(k);
            let dt = t - newest - tm;
            stt += dt * dt;
            stp += (p - pm) * dt;
        }
        if stt <= 0.0 {
            return None;
        }
        Some((stp / stt, sqrt(ss / nf / stt)))
    }
}

/// Velocity-matching alignment of the sensor frame (no mounting needed).
///
/// The reference frame r is the sensor frame at the first GNSS velocity, held inertially
/// fixed: the gyro increments track `C_rs`, the accelerometer increments sum to
/// `α(t) = ∫ C_rs f dt`. Between that fix and a later one, `α_k − α_0 = C_rn (v_k − v_0 − g Δt)`
/// (Earth rate and transport rate neglected over the few seconds this takes), one vector pair
/// per fix; the attitude `C_rn` minimises `Σ ‖b_k − C_rn n_k‖²`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SensorAlignment {
    q_rs: UnitQuaternion<f64>,
    alpha_r: Vector3<f64>,
    /// (t, α, v) at the first fix.
    first: Option<(f64, Vector3<f64>, Vector3<f64>)>,
    /// `Σ b_k n_kᵀ`.
    b: Matrix3<f64>,
    /// Largest horizontal velocity change from the first fix seen, m/s.
    dv_h_max: f64,
}

/// Longest span of one velocity-matching accumulation before it starts again, s (the gyro
/// bias of a consumer IMU, 100 °/h, turns r by 0.6° in that time).
const MAX_SPAN_S: f64 = 20.0;

/// Longest span of an accumulation while the GNSS velocity is zero, s.
const REST_SPAN_S: f64 = 2.0;

impl SensorAlignment {
    pub fn new() -> Self {
        Self {
            q_rs: UnitQuaternion::identity(),
            alpha_r: Vector3::zeros(),
            first: None,
            b: Matrix3::zeros(),
            dv_h_max: 0.0,
        }
    }

    /// One IMU increment in the sensor frame.
    pub fn imu(&mut self, dtheta_s: &Vector3<f64>, dv_s: &Vector3<f64>) {
        let half = self.q_rs * UnitQuaternion::from_scaled_axis(dtheta_s * 0.5);
        self.alpha_r += half * dv_s;
        self.q_rs *= UnitQuaternion::from_scaled_axis(*dtheta_s);
        self.q_rs.renormalize();
    }

    /// A GNSS velocity at `t_s` (NED, m/s) with the local gravity magnitude `gamma`; `at_rest`
    /// when it is zero within its noise. At rest the accumulation restarts every
    /// [`REST_SPAN_S`], so that motion starts at most that long after its reference: the
    /// gyro bias turns the integrated gravity by `ω_b T` (100 °/h over 7 s puts 0.2 m/s of it
    /// into the horizontal, as much as a slow start's whole velocity change).
    pub fn fix(&mut self, t_s: f64, v: &Vector3<f64>, gamma: f64, at_rest: bool) {
        match self.first {
            Some((t0, _, _)) if t_s - t0 <= MAX_SPAN_S && !(at_rest && t_s - t0 > REST_SPAN_S) => {}
            _ => {
                *self = Self::new();
                self.first = Some((t_s, Vector3::zeros(), *v));
                return;
            }
        }
        let Some((t0, a0, v0)) = self.first else {
            return;
        };
        let b = self.alpha_r - a0;
        let dv = v - v0;
        let n = dv - Vector3::new(0.0, 0.0, gamma) * (t_s - t0);
        self.b += b * n.transpose();
        self.dv_h_max = self.dv_h_max.max(hypot(dv.x, dv.y));
    }

    /// Largest horizontal GNSS velocity change in the accumulation, m/s.
    pub fn dv_h_max(&self) -> f64 {
        self.dv_h_max
    }

    /// Time since the accumulation's first fix, s.
    pub fn span_s(&self, t_s: f64) -> f64 {
        self.first.map_or(0.0, |(t0, _, _)| t_s - t0)
    }

    /// The sensor attitude now, `C_ns` (sensor → NED), once the horizontal velocity change
    /// reached `min_dv_h_m_s`.
    pub fn c_ns(&self, min_dv_h_m_s: f64) -> Option<Matrix3<f64>> {
        if self.first.is_none() || self.dv_h_max < min_dv_h_m_s {
            return None;
        }
        let svd = self.b.svd(true, true);
        // All pairs along one direction (a constant acceleration from the first fix on) leave
        // the rotation about it free: wait for a second direction.
        let mut sv = svd.singular_values;
        sv.as_mut_slice().sort_unstable_by(|a, b| b.total_cmp(a));
        if sv[1].is_nan() || sv[1] <= 1e-7 * sv[0] {
            return None;
        }
        let (u, v_t) = (svd.u?, svd.v_t?);
        let d = (u.determinant() * v_t.determinant()).signum();
        let c_rn = u * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d)) * v_t;
        Some(c_rn.transpose() * self.q_rs.to_rotation_matrix().into_inner())
    }
}

/// An IMU-to-vehicle mounting: the `imu_mounting_rpy_deg` angles of a sensor-to-body rotation
/// `c_bs`, and the nearest of the 24 axis arrangements.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mounting {
    /// Roll, pitch, yaw of the IMU axes from the vehicle frame (3-2-1), ° — the value of
    /// `imu_mounting_rpy_deg` that reproduces it.
    pub rpy_deg: [f64; 3],
    /// 1-σ of each angle (of the small rotation about the vehicle axes), °.
    pub sigma_deg: [f64; 3],
    /// The nearest axis arrangement (each IMU axis along ± a vehicle axis), as roll, pitch,
    /// yaw, °.
    pub arrangement_rpy_deg: [f64; 3],
    /// Principal angle between the mounting and that arrangement, °.
    pub off_arrangement_deg: f64,
    /// Whether the mounting was estimated (false: as configured).
    pub estimated: bool,
}

impl Mounting {
    /// The report for the sensor-to-body rotation `c_bs` with 1-σ `sigma_rad`.
    pub fn from_c_bs(c_bs: &Matrix3<f64>, sigma_rad: &Vector3<f64>, estimated: bool) -> Self {
        let rpy = |c_sb: &Matrix3<f64>| {
            let e =
                Euler321::from_dcm(&Dcm::orthonormalize(c_sb).unwrap_or_else(|_| Dcm::identity()));
            let [y, p, r] = e.to_deg();
            [r, p, y]
        };
        let arr = nearest_arrangement(c_bs);
        let rel = c_bs * arr.transpose();
        let cos = ((rel.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
        Self {
            rpy_deg: rpy(&c_bs.transpose()),
            sigma_deg: (sigma_rad * (180.0 / core::f64::consts::PI)).into(),
            arrangement_rpy_deg: rpy(&arr.transpose()),
            off_arrangement_deg: crate::math::acos(cos).to_degrees(),
            estimated,
        }
    }
}

/// The signed permutation matrix (det +1) nearest to the rotation `c`: the one of the 24
/// that maximises `trace(Pᵀ c)`.
pub(crate) fn nearest_arrangement(c: &Matrix3<f64>) -> Matrix3<f64> {
    const PERMS: [[usize; 3]; 6] = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    let mut best = (f64::NEG_INFINITY, Matrix3::identity());
    for perm in PERMS {
        for signs in 0..8u8 {
            let mut p = Matrix3::zeros();
            for (row, &col) in perm.iter().enumerate() {
                p[(row, col)] = if signs >> row & 1 == 1 { -1.0 } else { 1.0 };
            }
            if p.determinant() < 0.0 {
                continue;
            }
            let score = (p.transpose() * c).trace();
            if score > best.0 {
                best = (score, p);
            }
        }
    }
    best.1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fix_velocity_is_the_slope() {
        let o = Lla::new(0.8, 0.15, 100.0).unwrap();
        let mut fv = FixVelocity::new();
        for k in 0..10 {
            let t = k as f64 * 0.5;
            let d = Vector3::new(3.0 * t, -4.0 * t, 0.5 * t);
            let (a, b, c) = ned_to_dlla(&o, &d);
            let lla = Lla::new(o.lat_rad() + a, o.lon_rad() + b, o.alt_m() + c).unwrap();
            fv.push(t, &lla, 1.0);
        }
        let (v, s) = fv.velocity(2.0).unwrap();
        assert!((v - Vector3::new(3.0, -4.0, 0.5)).norm() < 1e-6, "{v}");
        // Five fixes 0.5 s apart: Σ(t − t̄)² = 2.5 s², σ = 1/√2.5.
        assert!((s - 1.0 / 2.5f64.sqrt()).abs() < 1e-9, "{s}");
    }

    #[test]
    fn arrangement_of_an_upside_down_imu() {
        // x forward, z up (roll 180°) turned 90° in yaw, plus a 3° pitch.
        let c_sb = Euler321::from_deg(90.0, 3.0, 180.0).unwrap().to_dcm();
        let m = Mounting::from_c_bs(&c_sb.matrix().transpose(), &Vector3::zeros(), true);
        assert!((m.off_arrangement_deg - 3.0).abs() < 1e-6, "{m:?}");
        let back = Euler321::from_deg(
            m.arrangement_rpy_deg[2],
            m.arrangement_rpy_deg[1],
            m.arrangement_rpy_deg[0],
        )
        .unwrap()
        .to_dcm();
        let want = Euler321::from_deg(90.0, 0.0, 180.0).unwrap().to_dcm();
        assert!((back.matrix() - want.matrix()).norm() < 1e-9);
        let again = Euler321::from_deg(m.rpy_deg[2], m.rpy_deg[1], m.rpy_deg[0])
            .unwrap()
            .to_dcm();
        assert!((again.matrix() - c_sb.matrix()).norm() < 1e-9);
    }

    #[test]
    fn velocity_matching_recovers_the_sensor_attitude() {
        // A sensor at C_ns, not rotating, at rest for 1 s, then accelerating north-east at
        // 1 m/s² for 3 s.
        let c_ns = Euler321::from_deg(-120.0, 10.0, 170.0)
            .unwrap()
            .to_dcm()
            .matrix()
            .transpose();
        let g = 9.8;
        let a_n = Vector3::new(0.8, 0.6, 0.0);
        let gravity = Vector3::new(0.0, 0.0, g);
        let mut s = SensorAlignment::new();
        let dt = 0.01;
        s.fix(0.0, &Vector3::zeros(), g, true);
        for k in 1..=400 {
            let t = k as f64 * dt;
            let a = if t > 1.0 { a_n } else { Vector3::zeros() };
            s.imu(&Vector3::zeros(), &(c_ns.transpose() * (a - gravity) * dt));
            if k % 25 == 0 {
                s.fix(t, &(a_n * (t - 1.0).max(0.0)), g, false);
            }
        }
        assert!((s.dv_h_max() - 3.0).abs() < 1e-9);
        assert!(s.c_ns(4.0).is_none());
        let est = s.c_ns(1.0).unwrap();
        assert!((est - c_ns).norm() < 1e-9, "{est}");
        // Accelerating from the first fix on: one direction only, no answer.
        let mut one = SensorAlignment::new();
        one.fix(0.0, &Vector3::zeros(), g, true);
        for k in 1..=300 {
            one.imu(
                &Vector3::zeros(),
                &(c_ns.transpose() * (a_n - gravity) * dt),
            );
            if k % 25 == 0 {
                one.fix(k as f64 * dt, &(a_n * (k as f64 * dt)), g, false);
            }
        }
        assert!(one.dv_h_max() > 2.9 && one.c_ns(1.0).is_none());
    }
}
