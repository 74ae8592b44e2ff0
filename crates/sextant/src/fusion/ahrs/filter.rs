//! The multiplicative error-state Kalman filter (attitude, gyro bias, optional online hard
//! iron), generic over the number of error states.

use nalgebra::{Matrix2, Matrix3, SMatrix, UnitQuaternion, Vector2, Vector3};

use crate::attitude::integrate_delta_theta;
use crate::estimate::biquad::Biquad;
use crate::math::{abs, asin, atan2, hypot, sqrt, wrap_pi};

use super::detectors::{MagDetector, MagVerdict, RestDetector};
use super::params::{AhrsError, Params};

mod hard_iron;
mod public;

pub use public::{Ahrs, AhrsCovariance};

/// Error states without online hard iron: δθ_ned (rad) and δb_g (rad/s).
pub(crate) const ATTITUDE_STATES: usize = 6;
/// Error states with online hard iron: δθ_ned, δb_g and δb_m (µT, sensor frame).
pub(crate) const HARD_IRON_STATES: usize = 9;

/// An error state δx = (δθ_ned rad, δb_g rad/s[, δb_m µT]) of an `N`-state filter.
pub(crate) type ErrorState<const N: usize> = SMatrix<f64, N, 1>;

/// The `N`×`N` error-state covariance.
pub(crate) type Covariance<const N: usize> = SMatrix<f64, N, N>;

/// Whether `params` ask for online hard iron (with a magnetometer: the
/// [`HARD_IRON_STATES`] instance), i.e. [`Params::mag_bias_sigma_init_ut`] > 0.
pub(crate) fn estimates_hard_iron(params: &Params) -> bool {
    params.mag_bias_sigma_init_ut > 0.0
}

/// Velocity input that lets the filter remove centripetal acceleration (a = ω × v) from the
/// accelerometer before the gravity update (primer section 1.6.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VelocityAid {
    /// Speed along the body x axis (forward), m/s — a wheel odometer or air-speed sensor.
    ForwardSpeed(f64),
    /// Velocity in NED, m/s (e.g. from GNSS), rotated into the body with the current attitude.
    Ned(Vector3<f64>),
}

/// What happened during one [`Ahrs::update`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Status {
    /// The sample was not used: non-finite gyro or time step, negative time step, or no
    /// accelerometer to initialize from yet.
    pub skipped: bool,
    /// The attitude was (re)initialized from the accelerometer (and magnetometer) on this sample.
    pub initialized: bool,
    /// The time step exceeded [`Params::max_dt_s`]: the attitude was re-initialized.
    pub time_jump: bool,
    /// The rest detector reports the sensor at rest (the gyro bias is measured directly).
    pub rest: bool,
    /// The accelerometer was missing, non-finite or rejected as dynamic acceleration (between
    /// two Kalman steps, see [`Params::update_period_s`], the last step's verdict).
    pub acc_rejected: bool,
    /// The magnetometer sample disagreed with the learned reference field and was not used
    /// (between two Kalman steps, the last step's verdict).
    pub mag_disturbed: bool,
    /// A new reference field was adopted on this sample.
    pub mag_new_reference: bool,
    /// The magnetometer corrected the heading on this sample (only on Kalman steps).
    pub mag_used: bool,
    /// The online hard-iron states were reset on this sample: the field stayed inconsistent
    /// with the reference for [`Params::mag_bias_reset_time_s`] (a magnet attached or
    /// removed).
    pub mag_bias_reset: bool,
}

/// The last covariance propagation, as the smoother records it: the predicted attitude q⁻
/// and the step Δt. With the filtered covariance before it, these give the predicted
/// covariance P⁻ and Φ again ([`propagated_covariance`]), so the smoother need not store them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Propagation {
    pub(crate) q_nb: UnitQuaternion<f64>,
    pub(crate) dt_s: f64,
}

/// Φ's attitude–bias block G = −C_nb Δt for the attitude `q_nb` and step `dt_s`.
pub(crate) fn attitude_bias_block(q_nb: &UnitQuaternion<f64>, dt_s: f64) -> Matrix3<f64> {
    q_nb.to_rotation_matrix().into_inner() * (-dt_s)
}

