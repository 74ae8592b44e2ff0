//! `sextant simulate` with `[gnss_raw.base]` and `[gnss_raw.second_antenna]` into `sextant rtk`,
//! a reduced version of bench/rtk/sim.sh (one seed, 120 s, no slips or half cycles; the
//! bench's 20 seeds and their numbers are in bench/rtk/sim_results.md):
//!
//! * the RINEX files are written and `rtk` reads them as they are (base position from the
//!   base file's header, as the bench takes it);
//! * a 1 m moving baseline (second antenna 1 m ahead): `rtk --mode moving-base --heading-out`
//!   writes a heading CSV that `sextant_io::nav_input::HeadingCsvReader` (the reader of
//!   `sextant ins --heading`) reads; its fixed headings agree with the truth yaw within 0.5°
//!   RMS, and the reported σ is about carrier-phase σ over the length (eq. 1.5: a few mm over
//!   1 m, between 0.05° and 1°);
//! * a half-cycle flag (LLI bit 1) in the files: those phases are skipped, so no epoch is
//!   fixed before the half cycles resolve.

mod common;

use std::path::Path;

use common::{arg, json_of, scratch, simulate_into, stdout_of};
use sextant_io::nav_input::{HeadingCsvReader, RecordSource};

const SCENARIO: &str = r#"seed = 2
[trajectory]
start_lat_deg = 35.1656
start_lon_deg = 139.6134
start_alt_m = 70.0
start_heading_deg = 60.0
start_speed_m_s = 0.0
[imu]
grade = "industrial"
rate_hz = 10.0
[gnss_raw]
rate_hz = 1.0
constellations = ["GPS"]
bands = [1, 2]
start_gps_week = 1316
start_gps_sow = 518400.0
ionosphere = true
troposphere = true
multipath_sigma_m = 0.2
multipath_tau_s = 5.0
half_cycle_s = 4.0
[gnss_raw.base]
offset_ned_m = [300.0, 400.0, 0.0]
[gnss_raw.second_antenna]
lever_arm_b_m = [1.0, 0.0, 0.0]
[[segment]]
type = "hold"
duration_s = 20.0
[[segment]]
type = "accelerate"
speed_m_s = 10.0
[[segment]]
type = "turn"
by_deg = 90.0
radius_m = 60.0
[[segment]]
type = "hold"
duration_s = 60.0
"#;

/// The arguments of `sextant rtk`, kinematic, on the simulated folder `sim` into `out`, with
/// the base position from the base file's header (as the bench takes it) and `flag`.
fn kinematic_args(sim: &Path, out: &Path, flag: &str) -> Vec<String> {
    let base_header = std::fs::read_to_string(sim.join("base.obs")).unwrap();
    let base: Vec<&str> = base_header
        .lines()
        .find(|l| l.contains("APPROX POSITION XYZ"))
        .unwrap()
        .split_whitespace()
        .take(3)
        .collect();
    let path = |p: &Path| arg(p).to_string();
    vec![
        "rtk".into(),
        "--rover".into(),
        path(&sim.join("rover.obs")),
        "--base".into(),
        path(&sim.join("base.obs")),
        format!("--base-pos={}", base.join(",")),
        "--nav".into(),
        path(&sim.join("nav.rnx")),
        "-o".into(),
        path(out),
        flag.into(),
    ]
}

/// `args` as string slices.
fn refs(args: &[String]) -> Vec<&str> {
    args.iter().map(String::as_str).collect()
}

