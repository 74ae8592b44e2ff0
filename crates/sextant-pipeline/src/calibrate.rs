//! Magnetometer and IMU calibration runs.