/// P⁻ = Φ P Φᵀ + Q over a step `dt_s` ending at the predicted attitude `q_nb`:
/// Φ = [[I, G], [0, I]] with G = −C_nb Δt and Q = diag(σ_g² Δt I, σ_b² Δt I) for 6 states;
/// with hard iron Φ = [[I, G, 0], [0, I, 0], [0, 0, I]] and Q gains σ_m² Δt I. Done
/// block-wise. The filter's propagation and the smoother's backward pass both call it, so the
/// smoother sees bit for bit the covariance the filter used.
pub(crate) fn propagated_covariance<const N: usize>(
    p: &Covariance<N>,
    q_nb: &UnitQuaternion<f64>,
    dt_s: f64,
    params: &Params,
) -> Covariance<N> {
    let g = attitude_bias_block(q_nb, dt_s);
    let a = p.fixed_view::<3, 3>(0, 0).into_owned();
    let b = p.fixed_view::<3, 3>(0, 3).into_owned();
    let d = p.fixed_view::<3, 3>(3, 3).into_owned();
    let gd = g * d;
    let gbt = g * b.transpose();
    let qg = params.gyr_noise_rad_s_sqrt_hz * params.gyr_noise_rad_s_sqrt_hz * dt_s;
    let qb = params.gyr_bias_rw_rad_s_sqrt_s * params.gyr_bias_rw_rad_s_sqrt_s * dt_s;
    let a_new = a + gbt + gbt.transpose() + gd * g.transpose() + Matrix3::identity() * qg;
    let b_new = b + gd;
    let d_new = d + Matrix3::identity() * qb;
    let mut out = *p;
    if N == HARD_IRON_STATES {
        // Attitude–hard-iron block E' = E + G F; F and M (but for Q) are unchanged by Φ.
        let e_new = p.fixed_view::<3, 3>(0, 6) + g * p.fixed_view::<3, 3>(3, 6);
        out.fixed_view_mut::<3, 3>(0, 6).copy_from(&e_new);
        out.fixed_view_mut::<3, 3>(6, 0)
            .copy_from(&e_new.transpose());
        let qm = params.mag_bias_rw_ut_sqrt_s * params.mag_bias_rw_ut_sqrt_s * dt_s;
        for i in 6..9 {
            out[(i, i)] += qm;
        }
    }
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&a_new);
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&b_new);
    out.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&b_new.transpose());
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&d_new);
    out
}

/// The error-state filter behind [`Ahrs`] with `N` error states: [`ATTITUDE_STATES`] (the
/// attitude and the gyro bias) or [`HARD_IRON_STATES`] (also the online hard iron). Every
/// matrix is `N`-sized and static, so the 6-state filter does exactly the 6-state work; the
/// hard-iron code is behind `N == HARD_IRON_STATES`, a constant for each instance. The
/// algorithm is described on [`Ahrs`].
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Filter<const N: usize> {
    params: Params,
    q_nb: UnitQuaternion<f64>,
    bias_rad_s: Vector3<f64>,
    p: Covariance<N>,
    initialized: bool,
    heading_referenced: bool,
    use_mag: bool,
    elapsed_s: f64,
    acc_reject_s: f64,
    acc_lp_n: Biquad<3>,
    /// Online hard-iron estimate b_m, µT, sensor frame (subtracted from the calibrated field;
    /// zero with 6 states).
    mag_bias_ut: Vector3<f64>,
    /// With online hard iron: how long the field has been inconsistent with the reference, s.
    mag_inconsistent_s: f64,
    /// Error-state correction accumulated by this sample's updates, injected once at the end.
    dx: ErrorState<N>,
    /// Set by the smoother's forward pass: record each covariance propagation in
    /// `propagation`.
    pub(crate) record_propagation: bool,
    /// The propagation of the current sample's Kalman step, if it had one (only while
    /// `record_propagation`; cleared at the start of every update).
    pub(crate) propagation: Option<Propagation>,
    rest: RestDetector,
    mag: MagDetector,
    /// Sample time the low-pass filters were designed for: steps within a relative 1e-9 of
    /// it reuse it, so that timestamp rounding (Δt = t_k − t_{k−1} jitters in the last bits)
    /// does not redesign the filters (trigonometry, exponentials) on every sample.
    filter_dt_s: f64,
    /// Hard/soft-iron parameters differ from (0, I): apply them.
    mag_calibrated: bool,
    /// Bias-corrected rate of the last sample, rad/s (for [`Filter::q_nb_output`]).
    omega_rad_s: Vector3<f64>,
    /// Time accumulated since the last Kalman step, s, and its snapped value (as
    /// `filter_dt_s`) for the magnetic detector.
    kf_dt_s: f64,
    kf_dt_f: f64,
    /// A free-fall sample was seen since the last Kalman step.
    free_fall: bool,
    /// Status of the last Kalman step (its rejection flags persist until the next one).
    last_step: Status,
    /// (declination, sin, cos) for [`Filter::heading_innovation`].
    declination_sin_cos: (f64, f64, f64),
    /// Forward pass of the offline smoother: the measurement noise densities are
    /// [`Params::offline_acc_noise_rad_sqrt_s`] and [`Params::offline_mag_noise_rad_sqrt_s`].
    pub(crate) offline: bool,
}

