//! Helpers shared by the end-to-end tests of the `sextant` binary.
#![allow(dead_code)] // each test binary uses its own subset

use std::process::{Command, Output};

/// The flags of bench/tight/walk.py's runs on the shared walk: the pedestrian profile, the data
/// README's datasheet noise and lever arm.
pub const WALK_SETUP: [&str; 7] = [
    "--profile",
    "pedestrian",
    "--gyro-noise",
    "0.0038deg/s/rtHz",
    "--accel-noise",
    "70ug/rtHz",
    "--lever-arm-m=0,0,0",
];

/// Runs the real `sextant` executable with `args`.
pub fn sextant(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sextant"))
        .args(args)
        .output()
        .expect("the sextant binary runs")
}

/// Standard output of a run that must succeed.
pub fn stdout_of(args: &[&str]) -> String {
    let out = sextant(args);
    assert!(
        out.status.success(),
        "sextant {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8 output")
}

/// Standard output of a successful run, parsed as JSON.
pub fn json_of(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&stdout_of(args)).expect("valid JSON on stdout")
}

/// Standard error of a run that must fail.
pub fn stderr_of_failure(args: &[&str]) -> String {
    let out = sextant(args);
    assert!(!out.status.success(), "sextant {args:?} should have failed");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// A fresh scratch folder `sextant-<test>-<pid>-<name>` in the system's temporary directory.
pub fn scratch(test: &str, name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("sextant-{test}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch folder");
    d
}

/// A CSV as its header and rows of numbers (empty or unparsable cells NaN).
pub fn numeric_table(p: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(p).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|c| c.trim().parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (header, rows)
}

/// `p` as a command-line argument.
pub fn arg(p: &std::path::Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

/// A drive scenario at 100 Hz: 3 s at rest, up to 10 m/s, an optional 90° turn, then
/// `cruise_s` straight; `gnss` is the body of its `[gnss]` table.
pub fn drive_scenario(seed: u64, gnss: &str, turn: bool, cruise_s: f64) -> String {
    let turn = if turn {
        "[[segment]]\ntype = \"turn\"\nby_deg = 90.0\nradius_m = 60.0\n"
    } else {
        ""
    };
    format!(
        "seed = {seed}\n[trajectory]\nstart_lat_deg = 47.3769\nstart_lon_deg = 8.5417\n\
         start_alt_m = 410.0\nstart_heading_deg = 30.0\n[imu]\ngrade = \"industrial\"\n\
         rate_hz = 100.0\n[gnss]\n{gnss}\n[[segment]]\ntype = \"hold\"\nduration_s = 3.0\n\
         [[segment]]\ntype = \"accelerate\"\nspeed_m_s = 10.0\n{turn}[[segment]]\n\
         type = \"hold\"\nduration_s = {cruise_s:?}\n"
    )
}

/// Simulates `scenario` into `dir`/sim (the scenario file is `dir`/scenario.toml): the folder.
pub fn simulate_into(dir: &std::path::Path, scenario: &str) -> std::path::PathBuf {
    let path = dir.join("scenario.toml");
    std::fs::write(&path, scenario).expect("scenario written");
    let sim = dir.join("sim");
    stdout_of(&["simulate", arg(&path), "-o", arg(&sim)]);
    sim
}

/// Simulates `scenario` into `dir`/sim: its (imu.csv, gnss.csv).
pub fn simulated_drive(
    dir: &std::path::Path,
    scenario: &str,
) -> (std::path::PathBuf, std::path::PathBuf) {
    let sim = simulate_into(dir, scenario);
    (sim.join("imu.csv"), sim.join("gnss.csv"))
}
/// A short drive (hold, accelerate to 15 m/s, a 90° turn, hold) with an industrial IMU and
/// 10 Hz GNSS: a scenario small enough for the debug binary.
pub const SHORT_DRIVE: &str = r#"
seed = 3
[trajectory]
start_lat_deg = 47.3769
start_lon_deg = 8.5417
start_alt_m = 410.0
start_heading_deg = 30.0
[imu]
grade = "industrial"
rate_hz = 100.0
[gnss]
rate_hz = 10.0
[[segment]]
type = "hold"
duration_s = 5.0
[[segment]]
type = "accelerate"
speed_m_s = 15.0
[[segment]]
type = "turn"
by_deg = 90.0
radius_m = 100.0
[[segment]]
type = "hold"
duration_s = 5.0
"#;

/// Copies the CSV `src` to `dst` with `change(header, fields)` applied to every row's fields.
pub fn edit_csv_rows(
    src: &std::path::Path,
    dst: &std::path::Path,
    change: impl Fn(&[&str], &mut Vec<String>),
) {
    let text = std::fs::read_to_string(src).expect("CSV");
    let mut lines = text.lines();
    let header = lines.next().expect("header");
    let names: Vec<&str> = header.split(',').collect();
    let mut out = format!("{header}\n");
    for l in lines {
        let mut fields: Vec<String> = l.split(',').map(String::from).collect();
        change(&names, &mut fields);
        out += &fields.join(",");
        out.push('\n');
    }
    std::fs::write(dst, out).expect("CSV written");
}

/// Simulates `scenario` into `out` with `seed` (quietly).
pub fn simulate_seed(scenario: &std::path::Path, out: &std::path::Path, seed: u64) {
    stdout_of(&[
        "simulate",
        arg(scenario),
        "-o",
        arg(out),
        "--seed",
        &seed.to_string(),
        "--quiet",
    ]);
}

/// The (event, t_s, value; NaN without one) of a `sextant ins --json` summary's integrity
/// events whose names `keep` accepts.
pub fn integrity_events(
    json: &serde_json::Value,
    keep: impl Fn(&str) -> bool,
) -> Vec<(String, f64, f64)> {
    json["integrity_events"]
        .as_array()
        .expect("integrity_events")
        .iter()
        .filter_map(|e| {
            let name = e["event"].as_str()?;
            keep(name).then(|| {
                let t = e["t_s"].as_f64().expect("t_s");
                (name.to_string(), t, e["value"].as_f64().unwrap_or(f64::NAN))
            })
        })
        .collect()
}
