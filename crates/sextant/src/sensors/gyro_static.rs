//! Optional gyro terms from the static intervals of a tumble: g-sensitivity and a
//! temperature polynomial of the bias.
//!
//! **Model.** At rest the gyro's mean output over static interval `i` is
//! `ω̄_i = b₀ + G f_i + Σ_{k=1}^{p} c_k (T_i − T_ref)^k` per axis, where `f_i` is the calibrated
//! specific force of that interval (m/s², from the accelerometer calibration), `G` the 3×3
//! g-sensitivity (rad/s per m/s²), `T_i` the mean temperature of the interval (°C) and
//! `T_ref` the mean of the `T_i`. The model is linear in `b₀`, `G` and the `c_k`, with the same
//! design matrix for the three axes, and is solved by linear least squares (columns scaled to
//! unit size before the normal equations); parameter σ from `s² (AᵀA)⁻¹` with `s²` the
//! residual variance of each axis. The corrected rate is
//! `ω = T_g (ω̃ − b₀ − G f − Σ c_k (T − T_ref)^k)`.
//!
//! The Earth-rate projection (≤ 15 °/h) is part of each `ω̄_i`: it varies with orientation
//! and so leaks into `G` unless the caller removes it first (use a level-referenced tumble or
//! subtract `C_bn ω_ie^n` per interval).

use alloc::vec::Vec;

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use super::imu_calibration::{AccelCalibration, ImuCalError, StaticInterval};
use crate::math::{abs, powi, sqrt};

/// Which optional terms to fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GyroStaticOptions {
    /// Fit the 3×3 g-sensitivity `G`.
    pub g_sensitivity: bool,
    /// Order `p` of the bias temperature polynomial (0: none; needs temperatures).
    pub temperature_order: usize,
}

/// A bias temperature polynomial `Σ_{k=1}^{p} c_k (T − T_ref)^k` per axis (gyro: rad/s;
/// accelerometer: m/s²).
#[derive(Debug, Clone, PartialEq)]
pub struct TemperaturePolynomial {
    /// `T_ref`, °C (mean of the static intervals' temperatures).
    pub reference_c: f64,
    /// `c_1 … c_p` per axis, in the bias unit per °Cᵏ.
    pub coefficients: Vec<Vector3<f64>>,
    /// σ of the coefficients.
    pub sigma: Vec<Vector3<f64>>,
}

impl TemperaturePolynomial {
    /// The bias change at `temp_c` relative to `T_ref`.
    pub fn at(&self, temp_c: f64) -> Vector3<f64> {
        let dt = temp_c - self.reference_c;
        self.coefficients
            .iter()
            .enumerate()
            .map(|(k, c)| c * powi(dt, k as i32 + 1))
            .sum()
    }
}

/// The fitted static gyro model (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct GyroStaticModel {
    /// `b₀`, rad/s (at `T_ref` when a temperature polynomial is fitted).
    pub bias_rad_s: Vector3<f64>,
    /// σ of `b₀`, rad/s.
    pub bias_sigma_rad_s: Vector3<f64>,
    /// `G`, rad/s per m/s² (row = gyro axis, column = specific-force axis), if fitted.
    pub g_sensitivity: Option<Matrix3<f64>>,
    /// σ of each entry of `G`.
    pub g_sensitivity_sigma: Option<Matrix3<f64>>,
    /// The temperature polynomial, if fitted.
    pub temperature: Option<TemperaturePolynomial>,
    /// RMS of the residuals over intervals and axes, rad/s.
    pub residual_rms_rad_s: f64,
    /// Number of static intervals used.
    pub n_intervals: usize,
}

impl GyroStaticModel {
    /// The modelled static output `b₀ + G f + Σ c_k (T − T_ref)^k` for calibrated specific
    /// force `f_m_s2` and temperature `temp_c` (ignored without a polynomial), rad/s.
    pub fn bias_at(&self, f_m_s2: &Vector3<f64>, temp_c: f64) -> Vector3<f64> {
        let mut b = self.bias_rad_s;
        if let Some(g) = &self.g_sensitivity {
            b += g * f_m_s2;
        }
        if let Some(p) = &self.temperature {
            b += p.at(temp_c);
        }
        b
    }
}

