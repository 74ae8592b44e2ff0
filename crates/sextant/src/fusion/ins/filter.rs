//! [`GnssIns`]: the loosely coupled error-state extended Kalman filter (primer sections
//! 2.8–2.10): strapdown mechanization at every IMU sample, covariance propagation in blocks,
//! sequential scalar Joseph updates, feedback of every correction into the nominal state.

mod aiding;
mod rest;
mod vehicle_sigma;
pub use vehicle_sigma::{heading_frame_sigma, AttitudeCovariance, MountingCovariance};

use super::alignment::{
    attitude, level, tilt_in_motion, yaw_for_azimuth, AlignSums, HeadingSource,
};
use super::coarse::{FixVelocity, Mounting, SensorAlignment};
use super::error::InsFilterError;
use super::gating::{
    gate_and_update, Gate, Linearized, MeasurementKind, MeasurementOutcome, PartOutcome, Verdict,
};
use super::history::{History, Snapshot};
use super::measurement::gnss::GnssMeasurement;
use super::measurement::gnss_error::GnssErrorModel;
use super::measurement::heading::HeadingMeasurement;
use super::measurement::zupt::StaticDetector;
use super::measurement::{baro, gnss, heading, magnetometer, nhc, zupt};
use super::params::{InsParams, SiParams, StateLayout, ATT, BA, BG, POS, VEL};
use super::process::{
    process_noise_diag, propagate_covariance, system_matrix, transition, IntervalSums,
};
use super::state::NominalState;
use crate::attitude::Euler321;
use crate::earth::magnetic::{DateRange, MagneticModel};
use crate::earth::Lla;
use crate::estimate::RtsNode;
use crate::ins::{ImuIncrement, InsState, Mechanization};
use crate::math::{atan2, hypot, sqrt};
use core::f64::consts::PI;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

mod tight;
pub(super) use tight::median;
pub use tight::{ClockFix, RangeCounts, RangeEpochOutcome, CLOCK_JUMP_M, MAX_SATELLITES};

/// Seconds without an accepted GNSS fix after which [`SolutionFlags::gnss_outage`] is set.
pub const GNSS_OUTAGE_S: f64 = 2.0;

/// What one IMU sample did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuStatus {
    /// Whether the filter is aligned (navigating).
    pub aligned: bool,
    /// Whether alignment completed at this sample.
    pub just_aligned: bool,
    /// The static detector's verdict when a window closed at this sample.
    pub static_window: Option<bool>,
    /// The ZUPT (main) / ZARU (second) applied at this sample, if any.
    pub zupt: Option<MeasurementOutcome>,
    /// The non-holonomic constraint applied at this sample, if any.
    pub nhc: Option<MeasurementOutcome>,
    /// Whether the covariance was propagated at this sample.
    pub covariance_propagated: bool,
}

/// Status flags of a [`Solution`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SolutionFlags {
    /// Aligned and navigating.
    pub aligned: bool,
    /// The last static-detector window was static (ZUPT/ZARU active).
    pub static_detected: bool,
    /// No GNSS fix was used in the last [`GNSS_OUTAGE_S`].
    pub gnss_outage: bool,
    /// Heading information (dual antenna, magnetometer, or GNSS velocity under horizontal
    /// acceleration) arrived within `heading_observable_window_s`.
    pub heading_observable: bool,
}

/// The filter's output at the latest IMU sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution {
    /// Time, s.
    pub t_s: f64,
    /// Nominal state (meaningful only when `flags.aligned`).
    pub state: NominalState,
    /// 1-σ of the position, north, east, down, m.
    pub sigma_pos_ned_m: Vector3<f64>,
    /// 1-σ of the velocity, m/s.
    pub sigma_v_ned_m_s: Vector3<f64>,
    /// 1-σ of the attitude error about north, east, down, rad (≈ roll, pitch, yaw σ when level
    /// and heading north; the down component is the yaw σ for any heading): of the vehicle
    /// attitude, the found or estimated mounting's uncertainty included.
    pub sigma_att_ned_rad: Vector3<f64>,
    /// The same error resolved in the heading frame ([`heading_frame_sigma`]): roll, pitch,
    /// yaw 1-σ for small roll and pitch, rad.
    pub sigma_att_heading_rad: Vector3<f64>,
    /// 1-σ of the gyro bias, rad/s.
    pub sigma_gyro_bias_rad_s: Vector3<f64>,
    /// 1-σ of the accelerometer bias, m/s².
    pub sigma_accel_bias_m_s2: Vector3<f64>,
    /// Flags.
    pub flags: SolutionFlags,
    /// How the heading was initialized (`None` before alignment).
    pub heading_source: Option<HeadingSource>,
}

impl Solution {
    /// Yaw, pitch, roll of the body (vehicle) frame (computed on request: the per-sample
    /// loop of a post-processing run need not pay for the inverse trigonometry).
    pub fn euler(&self) -> Euler321 {
        Euler321::from_quat(&self.state.q_nb)
    }
}

/// Consecutive-rejection counters, one per measurement kind.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Rejections {
    gnss_pos: u32,
    gnss_vel: u32,
    heading: u32,
    mag: u32,
    baro: u32,
}

/// The loosely coupled GNSS/INS error-state EKF with `N` error states (15 plus the optional
/// blocks enabled in [`InsParams`]; see [`StateLayout`]).
#[derive(Debug, Clone)]
pub struct GnssIns<const N: usize> {
    params: InsParams,
    si: SiParams,
    layout: StateLayout,
    tau: (f64, f64, f64),
    c_bs: Matrix3<f64>,
    mech: Mechanization,
    state: NominalState,
    heading_source: Option<HeadingSource>,
    t_s: Option<f64>,
    last_dt_s: f64,
    p: SMatrix<f64, N, N>,
    q_diag: SVector<f64, N>,
    f_last: SMatrix<f64, N, N>,
    sums: IntervalSums,
    history: History,
    detector: StaticDetector,
    last_static: bool,
    last_omega_b: Vector3<f64>,
    align: AlignSums,
    align_fix: Option<GnssMeasurement>,
    align_heading: Option<HeadingMeasurement>,
    /// Velocity from successive fixes (receivers without velocity), for the alignment.
    fix_velocity: FixVelocity,
    /// The alignment's GNSS velocity and its horizontal 1-σ per axis (from the receiver or
    /// from successive fixes).
    align_v: Option<(Vector3<f64>, f64)>,
    /// Velocity matching of the sensor frame (`auto_mounting`).
    sensor_align: SensorAlignment,
    /// 1-σ of the mounting found at alignment (zero when configured), rad.
    mounting_sigma_rad: Vector3<f64>,
    declination_rad: Option<f64>,
    rejections: Rejections,
    last_gnss_used_t: f64,
    last_heading_info_t: f64,
    last_excitation_t: f64,
    last_mag_t: f64,
    /// Time of the last non-holonomic constraint, s.
    last_nhc_t: f64,
    /// Consecutive rejections of the odometer, airspeed and DVL.
    aiding_rejections: aiding::Rejections,
    node_pending: Option<(RtsNode<N>, NominalState)>,
    node_ready: Option<(RtsNode<N>, NominalState)>,
    gnss_error: GnssErrorModel,
    /// The longest static span before the alignment (gyro bias at rest).
    rest: Option<rest::RestRate>,
}

