//! Barometric altitude: `h + b = alt`, with `h = −δr_D` (pressure altitude converted to
//! ellipsoidal height by the caller) and the barometer bias `b` of the aiding block when the
//! layout has one (primer section 3.5: a baro drifts with the weather).

use super::super::aiding::{AidingStates, BARO_BIAS};
use super::super::gating::Linearized;
use super::super::history::Snapshot;
use super::super::params::{StateLayout, POS};
use nalgebra::{SVector, Vector1};

/// Innovation `alt − (h + b)`, the row `−1` on δr_D and `+1` on the bias.
pub(crate) fn baro<const N: usize>(
    layout: &StateLayout,
    s: &Snapshot,
    aiding: &AidingStates,
    alt_m: f64,
    sigma_m: f64,
) -> Linearized<N, 1> {
    let mut h = SVector::<f64, N>::zeros();
    h[POS + 2] = -1.0;
    let bias_m = match layout.aiding {
        Some(k) => {
            h[k + BARO_BIAS] = 1.0;
            aiding.baro_bias_m
        }
        None => 0.0,
    };
    Linearized {
        y: Vector1::new(alt_m - s.lla.alt_m() - bias_m),
        h: [h],
        r: Vector1::new(sigma_m * sigma_m),
    }
}
