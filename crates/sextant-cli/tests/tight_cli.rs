//! Tightly coupled GNSS/INS end to end (`sextant ins --coupling tight --gnss-raw … --nav …`),
//! a reduced version of bench/tight/run.sh: one seed of examples/scenarios/gnss_raw.toml
//! (seed 1, the benchmark's run_000: canyon ratio 0.08 there; 7 of its 20 runs have a ratio
//! above 0.3 on their own, docs/gnss_ins.md, so this is a regression check, not the
//! benchmark).
//!
//! * Urban canyon: from 100 to 130 s only the 3 satellites highest at 100 s stay in
//!   gnss_raw.csv, then 2 until 160 s (the benchmark's cut). Loosely coupled (single-point
//!   fixes from the same epochs) coasts; tightly coupled keeps updating. Asserted: horizontal
//!   RMS over 100–160 s ≤ 0.3 × loose (the 20-seed pooled ratio is in docs/gnss_ins.md).
//! * One satellite from 100 to 120 s: every epoch there still updates the filter with it, and
//!   the error over the window stays below the loosely coupled canyon's.
//! * Full sky: tight horizontal RMS over 40–169 s ≤ 1.1 × loose.
//! * One faulty satellite (+40 m on its pseudorange from 60 s on): it is excluded epoch after
//!   epoch, not the epoch, and the error stays within 1.5 × the clean run's.

mod common;

use std::path::{Path, PathBuf};

use common::{arg, json_of, scratch};

const NAV: &str = "examples/scenarios/data/07590920.05n";

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// gnss_raw.csv rows with `keep(t_s, sat, rank)` (rank: the satellite's elevation rank at the
/// first epoch at or after 100 s, 0 = highest) and `bias(t_s, rank)` added to the pseudorange.
fn edit(
    src: &Path,
    dst: &Path,
    keep: impl Fn(f64, usize) -> bool,
    bias: impl Fn(f64, usize) -> f64,
) {
    let text = std::fs::read_to_string(src).expect("gnss_raw.csv");
    let mut lines = text.lines();
    let header = lines.next().expect("header");
    let names: Vec<&str> = header.split(',').collect();
    let col = |n: &str| names.iter().position(|h| *h == n).expect(n);
    let (ct, cs, ce, cp) = (
        col("t_s"),
        col("sat"),
        col("elevation_deg"),
        col("pseudorange_m"),
    );
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    let t = |r: &Vec<String>| r[ct].parse::<f64>().expect("t_s");
    let first = rows
        .iter()
        .map(t)
        .filter(|x| *x >= 100.0)
        .fold(f64::MAX, f64::min);
    let mut at_start: Vec<(f64, String)> = rows
        .iter()
        .filter(|r| t(r) == first)
        .map(|r| (r[ce].parse().expect("elevation"), r[cs].clone()))
        .collect();
    at_start.sort_by(|a, b| b.0.total_cmp(&a.0));
    at_start.dedup_by(|a, b| a.1 == b.1);
    let rank = |sat: &str| at_start.iter().position(|(_, s)| s == sat).unwrap_or(99);
    let mut out = String::from(header);
    out.push('\n');
    for mut r in rows {
        let (time, k) = (t(&r), rank(&r[cs]));
        if !keep(time, k) {
            continue;
        }
        let p: f64 = r[cp].parse().expect("pseudorange");
        r[cp] = format!("{}", p + bias(time, k));
        out += &r.join(",");
        out.push('\n');
    }
    std::fs::write(dst, out).expect("written");
}

/// Horizontal RMS error of nav.csv against truth.csv over [t0, t1] (rows at truth times).
fn horizontal_rms(nav: &Path, truth: &Path, t0: f64, t1: f64) -> f64 {
    let read = |p: &Path| -> Vec<(f64, f64, f64)> {
        let text = std::fs::read_to_string(p).expect("csv");
        text.lines()
            .skip(1)
            .filter_map(|l| {
                let v: Vec<f64> = l
                    .split(',')
                    .take(3)
                    .map(|f| f.parse().unwrap_or(f64::NAN))
                    .collect();
                v[1].is_finite().then_some((v[0], v[1], v[2]))
            })
            .collect()
    };
    let truth = read(truth);
    let (mut sum, mut n) = (0.0, 0);
    for (t, lat, lon) in read(nav).into_iter().filter(|r| r.0 >= t0 && r.0 <= t1) {
        let k = truth.partition_point(|r| r.0 < t - 1e-6);
        let Some(r) = truth.get(k).filter(|r| (r.0 - t).abs() < 1e-6) else {
            continue;
        };
        let dn = (lat - r.1).to_radians() * 6_371_000.0;
        let de = (lon - r.2).to_radians() * 6_371_000.0 * r.1.to_radians().cos();
        sum += dn * dn + de * de;
        n += 1;
    }
    assert!(n > 100, "{}: {n} rows in [{t0}, {t1}]", nav.display());
    (sum / n as f64).sqrt()
}

