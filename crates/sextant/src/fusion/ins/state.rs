//! The nominal (total) state of the error-state filter and the injection ⊕ of an error state.

use super::aiding::{AidingStates, AIDING_STATES};
use super::measurement::pseudorange::ReceiverClock;
use super::params::{StateLayout, ATT, BA, BG, POS, VEL};
use crate::earth::{Lla, Radii};
use crate::math::cos;
use nalgebra::{Matrix3, SVector, UnitQuaternion, Vector3};

/// The nominal navigation state and sensor-error estimates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NominalState {
    /// Time of the state, s.
    pub t_s: f64,
    /// Position of the IMU (WGS84 geodetic).
    pub lla: Lla,
    /// Velocity over the Earth, NED, m/s.
    pub v_ned_m_s: Vector3<f64>,
    /// Attitude of the body (vehicle) frame, body → NED.
    pub q_nb: UnitQuaternion<f64>,
    /// Gyro bias in the body frame, rad/s (subtracted from the measured rate).
    pub gyro_bias_rad_s: Vector3<f64>,
    /// Accelerometer bias in the body frame, m/s².
    pub accel_bias_m_s2: Vector3<f64>,
    /// Gyro scale-factor errors per body axis (dimensionless; measured = (1 + s) true + b).
    pub gyro_scale: Vector3<f64>,
    /// Accelerometer scale-factor errors per body axis (dimensionless).
    pub accel_scale: Vector3<f64>,
    /// GNSS antenna lever arm, body frame, m.
    pub lever_arm_b_m: Vector3<f64>,
    /// Residual rotation from the body to the vehicle frame of the non-holonomic constraint
    /// (small angles about x, y, z: `C_vb = I − [m×]`), rad.
    pub mounting_rad: Vector3<f64>,
    /// Receiver clock (tight coupling).
    pub clock: ReceiverClock,
    /// Odometer, airspeed and DVL scale factors, wind, barometer bias.
    pub aiding: AidingStates,
    /// Which error-state blocks exist (needed by [`NominalState::inject`]).
    pub layout: StateLayout,
}

/// `(I + [ψ×])`-type small rotation as a unit quaternion `exp(ψ)`.
pub(crate) fn small_rotation(psi: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_scaled_axis(*psi)
}

/// The north, east, down displacement (m) → latitude, longitude, height change at `lla`.
pub(crate) fn ned_to_dlla(lla: &Lla, d_ned: &Vector3<f64>) -> (f64, f64, f64) {
    let r = Radii::at(lla);
    let h = lla.alt_m();
    (
        d_ned.x / (r.meridian_m + h),
        d_ned.y / ((r.transverse_m + h) * cos(lla.lat_rad())),
        -d_ned.z,
    )
}

impl NominalState {
    /// A state at rest-free defaults: zero sensor errors, the given navigation state.
    pub fn new(
        t_s: f64,
        lla: Lla,
        v_ned_m_s: Vector3<f64>,
        q_nb: UnitQuaternion<f64>,
        layout: StateLayout,
    ) -> Self {
        Self {
            t_s,
            lla,
            v_ned_m_s,
            q_nb,
            gyro_bias_rad_s: Vector3::zeros(),
            accel_bias_m_s2: Vector3::zeros(),
            gyro_scale: Vector3::zeros(),
            accel_scale: Vector3::zeros(),
            lever_arm_b_m: Vector3::zeros(),
            mounting_rad: Vector3::zeros(),
            clock: ReceiverClock::default(),
            aiding: AidingStates::default(),
            layout,
        }
    }

    /// The state in the frame b' that its mounting estimate m makes of the body frame b, the
    /// estimated vehicle frame (`C_b'b = I − [m×]`): `C_nb' = C_nb C_b'bᵀ`, the body-frame
    /// biases and lever arm resolved in b', and m = 0; with `C_b'b`. `None` without mounting
    /// states or with m = 0.
    pub fn mounting_rebased(&self) -> Option<(NominalState, Matrix3<f64>)> {
        self.layout.mounting?;
        let m = self.mounting_rad;
        if m == Vector3::zeros() {
            return None;
        }
        let q_b_bp = UnitQuaternion::from_scaled_axis(m);
        let r: Matrix3<f64> = q_b_bp.inverse().to_rotation_matrix().into_inner();
        let mut s = *self;
        s.q_nb *= q_b_bp;
        s.gyro_bias_rad_s = r * self.gyro_bias_rad_s;
        s.accel_bias_m_s2 = r * self.accel_bias_m_s2;
        if self.layout.lever_arm.is_some() {
            s.lever_arm_b_m = r * self.lever_arm_b_m;
        }
        s.mounting_rad = Vector3::zeros();
        Some((s, r))
    }

    /// `x ⊕ δx`: the state corrected by an error state (true − estimate convention):
    /// position by the NED displacement δr, velocity and sensor errors additively, attitude by
    /// `q_nb ← exp(ψ) ⊗ q_nb`. Blocks absent from the layout are ignored; a correction that
    /// would leave the valid latitude range leaves the position unchanged.
    pub fn inject<const N: usize>(&self, dx: &SVector<f64, N>) -> NominalState {
        let mut s = *self;
        if N < 15 {
            return s;
        }
        let v3 = |i: usize| Vector3::new(dx[i], dx[i + 1], dx[i + 2]);
        let (dlat, dlon, dh) = ned_to_dlla(&self.lla, &v3(POS));
        if let Ok(l) = Lla::new(
            self.lla.lat_rad() + dlat,
            self.lla.lon_rad() + dlon,
            self.lla.alt_m() + dh,
        ) {
            s.lla = l;
        }
        s.v_ned_m_s += v3(VEL);
        s.q_nb = small_rotation(&v3(ATT)) * self.q_nb;
        s.gyro_bias_rad_s += v3(BG);
        s.accel_bias_m_s2 += v3(BA);
        let l = &self.layout;
        for (idx, target) in [
            (l.gyro_scale, &mut s.gyro_scale),
            (l.accel_scale, &mut s.accel_scale),
            (l.lever_arm, &mut s.lever_arm_b_m),
            (l.mounting, &mut s.mounting_rad),
        ] {
            if let Some(i) = idx {
                if i + 3 <= N {
                    *target += v3(i);
                }
            }
        }
        if let Some(i) = l.clock.filter(|i| i + 3 <= N) {
            s.clock.correct(&dx.as_slice()[i..i + 3]);
        }
        if let Some(i) = l.aiding.filter(|i| i + AIDING_STATES <= N) {
            s.aiding.add(&dx.as_slice()[i..i + AIDING_STATES]);
        }
        s
    }
}
