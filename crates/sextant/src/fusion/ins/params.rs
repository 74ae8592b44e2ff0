//! Filter parameters in datasheet units (units in every field name), their SI conversions and
//! the resulting error-state layout.

use super::aiding::{AidingParams, AidingSi, AIDING_STATES};
use super::error::InsFilterError;
use super::state::NominalState;
use crate::ins::Compensation;
use crate::sensors::units::G0_M_S2;
use core::f64::consts::PI;
use nalgebra::Vector3;

const DEG: f64 = PI / 180.0;

/// How the magnetometer is used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MagnetometerUse {
    /// Never.
    Off,
    /// For the initial heading and, after alignment, only while the vehicle is static (where
    /// GNSS velocity cannot observe heading, primer section 1.7.3). The default.
    AlignmentAndStatic,
    /// At every sample (clean magnetic environments only).
    Always,
}

/// Every tunable of [`super::GnssIns`]. `Default` gives documented values for a mid-grade MEMS
/// IMU and a single-frequency receiver; override what your datasheet says.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InsParams {
    // --- IMU noise (primer section 3.1) ---
    /// Gyro angle random walk, °/√h (default 0.3).
    pub gyro_arw_deg_per_sqrt_hr: f64,
    /// Accelerometer velocity random walk, m/s/√h (default 0.05).
    pub accel_vrw_m_s_per_sqrt_hr: f64,
    /// Gyro bias instability (1-σ of the first-order Gauss–Markov bias), °/h (default 5).
    pub gyro_bias_instability_deg_per_hr: f64,
    /// Gyro bias correlation time, s (default 300).
    pub gyro_bias_corr_time_s: f64,
    /// Accelerometer bias instability (1-σ of the Gauss–Markov bias), mg (default 0.05).
    pub accel_bias_instability_mg: f64,
    /// Accelerometer bias correlation time, s (default 300).
    pub accel_bias_corr_time_s: f64,
    /// Initial 1-σ of the gyro bias (turn-on bias), °/h (default 10).
    pub gyro_bias_init_deg_per_hr: f64,
    /// Initial 1-σ of the accelerometer bias, mg (default 1).
    pub accel_bias_init_mg: f64,
    // --- optional states ---
    /// Estimate gyro and accelerometer scale factors (6 more states, N = 21 …).
    pub estimate_scale_factors: bool,
    /// Initial 1-σ of the gyro scale factor, ppm (default 1000).
    pub gyro_scale_factor_ppm: f64,
    /// Initial 1-σ of the accelerometer scale factor, ppm (default 1000).
    pub accel_scale_factor_ppm: f64,
    /// Correlation time of the scale factors (Gauss–Markov with the initial σ), s (default 3600).
    pub scale_factor_corr_time_s: f64,
    /// Estimate the GNSS antenna lever arm (3 more states).
    pub estimate_lever_arm: bool,
    /// GNSS antenna lever arm from the IMU to the antenna phase centre, body (vehicle) frame
    /// x forward, y right, z down, m (default 0).
    pub gnss_lever_arm_b_m: Vector3<f64>,
    /// Initial 1-σ of the lever arm per axis when estimated, m (default 0.3).
    pub lever_arm_sigma_m: f64,
    /// Estimate the residual IMU-to-vehicle mounting angles (3 more states; observable through
    /// the non-holonomic constraint).
    pub estimate_mounting: bool,
    /// Initial 1-σ of the residual mounting angles, ° (default 2).
    pub mounting_sigma_deg: f64,
    /// IMU axes rotated (roll, pitch, yaw) from the body frame, ° (3-2-1 Euler angles of the
    /// sensor frame relative to the vehicle frame; default 0, 0, 0). The filter's body frame is
    /// the vehicle frame.
    pub imu_mounting_rpy_deg: [f64; 3],
    /// Find the mounting instead of taking `imu_mounting_rpy_deg` (default false): the
    /// in-motion alignment matches the sensor's specific force with the GNSS velocity changes
    /// (any orientation), and the vehicle frame is body x along the GNSS course, z down.
    pub auto_mounting: bool,
    /// Horizontal GNSS velocity change that the automatic mounting waits for, m/s (default 1).
    pub auto_mounting_min_dv_m_s: f64,
    /// Window of the velocity from successive position fixes when the receiver gives none, s
    /// (default 2; at least three fixes).
    pub fix_velocity_window_s: f64,
    /// Correlation time of the GNSS position error, s (default 0: white errors). Above 0, three
    /// first-order Gauss–Markov states carry the correlated part (`measurement::gnss_error`).
    pub gnss_error_corr_time_s: f64,
    /// Share of each fix's reported position variance that is time-correlated, in [0, 0.99]
    /// (default 0.8; used when `gnss_error_corr_time_s` > 0).
    pub gnss_error_share: f64,
    // --- timing ---
    /// Longest covariance propagation interval, s (default 0.1). Measurements also close an
    /// interval.
    pub covariance_interval_s: f64,
    /// Oldest measurement time of validity accepted behind the latest IMU sample, s
    /// (default 0.5).
    pub max_delay_s: f64,
    /// Receiver latency subtracted from every GNSS time tag to get its time of validity, s
    /// (default 0).
    pub gnss_latency_s: f64,
    // --- robustness ---
    /// Probability of the χ² gate: innovations with a larger NIS are rejected (default 0.9995).
    pub gate_probability: f64,
    /// NIS quantile above which a measurement is down-weighted (R inflated so its NIS equals
    /// the quantile, a Huber-like influence, default 0.99).
    pub downweight_probability: f64,
    /// After this many consecutive rejections of one measurement kind the next one is taken,
    /// down-weighted, to recover from an over-confident covariance (default 20).
    pub max_consecutive_rejections: u32,
    // --- alignment ---
    /// Static samples averaged for coarse leveling before alignment, s (default 1).
    pub align_static_time_s: f64,
    /// GNSS speed above which the course is taken as heading for in-motion alignment, m/s
    /// (default 3).
    pub align_min_speed_m_s: f64,
    /// Optional initial state: aligned at the first IMU sample, no self-alignment.
    pub initial_state: Option<NominalState>,
    /// 1-σ of the initial heading from in-motion alignment (course ≠ heading by side slip), °
    /// (default 5).
    pub align_course_sigma_deg: f64,
    // --- magnetometer ---
    /// Magnetometer use (default [`MagnetometerUse::AlignmentAndStatic`]).
    pub magnetometer: MagnetometerUse,
    /// 1-σ of a magnetometer heading, ° (default 3).
    pub mag_heading_sigma_deg: f64,
    /// Date for the WMM declination, decimal year (default 2026.0).
    pub magnetic_decimal_year: f64,
    /// Declination to use instead of WMM, ° east (default none).
    pub magnetic_declination_deg: Option<f64>,
    // --- static detector, ZUPT, ZARU ---
    /// Static detector window, s (default 0.5).
    pub static_window_s: f64,
    /// Static if the specific-force magnitude's standard deviation in the window is below, m/s²
    /// (default 0.05).
    pub static_accel_std_m_s2: f64,
    /// … and the angular rate's standard deviation and mean magnitude are below, °/s (default 0.5).
    pub static_gyro_max_deg_s: f64,
    /// … and (once aligned) the estimated speed is below, m/s (default 0.5).
    pub static_max_speed_m_s: f64,
    /// Zero-velocity update 1-σ per axis, m/s (default 0.02).
    pub zupt_sigma_m_s: f64,
    /// Zero-angular-rate update 1-σ per axis, °/h (default 5).
    pub zaru_sigma_deg_per_hr: f64,
    // --- non-holonomic constraint ---
    /// Apply the non-holonomic constraint (lateral and vertical vehicle velocity ≈ 0).
    pub nhc_enabled: bool,
    /// NHC 1-σ, m/s (default 0.1).
    pub nhc_sigma_m_s: f64,
    // --- heading observability indicator ---
    /// Horizontal specific force (beyond gravity) that makes heading observable through GNSS
    /// velocity, m/s² (default 0.3).
    pub heading_observable_accel_m_s2: f64,
    /// Heading counts as observed for this long after the last heading information, s
    /// (default 60).
    pub heading_observable_window_s: f64,
    /// Produce smoother nodes ([`super::GnssIns::take_node`]).
    pub smoothing: bool,
    /// What the IMU increments already contain (default [`Compensation::TwoSample`]: raw
    /// integrals or rates, coning and sculling applied by the mechanization).
    pub compensation: Compensation,
    /// Shortest interval between magnetometer updates, s (default 0.5).
    pub mag_min_interval_s: f64,
    /// 1-σ of the position in [`InsParams::initial_state`], m (default 5).
    pub initial_pos_sigma_m: f64,
    /// 1-σ of the velocity in the initial state, m/s (default 0.1).
    pub initial_vel_sigma_m_s: f64,
    /// 1-σ of roll and pitch in the initial state and after in-motion alignment, ° (default 2).
    pub initial_tilt_sigma_deg: f64,
    /// 1-σ of the yaw in the initial state, ° (default 2).
    pub initial_yaw_sigma_deg: f64,
    /// Estimate the receiver clock (3 more states: bias, drift, one inter-system bias) for
    /// pseudorange and Doppler updates, [`super::GnssIns::satellite_ranges`].
    pub estimate_receiver_clock: bool,
    /// Receiver clock white-frequency Allan coefficient h₀, s (default 2e-19, a TCXO).
    pub clock_h0_s: f64,
    /// Receiver clock random-walk-frequency Allan coefficient h₋₂, 1/s (default 2e-20).
    pub clock_h_minus2_per_s: f64,
    /// Odometer, airspeed, DVL and barometer noise, mountings and states.
    pub aiding: AidingParams,
    /// Static alignment of the yaw from the Earth rate (gyrocompassing) before any other
    /// heading source (default false).
    pub gyrocompass: bool,
    /// Largest predicted gyrocompass heading 1-σ accepted, ° (default 10); beyond it the
    /// alignment is refused.
    pub gyrocompass_max_sigma_deg: f64,
}