/// Largest 1-σ yaw of a velocity match that starts the navigation (2 σ_v / Δv), rad (8.6°:
/// the mounting states then refine it through the NHC within their linear range).
const MAX_MATCH_YAW_RAD: f64 = 0.15;

/// Rows (`rows`) or columns of the body-frame blocks (biases, lever arm) of `m` multiplied by
/// the rotation `r` (`T m` or `m Tᵀ` for `T` = `r` on those blocks, identity elsewhere).
fn rotate_body_blocks<const N: usize>(
    m: &mut SMatrix<f64, N, N>,
    r: &Matrix3<f64>,
    layout: &StateLayout,
    rows: bool,
) {
    for k in [Some(BG), Some(BA), layout.lever_arm].into_iter().flatten() {
        if rows {
            let block = r * m.fixed_rows::<3>(k);
            m.fixed_rows_mut::<3>(k).copy_from(&block);
        } else {
            let block = m.fixed_columns::<3>(k) * r.transpose();
            m.fixed_columns_mut::<3>(k).copy_from(&block);
        }
    }
}

fn diag3<const N: usize>(p: &SMatrix<f64, N, N>, i: usize) -> Vector3<f64> {
    Vector3::new(
        sqrt(p[(i, i)]),
        sqrt(p[(i + 1, i + 1)]),
        sqrt(p[(i + 2, i + 2)]),
    )
}

impl<const N: usize> GnssIns<N> {
    /// A filter, unaligned until alignment completes (immediately at the first IMU sample when
    /// `params.initial_state` is given).
    ///
    /// # Errors
    /// [`InsFilterError::Param`] for an invalid parameter, [`InsFilterError::StateDimension`]
    /// when `N` does not match the enabled states.
    pub fn new(params: InsParams) -> Result<Self, InsFilterError> {
        let si = params.si_units()?;
        let layout = StateLayout::from_params(&params);
        if layout.n != N {
            return Err(InsFilterError::StateDimension {
                n: N,
                needed: layout.n,
            });
        }
        let tau = (
            params.gyro_bias_corr_time_s,
            params.accel_bias_corr_time_s,
            params.scale_factor_corr_time_s,
        );
        let [r, p, y] = params.imu_mounting_rpy_deg;
        let c_sb = Euler321::from_deg(y, p, r)
            .map_err(|_| InsFilterError::Param {
                name: "imu_mounting_rpy_deg",
                value: p,
                expected: "pitch within ±90°",
            })?
            .to_dcm();
        let placeholder = NominalState::new(
            0.0,
            Lla::new(0.0, 0.0, 0.0).map_err(|_| InsFilterError::NonFinite {
                what: "origin",
                value: 0.0,
            })?,
            Vector3::zeros(),
            nalgebra::UnitQuaternion::identity(),
            layout,
        );
        Ok(Self {
            si,
            layout,
            tau,
            c_bs: if params.auto_mounting {
                Matrix3::identity()
            } else {
                c_sb.matrix().transpose()
            },
            mech: Mechanization::new(params.compensation),
            state: placeholder,
            heading_source: None,
            t_s: None,
            last_dt_s: 0.0,
            p: SMatrix::zeros(),
            q_diag: process_noise_diag(&layout, &si, tau),
            f_last: SMatrix::zeros(),
            sums: IntervalSums::zero(),
            history: History::new(params.max_delay_s),
            detector: StaticDetector::new(
                params.static_window_s,
                params.static_accel_std_m_s2,
                si.static_gyro_max_rad_s,
            ),
            last_static: false,
            last_omega_b: Vector3::zeros(),
            align: AlignSums::new(),
            align_fix: None,
            align_heading: None,
            fix_velocity: FixVelocity::new(),
            align_v: None,
            sensor_align: SensorAlignment::new(),
            mounting_sigma_rad: Vector3::zeros(),
            declination_rad: params.magnetic_declination_deg.map(|d| d * PI / 180.0),
            rejections: Rejections::default(),
            last_gnss_used_t: f64::NEG_INFINITY,
            last_heading_info_t: f64::NEG_INFINITY,
            last_excitation_t: f64::NEG_INFINITY,
            last_mag_t: f64::NEG_INFINITY,
            last_nhc_t: f64::NEG_INFINITY,
            aiding_rejections: aiding::Rejections::default(),
            node_pending: None,
            node_ready: None,
            gnss_error: GnssErrorModel::new(
                &layout,
                params.gnss_error_corr_time_s,
                params.gnss_error_share,
            ),
            rest: None,
            params,
        })
    }

    /// The state layout.
    pub fn layout(&self) -> StateLayout {
        self.layout
    }

    /// The error-state covariance (meaningful once aligned).
    pub fn covariance(&self) -> &SMatrix<f64, N, N> {
        &self.p
    }

    /// The nominal state at the latest IMU sample: [`solution`](Self::solution)'s state,
    /// without the 1-σ and flags it also computes.
    pub fn state(&self) -> &NominalState {
        &self.state
    }

    /// Whether the filter is aligned.
    pub fn is_aligned(&self) -> bool {
        self.heading_source.is_some()
    }

    /// `x ⊕ δx` ([`NominalState::inject`]), the smoother's injection.
    pub fn inject(state: &NominalState, dx: &SVector<f64, N>) -> NominalState {
        state.inject(dx)
    }

