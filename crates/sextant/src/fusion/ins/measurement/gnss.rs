//! GNSS position and velocity of the antenna at a lever arm (primer section 1.9; Groves 2013,
//! section 14.2.1): `r_ant = r + C_nb l`, `v_ant = v + C_nb (ω_nb^b × l)`.

use super::super::gating::Linearized;
use super::super::history::Snapshot;
use super::super::params::{StateLayout, ATT, BG, POS, VEL};
use super::super::process::skew;
use crate::earth::{earth_rate_ned, transport_rate_ned, Ned, Radii};
use crate::math::{abs, cos, wrap_pi};
use nalgebra::{Matrix3, SVector, Vector3};

/// One GNSS fix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GnssMeasurement {
    /// Receiver time tag, s (the time of validity is `t_s − gnss_latency_s`).
    pub t_s: f64,
    /// Latitude, rad.
    pub lat_rad: f64,
    /// Longitude, rad.
    pub lon_rad: f64,
    /// Ellipsoidal height, m.
    pub alt_m: f64,
    /// 1-σ of the position, north, east, down, m.
    pub sigma_ned_m: Vector3<f64>,
    /// NED velocity, m/s, when the receiver gives one.
    pub v_ned_m_s: Option<Vector3<f64>>,
    /// 1-σ of the velocity, m/s.
    pub sigma_v_ned_m_s: Vector3<f64>,
}

impl GnssMeasurement {
    /// Whether every value is finite and every σ positive.
    pub fn position_valid(&self) -> bool {
        [self.t_s, self.lat_rad, self.lon_rad, self.alt_m]
            .iter()
            .all(|v| v.is_finite())
            && abs(self.lat_rad) <= core::f64::consts::FRAC_PI_2
            && self.sigma_ned_m.iter().all(|s| s.is_finite() && *s > 0.0)
    }

    /// Whether the velocity part is present, finite and with positive σ.
    pub fn velocity_valid(&self) -> bool {
        self.v_ned_m_s
            .is_some_and(|v| v.iter().all(|c| c.is_finite()))
            && self
                .sigma_v_ned_m_s
                .iter()
                .all(|s| s.is_finite() && *s > 0.0)
    }
}

/// Adds the 3×3 block `m` to columns `c..c+3` of the three rows `h`.
pub(crate) fn rows<const N: usize>(m: &Matrix3<f64>, c: usize, h: &mut [SVector<f64, N>; 3]) {
    for i in 0..3 {
        for j in 0..3 {
            h[i][c + j] += m[(i, j)];
        }
    }
}

/// Position innovation (NED metres) and Jacobian:
/// `H = [I, 0, −[(C l)×], 0, 0, …, C (lever arm)]`.
pub(crate) fn position<const N: usize>(
    layout: &StateLayout,
    s: &Snapshot,
    lever_b: &Vector3<f64>,
    m: &GnssMeasurement,
) -> Linearized<N, 3> {
    let c = s.q_nb.to_rotation_matrix().into_inner();
    let d = c * lever_b;
    let r = Radii::at(&s.lla);
    let h = s.lla.alt_m();
    let meas = Vector3::new(
        (m.lat_rad - s.lla.lat_rad()) * (r.meridian_m + h),
        wrap_pi(m.lon_rad - s.lla.lon_rad()) * (r.transverse_m + h) * cos(s.lla.lat_rad()),
        -(m.alt_m - h),
    );
    let mut hr = [SVector::<f64, N>::zeros(); 3];
    rows(&Matrix3::identity(), POS, &mut hr);
    rows(&(-skew(&d)), ATT, &mut hr);
    if let Some(l) = layout.lever_arm {
        rows(&c, l, &mut hr);
    }
    Linearized {
        y: meas - d,
        h: hr,
        r: m.sigma_ned_m.component_mul(&m.sigma_ned_m),
    }
}

/// Velocity innovation and Jacobian, with `ω_nb^b = ω_ib^b − C_bn ω_in^n`:
/// `H = [0, I, −[(C(ω_nb × l))×], C[l×], 0, C[l×]diag(ω) (gyro SF), …, C[ω_nb×] (lever arm)]`.
pub(crate) fn velocity<const N: usize>(
    layout: &StateLayout,
    s: &Snapshot,
    lever_b: &Vector3<f64>,
    v_meas: &Vector3<f64>,
    sigma: &Vector3<f64>,
) -> Linearized<N, 3> {
    let c = s.q_nb.to_rotation_matrix().into_inner();
    let w_in = earth_rate_ned(&s.lla).0 + transport_rate_ned(&s.lla, &Ned(s.v)).0;
    let w_nb = s.omega_ib_b - c.transpose() * w_in;
    let u = c * w_nb.cross(lever_b);
    let mut hr = [SVector::<f64, N>::zeros(); 3];
    rows(&Matrix3::identity(), VEL, &mut hr);
    rows(&(-skew(&u)), ATT, &mut hr);
    let cl = c * skew(lever_b);
    rows(&cl, BG, &mut hr);
    if let Some(sg) = layout.gyro_scale {
        rows(&(cl * Matrix3::from_diagonal(&s.omega_ib_b)), sg, &mut hr);
    }
    if let Some(l) = layout.lever_arm {
        rows(&(c * skew(&w_nb)), l, &mut hr);
    }
    Linearized {
        y: v_meas - (s.v + u),
        h: hr,
        r: sigma.component_mul(sigma),
    }
}
