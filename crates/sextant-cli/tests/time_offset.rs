//! `sextant ins --estimate-time-offset` end to end: a simulated car (consumer IMU, 5 Hz GNSS
//! with velocity, eight turns) whose IMU time tags are moved 100 ms late. The offset reported
//! in `--json` must be within 5 ms of 100 ms (measured: 98.0 ms, 1-σ 1.7 ms); without the flag
//! none is reported.

mod common;

use common::{arg, json_of, scratch, simulate_into};

/// The common drive (3 s at rest, 10 m/s, a 90° turn) with a consumer IMU, 5 Hz GNSS and seven
/// more turns, left and right.
fn scenario() -> String {
    let mut s =
        common::drive_scenario(11, "rate_hz = 5.0", true, 5.0).replace("industrial", "consumer");
    for by_deg in [-90.0, 120.0, -60.0, 90.0, -120.0, 60.0, -90.0] {
        s += &format!(
            "[[segment]]\ntype = \"turn\"\nby_deg = {by_deg:?}\nradius_m = 50.0\n\
             [[segment]]\ntype = \"hold\"\nduration_s = 5.0\n"
        );
    }
    s
}

const LAG_S: f64 = 0.1;

/// `src` with `add_s` added to the first column of every data row.
fn rewrite(src: &std::path::Path, dst: &std::path::Path, add_s: f64) {
    let text = std::fs::read_to_string(src).unwrap();
    let mut out = String::new();
    for (i, line) in text.lines().enumerate() {
        let mut cells: Vec<String> = line.split(',').map(str::to_string).collect();
        if i > 0 {
            let t: f64 = cells[0].parse().unwrap();
            cells[0] = format!("{:.6}", t + add_s);
        }
        out += &cells.join(",");
        out.push('\n');
    }
    std::fs::write(dst, out).unwrap();
}

fn offset_of(imu: &std::path::Path, gnss: &std::path::Path, out: &std::path::Path) -> f64 {
    let v = json_of(&[
        "ins",
        "--imu",
        arg(imu),
        "--gnss",
        arg(gnss),
        "--profile",
        "car",
        "--estimate-time-offset",
        "--json",
        "-o",
        arg(out),
    ]);
    let t = &v["time_offset"];
    assert!(t["sigma_s"].as_f64().unwrap() > 0.0, "{v}");
    println!("{t}");
    t["offset_s"].as_f64().unwrap()
}

#[test]
fn a_100_ms_offset_is_found_to_5_ms_and_reported_only_when_asked() {
    let dir = scratch("time-offset", "car");
    let sim = simulate_into(&dir, &scenario());
    let imu = dir.join("imu_late.csv");
    rewrite(&sim.join("imu.csv"), &imu, LAG_S);
    let gnss = sim.join("gnss.csv");
    let with_velocity = offset_of(&imu, &gnss, &dir.join("a.csv"));
    assert!((with_velocity - LAG_S).abs() <= 0.005, "{with_velocity}");
    // Without the flag no offset is reported.
    let v = json_of(&[
        "ins",
        "--imu",
        arg(&imu),
        "--gnss",
        arg(&gnss),
        "--profile",
        "car",
        "--json",
        "-o",
        arg(&dir.join("c.csv")),
    ]);
    assert!(v.get("time_offset").is_none(), "{v}");
}