/// The specific-force low-pass: 2nd-order Butterworth at f_c = √2/(2π τ) (VQF's choice of
/// cut-off for a time constant τ), designed for 100 Hz and redesigned for the actual step.
fn acc_low_pass(tau_s: f64) -> Result<Biquad<3>, AhrsError> {
    let cutoff_hz = core::f64::consts::SQRT_2 / (2.0 * core::f64::consts::PI * tau_s);
    Biquad::butterworth_low_pass(cutoff_hz, 0.01).map_err(|_| AhrsError::InvalidParameter {
        name: "acc_lp_tau_s",
        value: tau_s,
        expected: "a time constant above 0.005 s (cut-off below 50 Hz)",
    })
}

const DOWN: Vector3<f64> = Vector3::new(0.0, 0.0, 1.0);

/// Eq. 2.23 for a finite per-sample Δθ: q ⊗ δq(Δθ), normalized (eq. 2.24). For the usual
/// small increments (half-angle γ < 0.05 rad, i.e. below 5.7° per sample) cos γ and sin γ/γ
/// come from their Taylor series to γ⁸ (truncation error < γ¹⁰/10! ≈ 3e-20), without libm
/// trigonometry; larger ones go through [`integrate_delta_theta`].
fn integrate_small(q: &UnitQuaternion<f64>, delta_theta: &Vector3<f64>) -> UnitQuaternion<f64> {
    let g2 = 0.25 * delta_theta.norm_squared();
    if g2 >= 0.0025 {
        return integrate_delta_theta(q, delta_theta).unwrap_or(*q);
    }
    let cos_g = 1.0 - g2 / 2.0 * (1.0 - g2 / 12.0 * (1.0 - g2 / 30.0 * (1.0 - g2 / 56.0)));
    let sinc_g = 1.0 - g2 / 6.0 * (1.0 - g2 / 20.0 * (1.0 - g2 / 42.0 * (1.0 - g2 / 72.0)));
    let dq = nalgebra::Quaternion::from_parts(cos_g, delta_theta * (0.5 * sinc_g));
    UnitQuaternion::new_normalize(q.quaternion() * dq)
}

/// q ⊗ exp(ω τ): `q` carried forward by the latency `tau_s` at body rate `omega`.
pub(crate) fn lead(
    q: &UnitQuaternion<f64>,
    omega: &Vector3<f64>,
    tau_s: f64,
) -> UnitQuaternion<f64> {
    if tau_s == 0.0 {
        return *q;
    }
    integrate_small(q, &(omega * tau_s))
}

impl<const N: usize> Filter<N> {
    /// This instance estimates the online hard iron.
    const HARD_IRON: bool = N == HARD_IRON_STATES;