/// Mean of the finite values of `temps_c[start..end]`, or `None` when there are none.
pub(crate) fn interval_mean(temps_c: &[f64], iv: &StaticInterval) -> Option<f64> {
    let window = temps_c.get(iv.start..iv.end)?;
    let (sum, n) = window
        .iter()
        .filter(|t| t.is_finite())
        .fold((0.0, 0usize), |(s, n), t| (s + t, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// Fits the static gyro model over `intervals` (from
/// [`find_static_intervals`](super::imu_calibration::find_static_intervals)), with `accel` the
/// accelerometer calibration of the same record and `temps_c` the per-sample temperature (°C)
/// when a temperature polynomial is asked for.
///
/// Errors: a non-finite interval mean (its index); a polynomial without temperatures or with an interval lacking any; fewer intervals
/// than unknowns + 1; orientations that do not span 3D (for `G`) or temperatures that do not
/// vary enough (for the polynomial), reported as a singular problem naming the missing motion.
pub fn fit_gyro_static(
    intervals: &[StaticInterval],
    accel: &AccelCalibration,
    temps_c: Option<&[f64]>,
    options: GyroStaticOptions,
) -> Result<GyroStaticModel, ImuCalError> {
    if let Some(index) = intervals
        .iter()
        .position(|iv| !(iv.mean_accel.iter().chain(iv.mean_gyro.iter())).all(|v| v.is_finite()))
    {
        return Err(ImuCalError::NonFinite { index });
    }
    let order = options.temperature_order;
    let temps: Vec<f64> = if order > 0 {
        let Some(temps_c) = temps_c else {
            return Err(ImuCalError::BadParameter {
                name: "temperature_order",
                value: order as f64,
                expected: "0 when the record has no temperature column",
            });
        };
        intervals
            .iter()
            .map(|iv| interval_mean(temps_c, iv))
            .collect::<Option<Vec<f64>>>()
            .ok_or(ImuCalError::BadParameter {
                name: "temperature",
                value: f64::NAN,
                expected: "finite temperatures in every static interval",
            })?
    } else {
        Vec::new()
    };
    let n_g = if options.g_sensitivity { 3 } else { 0 };
    let n_par = 1 + n_g + order;
    let n = intervals.len();
    if n < n_par + 1 {
        return Err(ImuCalError::TooFewPositions {
            got: n,
            needed: n_par + 1,
            model: "gyro static (bias, g-sensitivity, temperature)",
        });
    }
    let reference_c = if order > 0 {
        temps.iter().sum::<f64>() / n as f64
    } else {
        0.0
    };
    let forces: Vec<Vector3<f64>> = intervals
        .iter()
        .map(|iv| accel.apply(&iv.mean_accel))
        .collect();
    let mut a = DMatrix::from_fn(n, n_par, |i, j| {
        if j == 0 {
            1.0
        } else if j <= n_g {
            forces[i][j - 1]
        } else {
            powi(temps[i] - reference_c, (j - n_g) as i32)
        }
    });
    // Scale the columns to unit size so the normal equations stay well conditioned.
    let scale: Vec<f64> = (0..n_par)
        .map(|j| a.column(j).iter().fold(0.0f64, |m, v| m.max(abs(*v))))
        .collect();
    for (j, &s) in scale.iter().enumerate() {
        if s.is_nan() || s <= 0.0 {
            return Err(singular(j, n_g));
        }
        a.column_mut(j).iter_mut().for_each(|v| *v /= s);
    }
    let ata = a.transpose() * &a;
    let cond = condition(&ata);
    if cond.is_nan() || cond >= 1e12 {
        let weakest = weakest_column(&ata);
        return Err(singular(weakest, n_g));
    }
    let ata_inv = ata
        .try_inverse()
        .ok_or(ImuCalError::Singular("gyro static"))?;
    let mut x = DMatrix::zeros(n_par, 3);
    let mut sig = DMatrix::zeros(n_par, 3);
    let mut sq = 0.0;
    for axis in 0..3 {
        let y = DVector::from_fn(n, |i, _| intervals[i].mean_gyro[axis]);
        let p = &ata_inv * (a.transpose() * &y);
        let r = &y - &a * &p;
        sq += r.norm_squared();
        let s2 = r.norm_squared() / (n - n_par) as f64;
        for j in 0..n_par {
            x[(j, axis)] = p[j] / scale[j];
            sig[(j, axis)] = sqrt((ata_inv[(j, j)] * s2).max(0.0)) / scale[j];
        }
    }
    let row = |m: &DMatrix<f64>, j: usize| Vector3::new(m[(j, 0)], m[(j, 1)], m[(j, 2)]);
    // x[(1 + c, axis)] is ∂ω_axis/∂f_c: G[(axis, c)].
    let g_of = |m: &DMatrix<f64>| Matrix3::from_fn(|axis, c| m[(1 + c, axis)]);
    Ok(GyroStaticModel {
        bias_rad_s: row(&x, 0),
        bias_sigma_rad_s: row(&sig, 0),
        g_sensitivity: options.g_sensitivity.then(|| g_of(&x)),
        g_sensitivity_sigma: options.g_sensitivity.then(|| g_of(&sig)),
        temperature: (order > 0).then(|| TemperaturePolynomial {
            reference_c,
            coefficients: (0..order).map(|k| row(&x, 1 + n_g + k)).collect(),
            sigma: (0..order).map(|k| row(&sig, 1 + n_g + k)).collect(),
        }),
        residual_rms_rad_s: sqrt(sq / (3 * n) as f64),
        n_intervals: n,
    })
}

/// Ratio of the largest to the smallest eigenvalue of a symmetric positive semi-definite
/// matrix (∞ when singular).
fn condition(ata: &DMatrix<f64>) -> f64 {
    let eig = ata.clone().symmetric_eigen().eigenvalues;
    let (lo, hi) = eig.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &e| {
        (lo.min(e), hi.max(e))
    });
    if lo > 0.0 {
        hi / lo
    } else {
        f64::INFINITY
    }
}

/// The column that dominates the eigenvector of the smallest eigenvalue.
fn weakest_column(ata: &DMatrix<f64>) -> usize {
    let e = ata.clone().symmetric_eigen();
    let k = e.eigenvalues.imin();
    e.eigenvectors.column(k).iamax()
}

/// The singular-problem error naming the motion that column `j` lacks.
fn singular(j: usize, n_g: usize) -> ImuCalError {
    if j == 0 || j <= n_g {
        ImuCalError::Undetermined(
            "gyro g-sensitivity: the static orientations do not span 3D (hold the IMU still with \
             each axis up and down)",
        )
    } else {
        ImuCalError::Undetermined(
            "gyro bias temperature polynomial: the static intervals' temperatures do not vary \
             enough for this order (record over a wider temperature range or lower the order)",
        )
    }
}
