//! Monte Carlo check of the INS budget: static free-inertial runs of the primer's single-axis
//! error model (eq. 3.2 and 3.9, integrated numerically, not in closed form) against the
//! budget's 1-σ.
//!
//! Independent of the project's simulator and strapdown INS, each run
//! integrates eq. 3.9 itself: a gyro bias b_g ~ N(0, in-run stability²) and accel bias
//! b_a ~ N(0, in-run stability²) are drawn once per run; white gyro and accel noise of the
//! grade's ARW / VRW are drawn every step; the tilt error θ integrates the gyro error, the
//! velocity error integrates b_a + η_a + g sin θ (horizontal) or b_a + η_a + g (1 − cos θ)
//! (vertical), the position error integrates the velocity error (trapezoidal rule).

use rand::rngs::StdRng;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use sextant::budget::ins::{Channel, Grade, ImuSpec, InsBudget, RandomWalkModel};
use sextant::sensors::units::G0_M_S2;

const RUNS: usize = 200;
const T_END_S: f64 = 60.0;
const DT_S: f64 = 0.05;

/// RMS position error at `T_END_S` over `RUNS` seeded runs.
fn monte_carlo_rms(spec: &ImuSpec, channel: Channel, seed: u64) -> f64 {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut n = || -> f64 { StandardNormal.sample(&mut rng) };
    let steps = (T_END_S / DT_S).round() as usize;
    let (arw, vrw) = (spec.arw.si(), spec.vrw.si());
    let sqrt_dt = DT_S.sqrt();
    let mut sum_sq = 0.0;
    for _ in 0..RUNS {
        let bg = spec.gyro_bias.si() * n();
        let ba = spec.accel_bias.si() * n();
        let (mut theta, mut v, mut p) = (0.0f64, 0.0f64, 0.0f64);
        for _ in 0..steps {
            // Eq. 3.2/3.3 static: θ̇ = b_g + η_g; the white noise integrates to ARW √dt N(0,1).
            let theta_next = theta + bg * DT_S + arw * sqrt_dt * n();
            let leak = |th: f64| match channel {
                Channel::Horizontal => G0_M_S2 * th.sin(),
                Channel::Vertical => G0_M_S2 * (1.0 - th.cos()),
            };
            // Eq. 3.9/3.11: v̇ = b_a + η_a + gravity leak.
            let v_next =
                v + ba * DT_S + vrw * sqrt_dt * n() + 0.5 * (leak(theta) + leak(theta_next)) * DT_S;
            // Eq. 3.15.
            p += 0.5 * (v + v_next) * DT_S;
            theta = theta_next;
            v = v_next;
        }
        sum_sq += p * p;
    }
    (sum_sq / RUNS as f64).sqrt()
}

#[test]
fn position_spread_at_60_s_matches_the_budget_for_every_grade() {
    for (i, grade) in Grade::ALL.iter().enumerate() {
        let spec = grade.spec();
        for channel in Channel::ALL {
            let mc = monte_carlo_rms(&spec, channel, 1000 + i as u64);
            let budget = InsBudget::new(spec)
                .errors_at(T_END_S, channel)
                .unwrap()
                .rss()
                .position_m;
            let rel = mc / budget - 1.0;
            assert!(
                rel.abs() < 0.2,
                "{} {}: Monte Carlo {mc} m vs budget 1-σ {budget} m ({:+.1} %)",
                grade.name(),
                channel.name(),
                100.0 * rel
            );
            eprintln!("{} {}: {:+.1} %", grade.name(), channel.name(), 100.0 * rel);
            // Tighter than the 20 %: 200 runs estimate σ to about ±5 %.
            assert!(
                rel.abs() < 0.1,
                "{} {}: {rel}",
                grade.name(),
                channel.name()
            );
        }
    }
}

#[test]
fn table_3_1_linear_sum_is_a_bound_not_the_one_sigma() {
    let spec = Grade::Consumer.spec();
    let mc = monte_carlo_rms(&spec, Channel::Horizontal, 7);
    let sum = InsBudget::new(spec)
        .with_random_walk_model(RandomWalkModel::Primer)
        .errors_at(T_END_S, Channel::Horizontal)
        .unwrap()
        .linear_sum()
        .position_m;
    // 395 m printed as "400 m" vs a 1-σ spread of about 250 m.
    assert!(sum > 1.4 * mc, "linear sum {sum} m, Monte Carlo {mc} m");
}

#[test]
fn angle_random_walk_coefficient_is_one_over_root_twenty() {
    // ARW alone (navigation grade ARW, everything else zero): the spread of the doubly
    // integrated gravity leak follows g ARW t^{5/2}/√20, not the primer's 4/15 (19 % larger).
    let spec = ImuSpec::from_datasheet(0.0, 0.0, 0.0, 0.01).unwrap();
    let mc = monte_carlo_rms(&spec, Channel::Horizontal, 99);
    let at = |m: RandomWalkModel| {
        InsBudget::new(spec)
            .with_random_walk_model(m)
            .errors_at(T_END_S, Channel::Horizontal)
            .unwrap()
            .rss()
            .position_m
    };
    let stochastic = at(RandomWalkModel::Stochastic);
    let primer = at(RandomWalkModel::Primer);
    assert!((mc / stochastic - 1.0).abs() < 0.08, "{mc} vs {stochastic}");
    assert!(primer / mc - 1.0 > 0.1, "{primer} vs {mc}");
}