    /// A filter with parameters `params`; the magnetometer is used when given if `use_mag`.
    pub(crate) fn new(params: Params, use_mag: bool) -> Result<Self, AhrsError> {
        const { assert!(N == ATTITUDE_STATES || N == HARD_IRON_STATES) };
        params.validate()?;
        let mut p = Covariance::<N>::zeros();
        let b0 = params.gyr_bias_sigma_init_rad_s * params.gyr_bias_sigma_init_rad_s;
        for i in 3..6 {
            p[(i, i)] = b0;
        }
        let m0 = params.mag_bias_sigma_init_ut * params.mag_bias_sigma_init_ut;
        for i in 6..N {
            p[(i, i)] = m0;
        }
        Ok(Self {
            mag_bias_ut: Vector3::zeros(),
            mag_inconsistent_s: 0.0,
            params,
            q_nb: UnitQuaternion::identity(),
            bias_rad_s: Vector3::zeros(),
            p,
            initialized: false,
            heading_referenced: false,
            use_mag,
            elapsed_s: 0.0,
            acc_reject_s: 0.0,
            acc_lp_n: acc_low_pass(params.acc_lp_tau_s)?,
            dx: SMatrix::zeros(),
            record_propagation: false,
            propagation: None,
            rest: RestDetector::new(params.rest_filter_tau_s),
            mag: MagDetector::new(),
            offline: false,
            filter_dt_s: 0.0,
            omega_rad_s: Vector3::zeros(),
            mag_calibrated: params.hard_iron_ut != Vector3::zeros()
                || params.soft_iron != Matrix3::identity(),
            kf_dt_s: 0.0,
            kf_dt_f: 0.0,
            free_fall: false,
            last_step: Status::default(),
            declination_sin_cos: (0.0, 0.0, 1.0),
        })
    }

    /// The parameters.
    pub(crate) fn params(&self) -> &Params {
        &self.params
    }

    /// The attitude state q_nb (without latency compensation).
    pub(crate) fn q_nb(&self) -> UnitQuaternion<f64> {
        self.q_nb
    }

    /// q_nb carried forward by the sensor latency: q ⊗ exp(ω τ) (eq. 2.23).
    pub(crate) fn q_nb_output(&self) -> UnitQuaternion<f64> {
        lead(&self.q_nb, &self.omega_rad_s, self.params.sensor_latency_s)
    }

    /// Gyro bias estimate, rad/s, body frame.
    pub(crate) fn gyr_bias_rad_s(&self) -> Vector3<f64> {
        self.bias_rad_s
    }

    /// The 1σ of three consecutive states from `first`.
    fn sigma3(&self, first: usize) -> Vector3<f64> {
        Vector3::new(
            sqrt(self.p[(first, first)]),
            sqrt(self.p[(first + 1, first + 1)]),
            sqrt(self.p[(first + 2, first + 2)]),
        )
    }

    /// 1σ of the gyro bias, rad/s.
    pub(crate) fn gyr_bias_sigma_rad_s(&self) -> Vector3<f64> {
        self.sigma3(3)
    }

    /// Online hard-iron estimate, µT, sensor frame (zero with 6 states).
    pub(crate) fn mag_bias_ut(&self) -> Vector3<f64> {
        self.mag_bias_ut
    }

    /// 1σ of the online hard iron, µT (zero with 6 states).
    pub(crate) fn mag_bias_sigma_ut(&self) -> Vector3<f64> {
        if Self::HARD_IRON {
            self.sigma3(6)
        } else {
            Vector3::zeros()
        }
    }

    /// 1σ of the attitude error about north, east and down, rad.
    pub(crate) fn attitude_sigma_rad(&self) -> Vector3<f64> {
        self.sigma3(0)
    }

    /// The error-state covariance.
    pub(crate) fn covariance(&self) -> &Covariance<N> {
        &self.p
    }