impl Default for InsParams {
    fn default() -> Self {
        Self {
            gyro_arw_deg_per_sqrt_hr: 0.3,
            accel_vrw_m_s_per_sqrt_hr: 0.05,
            gyro_bias_instability_deg_per_hr: 5.0,
            gyro_bias_corr_time_s: 300.0,
            accel_bias_instability_mg: 0.05,
            accel_bias_corr_time_s: 300.0,
            gyro_bias_init_deg_per_hr: 10.0,
            accel_bias_init_mg: 1.0,
            estimate_scale_factors: false,
            gyro_scale_factor_ppm: 1000.0,
            accel_scale_factor_ppm: 1000.0,
            scale_factor_corr_time_s: 3600.0,
            estimate_lever_arm: false,
            gnss_lever_arm_b_m: Vector3::zeros(),
            lever_arm_sigma_m: 0.3,
            estimate_mounting: false,
            mounting_sigma_deg: 2.0,
            imu_mounting_rpy_deg: [0.0; 3],
            auto_mounting: false,
            auto_mounting_min_dv_m_s: 1.0,
            fix_velocity_window_s: 2.0,
            gnss_error_corr_time_s: 0.0,
            gnss_error_share: 0.8,
            covariance_interval_s: 0.1,
            max_delay_s: 0.5,
            gnss_latency_s: 0.0,
            gate_probability: 0.9995,
            downweight_probability: 0.99,
            max_consecutive_rejections: 20,
            align_static_time_s: 1.0,
            align_min_speed_m_s: 3.0,
            initial_state: None,
            align_course_sigma_deg: 5.0,
            magnetometer: MagnetometerUse::AlignmentAndStatic,
            mag_heading_sigma_deg: 3.0,
            magnetic_decimal_year: 2026.0,
            magnetic_declination_deg: None,
            static_window_s: 0.5,
            static_accel_std_m_s2: 0.05,
            static_gyro_max_deg_s: 0.5,
            static_max_speed_m_s: 0.5,
            zupt_sigma_m_s: 0.02,
            zaru_sigma_deg_per_hr: 5.0,
            nhc_enabled: false,
            nhc_sigma_m_s: 0.1,
            heading_observable_accel_m_s2: 0.3,
            heading_observable_window_s: 60.0,
            smoothing: false,
            compensation: Compensation::TwoSample,
            mag_min_interval_s: 0.5,
            initial_pos_sigma_m: 5.0,
            initial_vel_sigma_m_s: 0.1,
            initial_tilt_sigma_deg: 2.0,
            initial_yaw_sigma_deg: 2.0,
            estimate_receiver_clock: false,
            clock_h0_s: 2e-19,
            clock_h_minus2_per_s: 2e-20,
            aiding: AidingParams::default(),
            gyrocompass: false,
            gyrocompass_max_sigma_deg: 10.0,
        }
    }
}