    /// One IMU sample at `t_s` covering (t_prev, t_s], in the sensor frame (the mounting
    /// rotation is applied here). Samples must come in increasing time order.
    ///
    /// # Errors
    /// [`InsFilterError::TimeNotIncreasing`], [`InsFilterError::NonFinite`],
    /// [`InsFilterError::Mechanization`] (NaN increment, dt ≤ 0, position out of range). On
    /// error the filter is unchanged.
    pub fn imu(&mut self, t_s: f64, inc: &ImuIncrement) -> Result<ImuStatus, InsFilterError> {
        if !t_s.is_finite() {
            return Err(InsFilterError::NonFinite {
                what: "IMU time t_s",
                value: t_s,
            });
        }
        if let Some(prev) = self.t_s {
            if t_s <= prev {
                return Err(InsFilterError::TimeNotIncreasing {
                    t_s,
                    previous_s: prev,
                });
            }
        }
        inc.validate()?;
        let dt = inc.dt_s;
        let s = &self.state;
        let mut dth = self.c_bs * inc.delta_theta_b_rad - s.gyro_bias_rad_s * dt;
        let mut dv = self.c_bs * inc.delta_v_b_m_s - s.accel_bias_m_s2 * dt;
        if self.layout.gyro_scale.is_some() {
            dth.component_div_assign(&(Vector3::repeat(1.0) + s.gyro_scale));
            dv.component_div_assign(&(Vector3::repeat(1.0) + s.accel_scale));
        }
        let omega_b = dth / dt;
        let f_b = dv / dt;
        let window = self.detector.add(&omega_b, &f_b, dt);
        let mut status = ImuStatus {
            aligned: self.is_aligned(),
            just_aligned: false,
            static_window: window.map(|w| w.is_static),
            zupt: None,
            nhc: None,
            covariance_propagated: false,
        };

        if !self.is_aligned() {
            if let Some(init) = self.params.initial_state {
                self.t_s = Some(t_s);
                self.last_dt_s = dt;
                self.start(init, t_s, None, HeadingSource::Initial);
                status.aligned = true;
                status.just_aligned = true;
                return Ok(status);
            }
            if self.params.auto_mounting {
                self.sensor_align.imu(&dth, &dv);
            }
            self.turn_since_rest(&dth);
            self.align.sum_f_b += f_b;
            self.align.sum_omega_b += omega_b;
            self.align.n += 1.0;
            self.align.static_time_s += dt;
            if let Some(w) = window {
                self.last_static = w.is_static;
                self.align.last_window_f_b = Some(w.mean_f_b);
                if w.is_static {
                    self.keep_rest(t_s);
                } else {
                    let last = self.align.last_window_f_b;
                    let (fix_v, fix_next) = (self.align.fix_v, self.align.fix_next);
                    self.align = AlignSums::new();
                    self.align.last_window_f_b = last;
                    self.align.fix_v = fix_v;
                    self.align.fix_next = fix_next;
                }
            }
            self.t_s = Some(t_s);
            self.last_dt_s = dt;
            self.last_omega_b = omega_b;
            if self.try_align(t_s)? {
                status.aligned = true;
                status.just_aligned = true;
            }
            return Ok(status);
        }

        // Mechanization (unchanged filter on error).
        let mut ins = InsState {
            lla: self.state.lla,
            v_ned_m_s: self.state.v_ned_m_s,
            q_nb: self.state.q_nb,
        };
        let c_nb = self.state.q_nb.to_rotation_matrix().into_inner();
        // On error the step leaves its memory as it was, so the filter is unchanged.
        self.mech.step(
            &mut ins,
            &ImuIncrement {
                dt_s: dt,
                delta_theta_b_rad: dth,
                delta_v_b_m_s: dv,
            },
        )?;
        self.state.lla = ins.lla;
        self.state.v_ned_m_s = ins.v_ned_m_s;
        self.state.q_nb = ins.q_nb;
        self.state.t_s = t_s;
        self.t_s = Some(t_s);
        self.last_dt_s = dt;
        self.last_omega_b = omega_b;
        self.sums
            .add(&c_nb, &dth, &dv, dt, self.layout.gyro_scale.is_some());
        let f_n = c_nb * f_b;
        if hypot(f_n.x, f_n.y) > self.params.heading_observable_accel_m_s2 {
            self.last_excitation_t = t_s;
        }
        self.history.push(self.snapshot());

        if self.sums.dt_s >= self.params.covariance_interval_s * (1.0 - 1e-9) {
            self.propagate();
            status.covariance_propagated = true;
            if self.params.nhc_enabled {
                status.nhc = Some(self.apply_nhc(t_s));
            }
        } else if self.params.nhc_enabled
            && t_s - self.last_nhc_t >= 1.5 * self.params.covariance_interval_s
        {
            // Measurements faster than the covariance interval (GNSS above 10 Hz) close every
            // interval before it is full: the constraint still comes at this rate.
            status.nhc = Some(self.apply_nhc(t_s));
        }
        if let Some(w) = window {
            let speed = self.state.v_ned_m_s.norm();
            self.last_static = w.is_static && speed < self.params.static_max_speed_m_s;
            if self.last_static {
                status.zupt = Some(self.apply_zupt(t_s, &w.mean_omega_b, w.duration_s));
            }
        }
        Ok(status)
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot {
            t_s: self.state.t_s,
            lla: self.state.lla,
            v: self.state.v_ned_m_s,
            q_nb: self.state.q_nb,
            omega_ib_b: self.last_omega_b,
        }
    }

    /// Starts navigating from `state` with an honest initial covariance.
    fn start(
        &mut self,
        mut state: NominalState,
        t_s: f64,
        sigmas: Option<[Vector3<f64>; 3]>,
        source: HeadingSource,
    ) {
        state.t_s = t_s;
        state.layout = self.layout;
        let [sp, sv, sa] = sigmas.unwrap_or([
            Vector3::repeat(self.params.initial_pos_sigma_m),
            Vector3::repeat(self.params.initial_vel_sigma_m_s),
            Vector3::new(
                self.si.initial_tilt_sigma_rad,
                self.si.initial_tilt_sigma_rad,
                self.si.initial_yaw_sigma_rad,
            ),
        ]);
        let mut p = SMatrix::<f64, N, N>::zeros();
        for i in 0..3 {
            p[(POS + i, POS + i)] = sp[i] * sp[i];
            p[(VEL + i, VEL + i)] = sv[i] * sv[i];
            p[(ATT + i, ATT + i)] = sa[i] * sa[i];
            p[(BG + i, BG + i)] = self.si.gyro_bias_init_rad_s * self.si.gyro_bias_init_rad_s;
            p[(BA + i, BA + i)] = self.si.accel_bias_init_m_s2 * self.si.accel_bias_init_m_s2;
        }
        let mut set = |idx: Option<usize>, sigma: f64| {
            if let Some(k) = idx {
                for i in 0..3 {
                    p[(k + i, k + i)] = sigma * sigma;
                }
            }
        };
        set(self.layout.gyro_scale, self.si.gyro_sf_sigma);
        set(self.layout.accel_scale, self.si.accel_sf_sigma);
        set(self.layout.lever_arm, self.params.lever_arm_sigma_m);
        set(self.layout.mounting, self.si.mounting_sigma_rad);
        self.gnss_error.start(&mut p);
        if let Some(k) = self.layout.aiding {
            for (i, v) in self.si.aiding.p0.iter().enumerate() {
                p[(k + i, k + i)] = *v;
            }
        }
        if self.layout.lever_arm.is_none() || state.lever_arm_b_m == Vector3::zeros() {
            state.lever_arm_b_m = self.params.gnss_lever_arm_b_m;
        }
        self.p = p;
        self.state = state;
        self.heading_source = Some(source);
        self.mech = Mechanization::new(self.params.compensation);
        self.sums = IntervalSums::zero();
        self.history.clear();
        self.history.push(self.snapshot());
        self.last_heading_info_t = t_s;
        self.last_nhc_t = t_s;
        if self.declination_rad.is_none()
            && self.params.magnetometer != super::params::MagnetometerUse::Off
        {
            self.declination_rad = self.wmm_declination(&state.lla);
        }
        if self.params.smoothing {
            let node = RtsNode {
                t_s,
                phi_from_prev: SMatrix::identity(),
                p_prior: p,
                dx_injected: SVector::zeros(),
                p_post: p,
            };
            self.node_pending = Some((node, state));
        }
    }

