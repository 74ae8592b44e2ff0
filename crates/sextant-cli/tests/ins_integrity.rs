//! `sextant ins` integrity modes end to end: the spoofing detector on simulated drag-off
//! spoofs, clean seeds and the shared real data (its fixes file, and the single-point fixes of
//! its UBX log with the profile's and the datasheet's noise); the exclusion policy; gyrocompassing and its
//! refusal. bench/integrity/spoofing.py runs the longer version of the spoofing cases
//! (docs/gnss_ins.md gives its numbers).

mod common;

use common::{arg, json_of, scratch, sextant, stderr_of_failure, stdout_of};
use std::path::Path;

/// A drive of 20 s at rest, up to 15 m/s and 35 s straight (industrial IMU at 50 Hz, 10 Hz
/// GNSS at 30 % of the Table 3.3 errors), with `spoof` appended to the `[gnss]` table.
fn drive(spoof: &str) -> String {
    format!(
        "seed = 11\n[trajectory]\nstart_lat_deg = 47.3769\nstart_lon_deg = 8.5417\n\
         start_alt_m = 410.0\nstart_heading_deg = 30.0\n[imu]\ngrade = \"industrial\"\n\
         rate_hz = 50.0\n[gnss]\nrate_hz = 10.0\nerror_scale = 0.3\n{spoof}\n[[segment]]\n\
         type = \"hold\"\nduration_s = 20.0\n[[segment]]\ntype = \"accelerate\"\n\
         speed_m_s = 15.0\n[[segment]]\ntype = \"hold\"\nduration_s = 35.0\n"
    )
}

/// Start of the test spoof, s.
const SPOOF_START_S: f64 = 45.0;

/// A 0.5 m/s drag-off to the east from [`SPOOF_START_S`] to `end_s`.
fn drag_off(end_s: f64) -> String {
    format!(
        "[[gnss.spoofing]]\nstart_s = {SPOOF_START_S:?}\nend_s = {end_s:?}\ndrift_m_s = 0.5\n\
         azimuth_deg = 90.0"
    )
}

/// The times of the `spoofing_suspected` events in an events CSV.
fn suspected(events: &Path) -> Vec<f64> {
    std::fs::read_to_string(events)
        .unwrap()
        .lines()
        .filter(|l| l.contains(",spoofing_suspected,"))
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect()
}

/// `sextant ins --quiet` with `args`, writing `name`.csv and `name`_events.csv into `d`: the
/// times of its `spoofing_suspected` events.
fn ins_events(d: &Path, name: &str, args: &[&str]) -> Vec<f64> {
    let (nav, ev) = (
        d.join(format!("{name}.csv")),
        d.join(format!("{name}_events.csv")),
    );
    let mut all = vec!["ins", "--quiet", "-o", arg(&nav), "--events", arg(&ev)];
    all.extend(args);
    stdout_of(&all);
    suspected(&ev)
}

/// `sextant ins` with the car profile on the simulated run in `d`: the suspicion times.
fn ins_run(d: &Path) -> Vec<f64> {
    let (imu, gnss) = (d.join("imu.csv"), d.join("gnss.csv"));
    let args = [
        "--profile",
        "car",
        "--rate-hz",
        "10",
        "--imu",
        arg(&imu),
        "--gnss",
        arg(&gnss),
    ];
    ins_events(d, "nav", &args)
}

/// The input and output arguments of `sextant ins`.
fn files<'a>(imu: &'a Path, gnss: &'a Path, nav: &'a Path) -> [&'a str; 6] {
    ["--imu", arg(imu), "--gnss", arg(gnss), "-o", arg(nav)]
}

/// Simulates `runs` seeds of `scenario` into `dir`.
fn simulate(dir: &Path, scenario: &str, runs: usize) {
    let path = dir.join("scenario.toml");
    std::fs::write(&path, scenario).unwrap();
    let sim = dir.join("sim");
    stdout_of(&[
        "simulate",
        arg(&path),
        "-o",
        arg(&sim),
        "--runs",
        &runs.to_string(),
        "--quiet",
    ]);
}