    /// Heading residual declination − atan2(m_E, m_N), rad, of the raw magnetometer sample
    /// `mag_ut` (calibrated as in [`update`](Self::update), less the hard iron `mag_bias_ut`)
    /// against the attitude `q_nb`;
    /// `None` where the horizontal field is too weak to give a heading.
    #[cfg(feature = "alloc")]
    pub(crate) fn heading_residual(
        &self,
        q_nb: &UnitQuaternion<f64>,
        mag_bias_ut: &Vector3<f64>,
        mag_ut: &Vector3<f64>,
    ) -> Option<f64> {
        let m = if self.mag_calibrated {
            self.params.soft_iron * (mag_ut - self.params.hard_iron_ut)
        } else {
            *mag_ut
        } - mag_bias_ut;
        let m_n = q_nb * m;
        if hypot(m_n.x, m_n.y) < 0.05 * m.norm() {
            return None;
        }
        Some(wrap_pi(self.params.declination_rad - atan2(m_n.y, m_n.x)))
    }

    /// One sample, as [`Ahrs::update_aided`] describes.
    pub(crate) fn update_aided(
        &mut self,
        gyr_rad_s: &Vector3<f64>,
        acc_m_s2: Option<&Vector3<f64>>,
        mag_ut: Option<&Vector3<f64>>,
        velocity: Option<VelocityAid>,
        dt_s: f64,
    ) -> Status {
        let mut status = Status::default();
        self.propagation = None;
        if !(dt_s.is_finite() && dt_s >= 0.0) || gyr_rad_s.iter().any(|v| !v.is_finite()) {
            status.skipped = true;
            return status;
        }
        let acc = acc_m_s2
            .filter(|a| a.iter().all(|v| v.is_finite()) && a.norm_squared() > 0.0)
            .copied();
        let mag = mag_ut
            .filter(|_| self.use_mag)
            .filter(|m| m.iter().all(|v| v.is_finite()))
            .map(|m| {
                if self.mag_calibrated {
                    self.params.soft_iron * (m - self.params.hard_iron_ut)
                } else {
                    *m
                }
            })
            .map(|m| {
                if Self::HARD_IRON {
                    m - self.mag_bias_ut
                } else {
                    m
                }
            })
            .filter(|m| m.norm_squared() > 0.0);
        if abs(dt_s - self.filter_dt_s) > 1e-9 * self.filter_dt_s {
            self.filter_dt_s = dt_s;
        }
        let dt_f = self.filter_dt_s;
        if self.initialized && dt_s > self.params.max_dt_s {
            status.time_jump = true;
            self.initialized = false;
            self.rest.reset();
        }
        if !self.initialized {
            match acc {
                Some(acc) => {
                    self.initialize(acc, mag.as_ref());
                    status.initialized = true;
                    status.mag_used = self.heading_referenced;
                    self.rest.update(&self.params, gyr_rad_s, Some(&acc), dt_f);
                }
                None => {
                    status.skipped = true;
                    status.acc_rejected = true;
                }
            }
            return status;
        }
        self.elapsed_s += dt_s;
        let omega = gyr_rad_s - self.bias_rad_s;
        self.omega_rad_s = omega;
        self.q_nb = integrate_small(&self.q_nb, &(omega * dt_s));
        // Per sample: the detectors' and the specific force's low-pass filters.
        let gyr_lp = self
            .rest
            .update(&self.params, gyr_rad_s, acc.as_ref(), dt_f);
        status.rest = gyr_lp.is_some();
        let f_lp = acc.map(|acc| {
            let acc = match velocity {
                Some(v) => acc - omega.cross(&self.velocity_body(v)),
                None => acc,
            };
            // Free fall (|f| far below g) carries no gravity information: no update while it
            // lasts (the low-pass still sees it, which only shrinks |f̄|, not its direction).
            let p = &self.params;
            let min_norm = (1.0 - p.acc_reject_fraction) * p.gravity_m_s2;
            if acc.norm_squared() < min_norm * min_norm {
                self.free_fall = true;
            }
            self.acc_lp_n.filter_dt(&(self.q_nb * acc), dt_f)
        });
        self.kf_dt_s += dt_s;
        if self.kf_dt_s < self.params.update_period_s * (1.0 - 1e-9) {
            // Between Kalman steps: the flags of the last step.
            status.acc_rejected = self.last_step.acc_rejected || f_lp.is_none();
            status.mag_disturbed = self.last_step.mag_disturbed;
            return status;
        }
        let step = self.kf_dt_s;
        if abs(step - self.kf_dt_f) > 1e-9 * self.kf_dt_f {
            self.kf_dt_f = step;
        }
        let step_f = self.kf_dt_f;
        self.kf_dt_s = 0.0;
        self.p = propagated_covariance(&self.p, &self.q_nb, step, &self.params);
        if self.record_propagation {
            self.propagation = Some(Propagation {
                q_nb: self.q_nb,
                dt_s: step,
            });
        }
        // The updates below share the propagated state as linearization point; each one
        // corrects the residual for the correction accumulated so far (y − H δx).
        self.dx = ErrorState::<N>::zeros();
        if let Some(gyr_lp) = gyr_lp {
            self.rest_bias_update(&gyr_lp, step);
        }
        let free_fall = core::mem::take(&mut self.free_fall);
        status.acc_rejected = match f_lp {
            Some(f_lp) => !self.gravity_update(&f_lp, free_fall, step),
            None => true,
        };
        if let Some(mag) = mag {
            self.magnetic_update(&mag, omega.norm(), step, step_f, &mut status);
        }
        self.inject_accumulated();
        self.last_step = status;
        status
    }

