//! Automatic identification of the IEEE Std 952-1997 (Annex C) noise terms on an overlapping
//! Allan deviation curve of rate data.
//!
//! Method: every point gets the log-log slope of a least-squares line through it and its two
//! neighbours; a point is classed to the nearest of the slopes −1, −½, 0, +½, +1 when within
//! ±0.2 of it, else left unclassed (transition). Each term is searched only in the region of
//! the curve where its slope belongs: quantization (−1) and white rate noise (−½) left of the
//! curve's minimum, quantization before the white-noise run when there is one (short τ); rate
//! random walk (+½) and rate ramp (+1) right of the minimum (long τ). In its region the
//! longest run of consecutive points of the term's class — at least [`MIN_FIT_POINTS`]; ties
//! to the shorter τ — is fitted with a line of that fixed slope,
//! `log σ = log C + slope·log τ`, weighting each point by its EDF; a shorter run identifies
//! nothing. The term is read off the line:
//!
//! | term | slope | read | value |
//! |---|---|---|---|
//! | quantization Q | −1 | σ(√3 s) | `Q = C/√3` (unit·s) |
//! | white rate N (ARW / VRW) | −½ | σ(1 s) | `N = C` (unit·√s) |
//! | rate random walk K | +½ | σ(3 s) | `K = C·√3` (unit/√s) |
//! | rate ramp R | +1 | σ(√2 s) | `R = C·√2` (unit/s) |
//!
//! Every fitted term carries a confidence interval at the curve's level from the χ²
//! distribution with the largest EDF among its points (Greenhall & Riley's EDF, see
//! [`super::edf_greenhall`]): the points of one curve share their data, so their EDFs do not
//! add, and at long τ — where the rate random walk lives and few independent spans remain —
//! the interval is as wide as the best single point says.
//!
//! Bias instability is the curve's minimum divided by 0.664 (√(2 ln 2 / π), the flicker-noise
//! plateau), reported with the τ of the minimum; that τ serves as a first-order Gauss–Markov
//! correlation time for filter tuning (a heuristic: the GM deviation peaks near 1.9 T_c).

use super::{confidence, AllanCurve, AllanError, DeviationKind};
use crate::math::{abs, log10, powf, round, sqrt};

/// The fewest curve points a term is identified from.
pub const MIN_FIT_POINTS: usize = 4;

const DEG_PER_RAD: f64 = 180.0 / core::f64::consts::PI;
const STANDARD_GRAVITY_M_S2: f64 = 9.806_65;
/// Flicker-noise plateau factor: σ_min = 0.664·B (IEEE 952 Annex C).
const FLICKER_FACTOR: f64 = 0.664;
const CLASS_TOLERANCE: f64 = 0.2;

/// A fixed-slope line `σ(τ) = C·τ^slope` fitted to part of a curve, and the term read off it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FittedLine {
    /// Log-log slope (−1, −½, 0, ½ or 1).
    pub slope: f64,
    /// `C`: the line's deviation at τ = 1 s, in the input's rate unit.
    pub coefficient: f64,
    /// The noise coefficient in SI (see the module table): rad, rad/√s, rad/s, rad/s/√s,
    /// rad/s² for gyro data in rad/s.
    pub value: f64,
    /// Smallest τ of the points used, s.
    pub tau_min_s: f64,
    /// Largest τ of the points used, s.
    pub tau_max_s: f64,
    /// Number of curve points used (at least [`MIN_FIT_POINTS`]).
    pub n_points: usize,
    /// Lower end of the term's confidence interval (same unit as `value`).
    pub value_lo: f64,
    /// Upper end of the term's confidence interval.
    pub value_hi: f64,
    /// The EDF the interval is taken from (the largest of the points used).
    pub edf: f64,
}

impl FittedLine {
    /// The line's deviation at `tau_s`.
    pub fn at(&self, tau_s: f64) -> f64 {
        self.coefficient * powf(tau_s, self.slope)
    }
}

/// Bias instability read at the curve minimum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BiasInstability {
    /// `B = σ_min / 0.664`, in the input's rate unit.
    pub value: f64,
    /// The minimum deviation σ_min.
    pub deviation_min: f64,
    /// τ of the minimum, s (used as the bias correlation time).
    pub tau_s: f64,
    /// False when the minimum is the last point of the curve: the record was too short to see
    /// the bottom, and `value` is only an upper bound.
    pub is_interior_minimum: bool,
}

