//! AHRS parameters and errors.

use nalgebra::{Matrix3, Vector3};

/// Why an AHRS could not be built.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum AhrsError {
    /// A parameter is outside its valid range.
    #[error("AHRS parameter {name} = {value} is invalid; expected {expected}")]
    InvalidParameter {
        /// The field of [`Params`].
        name: &'static str,
        /// The value given (for matrices and vectors, the first offending element).
        value: f64,
        /// The valid range, in words.
        expected: &'static str,
    },
}

/// Tuning and configuration of the [`Ahrs`](super::Ahrs).
///
/// Every parameter is a physical quantity (a noise density, a time, a threshold), so one set
/// serves any sample rate. [`Params::default`] is the single set used for every BROAD trial
/// (see `docs/ahrs.md`); it suits MEMS IMUs in hand-held and robotic motion.
///
/// Filter time constants: with gyro noise density σ_g and a tilt measurement density σ_a the
/// steady-state tilt correction has a time constant of about σ_a/σ_g (likewise heading with
/// σ_m): the defaults give about 1.4 s for tilt and 6 s for heading (before the low-pass of
/// the specific force, which slows the tilt response further).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// Gyro angle random walk as the filter models it, rad/s/√Hz (including unmodelled scale
    /// factor and misalignment errors, so larger than a datasheet's ARW).
    pub gyr_noise_rad_s_sqrt_hz: f64,
    /// Gyro bias random walk, rad/s/√s.
    pub gyr_bias_rw_rad_s_sqrt_s: f64,
    /// Initial 1σ of each gyro bias component, rad/s.
    pub gyr_bias_sigma_init_rad_s: f64,
    /// Tilt measurement noise density of the normalized accelerometer (gravity direction),
    /// rad·√s, when no dynamic acceleration is detected.
    pub acc_noise_rad_sqrt_s: f64,
    /// Time constant of the low-pass applied to the specific force in the navigation frame
    /// before the gravity update, s: zero-mean dynamic accelerations (shaking, vibration,
    /// back-and-forth translation) average out instead of tilting the estimate.
    pub acc_lp_tau_s: f64,
    /// `acc_noise_rad_sqrt_s` for the forward pass of the offline smoother, rad·√s (the
    /// smoother uses each measurement twice, forward and backward, so it tolerates and wants
    /// different weights).
    pub offline_acc_noise_rad_sqrt_s: f64,
    /// Local gravity magnitude used to judge dynamic acceleration, m/s².
    pub gravity_m_s2: f64,
    /// Dynamic-acceleration scale, as a fraction of g: the accelerometer noise variance is
    /// multiplied by 1 + (‖|f̄| − g‖ / (g · this))² (f̄ the low-passed specific force), so
    /// sustained accelerations lose weight smoothly.
    pub acc_dynamic_fraction: f64,
    /// The accelerometer is rejected while ‖|f̄| − g‖ exceeds this fraction of g (free fall,
    /// sustained strong acceleration).
    pub acc_reject_fraction: f64,
    /// After this long with every accelerometer sample rejected, s, the filter accepts them
    /// again at full noise scaling (recovery from a wrong attitude or a sustained acceleration).
    pub acc_reject_timeout_s: f64,
    /// Heading measurement noise density of the tilt-compensated magnetometer, rad·√s.
    pub mag_noise_rad_sqrt_s: f64,
    /// `mag_noise_rad_sqrt_s` for the forward pass of the offline smoother, rad·√s.
    pub offline_mag_noise_rad_sqrt_s: f64,
    /// Offline smoother: magnetometer samples whose heading residual against the first
    /// smoothed solution, low-passed over [`Params::offline_mag_outlier_tau_s`], exceeds this
    /// are left out of a second pass, rad (0: one pass only).
    pub offline_mag_outlier_rad: f64,
    /// Time constant of the zero-phase low-pass of the offline heading residuals, s.
    pub offline_mag_outlier_tau_s: f64,
    /// Relative deviation of the field norm from the learned reference that marks a magnetic
    /// disturbance.
    pub mag_norm_threshold: f64,
    /// Deviation of the dip angle from the learned reference that marks a disturbance, rad.
    pub mag_dip_threshold_rad: f64,
    /// Time constant with which the reference norm and dip follow undisturbed measurements, s.
    pub mag_ref_tau_s: f64,
    /// A new, self-consistent field is accepted as the reference after it has been observed
    /// this long while the sensor rotates (proving it is homogeneous), s.
    pub mag_new_field_time_s: f64,
    /// Same as `mag_new_field_time_s` during the first `mag_startup_time_s` of operation.
    pub mag_new_field_first_time_s: f64,
    /// Length of the start-up phase for `mag_new_field_first_time_s`, s.
    pub mag_startup_time_s: f64,
    /// Minimum angular rate for `mag_new_field_time_s` to count, rad/s.
    pub mag_new_field_min_rate_rad_s: f64,
    /// After this long in disturbance, s, the current field becomes the reference (timeout).
    pub mag_reject_timeout_s: f64,
    /// Declination (true heading minus magnetic heading), rad; 0 gives magnetic heading.
    pub declination_rad: f64,
    /// Hard-iron offset h, µT (calibrated m = S (m_raw − h)).
    pub hard_iron_ut: Vector3<f64>,
    /// Soft-iron matrix S (identity when uncalibrated).
    pub soft_iron: Matrix3<f64>,
    /// Initial 1σ of each online hard-iron state (a magnetometer offset b_m in the sensor
    /// frame, µT, on top of the fixed calibration: m = S (m_raw − h) − b_m); 0 disables the
    /// online estimation (the heading-only magnetometer update is used).
    pub mag_bias_sigma_init_ut: f64,
    /// Random walk of the online hard-iron states, µT/√s.
    pub mag_bias_rw_ut_sqrt_s: f64,
    /// With online hard iron: a field that stays inconsistent with the reference this long
    /// (a magnet attached or removed) resets the hard-iron states to
    /// `mag_bias_sigma_init_ut`, s.
    pub mag_bias_reset_time_s: f64,
    /// Rest detection: the low-passed angular rate must stay below this, rad/s.
    pub rest_gyr_threshold_rad_s: f64,
    /// Rest detection: the accelerometer must stay within this of its low-passed value, m/s².
    pub rest_acc_threshold_m_s2: f64,
    /// Rest is declared after the thresholds held this long, s.
    pub rest_min_time_s: f64,
    /// Time constant of the rest detector's low-pass filters, s.
    pub rest_filter_tau_s: f64,
    /// Noise density of the low-passed gyro as a direct bias measurement at rest, rad/s·√s.
    pub rest_bias_noise_rad_s_sqrt_s: f64,
    /// Period of the Kalman steps (covariance propagation and the gravity, magnetometer and
    /// rest updates, each weighted for the time since the previous step), s; the attitude is
    /// integrated and the low-pass filters run with every sample. 0 runs a step per sample.
    /// The offline smoother's forward pass steps at the same period, and its backward pass
    /// runs over those steps.
    pub update_period_s: f64,
    /// Latency of the sensor samples behind their timestamps (the IMU's internal filter group
    /// delay and transport delay), s: the output attitude ([`Ahrs::q_nb_output`](super::Ahrs::q_nb_output),
    /// the batch and smoother results, the CLI) is the state carried forward by it with the
    /// current rate. 0 disables the compensation.
    pub sensor_latency_s: f64,
    /// A time step above this is a time jump, s: the attitude is re-initialized.
    pub max_dt_s: f64,
    /// Initial 1σ of roll and pitch after initialization from the accelerometer, rad.
    pub init_tilt_sigma_rad: f64,
    /// Initial 1σ of heading after initialization from the magnetometer (or, in 6-axis mode,
    /// the arbitrary initial heading), rad.
    pub init_heading_sigma_rad: f64,
}