    fn wmm_declination(&self, lla: &Lla) -> Option<f64> {
        MagneticModel::default()
            .field_with(
                lla.lat_rad(),
                lla.lon_rad(),
                lla.alt_m(),
                self.params.magnetic_decimal_year,
                DateRange::Extrapolate,
            )
            .ok()
            .map(|f| f.declination_rad)
    }

    /// Static leveling absorbs the accelerometer bias into the tilt: from
    /// `C_nb,est (f + b_a) = −g^n`, `ψ × g^n = −C_nb b_a`, i.e. `ψ_tilt = J b_a` with
    /// `J = [[0, 1, 0], [−1, 0, 0], [0, 0, 0]] C_nb / g`. The initial covariance carries that
    /// correlation (tilt `J P_ba Jᵀ` plus the averaging noise, cross terms `J P_ba`), so the
    /// filter later splits a leveling residual between tilt and bias consistently.
    fn correlate_leveling(&mut self, noise_rad: f64) {
        let c = self.state.q_nb.to_rotation_matrix().into_inner();
        let j = Matrix3::new(0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0) * c / 9.80665;
        let p_ba: Matrix3<f64> = self.p.fixed_view::<3, 3>(BA, BA).into_owned();
        let jpj = j * p_ba * j.transpose();
        let mut p_att = (jpj + jpj.transpose()) * 0.5;
        p_att[(0, 0)] += noise_rad * noise_rad;
        p_att[(1, 1)] += noise_rad * noise_rad;
        p_att[(2, 2)] = self.p[(ATT + 2, ATT + 2)];
        let cross = j * p_ba;
        self.p.fixed_view_mut::<3, 3>(ATT, ATT).copy_from(&p_att);
        self.p.fixed_view_mut::<3, 3>(ATT, BA).copy_from(&cross);
        self.p
            .fixed_view_mut::<3, 3>(BA, ATT)
            .copy_from(&cross.transpose());
        if let Some((node, _)) = self.node_pending.as_mut() {
            node.p_prior = self.p;
            node.p_post = self.p;
        }
    }

    /// Tries to complete the alignment at `t_s`; true if it did.
    ///
    /// # Errors
    /// [`InsFilterError::GyrocompassRefused`] when gyrocompassing is configured and cannot
    /// reach `gyrocompass_max_sigma_deg`.
    fn try_align(&mut self, t_s: f64) -> Result<bool, InsFilterError> {
        let Some(fix) = self.align_fix else {
            return Ok(false);
        };
        let Ok(lla) = Lla::new(fix.lat_rad, fix.lon_rad, fix.alt_m) else {
            return Ok(false);
        };
        let static_ready = self.align.static_time_s >= self.params.align_static_time_s
            && !self.params.auto_mounting;
        let tilt_sigma = (self.si.accel_bias_init_m_s2 / 9.8).max(0.05 * PI / 180.0);
        if static_ready {
            let (Some(f), Some(w)) = (self.align.mean_f_b(), self.align.mean_omega_b()) else {
                return Ok(false);
            };
            let (roll, pitch) = level(&f);
            let heading = if self.params.gyrocompass {
                let (lat, time) = (lla.lat_rad(), self.align.static_time_s);
                let (yaw, sy) =
                    super::gyrocompass::align(&self.params, roll, pitch, &w, lat, time)?;
                Some((yaw, sy, HeadingSource::Gyrocompass))
            } else if let Some(h) = self.align_heading {
                Some((
                    yaw_for_azimuth(roll, pitch, &h.baseline_b_m, h.heading_rad),
                    h.sigma_heading_rad,
                    HeadingSource::DualAntenna,
                ))
            } else if let (Some(m), true) = (
                self.align.mean_mag_b(),
                self.params.magnetometer != super::params::MagnetometerUse::Off,
            ) {
                let d = self.declination_rad.or_else(|| self.wmm_declination(&lla));
                self.declination_rad = d;
                d.map(|d| {
                    (
                        yaw_for_azimuth(roll, pitch, &m, d),
                        self.si.mag_sigma_rad,
                        HeadingSource::Magnetometer,
                    )
                })
            } else {
                None
            };
            if let Some((yaw, sy, src)) = heading {
                let st = NominalState::new(
                    t_s,
                    lla,
                    Vector3::zeros(),
                    attitude(yaw, pitch, roll),
                    self.layout,
                );
                let sv = 0.1;
                self.start(
                    st,
                    t_s,
                    Some([
                        fix.sigma_ned_m,
                        Vector3::repeat(sv),
                        Vector3::new(tilt_sigma, tilt_sigma, sy),
                    ]),
                    src,
                );
                let noise = self.si.vrw_m_s_per_sqrt_s / sqrt(self.align.static_time_s) / 9.8;
                self.correlate_leveling(noise.max(1e-5));
                return Ok(true);
            }
        }
        // In-motion alignment from the GNSS course.
        let Some((v, sigma_v)) = self.align_v else {
            return Ok(false);
        };
        let speed_h = hypot(v.x, v.y);
        if speed_h < self.params.align_min_speed_m_s || t_s - fix.t_s > 0.5 {
            return Ok(false);
        }
        // The course's own 1-σ from the velocity's (σ_v / speed) bounds the heading's; a speed
        // under 5 σ_v may be noise (a Rayleigh tail of e^−12.5 per epoch at rest).
        if sigma_v * 5.0 > speed_h {
            return Ok(false);
        }
        let course_sigma = self.si.align_course_sigma_rad.max(sigma_v / speed_h);
        if self.params.auto_mounting {
            let aligned = self.align_with_mounting(t_s, &fix, &lla, &v, sigma_v, course_sigma);
            if aligned {
                self.seed_gyro_bias_from_rest(t_s);
            }
            return Ok(aligned);
        }
        // Tilt from the last window's mean specific force against the GNSS acceleration
        // minus gravity; without them, the flight-path angle and no roll.
        let yaw = atan2(v.y, v.x);
        let pitch_v = atan2(-v.z, speed_h);
        let gamma = crate::earth::normal_gravity(lla.lat_rad(), lla.alt_m()).unwrap_or(9.8);
        // Velocities from successive fixes are too noisy to difference: level as if the
        // acceleration were zero, with a looser tilt.
        let derived = fix.v_ned_m_s.is_none() || !fix.velocity_valid();
        let acceleration = if derived {
            Some(Vector3::zeros())
        } else {
            self.align.gnss_acceleration(0.5)
        };
        let (roll, pitch) = self
            .align
            .last_window_f_b
            .zip(acceleration)
            .and_then(|(f_b, a_n)| {
                tilt_in_motion(yaw, &f_b, &(a_n - Vector3::new(0.0, 0.0, gamma)), pitch_v)
            })
            .unwrap_or((0.0, pitch_v));
        let dt = t_s - (fix.t_s - self.params.gnss_latency_s);
        let lla = Lla::new(
            lla.lat_rad() + super::state::ned_to_dlla(&lla, &(v * dt)).0,
            lla.lon_rad() + super::state::ned_to_dlla(&lla, &(v * dt)).1,
            lla.alt_m() - v.z * dt,
        )
        .unwrap_or(lla);
        let st = NominalState::new(t_s, lla, v, attitude(yaw, pitch, roll), self.layout);
        let ts = if derived {
            self.si.initial_tilt_sigma_rad.max(3.0 * PI / 180.0)
        } else {
            self.si.initial_tilt_sigma_rad
        };
        self.start(
            st,
            t_s,
            Some([
                fix.sigma_ned_m,
                if derived {
                    Vector3::repeat(sigma_v * 2.0)
                } else {
                    fix.sigma_v_ned_m_s * 2.0
                },
                Vector3::new(ts, ts, course_sigma),
            ]),
            HeadingSource::Course,
        );
        self.seed_gyro_bias_from_rest(t_s);
        Ok(true)
    }

