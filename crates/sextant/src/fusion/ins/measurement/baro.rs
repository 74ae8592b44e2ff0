//! Barometric altitude: `h = −δr_D` (pressure altitude converted to ellipsoidal height by the
//! caller).

use super::super::gating::Linearized;
use super::super::history::Snapshot;
use super::super::params::POS;
use nalgebra::{SVector, Vector1};

/// Innovation `alt − h` and the row `−1` on δr_D.
pub(crate) fn baro<const N: usize>(s: &Snapshot, alt_m: f64, sigma_m: f64) -> Linearized<N, 1> {
    let mut h = SVector::<f64, N>::zeros();
    h[POS + 2] = -1.0;
    Linearized {
        y: Vector1::new(alt_m - s.lla.alt_m()),
        h: [h],
        r: Vector1::new(sigma_m * sigma_m),
    }
}