impl Default for Params {
    fn default() -> Self {
        let deg = core::f64::consts::PI / 180.0;
        Self {
            gyr_noise_rad_s_sqrt_hz: 0.007,
            gyr_bias_rw_rad_s_sqrt_s: 3e-5,
            gyr_bias_sigma_init_rad_s: 1.0 * deg,
            acc_noise_rad_sqrt_s: 0.2 * deg,
            acc_lp_tau_s: 2.0,
            offline_acc_noise_rad_sqrt_s: 0.12 * deg,
            gravity_m_s2: crate::sensors::units::G0_M_S2,
            acc_dynamic_fraction: 0.1,
            acc_reject_fraction: 0.5,
            acc_reject_timeout_s: 5.0,
            mag_noise_rad_sqrt_s: 0.04,
            offline_mag_noise_rad_sqrt_s: 3.5 * deg,
            offline_mag_outlier_rad: 12.0 * deg,
            offline_mag_outlier_tau_s: 0.5,
            mag_norm_threshold: 0.1,
            mag_dip_threshold_rad: 10.0 * deg,
            mag_ref_tau_s: 20.0,
            mag_new_field_time_s: 20.0,
            mag_new_field_first_time_s: 5.0,
            mag_startup_time_s: 20.0,
            mag_new_field_min_rate_rad_s: 20.0 * deg,
            mag_reject_timeout_s: 60.0,
            declination_rad: 0.0,
            hard_iron_ut: Vector3::zeros(),
            soft_iron: Matrix3::identity(),
            mag_bias_sigma_init_ut: 0.0,
            mag_bias_rw_ut_sqrt_s: 0.02,
            mag_bias_reset_time_s: 5.0,
            rest_gyr_threshold_rad_s: 2.0 * deg,
            rest_acc_threshold_m_s2: 0.5,
            rest_min_time_s: 1.5,
            rest_filter_tau_s: 0.5,
            rest_bias_noise_rad_s_sqrt_s: 1e-3,
            update_period_s: 0.01,
            sensor_latency_s: 0.0,
            max_dt_s: 0.5,
            init_tilt_sigma_rad: 5.0 * deg,
            init_heading_sigma_rad: 30.0 * deg,
        }
    }
}