    /// Feeds a fix to the alignment: its velocity (from the receiver, else from successive
    /// fixes) for the course and the velocity matching.
    fn align_observe(&mut self, m: &GnssMeasurement, t_valid: f64) {
        let Ok(lla) = Lla::new(m.lat_rad, m.lon_rad, m.alt_m) else {
            return;
        };
        self.fix_velocity.push(
            t_valid,
            &lla,
            hypot(m.sigma_ned_m.x, m.sigma_ned_m.y) / core::f64::consts::SQRT_2,
        );
        let receiver_velocity = m.v_ned_m_s.is_some() && m.velocity_valid();
        self.align_v = match (m.v_ned_m_s, m.velocity_valid()) {
            (Some(v), true) => Some((v, m.sigma_v_ned_m_s.x.max(m.sigma_v_ned_m_s.y))),
            _ => self
                .fix_velocity
                .velocity(self.params.fix_velocity_window_s),
        };
        if let Some((v, sigma_v)) = self.align_v {
            if receiver_velocity {
                self.align.push_fix_velocity(t_valid, v);
            }
            if self.params.auto_mounting {
                let gamma = crate::earth::normal_gravity(lla.lat_rad(), lla.alt_m()).unwrap_or(9.8);
                let at_rest = hypot(v.x, v.y) < (3.0 * sigma_v).max(0.05);
                self.sensor_align.fix(t_valid, &v, gamma, at_rest);
            }
        }
    }

    /// In-motion alignment without a mounting: the sensor attitude from velocity matching,
    /// the vehicle attitude from the course (body x along the horizontal velocity, pitch the
    /// flight-path angle, no roll), and the mounting between them (`c_bs = C_bn C_ns`).
    fn align_with_mounting(
        &mut self,
        t_s: f64,
        fix: &GnssMeasurement,
        lla: &Lla,
        v: &Vector3<f64>,
        sigma_v: f64,
        course_sigma: f64,
    ) -> bool {
        // The horizontal velocity change must be large against the velocity noise: the yaw of
        // the match is good to about 2 σ_v / Δv; wait until that is under MAX_MATCH_YAW_RAD.
        let dv_min = self
            .params
            .auto_mounting_min_dv_m_s
            .max(2.0 * sigma_v.max(0.01) / MAX_MATCH_YAW_RAD);
        let Some(c_ns) = self.sensor_align.c_ns(dv_min) else {
            return false;
        };
        let speed_h = hypot(v.x, v.y);
        let q_nb = attitude(atan2(v.y, v.x), atan2(-v.z, speed_h), 0.0);
        let c_nb = q_nb.to_rotation_matrix().into_inner();
        self.c_bs = c_nb.transpose() * c_ns;
        // Velocity matching: yaw good to the velocity noise over the horizontal change; the
        // tilt to the accelerometer bias (as in static leveling).
        let dv = self.sensor_align.dv_h_max();
        let tilt = self.si.initial_tilt_sigma_rad;
        // … and to the gyro bias turning the integrated gravity by ω_b T over the span T
        // (a horizontal error of about g σ_bg T² / 2).
        let span = self.sensor_align.span_s(t_s);
        let gyro_term = 9.8 * self.si.gyro_bias_init_rad_s * span * span * 0.5;
        let yaw = (hypot(2.0 * sigma_v.max(0.01), gyro_term) / dv).max(0.5 * PI / 180.0);
        // The vehicle attitude's own error: road bank for roll, the course for yaw, and for
        // pitch also the flight-path angle's noise (the receiver's vertical velocity σ over
        // the speed). Not with velocities from successive fixes: their flight-path noise is
        // tens of degrees at walking speed, beyond the linear range of the mounting states.
        let flight_path = if fix.v_ned_m_s.is_some() && fix.velocity_valid() {
            fix.sigma_v_ned_m_s.z / speed_h
        } else {
            0.0
        };
        let vehicle_sigma = Vector3::new(tilt, hypot(tilt, flight_path), course_sigma);
        let dt = t_s - (fix.t_s - self.params.gnss_latency_s);
        let (dlat, dlon, dh) = super::state::ned_to_dlla(lla, &(v * dt));
        let lla =
            Lla::new(lla.lat_rad() + dlat, lla.lon_rad() + dlon, lla.alt_m() + dh).unwrap_or(*lla);
        let st = NominalState::new(t_s, lla, *v, q_nb, self.layout);
        self.start(
            st,
            t_s,
            Some([
                fix.sigma_ned_m,
                (fix.sigma_v_ned_m_s * 2.0).sup(&Vector3::repeat(sigma_v * 2.0)),
                Vector3::new(tilt, tilt, yaw),
            ]),
            HeadingSource::VelocityMatching,
        );
        self.correlate_mounting(&c_nb, &Vector3::new(tilt, tilt, yaw), &vehicle_sigma);
        true
    }

