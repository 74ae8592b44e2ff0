//! Magnetometer model: the Earth field from a world magnetic model at the trajectory's place
//! and date, hard and soft iron (primer eq. 3.18), noise and time-varying disturbances.
//!
//! `m̃ = S_I⁻¹ (m_E + m_e(t)) + b_HI + m_i(t) + w` (eq. 3.18), all in the sensor (= body)
//! frame, µT: `m_E = C_bn B_ned` from [`MagneticModel::field`], `m_e(t)` external
//! disturbances fixed in the NED frame (a passing car: a Gaussian pulse in time), `m_i(t)`
//! internal disturbances fixed in the body (a motor current switching on and off, or a
//! sinusoidal current), `w` white noise.
//!
//! Two disturbances model magnets: an [`Disturbance::Attached`] magnet carried with the
//! sensor from a time on (a hard-iron offset with optional soft iron, `m̃ ← A m̃ + h` from
//! then on), and a stationary [`Disturbance::Dipole`] fixed at a point the path passes: the
//! field of a magnetic dipole of moment m at offset r from it,
//! `B = μ₀/(4π) (3 r̂ (r̂ · m) − m) / |r|³` (constant in NED, not in the sensor frame).
//!
//! The model field is re-evaluated whenever the vehicle has moved more than
//! [`FIELD_REFRESH_M`] since the last evaluation (the field changes by well under 1 nT there).

use super::error::{check, SimError};
use super::rng::SimRng;
use crate::earth::magnetic::MagneticModel;
use crate::earth::{Lla, LocalTangentPlane};
use crate::math::exp;
use alloc::format;
use alloc::vec::Vec;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Distance after which the model field is evaluated again, m.
pub const FIELD_REFRESH_M: f64 = 100.0;

/// μ₀/(4π) in µT·m/A: a dipole of 1 A·m² gives 0.1 µT at 1 m on its axis ÷ 2.
const MU0_4PI_UT_M_A: f64 = 0.1;

/// Distance below which a dipole's field is evaluated at this distance, m (the dipole model
/// does not hold inside the magnet).
pub const DIPOLE_MIN_DISTANCE_M: f64 = 0.02;

/// A time-varying magnetic disturbance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Disturbance {
    /// A magnet carried with the sensor during [start, end): the measured field (Earth field,
    /// external disturbances and the fixed calibration errors) becomes
    /// `soft_iron · m̃ + hard_iron_ut`, sensor frame.
    Attached {
        /// Attachment time, s.
        start_s: f64,
        /// Removal time, s (infinite: never removed).
        end_s: f64,
        /// Offset the magnet adds, sensor frame, µT.
        hard_iron_ut: Vector3<f64>,
        /// Distortion the magnet's material adds (identity: none).
        soft_iron: Matrix3<f64>,
    },
    /// A magnetic dipole fixed at a point (a magnet lying beside the path).
    Dipole {
        /// Where the dipole is.
        at: Lla,
        /// Dipole moment, NED, A·m².
        moment_ned_a_m2: Vector3<f64>,
    },
    /// External, NED-fixed: `peak · exp(−((t − t_peak)/width)²)` (a vehicle passing by).
    Passing {
        /// Time of closest approach, s.
        t_peak_s: f64,
        /// Time width, s (> 0).
        width_s: f64,
        /// Field at closest approach, NED, µT.
        peak_ned_ut: Vector3<f64>,
    },
    /// Internal, body-fixed: a motor current on during [start, end); with a period > 0 the
    /// current is sinusoidal (`field · sin(2π t / period)`), else constant.
    Motor {
        /// Start, s.
        start_s: f64,
        /// End, s.
        end_s: f64,
        /// Field at full current, body frame, µT.
        field_b_ut: Vector3<f64>,
        /// Period of an alternating current, s (0: direct current).
        period_s: f64,
    },
}

