//! The attitude σ that `sextant ins` writes is honest for a self-aligned, self-mounted run:
//! over a few Monte Carlo runs of the car and walk scenarios of `bench/gnss-ins/nees.py`
//! (`bench/gnss-ins/nees_car.toml`, `nees_walk.toml`, with the filter configuration their
//! `# ins:` lines give), the attitude NEES of the σ columns against the simulator's truth
//! stays below the 95 % point of a consistent filter's average. It was about 500 when the
//! σ columns were those of the navigated frame alone, without the found mounting's
//! uncertainty (docs/gnss_ins.md, "Consistency and robustness"). The same holds for the
//! smoother's rows (`--smooth`), which fold in the smoothed covariance of the mounting and
//! its cross term with the attitude error (`bench/gnss-ins/nees.py --smooth`).

mod common;

use common::{arg as s, numeric_table as table};

/// Runs per scenario.
const RUNS: usize = 4;

/// The 97.5 % point of the average NEES of `RUNS` runs of a consistent filter,
/// χ²(0.975; 3·4) / 4 (`scipy.stats.chi2.ppf(0.975, 12) / 4`; Bar-Shalom, Li & Kirubarajan
/// 2001, section 5.4.2).
const HIGH: f64 = 5.83;

/// Well below a consistent filter's 2.5 % point χ²(0.025; 12) / 4 = 1.10: the σ is
/// conservative on these simulations (their flat roads and walker without side slip are
/// tighter than the road-bank and course priors of the mounting; nees.py measures 1.20 on
/// the car and 1.00 on the walk over 20 runs), and a σ inflated tenfold would fall under it.
const LOW: f64 = 0.3;

/// The filter configuration written in the scenario's `# ins:` comment lines.
fn ins_config(scenario: &str) -> String {
    scenario
        .lines()
        .filter_map(|l| l.strip_prefix("# ins:"))
        .map(|l| format!("{}\n", l.trim()))
        .collect()
}

/// Per epoch (1 Hz from 10 s after the alignment), the attitude NEES of one run of the
/// filter, or of the smoother with `smooth`: Σ over roll, pitch, yaw of (error / σ)².
fn attitude_nees(run: &std::path::Path, config: &std::path::Path, smooth: bool) -> Vec<f64> {
    let (imu, gnss, nav) = (
        run.join("imu.csv"),
        run.join("gnss.csv"),
        run.join("nav.csv"),
    );
    let mut args = vec![
        "ins",
        "--imu",
        s(&imu),
        "--gnss",
        s(&gnss),
        "--config",
        s(config),
        "-o",
        s(&nav),
        "--quiet",
    ];
    if smooth {
        args.push("--smooth");
    }
    common::stdout_of(&args);
    let (nh, nav) = table(&nav);
    let (th, truth) = table(&run.join("truth.csv"));
    let col = |h: &[String], name: &str| h.iter().position(|c| c == name).unwrap();
    let t0 = nav
        .iter()
        .find(|r| r[col(&nh, "lat_deg")].is_finite())
        .expect("aligned")[0];
    let at = |rows: &[Vec<f64>], t: f64| -> Vec<f64> {
        let k = rows.partition_point(|r| r[0] < t);
        rows[k.min(rows.len() - 1)].clone()
    };
    let end = nav.last().unwrap()[0].min(truth.last().unwrap()[0]) - 1.0;
    let mut out = Vec::new();
    let mut t = t0.ceil() + 10.0;
    while t < end {
        let (n, r) = (at(&nav, t), at(&truth, t));
        let mut nees = 0.0;
        for axis in ["roll", "pitch", "yaw"] {
            let e = n[col(&nh, &format!("{axis}_deg"))] - r[col(&th, &format!("{axis}_deg"))];
            let e = (e + 180.0).rem_euclid(360.0) - 180.0;
            nees += (e / n[col(&nh, &format!("sigma_{axis}_deg"))]).powi(2);
        }
        out.push(nees);
        t += 1.0;
    }
    out
}

/// Mean over the epochs of the average attitude NEES of `RUNS` runs of the scenario, of the
/// filter or (`smooth`) of the smoother.
fn mean_attitude_nees(name: &str, smooth: bool) -> f64 {
    let path = std::path::Path::new("../../bench/gnss-ins").join(format!("{name}.toml"));
    let pass = if smooth { "smoother" } else { "filter" };
    let dir = common::scratch("attitude-sigma", &format!("{name}-{pass}"));
    let config = dir.join("ins.toml");
    std::fs::write(
        &config,
        ins_config(&std::fs::read_to_string(&path).unwrap()),
    )
    .unwrap();
    let sim = dir.join("sim");
    common::stdout_of(&[
        "simulate",
        s(&path),
        "-o",
        s(&sim),
        "--seed",
        "1",
        "--runs",
        &RUNS.to_string(),
        "--quiet",
    ]);
    let runs: Vec<Vec<f64>> = (0..RUNS)
        .map(|k| attitude_nees(&sim.join(format!("run_{k:03}")), &config, smooth))
        .collect();
    let m = runs.iter().map(Vec::len).min().unwrap();
    assert!(m > 30, "{m} epochs");
    let avg: Vec<f64> = (0..m)
        .map(|i| runs.iter().map(|r| r[i]).sum::<f64>() / RUNS as f64)
        .collect();
    let mean = avg.iter().sum::<f64>() / m as f64;
    println!("{name} {pass}: mean attitude NEES {mean:.2} ({RUNS} runs, {m} epochs)");
    mean
}

/// Fails unless the mean attitude NEES of the scenario lies in [`LOW`, `HIGH`).
fn assert_honest(name: &str, smooth: bool) {
    let nees = mean_attitude_nees(name, smooth);
    assert!(
        (LOW..HIGH).contains(&nees),
        "{name} (smooth: {smooth}): attitude NEES {nees}"
    );
}

#[test]
fn car_attitude_sigma_is_honest() {
    assert_honest("nees_car", false);
}

#[test]
fn walk_attitude_sigma_is_honest() {
    assert_honest("nees_walk", false);
}

#[test]
fn car_smoother_attitude_sigma_is_honest() {
    assert_honest("nees_car", true);
}

#[test]
fn walk_smoother_attitude_sigma_is_honest() {
    assert_honest("nees_walk", true);
}
