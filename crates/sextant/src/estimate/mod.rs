//! Estimation: least squares, Kalman filter cores (KF, EKF, UKF) and a PID controller
//! (primer sections 2.7–2.10.1).
//!
//! - [`least_squares`]: linear, weighted and Gauss–Newton least squares (eq. 2.34–2.41), for
//!   static (`SMatrix`) and, with `alloc`, dynamic (`DMatrix`) sizes from one generic code path.
//! - [`kalman`]: the linear Kalman filter (eq. 2.46–2.50) with Joseph or standard covariance
//!   update; [`ekf`] adds the extended filter's nonlinear propagate/update (eq. 2.52–2.54) to
//!   the same type.
//! - [`ukf`]: the unscented Kalman filter with van der Merwe's scaled sigma points (§2.9.2).
//! - [`pid`]: a PID controller with anti-windup and filtered derivative on measurement
//!   (eq. 2.55–2.57).
//!
//! Every fallible call returns [`EstimateError`]; a filter or controller that fails leaves its
//! state unchanged.

pub mod biquad;
pub mod complementary;
pub mod digital_filter;
pub mod ekf;
pub mod error;
pub mod kalman;
pub mod least_squares;
pub mod observers;
pub mod pid;
pub mod rts_node;
pub mod ukf;

pub use error::EstimateError;
pub use kalman::{Innovation, KalmanFilter, UpdateForm};
pub use least_squares::{
    gauss_newton, linear_ls, weighted_ls, weighted_ls_cov, FnModel, GaussNewtonOptions, LsModel,
    LsSolution, NlsSolution, Weighting,
};
pub use pid::{AntiWindup, Pid, PidConfig};
pub use rts_node::RtsNode;
pub use ukf::{MerweSigmaPoints, UnscentedKalmanFilter};

/// The extended Kalman filter is the [`KalmanFilter`] type driven through its nonlinear methods
/// ([`KalmanFilter::predict_nonlinear`], [`KalmanFilter::update_nonlinear`]).
pub type ExtendedKalmanFilter<const N: usize> = KalmanFilter<N>;
