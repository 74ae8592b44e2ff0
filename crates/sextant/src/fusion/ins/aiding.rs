//! The aiding-sensor states and parameters of the filter: speed-sensor scale factors (wheel
//! odometer, airspeed, DVL), the horizontal wind and the barometer bias (primer sections 1.7.2
//! and 3.5; Groves 2013, sections 16.2–16.3 for odometry, airspeed and DVL aiding).
//!
//! The six states form one block of the error state ([`super::StateLayout::aiding`]), present
//! when [`AidingParams::estimate_states`] is set. Each is a random walk (a diagonal zero row of
//! `F`, white process noise), so the block adds nothing to the navigation rows of `F`.

use super::error::InsFilterError;
use super::params::check;
use crate::attitude::Euler321;
use nalgebra::{Matrix3, Vector3};

/// States in the aiding block.
pub const AIDING_STATES: usize = 6;
/// Offset of the odometer scale-factor error (dimensionless: measured = (1 + k) true).
pub const ODOMETER_SCALE: usize = 0;
/// Offset of the airspeed scale-factor error.
pub const AIRSPEED_SCALE: usize = 1;
/// Offset of the DVL scale-factor error.
pub const DVL_SCALE: usize = 2;
/// Offset of the wind north component (velocity of the air over the Earth), m/s.
pub const WIND_N: usize = 3;
/// Offset of the wind east component, m/s.
pub const WIND_E: usize = 4;
/// Offset of the barometer bias (measured height − true height), m.
pub const BARO_BIAS: usize = 5;

/// Noise, mounting and state parameters of the aiding sensors (datasheet units in the names).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AidingParams {
    /// Add the aiding block (6 states) to the error state (default false).
    pub estimate_states: bool,
    /// Odometer (wheel speed) 1-σ, m/s (default 0.05).
    pub odometer_sigma_m_s: f64,
    /// Odometer wheel contact point from the IMU, body frame, m (default 0).
    pub odometer_lever_arm_b_m: Vector3<f64>,
    /// Initial 1-σ of the odometer scale factor, ppm (default 20000).
    pub odometer_scale_sigma_ppm: f64,
    /// Airspeed 1-σ, m/s (default 0.3).
    pub airspeed_sigma_m_s: f64,
    /// Initial 1-σ of the airspeed scale factor, ppm (default 5000).
    pub airspeed_scale_sigma_ppm: f64,
    /// Airspeeds below this are not used (the direction of the air velocity is lost), m/s
    /// (default 3).
    pub airspeed_min_m_s: f64,
    /// Initial 1-σ of each horizontal wind component, m/s (default 10).
    pub wind_sigma_m_s: f64,
    /// Random walk of each wind component, m/s/√h (default 6).
    pub wind_random_walk_m_s_per_sqrt_hr: f64,
    /// DVL 1-σ per axis, m/s (default 0.02).
    pub dvl_sigma_m_s: f64,
    /// DVL transducer from the IMU, body frame, m (default 0).
    pub dvl_lever_arm_b_m: Vector3<f64>,
    /// DVL axes rotated (roll, pitch, yaw) from the body frame, ° (3-2-1, default 0).
    pub dvl_mounting_rpy_deg: [f64; 3],
    /// Initial 1-σ of the DVL scale factor (sound-speed error), ppm (default 5000).
    pub dvl_scale_sigma_ppm: f64,
    /// Barometer height 1-σ, m (default 0.5; the σ a front end passes to
    /// [`super::GnssIns::baro`] for its records).
    pub baro_sigma_m: f64,
    /// Initial 1-σ of the barometer bias, m (default 5).
    pub baro_bias_sigma_m: f64,
    /// Random walk of the barometer bias, m/√h (default 3).
    pub baro_bias_random_walk_m_per_sqrt_hr: f64,
    /// Random walk of the three scale factors, ppm/√h (default 100).
    pub scale_random_walk_ppm_per_sqrt_hr: f64,
}

impl Default for AidingParams {
    fn default() -> Self {
        Self {
            estimate_states: false,
            odometer_sigma_m_s: 0.05,
            odometer_lever_arm_b_m: Vector3::zeros(),
            odometer_scale_sigma_ppm: 20_000.0,
            airspeed_sigma_m_s: 0.3,
            airspeed_scale_sigma_ppm: 5_000.0,
            airspeed_min_m_s: 3.0,
            wind_sigma_m_s: 10.0,
            wind_random_walk_m_s_per_sqrt_hr: 6.0,
            dvl_sigma_m_s: 0.02,
            dvl_lever_arm_b_m: Vector3::zeros(),
            dvl_mounting_rpy_deg: [0.0; 3],
            dvl_scale_sigma_ppm: 5_000.0,
            baro_sigma_m: 0.5,
            baro_bias_sigma_m: 5.0,
            baro_bias_random_walk_m_per_sqrt_hr: 3.0,
            scale_random_walk_ppm_per_sqrt_hr: 100.0,
        }
    }
}

/// The aiding parameters in SI units: initial variances and process-noise densities of the
/// block, the DVL rotation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AidingSi {
    /// Initial variance per state.
    pub p0: [f64; AIDING_STATES],
    /// Process-noise density per state (variance per second).
    pub q: [f64; AIDING_STATES],
    /// `C_db`: body → DVL axes.
    pub c_db: Matrix3<f64>,
}