/// Magnetometer configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct MagConfig {
    /// Field model.
    pub model: MagneticModel,
    /// Date as a decimal year (see [`crate::earth::magnetic::decimal_year`]).
    pub decimal_year: f64,
    /// Soft-iron matrix `S_I` of eq. 3.18 (identity: none); the sensor applies `S_I⁻¹`.
    pub soft_iron: Matrix3<f64>,
    /// Hard-iron bias `b_HI`, µT.
    pub hard_iron_ut: Vector3<f64>,
    /// White-noise σ per sample, µT.
    pub noise_ut: f64,
    /// Disturbances.
    pub disturbances: Vec<Disturbance>,
}

impl Default for MagConfig {
    fn default() -> Self {
        Self {
            model: MagneticModel::Wmm2025,
            decimal_year: 2026.0,
            soft_iron: Matrix3::identity(),
            hard_iron_ut: Vector3::zeros(),
            noise_ut: 0.0,
            disturbances: Vec::new(),
        }
    }
}

/// RNG stream of the magnetometer.
pub const STREAM_MAG: u64 = 3;

/// A magnetometer run.
#[derive(Debug, Clone)]
pub struct Magnetometer {
    config: MagConfig,
    soft_iron_inv: Matrix3<f64>,
    rng: SimRng,
    cache: Option<(Lla, Vector3<f64>)>,
}

/// One magnetometer sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagMeasurement {
    /// Measured field, body frame, µT.
    pub m_b_ut: Vector3<f64>,
    /// The undisturbed Earth field, body frame, µT (truth).
    pub earth_b_ut: Vector3<f64>,
    /// Whether a disturbance is active (truth flag, > 0.1 µT).
    pub disturbed: bool,
}

impl Magnetometer {
    /// A magnetometer for run seed `seed`.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a singular soft-iron matrix, a negative noise σ or a
    /// non-positive disturbance width.
    pub fn new(config: MagConfig, seed: u64) -> Result<Self, SimError> {
        check(
            "mag.noise_ut",
            config.noise_ut,
            config.noise_ut >= 0.0,
            "≥ 0 µT",
        )?;
        let soft_iron_inv = config
            .soft_iron
            .try_inverse()
            .ok_or(SimError::InvalidParameter {
                name: "mag.soft_iron",
                value: config.soft_iron.determinant(),
                expected: "an invertible soft-iron matrix (determinant ≠ 0)",
            })?;
        for d in &config.disturbances {
            if let Disturbance::Passing { width_s, .. } = d {
                check("mag.passing.width_s", *width_s, *width_s > 0.0, "> 0 s")?;
            }
        }
        Ok(Self {
            config,
            soft_iron_inv,
            rng: SimRng::stream(seed, STREAM_MAG),
            cache: None,
        })
    }

    fn earth_field_ned(&mut self, at: &Lla) -> Result<Vector3<f64>, SimError> {
        if let Some((p, b)) = &self.cache {
            if LocalTangentPlane::new(*p).lla_to_ned(at).norm() < FIELD_REFRESH_M {
                return Ok(*b);
            }
        }
        let f = self
            .config
            .model
            .field(
                at.lat_rad(),
                at.lon_rad(),
                at.alt_m(),
                self.config.decimal_year,
            )
            .map_err(|e| SimError::InvalidField {
                item: "magnetometer".into(),
                field: "date",
                problem: format!("{e}"),
            })?;
        let b = f.b_ned_ut();
        self.cache = Some((*at, b));
        Ok(b)
    }

