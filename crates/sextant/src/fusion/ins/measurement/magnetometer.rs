//! Magnetometer heading (primer section 1.7.3): the body-frame field rotated into NED,
//! `u = C_nb m_b`, must point at the magnetic declination `D` (WMM,
//! [`crate::earth::magnetic`]). Only the azimuth is used, so a wrong field strength or dip
//! does not matter and tilt is handled by the full rotation: the model is that of a baseline
//! heading ([`super::heading`]) with the field as the baseline.

use super::super::gating::Linearized;
use super::super::history::Snapshot;
use super::heading::heading;
use nalgebra::Vector3;

/// Innovation `D − azimuth(C_nb m_b)` and its row.
pub(crate) fn mag_heading<const N: usize>(
    s: &Snapshot,
    mag_b_ut: &Vector3<f64>,
    declination_rad: f64,
    sigma_rad: f64,
) -> Linearized<N, 1> {
    heading(s, mag_b_ut, declination_rad, sigma_rad)
}
