//! The public AHRS: the filter instance the parameters ask for.

use nalgebra::{SMatrix, UnitQuaternion, Vector3};

use super::{estimates_hard_iron, Filter, Status, VelocityAid, ATTITUDE_STATES, HARD_IRON_STATES};
use crate::fusion::ahrs::params::{AhrsError, Params};

/// 9×9 error-state covariance: nav-frame attitude error δθ (rad), gyro bias error (rad/s),
/// then the online hard-iron error (µT, sensor frame; a zero block when it is not
/// estimated).
pub type AhrsCovariance = SMatrix<f64, 9, 9>;

/// Attitude and heading reference system: a multiplicative (error-state) Kalman filter on the
/// body → NED quaternion with gyro-bias states, and online hard-iron states when
/// [`Params::mag_bias_sigma_init_ut`] > 0.
///
/// - Propagation: q ← q ⊗ δq((ω − b) Δt) (eq. 2.23); error dynamics δθ̇ = −C_nb δb + w in the
///   navigation frame (q_true = exp(δθ) ⊗ q), bias a random walk.
/// - Gravity update: the normalized specific force, rotated into NED, must point up
///   (f = −g); its horizontal components observe the two tilt errors only. The specific force
///   is low-passed in the navigation frame first ([`Params::acc_lp_tau_s`]) so zero-mean
///   accelerations cancel; the variance grows with the remaining deviation of its norm from
///   g, and beyond [`Params::acc_reject_fraction`] it is rejected until
///   [`Params::acc_reject_timeout_s`].
/// - Heading update: the tilt-compensated magnetic heading (eq. 3.20–3.22 done with the full
///   attitude) against the declination, applied to the heading error only (tilt rows of the
///   gain zeroed, Joseph form), so a magnetic disturbance cannot tilt the solution. A learned
///   reference norm and dip gate it. With online hard iron, a full-vector update over the
///   attitude and hard-iron errors takes its place.
/// - At rest, the low-passed gyro measures the bias directly.
/// - The attitude is integrated and the low-pass filters run with every sample; the covariance
///   and the measurement updates run once per [`Params::update_period_s`], weighted for the
///   time since the previous step.
/// - The output [`Ahrs::q_nb_output`] compensates the sensor latency
///   ([`Params::sensor_latency_s`]).
///
/// The filter runs with 6 error states (attitude, gyro bias) or, with online hard iron, 9;
/// the constructor picks the instance, and each has static matrices of its own size, so
/// without hard iron no per-sample work is spent on it. Nothing allocates.
#[derive(Debug, Clone, PartialEq)]
pub struct Ahrs(Instance);

/// The filter with the error states in use.
// One filter per run, and no heap in `no_std`: the larger variant is kept inline.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
enum Instance {
    Attitude(Filter<ATTITUDE_STATES>),
    HardIron(Filter<HARD_IRON_STATES>),
}

/// `$body` with `$f` bound to the filter instance of `$ahrs` (either size).
macro_rules! with_filter {
    ($ahrs:expr, $f:ident => $body:expr) => {
        match $ahrs {
            Instance::Attitude($f) => $body,
            Instance::HardIron($f) => $body,
        }
    };
}

impl Ahrs {
    /// A 9-axis filter (magnetometer used when given) with parameters `params`; with
    /// [`Params::mag_bias_sigma_init_ut`] > 0 it estimates the hard iron online.
    pub fn new(params: Params) -> Result<Self, AhrsError> {
        Ok(Self(if estimates_hard_iron(&params) {
            Instance::HardIron(Filter::new(params, true)?)
        } else {
            Instance::Attitude(Filter::new(params, true)?)
        }))
    }

    /// A 6-axis filter: magnetometer samples are ignored; heading is relative to the initial
    /// heading (which is 0) and drifts with the uncorrected vertical gyro bias.
    pub fn new_6axis(params: Params) -> Result<Self, AhrsError> {
        // Without a magnetometer there is no hard iron to estimate.
        let params = Params {
            mag_bias_sigma_init_ut: 0.0,
            ..params
        };
        Ok(Self(Instance::Attitude(Filter::new(params, false)?)))
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        with_filter!(&self.0, f => f.params())
    }

    /// Whether the attitude has been initialized.
    pub fn is_initialized(&self) -> bool {
        with_filter!(&self.0, f => f.initialized)
    }

    /// Orientation of the sensor (body) frame with respect to NED: v_ned = q ⊗ v_b ⊗ q*, the
    /// filter state at the last sample (as integrated, without latency compensation).
    pub fn q_nb(&self) -> UnitQuaternion<f64> {
        with_filter!(&self.0, f => f.q_nb())
    }