#[test]
fn a_drag_off_spoof_is_detected_within_10_s_in_20_of_20_seeds_and_clean_seeds_raise_nothing() {
    let spoofed = scratch("integrity", "drag-off");
    simulate(&spoofed, &drive(&drag_off(60.0)), 20);
    let clean = scratch("integrity", "clean");
    simulate(&clean, &drive(""), 20);
    for k in 0..20 {
        let run = format!("sim/run_{k:03}");
        let t = ins_run(&spoofed.join(&run));
        assert!(
            t.iter().all(|&x| x >= SPOOF_START_S),
            "seed {k}: false alarm before the spoof: {t:?}"
        );
        let latency = t.first().map(|x| x - SPOOF_START_S);
        assert!(
            latency.is_some_and(|l| l <= 10.0),
            "seed {k}: spoof detected after {latency:?} s"
        );
        let t = ins_run(&clean.join(&run));
        assert!(t.is_empty(), "clean seed {k}: false alarm at {t:?}");
    }
}

#[test]
fn excluding_gnss_while_suspected_keeps_the_spoof_out_of_the_solution() {
    let d = scratch("integrity", "exclude");
    simulate(&d, &drive(&drag_off(1000.0)), 1);
    let sim = d.join("sim");
    let (imu, gnss, truth) = (
        sim.join("imu.csv"),
        sim.join("gnss.csv"),
        sim.join("truth.csv"),
    );
    let max_error = |policy: &str| {
        let nav = d.join(format!("{policy}.csv"));
        let mut args = vec![
            "ins",
            "--profile",
            "car",
            "--json",
            "--spoofing-policy",
            policy,
        ];
        args.extend(files(&imu, &gnss, &nav));
        args.extend(["--truth", arg(&truth)]);
        let v = json_of(&args);
        let excluded = v["spoofing_excluded"].as_u64().unwrap();
        (
            v["tables"]["filter"]["horizontal_max_m"].as_f64().unwrap(),
            excluded,
        )
    };
    let (flag, none) = max_error("flag");
    let (exclude, excluded) = max_error("exclude");
    assert_eq!(none, 0);
    // The last 10 s of the spoof: 0.5 m/s × 10 s = 5 m pulled off with `flag`; `exclude`
    // coasts on the IMU from the detection instead.
    assert!(excluded > 50, "{excluded} fixes excluded");
    assert!(
        exclude < 0.5 * flag,
        "max horizontal error {exclude} m excluding vs {flag} m flagging"
    );
}

#[test]
fn the_shared_real_walk_and_the_gnss_ins_sim_scenarios_raise_no_alarm() {
    let d = scratch("integrity", "real");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let walk = root.join("../shared/data/real/rtklibexplorer-walk_0827/sextant-csv");
    let (imu, gnss) = (walk.join("imu.csv"), walk.join("gnss.csv"));
    let walk_args = [
        "--profile",
        "pedestrian",
        "--imu",
        arg(&imu),
        "--gnss",
        arg(&gnss),
    ];
    let t = ins_events(&d, "walk", &walk_args);
    assert!(t.is_empty(), "walk: {t:?}");
    // Its single-point fixes from the receiver's log, the profile's noise and the datasheet's
    // (docs/gnss_ins.md, "Spoofing detection": a false alarm at 1756402329.0 s in both before
    // each part of the innovations was judged apart for the arming).
    let ubx = walk.join("../gnss_1730.ubx");
    let datasheet = [
        "--gyro-noise",
        "0.0038deg/s/rtHz",
        "--accel-noise",
        "70ug/rtHz",
    ];
    for (name, noise) in [
        ("walk_ubx", &[][..]),
        ("walk_ubx_datasheet", &datasheet[..]),
    ] {
        let args = [
            &["--profile", "pedestrian", "--lever-arm-m=0,0,0"][..],
            &["--imu", arg(&imu), "--gnss-raw", arg(&ubx)],
            noise,
        ]
        .concat();
        let t = ins_events(&d, name, &args);
        assert!(t.is_empty(), "{name}: {t:?}");
    }
    for s in ["dev_city_outage", "dev_climb_turns"] {
        let dir = root.join("../shared/data/gnss-ins-sim").join(s);
        let t = ins_events(&d, s, &["--rate-hz", "1", "--gnss-ins-sim", arg(&dir)]);
        assert!(t.is_empty(), "{s}: {t:?}");
    }
}