/// The noise terms found on one curve (`None`: no run of the term's slope was found).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseTerms {
    /// Quantization noise (slope −1).
    pub quantization: Option<FittedLine>,
    /// White rate noise: angle or velocity random walk (slope −½).
    pub white: Option<FittedLine>,
    /// Bias instability (minimum).
    pub bias_instability: Option<BiasInstability>,
    /// Rate random walk (slope +½).
    pub rate_random_walk: Option<FittedLine>,
    /// Rate ramp (slope +1).
    pub rate_ramp: Option<FittedLine>,
}

/// Gyro noise terms in datasheet units (input in rad/s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GyroDatasheet {
    /// Angle quantization, µrad.
    pub quantization_urad: Option<f64>,
    /// Angle random walk, °/√h.
    pub arw_deg_per_sqrt_hr: Option<f64>,
    /// Bias instability, °/h.
    pub bias_instability_deg_per_hr: Option<f64>,
    /// τ at the Allan minimum, s.
    pub bias_corr_time_s: Option<f64>,
    /// Rate random walk, °/h/√h.
    pub rrw_deg_per_hr_per_sqrt_hr: Option<f64>,
    /// Rate ramp, °/h².
    pub rate_ramp_deg_per_hr2: Option<f64>,
}

/// Accelerometer noise terms in datasheet units (input in m/s²).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AccelDatasheet {
    /// Velocity quantization, m/s.
    pub quantization_m_s: Option<f64>,
    /// Velocity random walk, m/s/√h.
    pub vrw_m_s_per_sqrt_hr: Option<f64>,
    /// Bias instability, mg (1 g = 9.80665 m/s²).
    pub bias_instability_mg: Option<f64>,
    /// τ at the Allan minimum, s.
    pub bias_corr_time_s: Option<f64>,
    /// Acceleration random walk, m/s²/√h.
    pub rrw_m_s2_per_sqrt_hr: Option<f64>,
    /// Acceleration ramp, m/s³.
    pub rate_ramp_m_s3: Option<f64>,
}

impl NoiseTerms {
    /// The terms in gyro datasheet units, for a curve of rate data in rad/s.
    pub fn gyro_datasheet(&self) -> GyroDatasheet {
        GyroDatasheet {
            quantization_urad: self.quantization.map(|l| l.value * 1e6),
            arw_deg_per_sqrt_hr: self.white.map(|l| l.value * DEG_PER_RAD * 60.0),
            bias_instability_deg_per_hr: self
                .bias_instability
                .map(|b| b.value * DEG_PER_RAD * 3600.0),
            bias_corr_time_s: self.bias_instability.map(|b| b.tau_s),
            rrw_deg_per_hr_per_sqrt_hr: self
                .rate_random_walk
                .map(|l| l.value * DEG_PER_RAD * 3600.0 * 60.0),
            rate_ramp_deg_per_hr2: self
                .rate_ramp
                .map(|l| l.value * DEG_PER_RAD * 3600.0 * 3600.0),
        }
    }

    /// The terms in accelerometer datasheet units, for a curve of data in m/s².
    pub fn accel_datasheet(&self) -> AccelDatasheet {
        AccelDatasheet {
            quantization_m_s: self.quantization.map(|l| l.value),
            vrw_m_s_per_sqrt_hr: self.white.map(|l| l.value * 60.0),
            bias_instability_mg: self
                .bias_instability
                .map(|b| b.value / STANDARD_GRAVITY_M_S2 * 1e3),
            bias_corr_time_s: self.bias_instability.map(|b| b.tau_s),
            rrw_m_s2_per_sqrt_hr: self.rate_random_walk.map(|l| l.value * 60.0),
            rate_ramp_m_s3: self.rate_ramp.map(|l| l.value),
        }
    }
}