/// Where each block of the error state sits: position 0–2, velocity 3–5, attitude 6–8, gyro
/// bias 9–11, accelerometer bias 12–14, then the enabled optional blocks in the order gyro
/// scale factor, accelerometer scale factor, lever arm, mounting, GNSS position error,
/// receiver clock, aiding.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateLayout {
    /// Total dimension.
    pub n: usize,
    /// First index of the gyro scale-factor block.
    pub gyro_scale: Option<usize>,
    /// First index of the accelerometer scale-factor block.
    pub accel_scale: Option<usize>,
    /// First index of the lever-arm block.
    pub lever_arm: Option<usize>,
    /// First index of the mounting-angle block.
    pub mounting: Option<usize>,
    /// First index of the correlated GNSS position error block (NED, m).
    pub gnss_error: Option<usize>,
    /// First index of the receiver-clock block (bias, drift, inter-system bias).
    pub clock: Option<usize>,
    /// First index of the aiding block ([`super::aiding`], 6 states).
    pub aiding: Option<usize>,
}

/// Index of the position error δr (NED, m: true − estimate).
pub const POS: usize = 0;
/// Index of the velocity error δv (NED, m/s).
pub const VEL: usize = 3;
/// Index of the attitude error ψ (NED rotation, rad: C_nb,true = (I + [ψ×]) C_nb,est).
pub const ATT: usize = 6;
/// Index of the gyro bias error, rad/s.
pub const BG: usize = 9;
/// Index of the accelerometer bias error, m/s².
pub const BA: usize = 12;