    /// After velocity matching, the attitude error ψ of the sensor (Wahba) is also the error
    /// of the found mounting: the vehicle attitude (course, flight-path angle, no roll) is
    /// known to `vehicle_sigma_rad` per vehicle axis (road bank, the flight-path angle's
    /// noise, side slip and the course's noise), so `m = −C_bn ψ + ε` and
    /// `P_mm = C_bn P_ψψ C_nb + diag(ε²)`, `P_mψ = −C_bn P_ψψ`. The 1-σ of the found mounting
    /// is that of `P_mm`; the mounting states, when estimated, start from it.
    fn correlate_mounting(
        &mut self,
        c_nb: &Matrix3<f64>,
        sigma_psi: &Vector3<f64>,
        vehicle_sigma_rad: &Vector3<f64>,
    ) {
        let p_psi = Matrix3::from_diagonal(&sigma_psi.component_mul(sigma_psi));
        let c_bn = c_nb.transpose();
        let e = vehicle_sigma_rad;
        let p_mm = c_bn * p_psi * *c_nb + Matrix3::from_diagonal(&e.component_mul(e));
        self.mounting_sigma_rad = p_mm.diagonal().map(sqrt);
        let Some(k) = self.layout.mounting else {
            return;
        };
        let p_mpsi = -c_bn * p_psi;
        self.p.fixed_view_mut::<3, 3>(k, k).copy_from(&p_mm);
        self.p.fixed_view_mut::<3, 3>(k, ATT).copy_from(&p_mpsi);
        self.p
            .fixed_view_mut::<3, 3>(ATT, k)
            .copy_from(&p_mpsi.transpose());
        if let Some((node, _)) = self.node_pending.as_mut() {
            node.p_prior = self.p;
            node.p_post = self.p;
        }
    }

    /// The IMU-to-vehicle mounting in use: the configured or found rotation with the
    /// estimated residual (`C_vs = (I − [m×]) C_bs`), its 1-σ (the mounting states' when
    /// estimated, else the alignment's), and the nearest axis arrangement.
    pub fn mounting(&self) -> Mounting {
        let m = self.state.mounting_rad;
        let c_vs = (Matrix3::identity() - super::process::skew(&m)) * self.c_bs;
        let sigma = match self.layout.mounting {
            Some(k) if self.is_aligned() => diag3(&self.p, k),
            _ => self.mounting_sigma_rad,
        };
        Mounting::from_c_bs(
            &c_vs,
            &sigma,
            self.params.auto_mounting || self.layout.mounting.is_some(),
        )
    }

    /// Moves the estimated mounting residual into the mounting rotation, so that the body frame
    /// the filter navigates is the vehicle frame and its attitude is the vehicle's: with
    /// `C_b'b = I − [m×]` (the new body frame b' is the estimated vehicle frame),
    /// `c_b's = C_b'b c_bs`, `C_nb' = C_nb C_b'bᵀ`, body-frame states (biases, lever arm)
    /// resolved in b', and m = 0. The attitude error ψ (navigation frame) and the mounting
    /// error are unchanged; the covariance of the body-frame blocks turns with them
    /// (`P ← T P Tᵀ`). Returns `C_b'b` when it turned anything.
    fn rebase_mounting(&mut self) -> Option<Matrix3<f64>> {
        let (state, r) = self.state.mounting_rebased()?;
        self.c_bs = r * self.c_bs;
        self.state = state;
        rotate_body_blocks(&mut self.p, &r, &self.layout, true);
        rotate_body_blocks(&mut self.p, &r, &self.layout, false);
        Some(r)
    }

    /// Propagates the covariance over the accumulated interval.
    fn propagate(&mut self) {
        let t = self.sums.dt_s;
        if t <= 0.0 {
            return;
        }
        let mut f: SMatrix<f64, N, N> = system_matrix(
            &self.layout,
            self.tau,
            &self.state.lla,
            &self.state.v_ned_m_s,
            &self.sums,
        );
        self.gnss_error.dynamics(&mut f);
        let mut phi = transition(&f, t);
        propagate_covariance(&mut self.p, &phi, &self.q_diag, t);
        self.gnss_error.decay(&phi);
        if let Some(r) = self.rebase_mounting() {
            rotate_body_blocks(&mut phi, &r, &self.layout, true);
        }
        self.f_last = f;
        self.propagate_clock(&mut phi, t);
        self.sums = IntervalSums::zero();
        if self.params.smoothing {
            self.node_ready = self.node_pending.take();
            let node = RtsNode {
                t_s: self.state.t_s,
                phi_from_prev: phi,
                p_prior: self.p,
                dx_injected: SVector::zeros(),
                p_post: self.p,
            };
            self.node_pending = Some((node, self.state));
        }
    }

    /// Common checks of a measurement at `t_valid`; the nominal state there.
    fn prepare(&mut self, t_valid: f64) -> Result<(Snapshot, f64), Verdict> {
        if !t_valid.is_finite() {
            return Err(Verdict::RejectedInvalid);
        }
        if !self.is_aligned() {
            return Err(Verdict::NotAligned);
        }
        let now = self.state.t_s;
        let delay = now - t_valid;
        if delay > self.params.max_delay_s {
            return Err(Verdict::RejectedTooOld);
        }
        if delay < -0.5 * self.last_dt_s - 1e-9 {
            return Err(Verdict::RejectedAhead);
        }
        self.propagate();
        if delay <= 1e-9 {
            return Ok((self.snapshot(), 0.0));
        }
        self.history
            .at(t_valid)
            .map(|s| (s, delay))
            .ok_or(Verdict::RejectedTooOld)
    }