    fn velocity_body(&self, v: VelocityAid) -> Vector3<f64> {
        match v {
            VelocityAid::ForwardSpeed(s) if s.is_finite() => Vector3::new(s, 0.0, 0.0),
            VelocityAid::Ned(v) if v.iter().all(|c| c.is_finite()) => {
                self.q_nb.inverse_transform_vector(&v)
            }
            _ => Vector3::zeros(),
        }
    }

    /// Roll and pitch from the specific force, heading from the tilt-compensated magnetometer
    /// (eq. 3.20–3.22) or kept (0 at start) without one.
    fn initialize(&mut self, acc: Vector3<f64>, mag: Option<&Vector3<f64>>) {
        let roll = atan2(-acc.y, -acc.z);
        let pitch = atan2(acc.x, hypot(acc.y, acc.z));
        let keep_yaw = self.q_nb.euler_angles().2;
        let mut q = UnitQuaternion::from_euler_angles(roll, pitch, keep_yaw);
        let tilt = self.params.init_tilt_sigma_rad * self.params.init_tilt_sigma_rad;
        let heading = self.params.init_heading_sigma_rad * self.params.init_heading_sigma_rad;
        self.heading_referenced = false;
        if let Some(m) = mag {
            let m_n = q * m;
            if hypot(m_n.x, m_n.y) > 1e-3 * m.norm() {
                let dpsi = wrap_pi(self.params.declination_rad - atan2(m_n.y, m_n.x));
                q = UnitQuaternion::from_axis_angle(&nalgebra::Vector3::z_axis(), dpsi) * q;
                self.heading_referenced = true;
                let dip = asin((q * m).z / m.norm());
                self.mag.update(&self.params, m.norm(), dip, 0.0, 0.0, 0.0);
            }
        }
        self.q_nb = q;
        // Attitude rows and columns reset; bias statistics (gyro and hard iron) kept (they
        // survive a time jump).
        for i in 0..3 {
            for j in 0..N {
                self.p[(i, j)] = 0.0;
                self.p[(j, i)] = 0.0;
            }
        }
        self.p[(0, 0)] = tilt;
        self.p[(1, 1)] = tilt;
        self.p[(2, 2)] = heading;
        self.initialized = true;
        self.acc_reject_s = 0.0;
        self.acc_lp_n.reset();
        self.kf_dt_s = 0.0;
        self.free_fall = false;
    }