impl StateLayout {
    /// The layout for the optional states enabled in `p`.
    pub fn from_params(p: &InsParams) -> Self {
        let mut n = 15;
        let mut take = |on: bool| {
            on.then(|| {
                n += 3;
                n - 3
            })
        };
        let gyro_scale = take(p.estimate_scale_factors);
        let accel_scale = take(p.estimate_scale_factors);
        let lever_arm = take(p.estimate_lever_arm);
        let mounting = take(p.estimate_mounting);
        let gnss_error = take(p.gnss_error_corr_time_s > 0.0);
        let clock = take(p.estimate_receiver_clock);
        let aiding = p.aiding.estimate_states.then_some(n);
        n += aiding.map_or(0, |_| AIDING_STATES);
        Self {
            n,
            gyro_scale,
            accel_scale,
            lever_arm,
            mounting,
            gnss_error,
            clock,
            aiding,
        }
    }
}

/// The parameters in SI units, as the filter uses them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SiParams {
    pub arw_rad_per_sqrt_s: f64,
    pub vrw_m_s_per_sqrt_s: f64,
    pub gyro_bias_sigma_rad_s: f64,
    pub accel_bias_sigma_m_s2: f64,
    pub gyro_bias_init_rad_s: f64,
    pub accel_bias_init_m_s2: f64,
    pub gyro_sf_sigma: f64,
    pub accel_sf_sigma: f64,
    pub mounting_sigma_rad: f64,
    pub align_course_sigma_rad: f64,
    pub mag_sigma_rad: f64,
    pub static_gyro_max_rad_s: f64,
    pub zaru_sigma_rad_s: f64,
    pub initial_tilt_sigma_rad: f64,
    pub initial_yaw_sigma_rad: f64,
    pub gate_nis: [f64; 3],
    pub downweight_nis: [f64; 3],
    pub aiding: AidingSi,
}

