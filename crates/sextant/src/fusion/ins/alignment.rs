//! Self-alignment (primer sections 1.7.3 and 2.5): coarse leveling from the averaged
//! specific force, then heading from (in this order of preference) a dual-antenna heading,
//! the magnetometer with the WMM declination at the GNSS position, or, moving, the GNSS
//! velocity course.

use super::measurement::direction_of;
use crate::attitude::Euler321;
use crate::math::{atan2, hypot, wrap_pi};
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
}

/// Roll and pitch from the mean specific force `f_b` (at rest `f_b = −C_bn g`, so
/// `φ = atan2(−f_y, −f_z)`, `θ = atan2(f_x, √(f_y² + f_z²))`).
pub(crate) fn level(f_b: &Vector3<f64>) -> (f64, f64) {
    let roll = atan2(-f_b.y, -f_b.z);
    let pitch = atan2(f_b.x, hypot(f_b.y, f_b.z));
    (roll, pitch)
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
    pub n: f64,
    pub sum_mag_b: Vector3<f64>,
    pub n_mag: f64,
    /// Mean specific force of the last detector window (for in-motion leveling).
    pub last_window_f_b: Option<Vector3<f64>>,
    /// Mean specific force of the last static period (kept when motion starts).
    pub last_static_f_b: Option<Vector3<f64>>,
}

impl AlignSums {
    pub fn new() -> Self {
        Self {
            static_time_s: 0.0,
            sum_f_b: Vector3::zeros(),
            n: 0.0,
            sum_mag_b: Vector3::zeros(),
            n_mag: 0.0,
            last_window_f_b: None,
            last_static_f_b: None,
        }
    }

    pub fn mean_f_b(&self) -> Option<Vector3<f64>> {
        (self.n > 0.0).then(|| self.sum_f_b / self.n)
    }

    pub fn mean_mag_b(&self) -> Option<Vector3<f64>> {
        (self.n_mag > 0.0).then(|| self.sum_mag_b / self.n_mag)
    }
}
