//! Jamming detection end to end (`sextant ins` with raw GNSS carrying C/N0; docs/gnss_ins.md,
//! "Jamming detection").
//!
//! * examples/scenarios/gnss_raw.toml with `jamming_s = [[100, 130]]` (15 dB off every
//!   satellite's C/N0, noise up by the same factor): `gnss_jamming_suspected` at most 3 s after
//!   100 s and `gnss_jamming_cleared` at most 5 s after 130 s (the monitor needs 2 epochs at
//!   1 Hz to raise and 3 to clear), for seeds 1–3 tightly and loosely coupled; the
//!   `gnss_jamming` column is 1 between the two events only; with `--jamming-policy exclude`
//!   no GNSS is used while it is.
//! * One satellite 20 dB down over the same window (blockage): no event.
//! * Clean seeds 1–5 and the shared walk (its RXM-RAWX, tight and loose): no event, the column
//!   all 0. The walk's fixes file (no C/N0) says that jamming is not monitored.

mod common;

use std::path::{Path, PathBuf};

use common::{arg, json_of, scratch};

const NAV: &str = "examples/scenarios/data/07590920.05n";
const WALK: &str = "../shared/data/real/rtklibexplorer-walk_0827";
const JAM_S: (f64, f64) = (100.0, 130.0);

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Simulates examples/scenarios/gnss_raw.toml with `seed` and, with `jam`, the jamming window.
fn simulate(dir: &Path, seed: u32, jam: bool) -> PathBuf {
    let text =
        std::fs::read_to_string(repo().join("examples/scenarios/gnss_raw.toml")).expect("scenario");
    let nav = repo().join(NAV);
    let mut text = text.replace(
        "nav = \"data/07590920.05n\"",
        &format!("nav = {:?}", arg(&nav)),
    );
    if jam {
        text = text.replace(
            "[gnss_raw]\n",
            &format!("[gnss_raw]\njamming_s = [[{:?}, {:?}]]\n", JAM_S.0, JAM_S.1),
        );
    }
    let scenario = dir.join(format!("scenario_{seed}_{jam}.toml"));
    std::fs::write(&scenario, text).expect("scenario written");
    let sim = dir.join(format!("sim_{seed}_{jam}"));
    common::simulate_seed(&scenario, &sim, u64::from(seed));
    sim
}

/// The arguments of a tightly coupled car run on the scenario's navigation file `nav`.
fn tight_car(nav: &Path) -> [&str; 6] {
    ["--nav", arg(nav), "--coupling", "tight", "--profile", "car"]
}

/// `sextant ins` on raw GNSS (`--gnss-raw FILE` plus `extra`): the nav.csv and the summary.
fn ins(imu: &Path, raw: &Path, extra: &[&str], out: &Path) -> serde_json::Value {
    let head = [
        "ins",
        "--imu",
        arg(imu),
        "--gnss-raw",
        arg(raw),
        "--json",
        "-o",
        arg(out),
    ];
    json_of(&[&head[..], extra].concat())
}

/// The (event, t_s) of the summary's jamming events.
fn jamming_events(json: &serde_json::Value) -> Vec<(String, f64)> {
    let events = common::integrity_events(json, |name| name.starts_with("gnss_jamming"));
    events.into_iter().map(|(name, t, _)| (name, t)).collect()
}

/// The (t_s, value) of column `name` of a nav.csv.
fn column(nav: &Path, name: &str) -> Vec<(f64, f64)> {
    let text = std::fs::read_to_string(nav).expect("nav.csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    assert_eq!(header.last(), Some(&"gnss_jamming"), "the last column");
    let c = header.iter().position(|h| *h == name).expect(name);
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[0].parse().expect("t_s"), f[c].parse().unwrap_or(f64::NAN))
        })
        .collect()
}

