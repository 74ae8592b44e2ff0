//! Self-alignment (primer sections 1.7.3 and 2.5): coarse leveling from the averaged
//! specific force, then heading from (in this order of preference) a dual-antenna heading,
//! the magnetometer with the WMM declination at the GNSS position, or, moving, the GNSS
//! velocity course; when configured, gyrocompassing from the Earth rate comes first
//! ([`super::gyrocompass`]).

use super::measurement::direction_of;
use crate::attitude::Euler321;
use crate::math::{abs, acos, atan2, hypot, wrap_pi};
use nalgebra::{UnitQuaternion, Vector3};

/// Where the initial heading came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HeadingSource {
    /// The initial state in the parameters.
    Initial,
    /// A dual-antenna heading.
    DualAntenna,
    /// The magnetometer and the declination.
    Magnetometer,
    /// The GNSS velocity course (in-motion alignment).
    Course,
    /// Gyrocompassing: the Earth rate seen by the gyros at rest.
    Gyrocompass,
    /// Velocity matching of the sensor frame with the course (in-motion alignment without a
    /// mounting, [`super::InsParams::auto_mounting`]).
    VelocityMatching,
}

/// Roll and pitch from the mean specific force `f_b` (at rest `f_b = −C_bn g`, so
/// `φ = atan2(−f_y, −f_z)`, `θ = atan2(f_x, √(f_y² + f_z²))`).
pub(crate) fn level(f_b: &Vector3<f64>) -> (f64, f64) {
    let roll = atan2(-f_b.y, -f_b.z);
    let pitch = atan2(f_b.x, hypot(f_b.y, f_b.z));
    (roll, pitch)
}

/// Roll and pitch in motion: with the yaw known (the course), find the attitude that rotates
/// the nav-frame specific force `f_n = a_n − g_n` (acceleration from GNSS velocities) into the
/// measured body specific force `f_b` (`f_b = R1(φ) R2(θ) R3(ψ) f_n`). The pitch solves
/// `f_b,x = cos θ u_x − sin θ u_z` (`u = R3(ψ) f_n`; of the two roots the one nearer
/// `pitch_hint`), the roll is the angle between `R2(θ) u` and `f_b` in the y–z plane.
pub(crate) fn tilt_in_motion(
    yaw: f64,
    f_b: &Vector3<f64>,
    f_n: &Vector3<f64>,
    pitch_hint: f64,
) -> Option<(f64, f64)> {
    let u = crate::attitude::r3(yaw) * f_n;
    let r = hypot(u.x, u.z);
    if r < 1.0 {
        return None;
    }
    let alpha = atan2(u.z, u.x);
    let c = acos((f_b.x / r).clamp(-1.0, 1.0));
    let best = [c - alpha, -c - alpha]
        .into_iter()
        .map(wrap_pi)
        .filter(|t| abs(*t) <= core::f64::consts::FRAC_PI_2)
        .min_by(|a, b| abs(a - pitch_hint).total_cmp(&abs(b - pitch_hint)))?;
    let w = crate::attitude::r2(best) * u;
    let roll = wrap_pi(atan2(f_b.y, f_b.z) - atan2(w.y, w.z));
    Some((roll, best))
}

/// `q_nb` from yaw, pitch, roll.
pub(crate) fn attitude(yaw: f64, pitch: f64, roll: f64) -> UnitQuaternion<f64> {
    Euler321::new(wrap_pi(yaw), pitch, wrap_pi(roll))
        .map(|e| e.to_quat())
        .unwrap_or_else(|_| UnitQuaternion::identity())
}

/// The yaw that gives the body vector `b` the NED azimuth `azimuth_rad` at the given roll and
/// pitch (`azimuth(C_nb(ψ) b) = azimuth(C_nb(0) b) + ψ`).
pub(crate) fn yaw_for_azimuth(roll: f64, pitch: f64, b: &Vector3<f64>, azimuth_rad: f64) -> f64 {
    let (az0, _, _, _) = direction_of(&(attitude(0.0, pitch, roll) * b));
    wrap_pi(azimuth_rad - az0)
}

/// Running sums of the alignment phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AlignSums {
    pub static_time_s: f64,
    pub sum_f_b: Vector3<f64>,
    /// Sum of the body rates of the static samples (for gyrocompassing).
    pub sum_omega_b: Vector3<f64>,
    pub n: f64,
    pub sum_mag_b: Vector3<f64>,
    pub n_mag: f64,
    /// Mean specific force of the last detector window (for in-motion leveling).
    pub last_window_f_b: Option<Vector3<f64>>,
    /// Recent GNSS velocities `(t_valid, v_ned)` (ring), for the in-motion acceleration.
    pub fix_v: [Option<(f64, Vector3<f64>)>; 16],
    /// Next slot of `fix_v`.
    pub fix_next: usize,
}

impl AlignSums {
    pub fn new() -> Self {
        Self {
            static_time_s: 0.0,
            sum_f_b: Vector3::zeros(),
            sum_omega_b: Vector3::zeros(),
            n: 0.0,
            sum_mag_b: Vector3::zeros(),
            n_mag: 0.0,
            last_window_f_b: None,
            fix_v: [None; 16],
            fix_next: 0,
        }
    }

    pub fn mean_f_b(&self) -> Option<Vector3<f64>> {
        (self.n > 0.0).then(|| self.sum_f_b / self.n)
    }

    /// Records a GNSS velocity.
    pub fn push_fix_velocity(&mut self, t_s: f64, v: Vector3<f64>) {
        self.fix_v[self.fix_next] = Some((t_s, v));
        self.fix_next = (self.fix_next + 1) % self.fix_v.len();
    }

    /// The NED acceleration from the GNSS velocities: newest minus the newest one at least
    /// `min_span_s` older.
    pub fn gnss_acceleration(&self, min_span_s: f64) -> Option<Vector3<f64>> {
        let newest = self
            .fix_v
            .iter()
            .flatten()
            .max_by(|a, b| a.0.total_cmp(&b.0))?;
        let old = self
            .fix_v
            .iter()
            .flatten()
            .filter(|e| newest.0 - e.0 >= min_span_s)
            .max_by(|a, b| a.0.total_cmp(&b.0))?;
        Some((newest.1 - old.1) / (newest.0 - old.0))
    }

    pub fn mean_omega_b(&self) -> Option<Vector3<f64>> {
        (self.n > 0.0).then(|| self.sum_omega_b / self.n)
    }

    pub fn mean_mag_b(&self) -> Option<Vector3<f64>> {
        (self.n_mag > 0.0).then(|| self.sum_mag_b / self.n_mag)
    }
}
