//! Dual-antenna GNSS heading and pitch (primer sections 1.8 and 5.4.1): the azimuth and
//! elevation of the antenna baseline `C_nb b` in NED, with accuracy from eq. 1.5.

use super::super::gating::Linearized;
use super::super::history::Snapshot;
use super::super::params::ATT;
use super::direction_of;
use crate::math::wrap_pi;
use nalgebra::{SVector, Vector1, Vector3};

/// A dual-antenna heading (and optionally pitch) of the baseline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingMeasurement {
    /// Time of validity, s.
    pub t_s: f64,
    /// Azimuth of the baseline (antenna 1 → antenna 2) from true north, rad.
    pub heading_rad: f64,
    /// 1-σ of the heading, rad ([`heading_sigma_rad`]).
    pub sigma_heading_rad: f64,
    /// Elevation of the baseline above the horizontal, rad, if measured.
    pub pitch_rad: Option<f64>,
    /// 1-σ of the pitch, rad.
    pub sigma_pitch_rad: f64,
    /// The baseline in the body (vehicle) frame, m.
    pub baseline_b_m: Vector3<f64>,
}

/// Primer eq. 1.5: angular error `θ_err = P_err / L` of a baseline of length `L` (m) with a
/// relative position error `P_err` (m), rad.
pub fn heading_sigma_rad(relative_position_error_m: f64, baseline_length_m: f64) -> f64 {
    relative_position_error_m / baseline_length_m
}

impl HeadingMeasurement {
    /// Whether every value is finite and every σ positive.
    pub fn valid(&self) -> bool {
        [self.t_s, self.heading_rad].iter().all(|v| v.is_finite())
            && self.sigma_heading_rad.is_finite()
            && self.sigma_heading_rad > 0.0
            && self.baseline_b_m.iter().all(|v| v.is_finite())
            && self.baseline_b_m.norm() > 0.0
            && self.pitch_rad.is_none_or(|p| {
                p.is_finite() && self.sigma_pitch_rad.is_finite() && self.sigma_pitch_rad > 0.0
            })
    }
}

/// Heading innovation (wrapped) and its row.
pub(crate) fn heading<const N: usize>(
    s: &Snapshot,
    baseline_b: &Vector3<f64>,
    heading_rad: f64,
    sigma_rad: f64,
) -> Linearized<N, 1> {
    let u = s.q_nb * baseline_b;
    let (az, _, g_az, _) = direction_of(&u);
    let mut h = SVector::<f64, N>::zeros();
    h.fixed_rows_mut::<3>(ATT).copy_from(&g_az);
    Linearized {
        y: Vector1::new(wrap_pi(heading_rad - az)),
        h: [h],
        r: Vector1::new(sigma_rad * sigma_rad),
    }
}

/// Pitch (elevation) innovation and its row.
pub(crate) fn pitch<const N: usize>(
    s: &Snapshot,
    baseline_b: &Vector3<f64>,
    pitch_rad: f64,
    sigma_rad: f64,
) -> Linearized<N, 1> {
    let u = s.q_nb * baseline_b;
    let (_, el, _, g_el) = direction_of(&u);
    let mut h = SVector::<f64, N>::zeros();
    h.fixed_rows_mut::<3>(ATT).copy_from(&g_el);
    Linearized {
        y: Vector1::new(pitch_rad - el),
        h: [h],
        r: Vector1::new(sigma_rad * sigma_rad),
    }
}