/// Identifies the noise terms on an overlapping Allan deviation curve (see the module doc).
///
/// Errors: a curve of another kind, or with fewer than 3 points.
pub fn identify_noise(curve: &AllanCurve) -> Result<NoiseTerms, AllanError> {
    if curve.kind != DeviationKind::Overlapping {
        return Err(AllanError::BadGrid(
            "noise identification needs an overlapping Allan deviation curve",
        ));
    }
    let pts = &curve.points;
    if pts.len() < 3 {
        return Err(AllanError::CurveTooShort(pts.len()));
    }
    let lt: alloc::vec::Vec<f64> = pts.iter().map(|p| log10(p.tau_s)).collect();
    let ls: alloc::vec::Vec<f64> = pts.iter().map(|p| log10(p.deviation)).collect();
    let classes: alloc::vec::Vec<Option<i32>> = (0..pts.len())
        .map(|i| {
            let a = i.saturating_sub(1);
            let b = (i + 1).min(pts.len() - 1);
            let slope = regression_slope(&lt[a..=b], &ls[a..=b]);
            // Classes in half-slopes: −2 = −1, −1 = −½, 0, 1 = +½, 2 = +1.
            let half = round(slope * 2.0);
            if (-2.0..=2.0).contains(&half) && abs(slope - half / 2.0) <= CLASS_TOLERANCE {
                Some(half as i32)
            } else {
                None
            }
        })
        .collect();

    let (imin, pmin) = pts
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.deviation.total_cmp(&b.1.deviation))
        .ok_or(AllanError::CurveTooShort(0))?;
    let bias_instability = Some(BiasInstability {
        value: pmin.deviation / FLICKER_FACTOR,
        deviation_min: pmin.deviation,
        tau_s: pmin.tau_s,
        is_interior_minimum: imin + 1 < pts.len(),
    });

    let fit =
        |class: i32, region: core::ops::Range<usize>, read: fn(f64) -> f64| -> Option<FittedLine> {
            let (start, len) = longest_run(&classes, class, region)?;
            let slope = class as f64 / 2.0;
            let run = start..start + len;
            let (mut wsum, mut acc, mut edf) = (0.0, 0.0, 0.0f64);
            for i in run.clone() {
                let w = pts[i].edf;
                wsum += w;
                acc += w * (ls[i] - slope * lt[i]);
                edf = edf.max(w);
            }
            let coefficient = powf(10.0, acc / wsum);
            let (lo, hi) = confidence::interval(coefficient, edf, curve.confidence);
            Some(FittedLine {
                slope,
                coefficient,
                value: read(coefficient),
                tau_min_s: pts[start].tau_s,
                tau_max_s: pts[start + len - 1].tau_s,
                n_points: len,
                value_lo: read(lo),
                value_hi: read(hi),
                edf,
            })
        };

    // Short τ: left of the minimum; quantization before the white-noise run. Long τ: right of
    // the minimum.
    let white = fit(-1, 0..imin + 1, |c| c);
    let quantization_end = white.map_or(imin + 1, |w| {
        pts.iter()
            .position(|p| p.tau_s >= w.tau_min_s)
            .map_or(imin + 1, |i| i + 1)
    });
    Ok(NoiseTerms {
        quantization: fit(-2, 0..quantization_end, |c| c / sqrt(3.0)),
        white,
        bias_instability,
        rate_random_walk: fit(1, imin..pts.len(), |c| c * sqrt(3.0)),
        rate_ramp: fit(2, imin..pts.len(), |c| c * sqrt(2.0)),
    })
}

/// Least-squares slope of `y` on `x`.
fn regression_slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (xi, yi) in x.iter().zip(y) {
        sxy += (xi - mx) * (yi - my);
        sxx += (xi - mx) * (xi - mx);
    }
    if sxx > 0.0 {
        sxy / sxx
    } else {
        0.0
    }
}

/// `(start, length)` of the longest run (at least [`MIN_FIT_POINTS`]) of `class` within
/// `region`; ties to the earliest.
fn longest_run(
    classes: &[Option<i32>],
    class: i32,
    region: core::ops::Range<usize>,
) -> Option<(usize, usize)> {
    let end = region.end.min(classes.len());
    let classes = &classes[..end];
    let mut best: Option<(usize, usize)> = None;
    let mut i = region.start;
    while i < classes.len() {
        if classes[i] == Some(class) {
            let start = i;
            while i < classes.len() && classes[i] == Some(class) {
                i += 1;
            }
            let len = i - start;
            if len >= MIN_FIT_POINTS && best.is_none_or(|(_, l)| len > l) {
                best = Some((start, len));
            }
        } else {
            i += 1;
        }
    }
    best
}