/// Runs `sextant ins` on `raw` with `coupling`: (nav.csv, the JSON summary).
fn ins(sim: &Path, raw: &Path, coupling: &str, name: &str) -> (PathBuf, serde_json::Value) {
    let nav = sim.join(format!("nav_{name}_{coupling}.csv"));
    let imu = sim.join("imu.csv");
    let json = json_of(&[
        "ins",
        "--profile",
        "car",
        "--imu",
        arg(&imu),
        "--gnss-raw",
        arg(raw),
        "--nav",
        arg(&repo().join(NAV)),
        "--coupling",
        coupling,
        "--rate-hz",
        "10",
        "--json",
        "-o",
        arg(&nav),
    ]);
    (nav, json)
}

#[test]
fn tight_coupling_bridges_a_canyon_excludes_a_faulty_satellite_and_matches_loose_in_open_sky() {
    let dir = scratch("tight", "canyon");
    let scenario = repo().join("examples/scenarios/gnss_raw.toml");
    let sim = dir.join("sim");
    common::simulate_seed(&scenario, &sim, 1);
    let full = sim.join("gnss_raw.csv");
    let truth = sim.join("truth.csv");

    let canyon = sim.join("canyon.csv");
    edit(
        &full,
        &canyon,
        |t, k| match t {
            t if (100.0..130.0).contains(&t) => k < 3,
            t if (130.0..=160.0).contains(&t) => k < 2,
            _ => true,
        },
        |_, _| 0.0,
    );
    let (loose, _) = ins(&sim, &canyon, "loose", "canyon");
    let (tight, report) = ins(&sim, &canyon, "tight", "canyon");
    let (e_loose, e_tight) = (
        horizontal_rms(&loose, &truth, 100.0, 160.0),
        horizontal_rms(&tight, &truth, 100.0, 160.0),
    );
    assert!(
        e_tight <= 0.3 * e_loose,
        "canyon: tight {e_tight:.2} m vs loose {e_loose:.2} m"
    );
    let by_sats = &report["raw"]["epochs_by_satellites_used"];
    assert!(by_sats[2].as_u64() >= Some(25), "{by_sats}");

    let single = sim.join("single.csv");
    edit(
        &full,
        &single,
        |t, k| !(100.0..=120.0).contains(&t) || k < 1,
        |_, _| 0.0,
    );
    let (tight, report) = ins(&sim, &single, "tight", "single");
    let by_sats = &report["raw"]["epochs_by_satellites_used"];
    assert!(by_sats[1].as_u64() >= Some(20), "{by_sats}");
    let e_single = horizontal_rms(&tight, &truth, 100.0, 120.0);
    assert!(
        e_single < e_loose,
        "one satellite: {e_single:.2} m vs loose canyon {e_loose:.2} m"
    );

    let (loose, _) = ins(&sim, &full, "loose", "sky");
    let (tight, clean) = ins(&sim, &full, "tight", "sky");
    let (e_loose, e_clean) = (
        horizontal_rms(&loose, &truth, 40.0, 169.0),
        horizontal_rms(&tight, &truth, 40.0, 169.0),
    );
    assert!(
        e_clean <= 1.1 * e_loose,
        "full sky: tight {e_clean:.2} m vs loose {e_loose:.2} m"
    );
    assert_eq!(clean["raw"]["pseudoranges_excluded"].as_u64(), Some(0));

    let faulty = sim.join("faulty.csv");
    edit(
        &full,
        &faulty,
        |_, _| true,
        |t, k| if t >= 60.0 && k == 1 { 40.0 } else { 0.0 },
    );
    let (tight, report) = ins(&sim, &faulty, "tight", "faulty");
    let excluded = report["raw"]["pseudoranges_excluded"].as_u64().unwrap_or(0);
    assert!(excluded >= 90, "{excluded} pseudoranges excluded");
    let used = report["raw"]["epochs_by_satellites_used"][0].as_u64();
    assert_eq!(used, Some(0), "an epoch lost all its satellites");
    let e_fault = horizontal_rms(&tight, &truth, 40.0, 169.0);
    assert!(
        e_fault <= 1.5 * e_clean,
        "faulty satellite: {e_fault:.2} m vs clean {e_clean:.2} m"
    );
}

#[test]
fn tight_coupling_needs_raw_observations() {
    let err = common::stderr_of_failure(&[
        "ins",
        "--imu",
        "x.csv",
        "--coupling",
        "tight",
        "-o",
        "nav.csv",
    ]);
    assert!(err.contains("--gnss-raw"), "{err}");
}
