//! Every shipped scenario in examples/scenarios/ is either navigated with its configuration in
//! examples/configs/ (simulate → ins, as a user runs them) within the bounds stated here, or is
//! listed as a sensor-calibration scenario without GNSS. A new scenario without a configuration
//! fails this test.
//!
//! The errors are computed here from the written nav.csv against the simulator's truth.csv
//! (truth interpolated linearly to each output row, north/east on the local radii), so the test
//! depends on the files a user sees, not on the filter's own report.

mod common;

use std::path::{Path, PathBuf};

use common::sextant;

/// Scenarios without GNSS, made for a calibration command, or navigated by the aiding
/// benchmark (its configurations in bench/aiding/), and why no INS config ships here.
const NOT_NAVIGATED: &[(&str, &str)] = &[
    (
        "static_2h",
        "2 h static log without GNSS, for sextant allan",
    ),
    (
        "mag_calibration",
        "rotations in place without GNSS, for sextant calibrate mag",
    ),
    (
        "car_odometer",
        "aiding benchmark with a GNSS outage: bench/aiding/run.sh",
    ),
    (
        "uav_wind",
        "aiding benchmark with a GNSS outage: bench/aiding/run.sh",
    ),
    (
        "auv_dvl",
        "aiding benchmark with a GNSS outage: bench/aiding/run.sh",
    ),
];

/// Stated bounds of a navigated scenario (filter, forward, after alignment).
struct Bounds {
    name: &'static str,
    seed: &'static str,
    horizontal_rms_m: f64,
    horizontal_max_m: f64,
    vertical_rms_m: f64,
    yaw_rms_deg: f64,
    /// Largest share of the GNSS fixes rejected (output rows flagged `gnss_rejected`).
    rejected_share: f64,
}

/// The bounds leave about twice the margin of today's filter (car 2.9 m / 7.7 m peak in the
/// tunnel; drone 1.6 m, 0 of 1465 fixes rejected; raw-GNSS car 1.8 m, GNSS-limited vertical).
const NAVIGATED: &[Bounds] = &[
    Bounds {
        name: "car_tunnel",
        seed: "1",
        horizontal_rms_m: 6.0,
        horizontal_max_m: 15.0,
        vertical_rms_m: 5.0,
        yaw_rms_deg: 0.5,
        rejected_share: 0.05,
    },
    Bounds {
        name: "drone_survey",
        seed: "2",
        horizontal_rms_m: 4.0,
        horizontal_max_m: 8.0,
        vertical_rms_m: 5.0,
        yaw_rms_deg: 2.0,
        rejected_share: 0.05,
    },
    Bounds {
        name: "gnss_raw",
        seed: "3",
        horizontal_rms_m: 5.0,
        horizontal_max_m: 10.0,
        vertical_rms_m: 40.0,
        yaw_rms_deg: 0.5,
        rejected_share: 0.05,
    },
];

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Header index of `name`.
fn col(header: &[&str], name: &str) -> usize {
    header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

/// Rows of a CSV file as numbers, with its header.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("a header")
        .split(',')
        .map(String::from)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|f| f.trim().parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (header, rows)
}

/// Errors of nav.csv against truth.csv: (horizontal RMS, horizontal max, vertical RMS, yaw RMS
/// in degrees, share of the `fixes` rejected, share of rows with a solution).
fn score(nav: &Path, truth: &Path, fixes: usize) -> [f64; 6] {
    let (nh, nav) = read_csv(nav);
    let (th, truth) = read_csv(truth);
    let nh: Vec<&str> = nh.iter().map(String::as_str).collect();
    let th: Vec<&str> = th.iter().map(String::as_str).collect();
    let n = [
        "t_s",
        "lat_deg",
        "lon_deg",
        "alt_m",
        "yaw_deg",
        "gnss_rejected",
    ]
    .map(|c| col(&nh, c));
    let t = ["t_s", "lat_deg", "lon_deg", "alt_m", "yaw_deg"].map(|c| col(&th, c));
    let (mut h2, mut hmax, mut v2, mut y2, mut count, mut rejected) =
        (0.0, 0.0_f64, 0.0, 0.0, 0, 0);
    for row in &nav {
        rejected += usize::from(row[n[5]] == 1.0);
        if !row[n[1]].is_finite() {
            continue;
        }
        let time = row[n[0]];
        let k = truth.partition_point(|r| r[t[0]] <= time);
        if k == 0 || k == truth.len() {
            continue;
        }
        let (a, b) = (&truth[k - 1], &truth[k]);
        let w = (time - a[t[0]]) / (b[t[0]] - a[t[0]]);
        let at = |i: usize| a[i] + w * (b[i] - a[i]);
        let lat = at(t[1]).to_radians();
        let r_m = 6_371_000.0 + at(t[3]);
        let dn = (row[n[1]] - at(t[1])).to_radians() * r_m;
        let de = (row[n[2]] - at(t[2])).to_radians() * r_m * lat.cos();
        let dh = (dn * dn + de * de).sqrt();
        let dyaw = ((row[n[4]] - a[t[4]] + 540.0).rem_euclid(360.0)) - 180.0;
        h2 += dh * dh;
        hmax = hmax.max(dh);
        v2 += (row[n[3]] - at(t[3])).powi(2);
        y2 += dyaw * dyaw;
        count += 1;
    }
    let c = count as f64;
    [
        (h2 / c).sqrt(),
        hmax,
        (v2 / c).sqrt(),
        (y2 / c).sqrt(),
        rejected as f64 / fixes as f64,
        c / nav.len() as f64,
    ]
}

