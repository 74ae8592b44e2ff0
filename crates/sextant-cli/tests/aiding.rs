//! `sextant ins --aiding` through a GNSS outage on the shipped aiding scenarios (simulate →
//! ins, as a user runs them, with the configurations of bench/aiding/), held to the limits the
//! project set for aided navigation: the horizontal error during the outage at most 0.5 % of
//! the distance travelled in it with an odometer (car, NHC, 300 s) and with a DVL (dive), 2 %
//! with airspeed (UAV, 120 s, 5 m/s wind) and the wind to 0.5 m/s. To stay quick in a debug
//! build the IMUs run at 50 Hz and the dive's survey legs are shortened (100 s instead of
//! 280 s); bench/aiding/run.sh runs the scenarios as shipped over several seeds.
//!
//! The errors are computed here from the written nav.csv against the simulator's truth.csv
//! (truth interpolated linearly to each row, north/east on the local WGS84 radii).

mod common;

use std::path::{Path, PathBuf};

use common::{json_of, scratch, sextant, stdout_of};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Rows of `t_s, lat_deg, lon_deg, alt_m` of a navigation or truth CSV (rows without a
/// solution skipped).
fn positions(path: &Path) -> Vec<[f64; 4]> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let idx = [col("t_s"), col("lat_deg"), col("lon_deg"), col("alt_m")];
    lines
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let v = idx.map(|i| f[i].parse::<f64>().unwrap_or(f64::NAN));
            v.iter().all(|x| x.is_finite()).then_some(v)
        })
        .collect()
}

/// North and east metres from `a` to `b` (degrees) on the WGS84 radii at `a`.
fn ne_m(a: &[f64; 4], b: &[f64; 4]) -> (f64, f64) {
    let e2 = 6.694_379_990_14e-3;
    let lat = a[1].to_radians();
    let w = (1.0 - e2 * lat.sin().powi(2)).sqrt();
    let (rm, rn) = (6_378_137.0 * (1.0 - e2) / w.powi(3), 6_378_137.0 / w);
    (
        (b[1] - a[1]).to_radians() * rm,
        (b[2] - a[2]).to_radians() * rn * lat.cos(),
    )
}

/// The largest horizontal error in `[t0, t1]` and the distance travelled then, m.
fn outage_error(nav: &Path, truth: &Path, t0: f64, t1: f64) -> (f64, f64) {
    let truth = positions(truth);
    let mut worst: f64 = 0.0;
    for n in positions(nav).iter().filter(|n| n[0] >= t0 && n[0] <= t1) {
        let i = truth.partition_point(|r| r[0] < n[0]);
        if i == 0 || i >= truth.len() {
            continue;
        }
        let (a, b) = (&truth[i - 1], &truth[i]);
        let w = (n[0] - a[0]) / (b[0] - a[0]);
        let r = [
            n[0],
            a[1] + (b[1] - a[1]) * w,
            a[2] + (b[2] - a[2]) * w,
            0.0,
        ];
        let (dn, de) = ne_m(&r, n);
        worst = worst.max(dn.hypot(de));
    }
    let inside: Vec<&[f64; 4]> = truth.iter().filter(|r| r[0] >= t0 && r[0] <= t1).collect();
    let dist = inside
        .windows(2)
        .map(|p| {
            let (dn, de) = ne_m(p[0], p[1]);
            dn.hypot(de)
        })
        .sum();
    (worst, dist)
}

/// Simulates the scenario `name` (its text passed through `edit`) and runs `sextant ins
/// --aiding` over it with GNSS dropped in `window`; the run's folder and JSON summary.
fn navigate(
    name: &str,
    profile: &str,
    window: &str,
    edit: impl Fn(String) -> String,
) -> (PathBuf, serde_json::Value) {
    let dir = scratch("aiding", name);
    let scenario = dir.join(format!("{name}.toml"));
    let text = std::fs::read_to_string(repo().join(format!("examples/scenarios/{name}.toml")));
    std::fs::write(&scenario, edit(text.unwrap())).unwrap();
    let sim = dir.join("sim");
    stdout_of(&[
        "simulate",
        scenario.to_str().unwrap(),
        "-o",
        sim.to_str().unwrap(),
        "--quiet",
    ]);
    let p = |f: &str| sim.join(f).to_str().unwrap().to_string();
    let config = repo().join(format!("bench/aiding/ins_{name}.toml"));
    let summary = json_of(&[
        "ins",
        "--imu",
        &p("imu.csv"),
        "--gnss",
        &p("gnss.csv"),
        "--aiding",
        &p("aiding.csv"),
        "--profile",
        profile,
        "--config",
        config.to_str().unwrap(),
        "--drop-gnss",
        window,
        "--rate-hz",
        "5",
        "-o",
        &p("nav.csv"),
        "--json",
    ]);
    (sim, summary)
}