    /// Measures at `t_s` at position `at` with attitude `q_nb`.
    ///
    /// # Errors
    /// [`SimError::InvalidField`] if the model rejects the date.
    pub fn measure(
        &mut self,
        t_s: f64,
        at: &Lla,
        q_nb: &UnitQuaternion<f64>,
    ) -> Result<MagMeasurement, SimError> {
        let b_ned = self.earth_field_ned(at)?;
        let mut ext = Vector3::zeros();
        let mut int = Vector3::zeros();
        let mut attached = false;
        for d in &self.config.disturbances {
            match *d {
                Disturbance::Attached { .. } => {}
                Disturbance::Dipole {
                    at: dipole_at,
                    moment_ned_a_m2,
                } => {
                    ext += dipole_field_ned_ut(
                        &LocalTangentPlane::new(dipole_at).lla_to_ned(at).0,
                        &moment_ned_a_m2,
                    );
                }
                Disturbance::Passing {
                    t_peak_s,
                    width_s,
                    peak_ned_ut,
                } => {
                    let u = (t_s - t_peak_s) / width_s;
                    ext += peak_ned_ut * exp(-u * u);
                }
                Disturbance::Motor {
                    start_s,
                    end_s,
                    field_b_ut,
                    period_s,
                } => {
                    if t_s >= start_s && t_s < end_s {
                        let k = if period_s > 0.0 {
                            crate::math::sin(2.0 * core::f64::consts::PI * t_s / period_s)
                        } else {
                            1.0
                        };
                        int += field_b_ut * k;
                    }
                }
            }
        }
        let earth_b = q_nb.inverse_transform_vector(&b_ned);
        let ext_b = q_nb.inverse_transform_vector(&ext);
        let noise = self.rng.normal3(&Vector3::repeat(self.config.noise_ut));
        let mut m = self.soft_iron_inv * (earth_b + ext_b) + self.config.hard_iron_ut + int;
        for d in &self.config.disturbances {
            if let Disturbance::Attached {
                start_s,
                end_s,
                hard_iron_ut,
                soft_iron,
            } = *d
            {
                if t_s >= start_s && t_s < end_s {
                    m = soft_iron * m + hard_iron_ut;
                    attached = true;
                }
            }
        }
        Ok(MagMeasurement {
            m_b_ut: m + noise,
            earth_b_ut: earth_b,
            disturbed: attached || (ext.norm() + int.norm()) > 0.1,
        })
    }
}

/// Field of a dipole of moment `moment_a_m2` at offset `r_m` from it, µT, in the frame of
/// both: μ₀/(4π) (3 r̂ (r̂ · m) − m) / |r|³, |r| at least [`DIPOLE_MIN_DISTANCE_M`].
pub fn dipole_field_ned_ut(r_m: &Vector3<f64>, moment_a_m2: &Vector3<f64>) -> Vector3<f64> {
    let d = r_m.norm().max(DIPOLE_MIN_DISTANCE_M);
    let u = if r_m.norm() > 0.0 {
        r_m / r_m.norm()
    } else {
        Vector3::z()
    };
    (u * (3.0 * u.dot(moment_a_m2)) - moment_a_m2) * (MU0_4PI_UT_M_A / (d * d * d))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dipole_field_on_axis_and_across() {
        // On the axis B = 2 · μ₀/(4π) m / r³; across it B = −μ₀/(4π) m / r³.
        let m = Vector3::new(0.0, 0.0, 1.0);
        let on_axis = dipole_field_ned_ut(&Vector3::new(0.0, 0.0, 0.5), &m);
        assert!((on_axis - Vector3::new(0.0, 0.0, 2.0 * 0.1 / 0.125)).norm() < 1e-12);
        let across = dipole_field_ned_ut(&Vector3::new(0.5, 0.0, 0.0), &m);
        assert!((across - Vector3::new(0.0, 0.0, -0.1 / 0.125)).norm() < 1e-12);
    }

    #[test]
    fn attached_magnet_switches_on_at_its_time() {
        let h = Vector3::new(50.0, 0.0, 0.0);
        let config = MagConfig {
            disturbances: alloc::vec![Disturbance::Attached {
                start_s: 10.0,
                end_s: f64::INFINITY,
                hard_iron_ut: h,
                soft_iron: Matrix3::identity() * 1.1,
            }],
            ..MagConfig::default()
        };
        let mut mag = Magnetometer::new(config, 1).unwrap();
        let at = Lla::from_degrees(52.5, 13.4, 0.0).unwrap();
        let q = UnitQuaternion::identity();
        let before = mag.measure(9.99, &at, &q).unwrap();
        assert_eq!(before.m_b_ut, before.earth_b_ut);
        assert!(!before.disturbed);
        let after = mag.measure(10.0, &at, &q).unwrap();
        assert!((after.m_b_ut - (before.earth_b_ut * 1.1 + h)).norm() < 1e-9);
        assert!(after.disturbed);
    }
}