#[test]
fn every_scenario_has_a_config_or_a_reason() {
    let dir = repo().join("examples/scenarios");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .expect("examples/scenarios")
        .filter_map(|e| {
            let p = e.ok()?.path();
            (p.extension()? == "toml").then(|| p.file_stem()?.to_str().map(String::from))?
        })
        .collect();
    names.sort();
    assert!(!names.is_empty());
    for name in names {
        let navigated = NAVIGATED.iter().any(|b| b.name == name);
        let excused = NOT_NAVIGATED.iter().any(|(n, _)| *n == name);
        assert!(
            navigated != excused,
            "scenario {name}: list it once, in NAVIGATED (with examples/configs/ins_{name}.toml) or NOT_NAVIGATED"
        );
        let config = repo().join(format!("examples/configs/ins_{name}.toml"));
        assert_eq!(config.exists(), navigated, "{}", config.display());
    }
}

#[test]
fn every_navigated_scenario_stays_within_its_bounds() {
    let tmp = tempfile::tempdir().expect("a temporary folder");
    let mut failures = Vec::new();
    for b in NAVIGATED {
        let scenario = repo().join(format!("examples/scenarios/{}.toml", b.name));
        let config = repo().join(format!("examples/configs/ins_{}.toml", b.name));
        let sim = tmp.path().join(b.name);
        let p = |p: &Path| p.to_str().expect("utf-8 path").to_string();
        let out = sextant(&["simulate", &p(&scenario), "-o", &p(&sim), "--seed", b.seed]);
        assert!(
            out.status.success(),
            "simulate {}: {}",
            b.name,
            String::from_utf8_lossy(&out.stderr)
        );
        let nav = sim.join("nav.csv");
        let out = sextant(&[
            "ins",
            "--imu",
            &p(&sim.join("imu.csv")),
            "--gnss",
            &p(&sim.join("gnss.csv")),
            "--config",
            &p(&config),
            "-o",
            &p(&nav),
        ]);
        assert!(
            out.status.success(),
            "ins {}: {}",
            b.name,
            String::from_utf8_lossy(&out.stderr)
        );
        let (_, gnss) = read_csv(&sim.join("gnss.csv"));
        let [h, hmax, v, yaw, rejected, solved] = score(&nav, &sim.join("truth.csv"), gnss.len());
        let line = format!(
            "{}: horizontal RMS {h:.2} m (≤ {}), max {hmax:.2} m (≤ {}), vertical RMS {v:.2} m (≤ {}), yaw RMS {yaw:.3}° (≤ {}), rejected {:.1} % of the fixes (≤ {:.1} %), solved {:.0} % (≥ 70 %)",
            b.name,
            b.horizontal_rms_m,
            b.horizontal_max_m,
            b.vertical_rms_m,
            b.yaw_rms_deg,
            100.0 * rejected,
            100.0 * b.rejected_share,
            100.0 * solved
        );
        eprintln!("{line}");
        let ok = h <= b.horizontal_rms_m
            && hmax <= b.horizontal_max_m
            && v <= b.vertical_rms_m
            && yaw <= b.yaw_rms_deg
            && rejected <= b.rejected_share
            && solved >= 0.7;
        if !ok {
            failures.push(line);
        }
    }
    assert!(
        failures.is_empty(),
        "out of bounds:\n{}",
        failures.join("\n")
    );
}