    /// Applies the error-state correction δx = (δθ_ned, δb_g[, δb_m]) and resets it to zero.
    fn inject(&mut self, dx: &ErrorState<N>) {
        let dtheta = Vector3::new(dx[0], dx[1], dx[2]);
        // Per-sample corrections are tiny (≈ 1e-5 rad): exp(δθ) to second order, renormalized
        // (error O(|δθ|³)), without trigonometry; larger ones exactly.
        let rotation = if dtheta.norm_squared() < 1e-8 {
            UnitQuaternion::new_normalize(nalgebra::Quaternion::from_parts(
                1.0 - dtheta.norm_squared() / 8.0,
                dtheta * 0.5,
            ))
        } else {
            UnitQuaternion::from_scaled_axis(dtheta)
        };
        self.q_nb = rotation * self.q_nb;
        // Keep the filtered specific force expressed in the corrected navigation frame.
        self.acc_lp_n
            .map_state(&rotation.to_rotation_matrix().into_inner());
        self.bias_rad_s += Vector3::new(dx[3], dx[4], dx[5]);
        if Self::HARD_IRON {
            self.mag_bias_ut += Vector3::new(dx[6], dx[7], dx[8]);
        }
    }

    /// Injects the accumulated correction and symmetrizes P (once per sample).
    fn inject_accumulated(&mut self) {
        let dx = self.dx;
        self.dx = ErrorState::<N>::zeros();
        self.inject(&dx);
        self.symmetrize();
    }

    fn symmetrize(&mut self) {
        self.p = (self.p + self.p.transpose()) * 0.5;
    }

    /// At rest the low-passed gyro is the bias: z = b + v, H = [0 I].
    fn rest_bias_update(&mut self, gyr_lp: &Vector3<f64>, dt_s: f64) {
        let r = self.params.rest_bias_noise_rad_s_sqrt_s * self.params.rest_bias_noise_rad_s_sqrt_s
            / dt_s.max(1e-6);
        let s = self.p.fixed_view::<3, 3>(3, 3).into_owned() + Matrix3::identity() * r;
        let Some(s_inv) = s.try_inverse() else { return };
        let pht = self.p.fixed_view::<N, 3>(0, 3).into_owned();
        let k = pht * s_inv;
        let y = gyr_lp - self.bias_rad_s - Vector3::new(self.dx[3], self.dx[4], self.dx[5]);
        self.dx += k * y;
        self.p -= k * pht.transpose();
    }

    /// Gravity (tilt) update with the low-passed specific force `f_lp` (NED); returns whether
    /// the accelerometer was used (not in `free_fall`, not rejected as dynamic).
    fn gravity_update(&mut self, f_lp: &Vector3<f64>, free_fall: bool, dt_s: f64) -> bool {
        // The low-passed specific force in NED, normalized, must be (0, 0, −1): f = −g.
        let p = &self.params;
        if free_fall {
            self.acc_reject_s += dt_s;
            return false;
        }
        let f_norm = f_lp.norm();
        let dev = abs(f_norm - p.gravity_m_s2) / p.gravity_m_s2;
        if dev > p.acc_reject_fraction || f_norm <= 0.0 {
            self.acc_reject_s += dt_s;
            if self.acc_reject_s < p.acc_reject_timeout_s || f_norm <= 0.0 {
                return false;
            }
        } else {
            self.acc_reject_s = 0.0;
        }
        let u = f_lp / f_norm;
        let residual = -DOWN - u;
        let scale = 1.0 + (dev / p.acc_dynamic_fraction) * (dev / p.acc_dynamic_fraction);
        let noise = if self.offline {
            p.offline_acc_noise_rad_sqrt_s
        } else {
            p.acc_noise_rad_sqrt_s
        };
        let r = noise * noise / dt_s.max(1e-6) * scale;
        // Rows x, y of −[u×]: the residual's horizontal part as a function of δθ (the bias
        // columns of H are zero, so only the attitude columns of P enter).
        let h = nalgebra::Matrix2x3::new(0.0, u.z, -u.y, -u.z, 0.0, u.x);
        let pht = self.p.fixed_view::<N, 3>(0, 0) * h.transpose();
        let s = h * pht.fixed_view::<3, 2>(0, 0) + Matrix2::identity() * r;
        let Some(s_inv) = s.try_inverse() else {
            return false;
        };
        let k = pht * s_inv;
        let y = Vector2::new(residual.x, residual.y) - h * self.dx.fixed_view::<3, 1>(0, 0);
        self.dx += k * y;
        self.p -= k * pht.transpose();
        true
    }

