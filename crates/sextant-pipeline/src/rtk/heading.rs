//! The moving-baseline heading of an RTK epoch (GNSS compass): the azimuth and elevation of the
//! fixed baseline rover − base in the ENU frame at the base, ψ = atan2(e, n) and
//! θ = atan2(u, √(e² + n²)), with their 1-σ from the baseline's covariance by first-order
//! propagation, σ² = J·P_enu·Jᵀ. For a baseline of length L with an isotropic position σ_P this
//! is σ = σ_P / L, the primer's eq. 1.5 (θ_err = P_err / L). The rows are the heading CSV that
//! `sextant ins --heading` reads (`sextant_io::nav_input::HeadingCsvReader`).

use nalgebra::{Matrix3, RowVector3, Vector3};
use sextant::earth::local::c_enu_e;

use super::{RtkEpoch, Solution};

/// The heading CSV's columns: `t_s` as the RTK CSV's (GPST seconds since 1970), the baseline
/// heading from north in [0°, 360°) and its elevation (pitch) with their 1-σ, `valid` (1 for a
/// fixed baseline; 0 otherwise, with NaN angles) and the baseline length.
pub const HEADING_COLUMNS: [&str; 7] = [
    "t_s",
    "heading_deg",
    "sigma_heading_deg",
    "pitch_deg",
    "sigma_pitch_deg",
    "valid",
    "baseline_length_m",
];

/// Heading, pitch and their 1-σ of a baseline `b_enu_m` with covariance `p_enu_m2`, rad
/// (`None` for a vertical or zero baseline).
pub fn baseline_attitude(b_enu_m: &Vector3<f64>, p_enu_m2: &Matrix3<f64>) -> Option<[f64; 4]> {
    let (e, n, u) = (b_enu_m[0], b_enu_m[1], b_enu_m[2]);
    let h2 = e * e + n * n;
    let l2 = h2 + u * u;
    let h = h2.sqrt();
    if h < 1e-6 {
        return None;
    }
    let j_heading = RowVector3::new(n / h2, -e / h2, 0.0);
    let j_pitch = RowVector3::new(-e * u / (l2 * h), -n * u / (l2 * h), h / l2);
    let var = |j: &RowVector3<f64>| (j * p_enu_m2 * j.transpose())[(0, 0)].max(0.0).sqrt();
    Some([
        e.atan2(n).rem_euclid(std::f64::consts::TAU),
        var(&j_heading),
        u.atan2(h),
        var(&j_pitch),
    ])
}

impl RtkEpoch {
    /// The epoch's heading CSV row (see [`HEADING_COLUMNS`]).
    pub fn heading_row(&self) -> [f64; 7] {
        let t_s = self.row()[0];
        let mut out = [t_s, f64::NAN, f64::NAN, f64::NAN, f64::NAN, 0.0, f64::NAN];
        let (Solution::Fixed(s), Ok(base_lla)) = (&self.solution, self.base_position.to_lla())
        else {
            return out;
        };
        let c = c_enu_e(&base_lla);
        let b = c * (s.position.vector() - self.base_position.vector());
        let p = c * s.covariance_ecef_m2 * c.transpose();
        if let Some(a) = baseline_attitude(&b, &p) {
            out[1..5].copy_from_slice(&a.map(f64::to_degrees));
            out[5] = 1.0;
            out[6] = b.norm();
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 1 m baseline to the north-east, 0.3 m up, with an isotropic 3 mm σ: the σ of eq. 1.5
    /// over the horizontal length for the heading, and over the full length for the pitch.
    #[test]
    fn heading_pitch_and_eq_1_5_sigma() {
        let b = Vector3::new(0.6, 0.6, 0.3);
        let p = Matrix3::identity() * 0.003f64.powi(2);
        let [psi, s_psi, theta, s_theta] = baseline_attitude(&b, &p).unwrap();
        assert!((psi.to_degrees() - 45.0).abs() < 1e-12);
        let h = (0.72f64).sqrt();
        assert!((theta - (0.3f64).atan2(h)).abs() < 1e-12);
        assert!((s_psi - 0.003 / h).abs() < 1e-12, "{s_psi}");
        assert!((s_theta - 0.003 / (0.72f64 + 0.09).sqrt()).abs() < 1e-12);
        // West of north gives a heading near 360°, not a negative one.
        let [psi, ..] = baseline_attitude(&Vector3::new(-0.01, 1.0, 0.0), &p).unwrap();
        assert!(psi.to_degrees() > 359.0);
        assert!(baseline_attitude(&Vector3::new(0.0, 0.0, 1.0), &p).is_none());
    }
}