    /// [`q_nb`](Self::q_nb) carried forward by [`Params::sensor_latency_s`] with the last
    /// bias-corrected rate ω: q ⊗ exp(ω τ) (eq. 2.23), the orientation at the sample's
    /// timestamp when the sensor delivers its samples τ late. Equal to `q_nb` for τ = 0.
    pub fn q_nb_output(&self) -> UnitQuaternion<f64> {
        with_filter!(&self.0, f => f.q_nb_output())
    }

    /// Gyro bias estimate, rad/s, body frame (subtracted from the measured rate).
    pub fn gyr_bias_rad_s(&self) -> Vector3<f64> {
        with_filter!(&self.0, f => f.gyr_bias_rad_s())
    }

    /// 1σ of each gyro bias component, rad/s.
    pub fn gyr_bias_sigma_rad_s(&self) -> Vector3<f64> {
        with_filter!(&self.0, f => f.gyr_bias_sigma_rad_s())
    }

    /// Online hard-iron estimate b_m, µT, sensor frame: the offset removed from the calibrated
    /// field (zero when not estimated).
    pub fn mag_bias_ut(&self) -> Vector3<f64> {
        with_filter!(&self.0, f => f.mag_bias_ut())
    }

    /// 1σ of each online hard-iron component, µT (zero when not estimated).
    pub fn mag_bias_sigma_ut(&self) -> Vector3<f64> {
        with_filter!(&self.0, f => f.mag_bias_sigma_ut())
    }

    /// 1σ of the attitude error about north, east and down, rad (the last one is heading).
    pub fn attitude_sigma_rad(&self) -> Vector3<f64> {
        with_filter!(&self.0, f => f.attitude_sigma_rad())
    }

    /// The error-state covariance (δθ_ned, δb_g, δb_m); the hard-iron rows and columns are
    /// zero when it is not estimated.
    pub fn covariance(&self) -> AhrsCovariance {
        let mut out = AhrsCovariance::zeros();
        match &self.0 {
            Instance::Attitude(f) => out
                .fixed_view_mut::<ATTITUDE_STATES, ATTITUDE_STATES>(0, 0)
                .copy_from(f.covariance()),
            Instance::HardIron(f) => out.copy_from(f.covariance()),
        }
        out
    }

    /// Whether the heading has been referenced to the magnetometer (false in 6-axis mode).
    pub fn is_heading_referenced(&self) -> bool {
        with_filter!(&self.0, f => f.heading_referenced)
    }

    /// The learned magnetic reference `(norm µT, dip rad)`, if any.
    pub fn mag_reference(&self) -> Option<(f64, f64)> {
        with_filter!(&self.0, f => f.mag.reference())
    }

    /// One step: gyro `gyr_rad_s` (rad/s), optional accelerometer `acc_m_s2` (specific force,
    /// m/s²) and magnetometer `mag_ut` (µT, raw: the hard/soft-iron calibration of [`Params`]
    /// is applied here), all in the sensor frame, taken `dt_s` after the previous sample.
    ///
    /// Never fails: unusable inputs are skipped and reported in the returned [`Status`]
    /// (non-finite gyro or `dt_s` skips the whole sample; a non-finite accelerometer or
    /// magnetometer skips that update). The first sample with a usable accelerometer
    /// initializes roll and pitch, and heading from the magnetometer when there is one.
    pub fn update(
        &mut self,
        gyr_rad_s: &Vector3<f64>,
        acc_m_s2: Option<&Vector3<f64>>,
        mag_ut: Option<&Vector3<f64>>,
        dt_s: f64,
    ) -> Status {
        self.update_aided(gyr_rad_s, acc_m_s2, mag_ut, None, dt_s)
    }

    /// As [`update`](Self::update), with an optional velocity input that removes the
    /// centripetal acceleration ω × v from the accelerometer (coordinated turns).
    pub fn update_aided(
        &mut self,
        gyr_rad_s: &Vector3<f64>,
        acc_m_s2: Option<&Vector3<f64>>,
        mag_ut: Option<&Vector3<f64>>,
        velocity: Option<VelocityAid>,
        dt_s: f64,
    ) -> Status {
        with_filter!(&mut self.0, f => f.update_aided(gyr_rad_s, acc_m_s2, mag_ut, velocity, dt_s))
    }
}

#[cfg(feature = "alloc")]
impl crate::fusion::ahrs::AhrsEstimate {
    /// The current estimate of `ahrs` (its latency-compensated
    /// [`q_nb_output`](Ahrs::q_nb_output)), with the `status` its last update returned.
    pub fn of(ahrs: &Ahrs, status: Status) -> Self {
        with_filter!(&ahrs.0, f => Self::of_filter(f, f.q_nb_output(), status))
    }
}