    /// declination − atan2(m_E, m_N), wrapped to (−π, π]: the horizontal field is rotated by
    /// the declination (cos/sin cached) and, for the usual small innovation (|tan| < 0.1),
    /// atan is evaluated by its odd series to t¹¹ (error < 1e-13 rad) instead of libm's atan2.
    fn heading_innovation(&mut self, m_north: f64, m_east: f64) -> f64 {
        if self.declination_sin_cos.0 != self.params.declination_rad {
            let (s, c) = crate::math::sin_cos(self.params.declination_rad);
            self.declination_sin_cos = (self.params.declination_rad, s, c);
        }
        let (_, s, c) = self.declination_sin_cos;
        // Field direction relative to the declination direction: x along, y across.
        let x = c * m_north + s * m_east;
        let y = c * m_east - s * m_north;
        if x > 0.0 && abs(y) < 0.1 * x {
            let t = y / x;
            let t2 = t * t;
            let series = t
                * (1.0
                    - t2 * (1.0 / 3.0
                        - t2 * (1.0 / 5.0
                            - t2 * (1.0 / 7.0 - t2 * (1.0 / 9.0 - t2 * (1.0 / 11.0))))));
            -series
        } else {
            wrap_pi(self.params.declination_rad - atan2(m_east, m_north))
        }
    }

    /// The first heading from the magnetometer after an initialization without one: the
    /// heading is turned by `innovation` and its σ set to [`Params::init_heading_sigma_rad`],
    /// uncorrelated with the other states.
    fn adopt_heading(&mut self, innovation: f64, status: &mut Status) {
        self.q_nb = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), innovation) * self.q_nb;
        let sigma2 = self.params.init_heading_sigma_rad * self.params.init_heading_sigma_rad;
        for i in 0..N {
            self.p[(2, i)] = 0.0;
            self.p[(i, 2)] = 0.0;
        }
        self.p[(2, 2)] = sigma2;
        self.dx[2] = 0.0;
        self.heading_referenced = true;
        status.mag_used = true;
    }

    /// Heading-only magnetometer update with disturbance detection.
    /// `dt_f` is `dt_s` snapped to the detectors' design step.
    fn magnetic_update(
        &mut self,
        mag: &Vector3<f64>,
        rate: f64,
        dt_s: f64,
        dt_f: f64,
        status: &mut Status,
    ) {
        if Self::HARD_IRON {
            self.hard_iron_update(mag, rate, dt_s, dt_f, status);
            return;
        }
        let norm = mag.norm();
        let m_n = self.q_nb * mag;
        let dip = asin((m_n.z / norm).clamp(-1.0, 1.0));
        let verdict = self
            .mag
            .update(&self.params, norm, dip, rate, dt_f, self.elapsed_s);
        match verdict {
            MagVerdict::Disturbed => {
                status.mag_disturbed = true;
                return;
            }
            MagVerdict::NewReference => status.mag_new_reference = true,
            MagVerdict::Accepted => {}
        }
        let horizontal = hypot(m_n.x, m_n.y);
        if horizontal < 0.05 * norm {
            return;
        }
        let innovation = self.heading_innovation(m_n.x, m_n.y);
        if !self.heading_referenced {
            self.adopt_heading(innovation, status);
            return;
        }
        // Heading noise grows as the horizontal field shrinks relative to the total.
        let ratio = norm / horizontal;
        let noise = if self.offline {
            self.params.offline_mag_noise_rad_sqrt_s
        } else {
            self.params.mag_noise_rad_sqrt_s
        };
        let r = noise * noise / dt_s.max(1e-6) * ratio * ratio;
        let p3 = self.p.column(2).into_owned();
        let s = p3[2] + r;
        let mut k = p3 / s;
        k[0] = 0.0;
        k[1] = 0.0;
        // Joseph form for the modified gain: P − K p3ᵀ − p3 Kᵀ + (P33 + R) K Kᵀ.
        let kp = k * p3.transpose();
        self.p = self.p - kp - kp.transpose() + k * k.transpose() * s;
        self.dx += k * (innovation - self.dx[2]);
        status.mag_used = true;
    }
}
