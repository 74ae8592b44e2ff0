//! Noise identification on simulated static gyro data with known ARW, a Gauss–Markov bias and
//! rate random walk; and the filter noise configuration written from it.

use rand::{rngs::StdRng, SeedableRng};
use rand_distr::{Distribution, Normal};
use sextant::sensors::allan::{
    allan_deviation, identify_noise, DeviationKind, GyroDatasheet, ImuNoiseConfig, NoiseTerms,
    TauGrid,
};

const TAU0_S: f64 = 0.01;
/// True angle random walk, rad/√s (≈ 3.44 °/√h).
const ARW: f64 = 1e-3;
/// True rate random walk, rad/s/√s.
const RRW: f64 = 1e-3;

fn simulate(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = StdRng::seed_from_u64(seed);
    let unit = Normal::new(0.0, 1.0).unwrap();
    let white_sigma = ARW / TAU0_S.sqrt();
    let rrw_step = RRW * TAU0_S.sqrt();
    // First-order Gauss–Markov bias: σ_b = 3e-4 rad/s, T_c = 1 s.
    let phi = (-TAU0_S / 1.0f64).exp();
    let gm_drive = 3e-4 * (1.0 - phi * phi).sqrt();
    let (mut walk, mut gm) = (0.0, 0.0);
    (0..n)
        .map(|_| {
            walk += rrw_step * unit.sample(&mut rng);
            gm = phi * gm + gm_drive * unit.sample(&mut rng);
            0.01 + white_sigma * unit.sample(&mut rng) + walk + gm
        })
        .collect()
}

fn identify(n: usize, seed: u64) -> NoiseTerms {
    let data = simulate(n, seed);
    let curve = allan_deviation(
        &data,
        TAU0_S,
        DeviationKind::Overlapping,
        &TauGrid::PerDecade(10),
        0.683,
    )
    .unwrap();
    identify_noise(&curve).unwrap()
}

fn check(terms: &NoiseTerms, tol: f64) {
    let white = terms.white.expect("ARW found");
    let rrw = terms.rate_random_walk.expect("RRW found");
    assert!(
        (white.value / ARW - 1.0).abs() < tol,
        "ARW {} vs {ARW}",
        white.value
    );
    assert!(
        (rrw.value / RRW - 1.0).abs() < tol,
        "RRW {} vs {RRW}",
        rrw.value
    );
    assert!(
        white.tau_max_s < 1.0 && rrw.tau_min_s > 2.0,
        "{white:?} {rrw:?}"
    );
    assert!((white.at(1.0) - white.coefficient).abs() < 1e-15);
    let bi = terms.bias_instability.unwrap();
    assert!(bi.is_interior_minimum);
    assert!(bi.tau_s > 0.5 && bi.tau_s < 10.0, "{bi:?}");
    assert!((bi.value - bi.deviation_min / 0.664).abs() < 1e-15);
}

#[test]
fn arw_and_rrw_within_10_percent_on_a_short_record() {
    // 5.6 h at 100 Hz.
    check(&identify(2_000_000, 7), 0.10);
}

#[test]
#[ignore = "long record (2e7 samples): run with --ignored in release"]
fn arw_and_rrw_within_6_percent_on_a_long_record() {
    // The +½ run starts inside the transition from the Gauss–Markov bump, which biases the
    // RRW fit high by a few percent (4.4 % with this seed); ARW is within 0.5 %.
    check(&identify(20_000_000, 11), 0.06);
}

#[test]
fn datasheet_units_and_toml() {
    let terms = identify(200_000, 3);
    let g = terms.gyro_datasheet();
    let arw = g.arw_deg_per_sqrt_hr.unwrap();
    assert!((arw - terms.white.unwrap().value * 180.0 / std::f64::consts::PI * 60.0).abs() < 1e-12);
    let bi = g.bias_instability_deg_per_hr.unwrap();
    let bi_si = terms.bias_instability.unwrap().value;
    assert!((bi - bi_si * 3600.0 * 180.0 / std::f64::consts::PI).abs() < 1e-9);
    let a = terms.accel_datasheet();
    assert!((a.bias_instability_mg.unwrap() - bi_si / 9.80665 * 1e3).abs() < 1e-12);
    assert!((a.vrw_m_s_per_sqrt_hr.unwrap() - terms.white.unwrap().value * 60.0).abs() < 1e-15);

    let cfg = ImuNoiseConfig::from_axes(&[terms, terms], &[terms]);
    let toml = cfg.to_toml();
    assert!(toml.starts_with("[imu.noise]\n"));
    // Values are unit strings the datasheet parser reads back to the same SI value.
    let value = |key: &str| {
        let line = toml
            .lines()
            .find(|l| l.starts_with(&format!("{key} = \"")))
            .unwrap_or_else(|| panic!("no {key} in {toml}"));
        let text = line.split(" = ").nth(1).unwrap().trim_matches('"');
        sextant::sensors::quantity::parse_quantity(text).unwrap()
    };
    match value("gyro_noise") {
        sextant::sensors::quantity::Quantity::GyroDensity(d) => {
            let want = terms.white.unwrap().value;
            assert!((d.si() / want - 1.0).abs() < 1e-6, "{} vs {want}", d.si());
        }
        q => panic!("gyro_noise is {q:?}"),
    }
    match value("accel_bias_instability") {
        sextant::sensors::quantity::Quantity::Acceleration { m_s2 } => {
            assert!((m_s2 / bi_si - 1.0).abs() < 1e-6)
        }
        q => panic!("accel_bias_instability is {q:?}"),
    }
    assert!(matches!(
        value("gyro_bias_corr_time"),
        sextant::sensors::quantity::Quantity::Time { .. }
    ));
}

#[test]
fn worst_axis_and_missing_terms_in_toml() {
    let x = GyroDatasheet {
        arw_deg_per_sqrt_hr: Some(0.1),
        bias_instability_deg_per_hr: Some(2.0),
        bias_corr_time_s: Some(50.0),
        ..Default::default()
    };
    let y = GyroDatasheet {
        arw_deg_per_sqrt_hr: Some(0.25),
        bias_instability_deg_per_hr: Some(5.0),
        bias_corr_time_s: Some(20.0),
        ..Default::default()
    };
    use sextant::sensors::allan::SensorNoise;
    let cfg = ImuNoiseConfig {
        gyro: GyroDatasheet::worst_axis(&[x, y]),
        accel: None,
    };
    assert_eq!(
        cfg.to_toml(),
        "[imu.noise]\n\
         # From overlapping Allan deviation (IEEE 952 terms); worst axis.\n\
         gyro_noise = \"4.166667e-3 deg/s/rtHz\"\n\
         gyro_bias_instability = \"5.000000e0 deg/h\"\n\
         gyro_bias_corr_time = \"2.000000e1 s\"\n\
         # gyro_rate_random_walk: not identified on this record\n\
         # gyro_quantization: not identified on this record\n\
         # gyro_rate_ramp: not identified on this record\n"
    );
}