fn at_50_hz(s: String) -> String {
    s.replace("rate_hz = 100.0", "rate_hz = 50.0")
}

#[test]
fn odometer_and_nhc_bridge_a_300_s_outage_within_half_a_percent() {
    let (sim, summary) = navigate("car_odometer", "car", "220:520", at_50_hz);
    let (err, dist) = outage_error(&sim.join("nav.csv"), &sim.join("truth.csv"), 220.0, 520.0);
    let pct = 100.0 * err / dist;
    assert!(dist > 3000.0, "distance in the outage {dist} m");
    assert!(
        pct <= 0.5,
        "odometer: {err:.1} m over {dist:.0} m = {pct:.3} %"
    );
    let a = &summary["aiding"];
    assert!(a["odometer"]["used"].as_u64().unwrap() > 4000, "{a}");
    // The simulated odometer's scale factor is 3000 ppm.
    let k = a["estimates"]["odometer_scale"].as_f64().unwrap();
    assert!((k - 3e-3).abs() < 5e-4, "odometer scale factor {k}");
}

#[test]
fn airspeed_learns_the_wind_and_bridges_a_120_s_outage_within_two_percent() {
    let (sim, summary) = navigate("uav_wind", "uav", "240:360", at_50_hz);
    let (err, dist) = outage_error(&sim.join("nav.csv"), &sim.join("truth.csv"), 240.0, 360.0);
    let pct = 100.0 * err / dist;
    assert!(dist > 1500.0, "distance in the outage {dist} m");
    assert!(
        pct <= 2.0,
        "airspeed: {err:.1} m over {dist:.0} m = {pct:.3} %"
    );
    // The scenario's wind: 3 m/s north, 4 m/s east (5 m/s).
    let w = &summary["aiding"]["estimates"]["wind_ne_m_s"];
    let (wn, we) = (w[0].as_f64().unwrap(), w[1].as_f64().unwrap());
    let werr = (wn - 3.0).hypot(we - 4.0);
    assert!(
        werr <= 0.5,
        "wind ({wn:.2}, {we:.2}) m/s: {werr:.2} m/s off"
    );
}

#[test]
fn dvl_bridges_a_dive_within_half_a_percent() {
    let short = |s: String| s.replace("duration_s = 280.0", "duration_s = 100.0");
    let (sim, summary) = navigate("auv_dvl", "boat", "150:9999", short);
    // The outage ends when the vehicle is back at the surface.
    let truth = positions(&sim.join("truth.csv"));
    let surfaced = truth
        .iter()
        .find(|r| r[0] > 300.0 && r[3] > -0.01)
        .map(|r| r[0])
        .unwrap();
    let (err, dist) = outage_error(
        &sim.join("nav.csv"),
        &sim.join("truth.csv"),
        150.0,
        surfaced,
    );
    let pct = 100.0 * err / dist;
    assert!(dist > 1500.0, "distance in the dive {dist} m");
    assert!(pct <= 0.5, "DVL: {err:.1} m over {dist:.0} m = {pct:.3} %");
    let a = &summary["aiding"];
    assert!(a["dvl"]["used"].as_u64().unwrap() > 4000, "{a}");
    assert_eq!(a["odometer"]["delivered"].as_u64(), Some(0));
}

#[test]
fn a_bad_aiding_file_names_file_line_and_column() {
    let dir = scratch("aiding", "bad");
    let imu = dir.join("imu.csv");
    let mut text =
        String::from("t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n");
    for k in 1..=50 {
        text += &format!("{},0,0,0,0,0,-9.8\n", k as f64 * 0.01);
    }
    std::fs::write(&imu, text).unwrap();
    let bad = dir.join("aiding.csv");
    std::fs::write(&bad, "t_s,odometer_m_s\n0.0,1.0\n0.1,fast\n").unwrap();
    let out = sextant(&[
        "ins",
        "--imu",
        imu.to_str().unwrap(),
        "--aiding",
        bad.to_str().unwrap(),
        "-o",
        dir.join("nav.csv").to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("aiding.csv:3") && e.contains("odometer_m_s") && e.contains("fast"),
        "{e}"
    );
    assert!(
        !dir.join("nav.csv").exists(),
        "no output after a failed run"
    );
}
