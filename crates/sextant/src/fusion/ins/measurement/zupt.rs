//! Static detection on IMU data and the zero-velocity (ZUPT) and zero-angular-rate (ZARU)
//! updates it enables (Skog et al. 2010, IEEE TBME 57(11), for the detector statistics).

use super::super::gating::Linearized;
use super::super::history::Snapshot;
use super::super::params::{StateLayout, BG, VEL};
use crate::earth::earth_rate_ned;
use crate::math::sqrt;
use nalgebra::{SVector, Vector3};

/// Statistics of one detector window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StaticWindow {
    /// Whether the window was static.
    pub is_static: bool,
    /// Mean specific force, body, m/s².
    pub mean_f_b: Vector3<f64>,
    /// Mean compensated angular rate, body, rad/s.
    pub mean_omega_b: Vector3<f64>,
    /// Window length, s.
    pub duration_s: f64,
}

/// Block-wise static detector: over consecutive windows of `window_s`, static when the
/// standard deviation of |f| is below `acc_std` and both the standard deviation and the mean
/// of the angular rate are below `gyro_max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StaticDetector {
    window_s: f64,
    acc_std: f64,
    gyro_max: f64,
    t: f64,
    n: f64,
    sum_fn: f64,
    sum_fn2: f64,
    sum_f: Vector3<f64>,
    sum_w: Vector3<f64>,
    sum_w2: f64,
}

impl StaticDetector {
    pub fn new(window_s: f64, acc_std: f64, gyro_max: f64) -> Self {
        Self {
            window_s,
            acc_std,
            gyro_max,
            t: 0.0,
            n: 0.0,
            sum_fn: 0.0,
            sum_fn2: 0.0,
            sum_f: Vector3::zeros(),
            sum_w: Vector3::zeros(),
            sum_w2: 0.0,
        }
    }

    /// Adds one sample (rates in rad/s and m/s²); returns the window's verdict when it closes.
    #[inline]
    pub fn add(
        &mut self,
        omega_b: &Vector3<f64>,
        f_b: &Vector3<f64>,
        dt_s: f64,
    ) -> Option<StaticWindow> {
        let fn2 = f_b.norm_squared();
        self.t += dt_s;
        self.n += 1.0;
        self.sum_fn += sqrt(fn2);
        self.sum_fn2 += fn2;
        self.sum_f += f_b;
        self.sum_w += omega_b;
        self.sum_w2 += omega_b.norm_squared();
        if self.t < self.window_s {
            return None;
        }
        let n = self.n;
        let mean_fn = self.sum_fn / n;
        let var_fn = (self.sum_fn2 / n - mean_fn * mean_fn).max(0.0);
        let mean_w = self.sum_w / n;
        let var_w = (self.sum_w2 / n - mean_w.norm_squared()).max(0.0);
        let out = StaticWindow {
            is_static: sqrt(var_fn) < self.acc_std
                && sqrt(var_w) < self.gyro_max
                && mean_w.norm() < self.gyro_max,
            mean_f_b: self.sum_f / n,
            mean_omega_b: mean_w,
            duration_s: self.t,
        };
        *self = Self::new(self.window_s, self.acc_std, self.gyro_max);
        Some(out)
    }
}

/// ZUPT: innovation `0 − v̂`, rows `I` on δv.
pub(crate) fn zupt<const N: usize>(s: &Snapshot, sigma_m_s: f64) -> Linearized<N, 3> {
    let mut h = [SVector::<f64, N>::zeros(); 3];
    for (i, row) in h.iter_mut().enumerate() {
        row[VEL + i] = 1.0;
    }
    Linearized {
        y: -s.v,
        h,
        r: Vector3::repeat(sigma_m_s * sigma_m_s),
    }
}

/// ZARU: at rest the compensated rate must equal the Earth rate in the body frame;
/// innovation `C_bn ω_ie − ω̂ = −δb_g − diag(ω̂) δs_g`, rows `−I` on δb_g, `−diag(ω̂)` on δs_g.
pub(crate) fn zaru<const N: usize>(
    layout: &StateLayout,
    s: &Snapshot,
    mean_omega_b: &Vector3<f64>,
    sigma_rad_s: f64,
) -> Linearized<N, 3> {
    let w_ie_b = s.q_nb.inverse() * earth_rate_ned(&s.lla).0;
    let mut h = [SVector::<f64, N>::zeros(); 3];
    for (i, row) in h.iter_mut().enumerate() {
        row[BG + i] = -1.0;
        if let Some(sg) = layout.gyro_scale {
            row[sg + i] = -mean_omega_b[i];
        }
    }
    Linearized {
        y: w_ie_b - mean_omega_b,
        h,
        r: Vector3::repeat(sigma_rad_s * sigma_rad_s),
    }
}
