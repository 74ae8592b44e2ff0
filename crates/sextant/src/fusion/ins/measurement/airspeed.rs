//! True airspeed: the magnitude of the velocity relative to the air, `z = (1 + s) ‖v − w‖`
//! with the horizontal wind `w = (w_N, w_E, 0)` of the aiding block (Groves 2013,
//! section 16.3.1). The wind is observable when the heading of the air velocity changes.

use super::super::aiding::{AidingStates, AIRSPEED_SCALE, WIND_E, WIND_N};
use super::super::gating::Linearized;
use super::super::history::Snapshot;
use super::super::params::{StateLayout, VEL};
use nalgebra::{SVector, Vector1, Vector3};

/// Innovation `z − (1 + s)‖a‖`, `a = v − w`, and the row `(1 + s) âᵀ` on δv, `−(1 + s) â_NE`
/// on the wind, `‖a‖` on the scale factor; `None` when `‖a‖` is below `min_m_s`.
pub(crate) fn airspeed<const N: usize>(
    layout: &StateLayout,
    s: &Snapshot,
    aiding: &AidingStates,
    airspeed_m_s: f64,
    sigma_m_s: f64,
    min_m_s: f64,
) -> Option<Linearized<N, 1>> {
    let [wn, we] = aiding.wind_ne_m_s;
    let a = s.v - Vector3::new(wn, we, 0.0);
    let norm = a.norm();
    if !(norm >= min_m_s && norm > 0.0) {
        return None;
    }
    let g = 1.0 + aiding.airspeed_scale;
    let u = a / norm * g;
    let mut h = SVector::<f64, N>::zeros();
    for j in 0..3 {
        h[VEL + j] = u[j];
    }
    if let Some(k) = layout.aiding {
        h[k + WIND_N] = -u.x;
        h[k + WIND_E] = -u.y;
        h[k + AIRSPEED_SCALE] = norm;
    }
    Some(Linearized {
        y: Vector1::new(airspeed_m_s - g * norm),
        h: [h],
        r: Vector1::new(sigma_m_s * sigma_m_s),
    })
}
