//! Sensor fusion: estimators that combine several sensors into one navigation solution.
//!
//! - [`ahrs`]: attitude and heading from gyroscope, accelerometer and (optionally)
//!   magnetometer, with a multiplicative error-state Kalman filter (primer sections 2.8–2.9,
//!   3.5.3–3.5.4) and an offline forward-backward (Rauch–Tung–Striebel) smoother.
//! - [`ins`]: the loosely coupled GNSS/INS error-state extended Kalman filter (primer sections
//!   1.7–1.9, 2.8–2.10).

pub mod ahrs;
pub mod ins;