pub(super) fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<(), InsFilterError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(InsFilterError::Param {
            name,
            value,
            expected,
        })
    }
}

impl InsParams {
    /// Checks every field and converts to SI.
    pub(crate) fn si_units(&self) -> Result<SiParams, InsFilterError> {
        let pos = "a finite value > 0";
        let nonneg = "a finite value ≥ 0";
        for (name, v) in [
            ("gyro_arw_deg_per_sqrt_hr", self.gyro_arw_deg_per_sqrt_hr),
            ("accel_vrw_m_s_per_sqrt_hr", self.accel_vrw_m_s_per_sqrt_hr),
            ("gyro_bias_corr_time_s", self.gyro_bias_corr_time_s),
            ("accel_bias_corr_time_s", self.accel_bias_corr_time_s),
            ("gyro_bias_init_deg_per_hr", self.gyro_bias_init_deg_per_hr),
            ("accel_bias_init_mg", self.accel_bias_init_mg),
            ("gyro_scale_factor_ppm", self.gyro_scale_factor_ppm),
            ("accel_scale_factor_ppm", self.accel_scale_factor_ppm),
            ("scale_factor_corr_time_s", self.scale_factor_corr_time_s),
            ("lever_arm_sigma_m", self.lever_arm_sigma_m),
            ("mounting_sigma_deg", self.mounting_sigma_deg),
            ("covariance_interval_s", self.covariance_interval_s),
            ("auto_mounting_min_dv_m_s", self.auto_mounting_min_dv_m_s),
            ("fix_velocity_window_s", self.fix_velocity_window_s),
            ("align_static_time_s", self.align_static_time_s),
            ("align_min_speed_m_s", self.align_min_speed_m_s),
            ("align_course_sigma_deg", self.align_course_sigma_deg),
            ("mag_heading_sigma_deg", self.mag_heading_sigma_deg),
            ("static_window_s", self.static_window_s),
            ("static_accel_std_m_s2", self.static_accel_std_m_s2),
            ("static_gyro_max_deg_s", self.static_gyro_max_deg_s),
            ("zupt_sigma_m_s", self.zupt_sigma_m_s),
            ("zaru_sigma_deg_per_hr", self.zaru_sigma_deg_per_hr),
            ("nhc_sigma_m_s", self.nhc_sigma_m_s),
            (
                "heading_observable_window_s",
                self.heading_observable_window_s,
            ),
            ("initial_pos_sigma_m", self.initial_pos_sigma_m),
            ("initial_vel_sigma_m_s", self.initial_vel_sigma_m_s),
            ("initial_tilt_sigma_deg", self.initial_tilt_sigma_deg),
            ("initial_yaw_sigma_deg", self.initial_yaw_sigma_deg),
            ("gyrocompass_max_sigma_deg", self.gyrocompass_max_sigma_deg),
        ] {
            check(name, v, v > 0.0, pos)?;
        }
        for (name, v) in [
            (
                "gyro_bias_instability_deg_per_hr",
                self.gyro_bias_instability_deg_per_hr,
            ),
            ("accel_bias_instability_mg", self.accel_bias_instability_mg),
            ("max_delay_s", self.max_delay_s),
            ("static_max_speed_m_s", self.static_max_speed_m_s),
            (
                "heading_observable_accel_m_s2",
                self.heading_observable_accel_m_s2,
            ),
            ("magnetic_decimal_year", self.magnetic_decimal_year),
            ("mag_min_interval_s", self.mag_min_interval_s),
            ("gnss_error_corr_time_s", self.gnss_error_corr_time_s),
            ("clock_h0_s", self.clock_h0_s),
            ("clock_h_minus2_per_s", self.clock_h_minus2_per_s),
        ] {
            check(name, v, v >= 0.0, nonneg)?;
        }
        check(
            "gnss_latency_s",
            self.gnss_latency_s,
            true,
            "a finite value",
        )?;
        for (i, v) in self.gnss_lever_arm_b_m.iter().enumerate() {
            let name = [
                "gnss_lever_arm_b_m[0]",
                "gnss_lever_arm_b_m[1]",
                "gnss_lever_arm_b_m[2]",
            ][i];
            check(name, *v, true, "a finite value")?;
        }
        for (i, v) in self.imu_mounting_rpy_deg.iter().enumerate() {
            let name = [
                "imu_mounting_rpy_deg[0]",
                "imu_mounting_rpy_deg[1]",
                "imu_mounting_rpy_deg[2]",
            ][i];
            check(name, *v, true, "a finite value")?;
        }
        if let Some(d) = self.magnetic_declination_deg {
            check("magnetic_declination_deg", d, true, "a finite value")?;
        }
        check(
            "gnss_error_share",
            self.gnss_error_share,
            (0.0..=0.99).contains(&self.gnss_error_share),
            "a share in [0, 0.99]",
        )?;
        let prob = "a probability in (0, 1)";
        check(
            "gate_probability",
            self.gate_probability,
            self.gate_probability > 0.0 && self.gate_probability < 1.0,
            prob,
        )?;
        check(
            "downweight_probability",
            self.downweight_probability,
            self.downweight_probability > 0.0
                && self.downweight_probability <= self.gate_probability,
            "a probability in (0, gate_probability]",
        )?;
        let quantiles = |p: f64| -> [f64; 3] {
            let q = |k: f64| crate::stats::chi_square_quantile(p, k).unwrap_or(f64::INFINITY);
            [q(1.0), q(2.0), q(3.0)]
        };
        Ok(SiParams {
            arw_rad_per_sqrt_s: self.gyro_arw_deg_per_sqrt_hr * DEG / 60.0,
            vrw_m_s_per_sqrt_s: self.accel_vrw_m_s_per_sqrt_hr / 60.0,
            gyro_bias_sigma_rad_s: self.gyro_bias_instability_deg_per_hr * DEG / 3600.0,
            accel_bias_sigma_m_s2: self.accel_bias_instability_mg * 1e-3 * G0_M_S2,
            gyro_bias_init_rad_s: self.gyro_bias_init_deg_per_hr * DEG / 3600.0,
            accel_bias_init_m_s2: self.accel_bias_init_mg * 1e-3 * G0_M_S2,
            gyro_sf_sigma: self.gyro_scale_factor_ppm * 1e-6,
            accel_sf_sigma: self.accel_scale_factor_ppm * 1e-6,
            mounting_sigma_rad: self.mounting_sigma_deg * DEG,
            align_course_sigma_rad: self.align_course_sigma_deg * DEG,
            mag_sigma_rad: self.mag_heading_sigma_deg * DEG,
            static_gyro_max_rad_s: self.static_gyro_max_deg_s * DEG,
            zaru_sigma_rad_s: self.zaru_sigma_deg_per_hr * DEG / 3600.0,
            initial_tilt_sigma_rad: self.initial_tilt_sigma_deg * DEG,
            initial_yaw_sigma_rad: self.initial_yaw_sigma_deg * DEG,
            gate_nis: quantiles(self.gate_probability),
            downweight_nis: quantiles(self.downweight_probability),
            aiding: self.aiding.si_units()?,
        })
    }
}
