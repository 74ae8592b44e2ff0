//! The filter's calibration states — gyro and accelerometer scale-factor errors and the GNSS
//! lever arm — with their 1-σ from the covariance diagonal, taken once per GNSS fix (not per
//! IMU sample) for the run's report.

use nalgebra::Vector3;
use sextant::fusion::ins::GnssIns;

/// A three-component estimate and the 1-σ of each component, in the unit its name says.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate3 {
    /// The estimate.
    pub value: [f64; 3],
    /// Its 1-σ.
    pub sigma: [f64; 3],
}

/// The calibration states after one GNSS fix; a block is `None` when the run does not
/// estimate it (`estimate_scale_factors`, `estimate_lever_arm`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CalibrationStates {
    /// Filter time, s.
    pub t_s: f64,
    /// Gyro scale-factor errors per body axis, ppm.
    pub gyro_scale_ppm: Option<Estimate3>,
    /// Accelerometer scale-factor errors per body axis, ppm.
    pub accel_scale_ppm: Option<Estimate3>,
    /// GNSS antenna lever arm, body frame, m.
    pub lever_arm_b_m: Option<Estimate3>,
}

impl CalibrationStates {
    /// The states of `ekf` now; `None` before alignment or when neither block is estimated.
    pub fn of<const N: usize>(ekf: &GnssIns<N>) -> Option<Self> {
        let layout = ekf.layout();
        if !ekf.is_aligned() || (layout.gyro_scale.is_none() && layout.lever_arm.is_none()) {
            return None;
        }
        let p = ekf.covariance();
        let solution = ekf.solution();
        let state = &solution.state;
        let block = |first: Option<usize>, value: &Vector3<f64>, scale: f64| {
            first.map(|i| Estimate3 {
                value: [value.x * scale, value.y * scale, value.z * scale],
                sigma: [0, 1, 2].map(|k| p[(i + k, i + k)].max(0.0).sqrt() * scale),
            })
        };
        Some(Self {
            t_s: solution.t_s,
            gyro_scale_ppm: block(layout.gyro_scale, &state.gyro_scale, 1e6),
            accel_scale_ppm: block(layout.accel_scale, &state.accel_scale, 1e6),
            lever_arm_b_m: block(layout.lever_arm, &state.lever_arm_b_m, 1.0),
        })
    }
}