    /// Gates and applies `m` (rows taken at a time `delay` s in the past: `H ← H (I − F Δt)`),
    /// injecting the correction.
    fn update<const M: usize>(
        &mut self,
        mut m: Linearized<N, M>,
        delay: f64,
        force: bool,
    ) -> PartOutcome {
        if delay > 0.0 {
            for h in m.h.iter_mut() {
                let hf = self.f_last.tr_mul(h);
                *h -= hf * delay;
            }
        }
        let gate = Gate {
            reject_nis: self.si.gate_nis[M.min(3) - 1],
            downweight_nis: self.si.downweight_nis[M.min(3) - 1],
            force,
        };
        let mut dx = SVector::<f64, N>::zeros();
        let out = gate_and_update(&mut self.p, &mut dx, &m, gate);
        if out.verdict.used() {
            self.feed_back(&dx);
        }
        out
    }

    /// Injects `dx` into the nominal state and the history (error-state reset).
    fn feed_back(&mut self, dx: &SVector<f64, N>) {
        self.state = self.state.inject(dx);
        self.gnss_error.inject(dx);
        let v3 = |i: usize| Vector3::new(dx[i], dx[i + 1], dx[i + 2]);
        self.history.correct(&v3(POS), &v3(VEL), &v3(ATT));
        if let Some((node, st)) = self.node_pending.as_mut() {
            node.dx_injected += dx;
            node.p_post = self.p;
            *st = self.state;
        }
    }

    fn count(counter: &mut u32, out: &PartOutcome) {
        if out.verdict == Verdict::RejectedGate {
            *counter += 1;
        } else if out.verdict.used() {
            *counter = 0;
        }
    }

    /// A GNSS fix: position (main part) and velocity (second part) at the antenna, each gated
    /// and applied at the fix's time of validity. Before alignment the fix feeds the alignment.
    pub fn gnss(&mut self, m: &GnssMeasurement) -> MeasurementOutcome {
        let t_valid = m.t_s - self.params.gnss_latency_s;
        let vel_dof = m.v_ned_m_s.map(|_| 3u8);
        if !m.position_valid() {
            return MeasurementOutcome::all(
                MeasurementKind::Gnss,
                t_valid,
                Verdict::RejectedInvalid,
                3,
                vel_dof,
            );
        }
        if !self.is_aligned() {
            self.align_fix = Some(*m);
            self.align_observe(m, t_valid);
            if let Some(t) = self.t_s {
                // A gyrocompass refusal comes back from the next IMU sample.
                let _ = self.try_align(t);
            }
            return MeasurementOutcome::all(
                MeasurementKind::Gnss,
                t_valid,
                Verdict::NotAligned,
                3,
                vel_dof,
            );
        }
        let (snap, delay) = match self.prepare(t_valid) {
            Ok(x) => x,
            Err(v) => {
                return MeasurementOutcome::all(MeasurementKind::Gnss, t_valid, v, 3, vel_dof)
            }
        };
        let lever = self.state.lever_arm_b_m;
        let force = self.rejections.gnss_pos >= self.params.max_consecutive_rejections;
        let lin = gnss::position(&self.layout, &snap, &lever, m);
        let lin = self.gnss_error.position(lin, m, &mut self.q_diag);
        let pos = self.update(lin, delay, force);
        Self::count(&mut self.rejections.gnss_pos, &pos);
        let vel = m.v_ned_m_s.map(|v| {
            if !m.velocity_valid() {
                return PartOutcome::skipped(Verdict::RejectedInvalid, 3);
            }
            let snap = self.history.at(t_valid).unwrap_or(snap);
            let lever = self.state.lever_arm_b_m;
            let force = self.rejections.gnss_vel >= self.params.max_consecutive_rejections;
            let out = self.update(
                gnss::velocity(&self.layout, &snap, &lever, &v, &m.sigma_v_ned_m_s),
                delay,
                force,
            );
            Self::count(&mut self.rejections.gnss_vel, &out);
            out
        });
        if pos.verdict.used() || vel.is_some_and(|v| v.verdict.used()) {
            self.last_gnss_used_t = t_valid;
        }
        if vel.is_some_and(|v| v.verdict.used()) && self.state.t_s - self.last_excitation_t < 1.0 {
            self.last_heading_info_t = self.state.t_s;
        }
        MeasurementOutcome {
            kind: MeasurementKind::Gnss,
            t_valid_s: t_valid,
            main: pos,
            second: vel,
        }
    }

    /// A dual-antenna heading (main) and pitch (second). Before alignment it feeds the
    /// alignment.
    pub fn heading(&mut self, m: &HeadingMeasurement) -> MeasurementOutcome {
        let pitch_dof = m.pitch_rad.map(|_| 1u8);
        if !m.valid() {
            return MeasurementOutcome::all(
                MeasurementKind::Heading,
                m.t_s,
                Verdict::RejectedInvalid,
                1,
                pitch_dof,
            );
        }
        if !self.is_aligned() {
            self.align_heading = Some(*m);
            return MeasurementOutcome::all(
                MeasurementKind::Heading,
                m.t_s,
                Verdict::NotAligned,
                1,
                pitch_dof,
            );
        }
        let (snap, delay) = match self.prepare(m.t_s) {
            Ok(x) => x,
            Err(v) => {
                return MeasurementOutcome::all(MeasurementKind::Heading, m.t_s, v, 1, pitch_dof)
            }
        };
        let force = self.rejections.heading >= self.params.max_consecutive_rejections;
        let main = self.update(
            heading::heading(&snap, &m.baseline_b_m, m.heading_rad, m.sigma_heading_rad),
            delay,
            force,
        );
        Self::count(&mut self.rejections.heading, &main);
        let second = m.pitch_rad.map(|p| {
            let snap = self.history.at(m.t_s).unwrap_or(snap);
            self.update(
                heading::pitch(&snap, &m.baseline_b_m, p, m.sigma_pitch_rad),
                delay,
                force,
            )
        });
        if main.verdict.used() {
            self.last_heading_info_t = self.state.t_s;
        }
        MeasurementOutcome {
            kind: MeasurementKind::Heading,
            t_valid_s: m.t_s,
            main,
            second,
        }
    }

