//! Magnetometer heading (primer section 1.7.3): the body-frame field rotated into NED,
//! `u = C_nb m_b`, must point at the magnetic declination `D` (WMM,
//! [`crate::earth::magnetic`]). Only the azimuth is used, so a wrong field strength or dip
//! does not matter and tilt is handled by the full rotation: the model is that of a baseline
//! heading ([`super::heading`]) with the field as the baseline. The update corrects heading
//! only (its row keeps the ψ_D component): with the steep dip of mid latitudes the azimuth
//! of the field also depends on tilt, and a declination or disturbance error would otherwise
//! leak into roll and pitch (and, through the ZUPT, into the accelerometer bias), as the
//! primer's AHRS does (section 3.5.4).

use super::super::gating::Linearized;
use super::super::history::Snapshot;
use super::super::params::ATT;
use super::heading::heading;
use nalgebra::Vector3;

/// Innovation `D − azimuth(C_nb m_b)` and its row.
pub(crate) fn mag_heading<const N: usize>(
    s: &Snapshot,
    mag_b_ut: &Vector3<f64>,
    declination_rad: f64,
    sigma_rad: f64,
) -> Linearized<N, 1> {
    let mut m = heading(s, mag_b_ut, declination_rad, sigma_rad);
    m.h[0][ATT] = 0.0;
    m.h[0][ATT + 1] = 0.0;
    m
}