/// Column `name` of a CSV header.
fn col(header: &str, name: &str) -> usize {
    header
        .split(',')
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

#[test]
fn simulated_moving_baseline_heading_reads_into_ins() {
    let dir = scratch("rtk_sim", "compass");
    let sim = simulate_into(&dir, SCENARIO);
    for f in ["rover.obs", "base.obs", "antenna2.obs", "nav.rnx"] {
        assert!(sim.join(f).exists(), "{f}");
    }
    let out = dir.join("rtk.csv");
    let kin = json_of(&refs(&kinematic_args(&sim, &out, "--json")));
    let ttff = kin["time_to_first_fix_s"].as_f64().expect("a fix");
    assert!(
        ttff >= 4.0,
        "fixed at {ttff} s, before the half cycles resolve"
    );
    let heading = dir.join("heading.csv");
    let mb = json_of(&[
        "rtk",
        "--rover",
        arg(&sim.join("antenna2.obs")),
        "--base",
        arg(&sim.join("rover.obs")),
        "--mode",
        "moving-base",
        "--nav",
        arg(&sim.join("nav.rnx")),
        "-o",
        arg(&dir.join("mb.csv")),
        "--heading-out",
        arg(&heading),
        "--json",
    ]);
    let epochs = mb["epochs"].as_u64().unwrap();
    let fixed = mb["fixed"].as_u64().unwrap();
    assert!(fixed * 2 >= epochs, "{fixed} of {epochs} fixed");
    // Truth yaw at the heading epochs (truth at 10 Hz from scenario time 0 = first epoch).
    let truth = std::fs::read_to_string(sim.join("truth.csv")).unwrap();
    let mut lines = truth.lines();
    let yaw_col = col(lines.next().unwrap(), "yaw_deg");
    let yaw: Vec<f64> = lines
        .map(|l| l.split(',').nth(yaw_col).unwrap().parse().unwrap())
        .collect();
    // Scenario time 0 is the first row's epoch (valid or not; the reader skips invalid ones).
    let text = std::fs::read_to_string(&heading).unwrap();
    let first = text.lines().nth(1).unwrap().split(',').next().unwrap();
    let t0 = first.parse::<f64>().unwrap().floor();
    let mut reader = HeadingCsvReader::open(&heading).unwrap();
    let (mut n, mut sq, mut sigma_sq) = (0usize, 0.0, 0.0);
    while let Some(r) = reader.next_record().unwrap() {
        let k = ((r.t_s - t0) * 10.0).round() as usize;
        let e = (r.heading_rad.to_degrees() - yaw[k] + 540.0).rem_euclid(360.0) - 180.0;
        sq += e * e;
        sigma_sq += r.sigma_heading_rad.to_degrees().powi(2);
        assert!(r.pitch_rad.is_some());
        n += 1;
    }
    assert_eq!(n as u64, fixed, "one valid heading per fixed epoch");
    let rms = (sq / n as f64).sqrt();
    let sigma = (sigma_sq / n as f64).sqrt();
    assert!(rms < 0.5, "heading RMS {rms}°");
    assert!((0.05..1.0).contains(&sigma), "σ RMS {sigma}°");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Rows of a CSV file as (header, rows of fields).
fn csv_rows(path: &std::path::Path) -> (String, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse::<f64>().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (header, rows)
}

/// (seed, fewest fixed epochs): two of the held-out seeds 11–20 on which bench/rtk/sim.sh
/// finds no wrong fix (334 and 354 of 502 fixed there; other seeds still have some, see
/// bench/rtk/sim_results.md), so this guards what works against regressions.
const SEEDS: [(u64, usize); 2] = [(11, 300), (15, 320)];

/// The bench's car (bench/rtk/sim_car_base.toml: base 5 km away, GPS L1 + L2, about 10 cycle
/// slips per receiver, half cycles, 1 ppm ionospheric gradient, code multipath 0.5 m with
/// τ = 30 s), [`SEEDS`], kinematic: no fixed epoch more than 0.10 m from the truth (the
/// bench's wrong-fix rule) and at least the fixed epochs bench/rtk/sim_results.md reports for
/// these seeds, less a margin.
#[test]
fn simulated_car_has_no_wrong_fixes() {
    let scenario =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../bench/rtk/sim_car_base.toml");
    for (seed, min_fixed) in SEEDS {
        let dir = scratch("rtk_sim", &format!("car{seed}"));
        let text = std::fs::read_to_string(&scenario).unwrap();
        assert!(
            text.contains("\nseed = 1\n"),
            "the bench scenario sets seed = 1"
        );
        let sim = simulate_into(
            &dir,
            &text.replace("\nseed = 1\n", &format!("\nseed = {seed}\n")),
        );
        let out = dir.join("rtk.csv");
        stdout_of(&refs(&kinematic_args(&sim, &out, "--quiet")));
        let (th, truth) = csv_rows(&sim.join("truth.csv"));
        let (lat_t, lon_t, alt_t) = (col(&th, "lat_deg"), col(&th, "lon_deg"), col(&th, "alt_m"));
        let (h, sol) = csv_rows(&out);
        let (t, q) = (col(&h, "t_s"), col(&h, "fix_quality"));
        let (lat, lon, alt) = (col(&h, "lat_deg"), col(&h, "lon_deg"), col(&h, "alt_m"));
        let t0 = sol[0][t].floor();
        let (mut fixed, mut wrong) = (0, 0);
        for r in &sol {
            if r[q] != 1.0 {
                continue;
            }
            fixed += 1;
            // Truth at 10 Hz from scenario time 0 = the first epoch; local metres.
            let x = &truth[((r[t] - t0) * 10.0).round() as usize];
            let north = (r[lat] - x[lat_t]).to_radians() * 6.371e6;
            let east = (r[lon] - x[lon_t]).to_radians() * 6.371e6 * x[lat_t].to_radians().cos();
            let up = r[alt] - x[alt_t];
            if (north * north + east * east + up * up).sqrt() > 0.10 {
                wrong += 1;
            }
        }
        assert_eq!(
            wrong, 0,
            "seed {seed}: {wrong} of {fixed} fixed epochs off by > 0.10 m"
        );
        assert!(
            fixed >= min_fixed,
            "seed {seed}: {fixed} of {} fixed",
            sol.len()
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