    /// A magnetometer sample (sensor frame, µT). Used per [`InsParams::magnetometer`], at
    /// most every `mag_min_interval_s`; before alignment it is averaged for the initial
    /// heading.
    pub fn magnetometer(&mut self, t_s: f64, mag_b_ut: &Vector3<f64>) -> MeasurementOutcome {
        use super::params::MagnetometerUse;
        let out =
            |v: Verdict| MeasurementOutcome::all(MeasurementKind::Magnetometer, t_s, v, 1, None);
        if !t_s.is_finite() || !mag_b_ut.iter().all(|c| c.is_finite()) || mag_b_ut.norm() == 0.0 {
            return out(Verdict::RejectedInvalid);
        }
        if self.params.magnetometer == MagnetometerUse::Off {
            return out(Verdict::Unused);
        }
        let m_b = self.c_bs * mag_b_ut;
        if !self.is_aligned() {
            self.align.sum_mag_b += m_b;
            self.align.n_mag += 1.0;
            return out(Verdict::NotAligned);
        }
        let wanted = match self.params.magnetometer {
            MagnetometerUse::Always => true,
            MagnetometerUse::AlignmentAndStatic => self.last_static,
            MagnetometerUse::Off => false,
        };
        if !wanted || t_s - self.last_mag_t < self.params.mag_min_interval_s {
            return out(Verdict::Unused);
        }
        let Some(d) = self
            .declination_rad
            .or_else(|| self.wmm_declination(&self.state.lla))
        else {
            return out(Verdict::Unused);
        };
        self.declination_rad = Some(d);
        let (snap, delay) = match self.prepare(t_s) {
            Ok(x) => x,
            Err(v) => return out(v),
        };
        self.last_mag_t = t_s;
        let force = self.rejections.mag >= self.params.max_consecutive_rejections;
        let main = self.update(
            magnetometer::mag_heading(&snap, &m_b, d, self.si.mag_sigma_rad),
            delay,
            force,
        );
        Self::count(&mut self.rejections.mag, &main);
        if main.verdict.used() {
            self.last_heading_info_t = self.state.t_s;
        }
        MeasurementOutcome {
            kind: MeasurementKind::Magnetometer,
            t_valid_s: t_s,
            main,
            second: None,
        }
    }

    /// A barometric altitude (converted to ellipsoidal height by the caller), m, with 1-σ;
    /// less the estimated bias when the aiding block is present.
    pub fn baro(&mut self, t_s: f64, alt_m: f64, sigma_m: f64) -> MeasurementOutcome {
        let out = |v: Verdict| MeasurementOutcome::all(MeasurementKind::Baro, t_s, v, 1, None);
        if !(alt_m.is_finite() && sigma_m.is_finite() && sigma_m > 0.0) {
            return out(Verdict::RejectedInvalid);
        }
        let (snap, delay) = match self.prepare(t_s) {
            Ok(x) => x,
            Err(v) => return out(v),
        };
        let force = self.rejections.baro >= self.params.max_consecutive_rejections;
        let m = baro::baro(&self.layout, &snap, &self.state.aiding, alt_m, sigma_m);
        let main = self.update(m, delay, force);
        Self::count(&mut self.rejections.baro, &main);
        MeasurementOutcome {
            kind: MeasurementKind::Baro,
            t_valid_s: t_s,
            main,
            second: None,
        }
    }

    /// ZUPT and ZARU at the end of a static window of `duration_s`; the ZARU noise adds the
    /// angle random walk of the window mean, `ARW² / T`, to `zaru_sigma_deg_per_hr`.
    fn apply_zupt(
        &mut self,
        t_s: f64,
        mean_omega_b: &Vector3<f64>,
        duration_s: f64,
    ) -> MeasurementOutcome {
        let (snap, delay) = match self.prepare(t_s) {
            Ok(x) => x,
            Err(v) => return MeasurementOutcome::all(MeasurementKind::Zupt, t_s, v, 3, Some(3)),
        };
        let main = self.update(zupt::zupt(&snap, self.params.zupt_sigma_m_s), delay, false);
        let second = self.update(
            zupt::zaru(
                &self.layout,
                &snap,
                mean_omega_b,
                sqrt(
                    self.si.zaru_sigma_rad_s * self.si.zaru_sigma_rad_s
                        + self.si.arw_rad_per_sqrt_s * self.si.arw_rad_per_sqrt_s / duration_s,
                ),
            ),
            delay,
            false,
        );
        MeasurementOutcome {
            kind: MeasurementKind::Zupt,
            t_valid_s: t_s,
            main,
            second: Some(second),
        }
    }

    fn apply_nhc(&mut self, t_s: f64) -> MeasurementOutcome {
        self.last_nhc_t = t_s;
        let (snap, delay) = match self.prepare(t_s) {
            Ok(x) => x,
            Err(v) => return MeasurementOutcome::all(MeasurementKind::Nhc, t_s, v, 2, None),
        };
        let main = self.update(
            nhc::nhc(
                &self.layout,
                &snap,
                &self.state.mounting_rad,
                self.params.nhc_sigma_m_s,
            ),
            delay,
            false,
        );
        MeasurementOutcome {
            kind: MeasurementKind::Nhc,
            t_valid_s: t_s,
            main,
            second: None,
        }
    }

    /// The solution at the latest IMU sample.
    pub fn solution(&self) -> Solution {
        let t = self.t_s.unwrap_or(f64::NAN);
        let aligned = self.is_aligned();
        let (att_ned, att_heading) = self.vehicle_attitude_sigmas();
        Solution {
            t_s: t,
            state: self.state,
            sigma_pos_ned_m: diag3(&self.p, POS),
            sigma_v_ned_m_s: diag3(&self.p, VEL),
            sigma_att_ned_rad: att_ned,
            sigma_att_heading_rad: att_heading,
            sigma_gyro_bias_rad_s: diag3(&self.p, BG),
            sigma_accel_bias_m_s2: diag3(&self.p, BA),
            flags: SolutionFlags {
                aligned,
                static_detected: self.last_static,
                gnss_outage: aligned && t - self.last_gnss_used_t > GNSS_OUTAGE_S,
                heading_observable: aligned
                    && t - self.last_heading_info_t < self.params.heading_observable_window_s,
            },
            heading_source: self.heading_source,
        }
    }

    /// The smoother node completed since the last call (when `params.smoothing`): call after
    /// every [`imu`](Self::imu) and measurement call. Node k is finished when the covariance
    /// is next propagated.
    pub fn take_node(&mut self) -> Option<RtsNode<N>> {
        self.take_node_with_state().map(|(n, _)| n)
    }

    /// As [`take_node`](Self::take_node), with the nominal state x⁺ after the node's updates.
    pub fn take_node_with_state(&mut self) -> Option<(RtsNode<N>, NominalState)> {
        self.node_ready.take()
    }

    /// The node still being built (the last one), at the end of the data.
    pub fn finish_node(&mut self) -> Option<(RtsNode<N>, NominalState)> {
        self.node_pending.take()
    }
}
