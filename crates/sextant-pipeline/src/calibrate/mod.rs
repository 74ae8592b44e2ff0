//! Magnetometer and IMU calibration runs over a sensor CSV: hard/soft-iron calibration with
//! coverage and quality metrics (primer section 3.6, eq. 3.24), and the multi-position tumble
//! calibration of the accelerometer and gyro (primer eq. 3.1), each with its TOML output and
//! the data of its plot.

mod imu;
mod mag;

pub use imu::{
    calibrate_imu, ImuCalConfig, ImuCalibration, ImuRun, IntervalResidual, DEFAULT_GRAVITY_M_S2,
    DEFAULT_MIN_DURATION_S, DEFAULT_THRESHOLD_FACTOR, DEFAULT_WINDOW_S,
};
pub use mag::{calibrate_mag, read_mag, MagConfig, MagFit, MagPlot, MagRecord, MagRun};

use nalgebra::Vector3;

use crate::series::Column;

/// The samples of three columns (x, y, z) as vectors.
fn vectors(cols: &[Column]) -> Vec<Vector3<f64>> {
    (0..cols[0].values.len())
        .map(|i| Vector3::new(cols[0].values[i], cols[1].values[i], cols[2].values[i]))
        .collect()
}
