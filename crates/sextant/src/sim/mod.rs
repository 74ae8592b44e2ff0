//! Simulation: trajectories, their exact truth kinematics and sensor error models.
//!
//! Pipeline: a [`trajectory::MotionProfile`] (gnss-ins-sim motion definition, segment or
//! waypoint scenario, recorded truth) → [`truth::TruthGenerator`] (position, velocity,
//! attitude and the ideal coning/sculling-correct IMU increments, the exact inverse of
//! strapdown mechanization) → sensor models ([`imu_model`], and the aiding sensors) fed from
//! that truth. Every random draw comes from a seeded [`rng::SimRng`] stream, so a run is a
//! pure function of its seed.
//!
//! Needs the `alloc` feature (trajectories are stored).

pub mod aiding;
pub mod dual_antenna;
pub mod error;
pub mod gnss_pvt;
pub mod gnss_raw;
pub mod imu_model;
pub mod magnetometer;
pub mod rng;
pub mod trajectory;
pub mod truth;

pub use error::SimError;