#[test]
fn simulated_jamming_is_detected_within_seconds_and_clears_after_it() {
    let dir = scratch("ins_jamming", "jammed");
    let nav = repo().join(NAV);
    for seed in 1..=3 {
        let sim = simulate(&dir, seed, true);
        for coupling in ["tight", "loose"] {
            let out = sim.join(format!("nav_{coupling}.csv"));
            let args = [
                "--nav",
                arg(&nav),
                "--coupling",
                coupling,
                "--profile",
                "car",
            ];
            let json = ins(&sim.join("imu.csv"), &sim.join("gnss_raw.csv"), &args, &out);
            let events = jamming_events(&json);
            assert_eq!(events.len(), 2, "seed {seed} {coupling}: {events:?}");
            let (on, off) = (events[0].1, events[1].1);
            assert_eq!(events[0].0, "gnss_jamming_suspected");
            assert!(
                on >= JAM_S.0 && on <= JAM_S.0 + 3.0,
                "seed {seed}: raised at {on}"
            );
            assert_eq!(events[1].0, "gnss_jamming_cleared");
            assert!(
                off >= JAM_S.1 && off <= JAM_S.1 + 5.0,
                "seed {seed}: cleared at {off}"
            );
            for (t, flag) in column(&out, "gnss_jamming") {
                // Rows carry the state at their time; an epoch is applied a sample after it.
                let inside = t > on + 0.05 && t < off;
                let outside = t < on || t > off + 0.05;
                assert!(
                    !(inside && flag != 1.0 || outside && flag != 0.0),
                    "seed {seed} {coupling}: gnss_jamming {flag} at {t}"
                );
            }
        }
    }
    // Excluding GNSS while jammed: no GNSS used between the events.
    let sim = dir.join("sim_1_true");
    let out = sim.join("nav_exclude.csv");
    let args = [&tight_car(&nav)[..], &["--jamming-policy", "exclude"]].concat();
    let json = ins(&sim.join("imu.csv"), &sim.join("gnss_raw.csv"), &args, &out);
    let events = jamming_events(&json);
    let (on, off) = (events[0].1, events[1].1);
    let excluded = json["jamming_excluded"].as_u64().expect("jamming_excluded");
    assert!((25..=32).contains(&excluded), "{excluded} epochs excluded");
    let used: Vec<f64> = column(&out, "gnss_used")
        .into_iter()
        .filter(|(t, u)| *t > on + 1.0 && *t < off && *u == 1.0)
        .map(|(t, _)| t)
        .collect();
    assert!(used.is_empty(), "GNSS used while jammed at {used:?}");
}

/// gnss_raw.csv with the C/N0 of satellite `sat` lowered by `drop_db` inside [`JAM_S`].
fn block(src: &Path, dst: &Path, sat: &str, drop_db: f64) {
    common::edit_csv_rows(src, dst, |names, f| {
        let col = |n: &str| names.iter().position(|h| *h == n).expect(n);
        let (ct, cs, cc) = (col("t_s"), col("sat"), col("cn0_dbhz"));
        let t: f64 = f[ct].parse().expect("t_s");
        if f[cs] == sat && (JAM_S.0..JAM_S.1).contains(&t) {
            let c: f64 = f[cc].parse().expect("cn0");
            f[cc] = format!("{}", c - drop_db);
        }
    });
}

#[test]
fn clean_seeds_and_one_blocked_satellite_raise_no_jamming() {
    let dir = scratch("ins_jamming", "clean");
    let nav = repo().join(NAV);
    for seed in 1..=5 {
        let sim = simulate(&dir, seed, false);
        let out = sim.join("nav.csv");
        let args = tight_car(&nav);
        let json = ins(&sim.join("imu.csv"), &sim.join("gnss_raw.csv"), &args, &out);
        assert!(json["jamming_epochs"].as_u64() > Some(150), "seed {seed}");
        assert_eq!(jamming_events(&json), [], "seed {seed}");
        assert!(column(&out, "gnss_jamming").iter().all(|(_, f)| *f == 0.0));
        if seed == 1 {
            let text = std::fs::read_to_string(sim.join("gnss_raw.csv")).expect("raw");
            let sat = text
                .lines()
                .nth(1)
                .expect("row")
                .split(',')
                .nth(3)
                .expect("sat");
            let blocked = sim.join("blocked.csv");
            block(&sim.join("gnss_raw.csv"), &blocked, sat, 20.0);
            let json = ins(&sim.join("imu.csv"), &blocked, &args, &out);
            assert_eq!(jamming_events(&json), [], "{sat} blocked");
        }
    }
}

#[test]
fn the_real_walk_raises_no_jamming_and_a_fix_file_is_not_monitored() {
    let dir = scratch("ins_jamming", "walk");
    let walk = repo().join(WALK);
    let imu = walk.join("sextant-csv/imu.csv");
    let setup = ["--profile", "pedestrian", "--lever-arm-m=0,0,0"];
    for coupling in ["tight", "loose"] {
        let out = dir.join(format!("nav_{coupling}.csv"));
        let args = [&["--coupling", coupling][..], &setup[..]].concat();
        let json = ins(&imu, &walk.join("gnss_1730.ubx"), &args, &out);
        assert_eq!(json["jamming_epochs"].as_u64(), Some(536), "{coupling}");
        assert_eq!(jamming_events(&json), [], "{coupling}");
        assert!(column(&out, "gnss_jamming").iter().all(|(_, f)| *f == 0.0));
    }
    let out = dir.join("nav_fixes.csv");
    let fixes = walk.join("sextant-csv/gnss.csv");
    let args = [
        &[
            "ins",
            "--imu",
            arg(&imu),
            "--gnss",
            arg(&fixes),
            "-o",
            arg(&out),
        ][..],
        &setup[..],
    ]
    .concat();
    let run = common::sextant(&args);
    assert!(run.status.success(), "{args:?}");
    // The summary goes to standard error.
    let summary = String::from_utf8_lossy(&run.stderr);
    assert!(
        summary.contains("jamming not monitored (needs raw GNSS with C/N0"),
        "{summary}"
    );
    assert!(column(&out, "gnss_jamming").iter().all(|(_, f)| *f == 0.0));
}
