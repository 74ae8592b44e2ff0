//! The primer's worked examples (Appendix A.1–A.3) computed by the library, each value beside
//! the one the primer prints and the half unit in the last place it prints it with.

use anyhow::Context;
use nalgebra::{Matrix3, OMatrix, OVector, U2, U7};
use sextant::attitude::{quat_from_dcm, quat_squares_scalar_last, to_scalar_last, Euler321};
use sextant::estimate::linear_ls;
use sextant::sensors::noise::{AngleRandomWalk, GyroNoiseDensity};

/// One computed value next to the primer's printed one.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// What the value is (and the primer's equation).
    pub label: String,
    /// Sextant's value.
    pub computed: f64,
    /// The primer's printed value.
    pub primer: f64,
    /// Half a unit in the last place the primer prints.
    pub tolerance: f64,
}

impl Check {
    /// Whether the computed value agrees with the primer's to its printed precision.
    pub fn passes(&self) -> bool {
        (self.computed - self.primer).abs() <= self.tolerance
    }
}

/// A titled group of checks.
#[derive(Debug, Clone, PartialEq)]
pub struct Example {
    /// The example's title (section and inputs).
    pub title: &'static str,
    /// The computed values.
    pub checks: Vec<Check>,
    /// A remark on the values.
    pub note: Option<String>,
}

/// The Appendix A examples, computed.
pub fn examples() -> anyhow::Result<[Example; 3]> {
    Ok([
        attitude_example().context("Appendix A.1")?,
        noise_example().context("Appendix A.2")?,
        least_squares_example().context("Appendix A.3")?,
    ])
}

/// Appendix A.1: (ψ, θ, φ) = (102°, 20°, 14°) → DCM (eq. A.2) → quaternion (eq. A.3–A.4).
fn attitude_example() -> anyhow::Result<Example> {
    let euler = Euler321::from_deg(102.0, 20.0, 14.0)?;
    let c_bn = euler.to_dcm();
    #[rustfmt::skip]
    let primer_dcm = Matrix3::new(
        -0.1954, 0.9192, -0.3420,
        -0.9663, -0.1208, 0.2273,
        0.1676, 0.3749, 0.9118,
    );
    let mut checks = Vec::new();
    for i in 0..3 {
        for j in 0..3 {
            checks.push(Check {
                label: format!("C{}{}  (eq. A.2)", i + 1, j + 1),
                computed: c_bn.matrix()[(i, j)],
                primer: primer_dcm[(i, j)],
                tolerance: 0.5e-4,
            });
        }
    }
    let squares = quat_squares_scalar_last(&c_bn);
    let primer_squares = [0.0034, 0.0407, 0.5570, 0.3989];
    for (k, (&computed, &primer)) in squares.iter().zip(&primer_squares).enumerate() {
        checks.push(Check {
            label: format!("q{}²  (eq. A.3)", k + 1),
            computed,
            primer,
            tolerance: 0.5e-4,
        });
    }
    let q = to_scalar_last(&quat_from_dcm(&c_bn));
    let primer_q = [-0.0584, 0.2017, 0.7463, 0.6316];
    for (k, (&computed, &primer)) in q.iter().zip(&primer_q).enumerate() {
        checks.push(Check {
            label: format!("q{}  scalar-last (eq. A.4)", k + 1),
            computed,
            primer,
            tolerance: 0.5e-4,
        });
    }
    Ok(Example {
        title: "A.1  Euler (yaw 102°, pitch 20°, roll 14°) → DCM C_BN → quaternion",
        checks,
        note: Some(
            "q3² is the largest square, so the q3 branch of eq. 2.15 is used; the \
             scalar-last quaternion is Sextant's Hamilton q_nb reordered (x, y, z, w)."
                .to_string(),
        ),
    })
}

/// Appendix A.2: noise density → σ at a rate (eq. A.5–A.6); random walk → drift σ (eq. A.7–A.8).
fn noise_example() -> anyhow::Result<Example> {
    let density = GyroNoiseDensity::from_deg_per_s_per_sqrt_hz(0.01)?;
    let sigma = density.sigma_at(100.0)?;
    let arw = AngleRandomWalk::from_deg_per_sqrt_hr(0.03)?;
    let drift = arw.drift_after(100.0)?;
    Ok(Example {
        title: "A.2  Noise: density 0.01 °/s/√Hz at 100 Hz; ARW 0.03 °/√h over 100 s",
        checks: vec![
            Check {
                label: "σ at 100 Hz (°/s, eq. A.6)".to_string(),
                computed: sigma.deg_s(),
                primer: 0.1,
                tolerance: 0.05,
            },
            Check {
                label: "drift σ after 100 s (°, eq. A.8)".to_string(),
                computed: drift.deg(),
                primer: 0.005,
                tolerance: 0.0005,
            },
        ],
        note: Some(format!(
            "the same density is an ARW of {:.3} °/√h (√h = 60 √s).",
            density.deg_per_sqrt_hr()
        )),
    })
}

/// Appendix A.3: the line of best fit z = m t + b through seven points (eq. A.9–A.12).
fn least_squares_example() -> anyhow::Result<Example> {
    let t = [0.0, 2.0, 3.0, 4.0, 2.5, 5.0, 1.0];
    let z = [1.0, 1.5, 4.0, 3.0, 3.0, 4.0, 3.0];
    let h = OMatrix::<f64, U7, U2>::from_fn(|row, col| if col == 0 { t[row] } else { 1.0 });
    let y = OVector::<f64, U7>::from_column_slice(&z);
    let solution = linear_ls(&h, &y)?;
    let (m, b) = (solution.x[0], solution.x[1]);
    Ok(Example {
        title: "A.3  Linear least squares line of best fit z = m·t + b (eq. 2.36)",
        checks: vec![
            Check {
                label: "slope m".to_string(),
                computed: m,
                primer: 0.5,
                tolerance: 0.05,
            },
            Check {
                label: "intercept b".to_string(),
                computed: b,
                primer: 1.5,
                tolerance: 0.05,
            },
        ],
        note: Some(format!(
            "the exact solution is m = 1/2, b = 43/28 = {:.6}; the primer prints b rounded to \
             one decimal.",
            43.0 / 28.0
        )),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_value_agrees_with_the_primer() {
        let examples = examples().unwrap();
        assert_eq!(examples.iter().map(|e| e.checks.len()).sum::<usize>(), 21);
        for check in examples.iter().flat_map(|e| &e.checks) {
            assert!(check.passes(), "{check:?}");
        }
    }
}