/// The shipped car drive through a tunnel (examples/scenarios/car_tunnel.toml, seed 1) has a
/// multipath burst of about 8 m for 5 s at t = 204.5 s (velocity unaffected), which raised
/// `spoofing_suspected` at 204.7 s until the CUSUM counted a correlated position error once
/// per second instead of once per fix (`SpoofingParams::position_decorrelation_s`).
#[test]
fn the_car_tunnel_drives_multipath_burst_is_no_spoof() {
    let d = scratch("integrity", "car_tunnel");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let shipped = std::fs::read_to_string(root.join("examples/scenarios/car_tunnel.toml")).unwrap();
    assert!(shipped.contains("\nseed = 42\n"));
    simulate(&d, &shipped.replace("\nseed = 42\n", "\nseed = 1\n"), 1);
    let sim = d.join("sim");
    let (imu, gnss) = (sim.join("imu.csv"), sim.join("gnss.csv"));
    let t = ins_events(&d, "car", &["--imu", arg(&imu), "--gnss", arg(&gnss)]);
    assert!(t.is_empty(), "car_tunnel seed 1: false alarm at {t:?}");
}

/// Five minutes and a little at rest (the solution covers the last seconds only: the run is
/// `--allow-partial`) at 45° latitude, yaw 30°: a navigation-grade IMU at
/// 100 Hz, GNSS at 1 Hz.
const STATIC_NAVIGATION: &str = "seed = 5\n[trajectory]\nstart_lat_deg = 45.0\n\
    start_lon_deg = 8.0\nstart_alt_m = 400.0\nstart_heading_deg = 30.0\n[imu]\n\
    grade = \"navigation\"\nrate_hz = 100.0\n[gnss]\nrate_hz = 1.0\n[[segment]]\n\
    type = \"hold\"\nduration_s = 305.0\n";

#[test]
fn gyrocompassing_a_navigation_grade_imu_and_refusing_a_consumer_one() {
    let d = scratch("integrity", "gyrocompass");
    simulate(&d, STATIC_NAVIGATION, 1);
    let sim = d.join("sim");
    let (imu, gnss, nav) = (sim.join("imu.csv"), sim.join("gnss.csv"), d.join("nav.csv"));
    let mut base = vec!["ins", "--no-mag", "--allow-partial", "--gyrocompass"];
    base.extend(files(&imu, &gnss, &nav));
    base.push("--imu-grade");
    let mut args = base.clone();
    args.extend(["navigation", "--json"]);
    let v = json_of(&args);
    assert_eq!(v["aligned"]["method"], "Gyrocompass");
    let text = std::fs::read_to_string(&nav).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let row: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|x| x.parse().unwrap_or(f64::NAN))
                .collect::<Vec<f64>>()
        })
        .find(|r| r[col("aligned")] == 1.0)
        .unwrap();
    let (yaw, sigma) = (row[col("yaw_deg")], row[col("sigma_yaw_deg")]);
    // Predicted: 0.01 °/h bias and 0.01 °/√h over 300 s against 15.04 °/h · cos 45°: 0.194°.
    assert!((sigma - 0.194).abs() < 0.005, "σ {sigma}°");
    assert!((yaw - 30.0).abs() < 2.0 * sigma, "yaw {yaw}° (σ {sigma}°)");
    // `sextant budget heading --gyrocompass` predicts the filter's σ from the same grade (the
    // filter's row is a few IMU samples after the alignment: its σ has grown a little).
    let budget = |grade| {
        let lat = ["--gyrocompass", "--lat-deg", "45", "--imu-grade", grade];
        [&["budget", "heading"][..], &lat].concat()
    };
    let b = json_of(&[&budget("navigation")[..], &["--json"]].concat());
    let predicted = b["gyrocompass_imu"]["heading_sigma_deg"].as_f64().unwrap();
    assert!((predicted - sigma).abs() < 1e-3, "{predicted}° vs {sigma}°");

    let mut args = base;
    args.push("consumer");
    let e = stderr_of_failure(&args);
    assert!(e.contains("gyrocompassing refused"), "{e}");
    assert!(!sextant(&args).status.success());
    // The budget refuses the same IMU with the filter's message.
    let e = stderr_of_failure(&budget("consumer"));
    assert!(e.contains("gyrocompassing refused"), "{e}");
}
