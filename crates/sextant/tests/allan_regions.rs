//! Noise terms are identified only from runs of at least `MIN_FIT_POINTS` points in the region
//! of the curve where their slope belongs; their fit range and EDF-based interval are reported.

use sextant::sensors::allan::{
    identify_noise, AllanCurve, AllanPoint, DeviationKind, NoiseExponent, MIN_FIT_POINTS,
};

/// A curve through (τ, σ) points, 10 per decade from τ = 0.01 s, with a flat EDF of 100.
fn curve(sigma: impl Fn(f64) -> f64, n: usize) -> AllanCurve {
    let points = (0..n)
        .map(|i| {
            let tau_s = 0.01 * 10f64.powf(i as f64 / 10.0);
            let d = sigma(tau_s);
            AllanPoint {
                tau_s,
                m: i + 1,
                deviation: d,
                n_terms: 1000,
                edf: 100.0 / (1.0 + i as f64),
                noise: NoiseExponent::WhiteRate,
                deviation_lo: 0.9 * d,
                deviation_hi: 1.1 * d,
            }
        })
        .collect();
    AllanCurve {
        kind: DeviationKind::Overlapping,
        tau0_s: 0.01,
        n_samples: 1_000_000,
        n_nan: 0,
        confidence: 0.683,
        points,
    }
}

#[test]
fn a_slope_minus_one_tail_at_long_tau_is_no_quantization() {
    // White noise N = 0.01 to τ = 100 s, a flat bottom, then a three-point drop of slope −1
    // at τ ≈ 3000 s (the shape of an accelerometer record with a few long-τ spans).
    let sigma = |t: f64| {
        if t < 100.0 {
            0.01 / t.sqrt()
        } else if t < 2000.0 {
            0.001
        } else {
            0.001 * 2000.0 / t
        }
    };
    let c = curve(sigma, 57);
    let terms = identify_noise(&c).unwrap();
    assert!(terms.quantization.is_none(), "{:?}", terms.quantization);
    let white = terms.white.expect("white noise");
    assert!((white.value / 0.01 - 1.0).abs() < 1e-9);
    assert!(white.n_points >= MIN_FIT_POINTS && white.tau_max_s < 100.0);
    assert!(white.value_lo < white.value && white.value < white.value_hi);
}

#[test]
fn short_runs_identify_nothing_and_rrw_lives_at_long_tau() {
    // Quantization for three points only, then white noise, the minimum, then a rate random
    // walk over a decade.
    let sigma = |t: f64| {
        let q = if t < 0.02 { 1e-4 / t } else { 0.0 };
        let w = 0.001 / t.sqrt();
        let k = 1e-5 * (t / 3.0).sqrt();
        q + w + k
    };
    let c = curve(sigma, 70);
    let terms = identify_noise(&c).unwrap();
    assert!(terms.quantization.is_none(), "{:?}", terms.quantization);
    let rrw = terms.rate_random_walk.expect("rate random walk");
    let tau_min = terms.bias_instability.unwrap().tau_s;
    assert!(rrw.n_points >= MIN_FIT_POINTS);
    assert!(
        rrw.tau_min_s > tau_min,
        "{rrw:?} starts before the minimum at {tau_min}"
    );
    // Few degrees of freedom at long τ: a wide interval.
    assert!(rrw.value_hi / rrw.value_lo > 1.1, "{rrw:?}");
}
