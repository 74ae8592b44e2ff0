//! Measurement models: each turns a measurement and the nominal state at its time of validity
//! into an innovation `y = z − h(x̂)`, Jacobian rows w.r.t. the error state and noise
//! variances (the filter gates and applies them).

pub mod airspeed;
pub mod baro;
pub mod dvl;
pub mod gnss;
pub(crate) mod gnss_error;
pub mod heading;
pub mod magnetometer;
pub mod nhc;
pub mod odometer;
pub mod pseudorange;
pub mod zupt;

use crate::math::{atan2, hypot};
use nalgebra::Vector3;

/// Azimuth `atan2(u_E, u_N)` and elevation `atan2(−u_D, |u_h|)` of a NED vector `u = C_nb b`
/// and their gradients w.r.t. the attitude error ψ (`δu = ψ × u = −[u×] ψ`, so
/// `∂α/∂ψ = u × ∂α/∂u`). Used for dual-antenna baselines, the body x axis (yaw) and the
/// magnetic field (magnetometer heading).
pub(crate) fn direction_of(u: &Vector3<f64>) -> (f64, f64, Vector3<f64>, Vector3<f64>) {
    let rho2 = u.x * u.x + u.y * u.y;
    let rho = hypot(u.x, u.y);
    let az = atan2(u.y, u.x);
    let el = atan2(-u.z, rho);
    let g_az = if rho2 > 0.0 {
        Vector3::new(-u.y / rho2, u.x / rho2, 0.0)
    } else {
        Vector3::zeros()
    };
    let n2 = rho2 + u.z * u.z;
    let g_el = if rho > 0.0 && n2 > 0.0 {
        Vector3::new(u.z * u.x / rho, u.z * u.y / rho, -rho) / n2
    } else {
        Vector3::zeros()
    };
    (az, el, u.cross(&g_az), u.cross(&g_el))
}