impl AidingParams {
    /// Checks every field and converts to SI.
    pub(crate) fn si_units(&self) -> Result<AidingSi, InsFilterError> {
        let pos = "a finite value > 0";
        let nonneg = "a finite value ≥ 0";
        for (name, v) in [
            ("odometer_sigma_m_s", self.odometer_sigma_m_s),
            ("airspeed_sigma_m_s", self.airspeed_sigma_m_s),
            ("dvl_sigma_m_s", self.dvl_sigma_m_s),
            ("baro_sigma_m", self.baro_sigma_m),
        ] {
            check(name, v, v > 0.0, pos)?;
        }
        for (name, v) in [
            ("odometer_scale_sigma_ppm", self.odometer_scale_sigma_ppm),
            ("airspeed_scale_sigma_ppm", self.airspeed_scale_sigma_ppm),
            ("airspeed_min_m_s", self.airspeed_min_m_s),
            ("wind_sigma_m_s", self.wind_sigma_m_s),
            (
                "wind_random_walk_m_s_per_sqrt_hr",
                self.wind_random_walk_m_s_per_sqrt_hr,
            ),
            ("dvl_scale_sigma_ppm", self.dvl_scale_sigma_ppm),
            ("baro_bias_sigma_m", self.baro_bias_sigma_m),
            (
                "baro_bias_random_walk_m_per_sqrt_hr",
                self.baro_bias_random_walk_m_per_sqrt_hr,
            ),
            (
                "scale_random_walk_ppm_per_sqrt_hr",
                self.scale_random_walk_ppm_per_sqrt_hr,
            ),
        ] {
            check(name, v, v >= 0.0, nonneg)?;
        }
        for (name, v) in [
            ("odometer_lever_arm_b_m", &self.odometer_lever_arm_b_m),
            ("dvl_lever_arm_b_m", &self.dvl_lever_arm_b_m),
        ] {
            for c in v.iter() {
                check(name, *c, true, "finite values")?;
            }
        }
        let [r, p, y] = self.dvl_mounting_rpy_deg;
        for a in [r, p, y] {
            check("dvl_mounting_rpy_deg", a, true, "finite values")?;
        }
        let c_db = Euler321::from_deg(y, p, r)
            .map_err(|_| InsFilterError::Param {
                name: "dvl_mounting_rpy_deg",
                value: p,
                expected: "pitch within ±90°",
            })?
            .to_dcm();
        let ppm = |x: f64| x * 1e-6;
        let sq = |x: f64| x * x;
        let scale_q = sq(ppm(self.scale_random_walk_ppm_per_sqrt_hr)) / 3600.0;
        let wind_q = sq(self.wind_random_walk_m_s_per_sqrt_hr) / 3600.0;
        Ok(AidingSi {
            p0: [
                sq(ppm(self.odometer_scale_sigma_ppm)),
                sq(ppm(self.airspeed_scale_sigma_ppm)),
                sq(ppm(self.dvl_scale_sigma_ppm)),
                sq(self.wind_sigma_m_s),
                sq(self.wind_sigma_m_s),
                sq(self.baro_bias_sigma_m),
            ],
            q: [
                scale_q,
                scale_q,
                scale_q,
                wind_q,
                wind_q,
                sq(self.baro_bias_random_walk_m_per_sqrt_hr) / 3600.0,
            ],
            c_db: *c_db.matrix(),
        })
    }
}

/// The nominal values of the aiding states.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AidingStates {
    /// Odometer scale-factor error (measured = (1 + k) true).
    pub odometer_scale: f64,
    /// Airspeed scale-factor error.
    pub airspeed_scale: f64,
    /// DVL scale-factor error.
    pub dvl_scale: f64,
    /// Horizontal wind (velocity of the air over the Earth), north and east, m/s.
    pub wind_ne_m_s: [f64; 2],
    /// Barometer bias (measured − true height), m.
    pub baro_bias_m: f64,
}

impl AidingStates {
    /// The values in block order.
    pub fn to_array(&self) -> [f64; AIDING_STATES] {
        [
            self.odometer_scale,
            self.airspeed_scale,
            self.dvl_scale,
            self.wind_ne_m_s[0],
            self.wind_ne_m_s[1],
            self.baro_bias_m,
        ]
    }

    /// The states from values in block order.
    pub fn from_array(v: &[f64; AIDING_STATES]) -> Self {
        Self {
            odometer_scale: v[ODOMETER_SCALE],
            airspeed_scale: v[AIRSPEED_SCALE],
            dvl_scale: v[DVL_SCALE],
            wind_ne_m_s: [v[WIND_N], v[WIND_E]],
            baro_bias_m: v[BARO_BIAS],
        }
    }

    /// Adds an error-state block (true − estimate) to the values.
    pub(crate) fn add(&mut self, dx: &[f64]) {
        let mut v = self.to_array();
        for (x, d) in v.iter_mut().zip(dx) {
            *x += d;
        }
        *self = Self::from_array(&v);
    }
}

/// The aiding states with their 1-σ, for a run's summary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AidingEstimates {
    /// The nominal values.
    pub states: AidingStates,
    /// 1-σ of each state in block order.
    pub sigma: [f64; AIDING_STATES],
}