impl Params {
    /// Checks every field: densities, times and thresholds finite and positive, fractions in
    /// (0, 1], matrices finite.
    pub fn validate(&self) -> Result<(), AhrsError> {
        let positive: [(&'static str, f64); 29] = [
            (
                "offline_mag_noise_rad_sqrt_s",
                self.offline_mag_noise_rad_sqrt_s,
            ),
            (
                "offline_acc_noise_rad_sqrt_s",
                self.offline_acc_noise_rad_sqrt_s,
            ),
            ("acc_lp_tau_s", self.acc_lp_tau_s),
            ("gyr_noise_rad_s_sqrt_hz", self.gyr_noise_rad_s_sqrt_hz),
            ("gyr_bias_rw_rad_s_sqrt_s", self.gyr_bias_rw_rad_s_sqrt_s),
            ("gyr_bias_sigma_init_rad_s", self.gyr_bias_sigma_init_rad_s),
            ("acc_noise_rad_sqrt_s", self.acc_noise_rad_sqrt_s),
            ("gravity_m_s2", self.gravity_m_s2),
            ("acc_dynamic_fraction", self.acc_dynamic_fraction),
            ("acc_reject_fraction", self.acc_reject_fraction),
            ("acc_reject_timeout_s", self.acc_reject_timeout_s),
            ("mag_noise_rad_sqrt_s", self.mag_noise_rad_sqrt_s),
            ("mag_norm_threshold", self.mag_norm_threshold),
            ("mag_dip_threshold_rad", self.mag_dip_threshold_rad),
            ("mag_ref_tau_s", self.mag_ref_tau_s),
            ("mag_new_field_time_s", self.mag_new_field_time_s),
            (
                "mag_new_field_first_time_s",
                self.mag_new_field_first_time_s,
            ),
            ("mag_startup_time_s", self.mag_startup_time_s),
            ("mag_reject_timeout_s", self.mag_reject_timeout_s),
            ("rest_gyr_threshold_rad_s", self.rest_gyr_threshold_rad_s),
            ("rest_acc_threshold_m_s2", self.rest_acc_threshold_m_s2),
            ("rest_min_time_s", self.rest_min_time_s),
            ("rest_filter_tau_s", self.rest_filter_tau_s),
            (
                "rest_bias_noise_rad_s_sqrt_s",
                self.rest_bias_noise_rad_s_sqrt_s,
            ),
            ("max_dt_s", self.max_dt_s),
            ("mag_bias_rw_ut_sqrt_s", self.mag_bias_rw_ut_sqrt_s),
            ("mag_bias_reset_time_s", self.mag_bias_reset_time_s),
            ("init_tilt_sigma_rad", self.init_tilt_sigma_rad),
            ("init_heading_sigma_rad", self.init_heading_sigma_rad),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(AhrsError::InvalidParameter {
                    name,
                    value,
                    expected: "a finite number > 0",
                });
            }
        }
        let non_negative = [
            (
                "mag_new_field_min_rate_rad_s",
                self.mag_new_field_min_rate_rad_s,
            ),
            ("update_period_s", self.update_period_s),
            ("sensor_latency_s", self.sensor_latency_s),
            ("offline_mag_outlier_rad", self.offline_mag_outlier_rad),
            ("offline_mag_outlier_tau_s", self.offline_mag_outlier_tau_s),
            ("mag_bias_sigma_init_ut", self.mag_bias_sigma_init_ut),
        ];
        for (name, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(AhrsError::InvalidParameter {
                    name,
                    value,
                    expected: "a finite number ≥ 0",
                });
            }
        }
        if !self.declination_rad.is_finite() {
            return Err(AhrsError::InvalidParameter {
                name: "declination_rad",
                value: self.declination_rad,
                expected: "a finite angle",
            });
        }
        if let Some(&v) = self.hard_iron_ut.iter().find(|v| !v.is_finite()) {
            return Err(AhrsError::InvalidParameter {
                name: "hard_iron_ut",
                value: v,
                expected: "finite components",
            });
        }
        if let Some(&v) = self.soft_iron.iter().find(|v| !v.is_finite()) {
            return Err(AhrsError::InvalidParameter {
                name: "soft_iron",
                value: v,
                expected: "finite elements",
            });
        }
        let det = self.soft_iron.determinant();
        if crate::math::abs(det) < 1e-9 {
            return Err(AhrsError::InvalidParameter {
                name: "soft_iron (determinant)",
                value: det,
                expected: "an invertible matrix",
            });
        }
        Ok(())
    }
}
