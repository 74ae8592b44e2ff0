//! Receiver clock and time-tag jumps of raw GNSS (`sextant ins`; docs/gnss_ins.md, "Clock and
//! time jumps"):
//!
//! * examples/scenarios/gnss_raw.toml seed 1 with every pseudorange 1 ms × c (299 792.458 m)
//!   longer from 120 s on (a receiver steering its clock by 1 ms): tightly coupled, one
//!   `gnss_clock_jump` at 120 s whose value is the step within 30 m (the re-initialized bias is
//!   the median of the clock-free innovations; the filter's clock σ after initialization is
//!   30 m);
//! * the same with the receiver time tag (`t_gps_s`) 0.5 s ahead from 140 s on: one
//!   `gnss_time_jump` at 140 s of 0.5 s;
//! * the clean file: neither;
//! * the walk's RINEX (`sextant convert gnss_1730.ubx`) with one epoch repeated: one
//!   `gnss_time_backwards` (0 s) and the repeated epoch left out.

mod common;

use std::path::{Path, PathBuf};

use common::{arg, json_of, scratch, stdout_of};

const NAV: &str = "examples/scenarios/data/07590920.05n";
const WALK: &str = "../shared/data/real/rtklibexplorer-walk_0827";
const C_M_S: f64 = 299_792_458.0;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// gnss_raw.csv with `change(t_s, column, value)` applied to every numeric field.
fn edit(src: &Path, dst: &Path, change: impl Fn(f64, &str, f64) -> f64) {
    common::edit_csv_rows(src, dst, |names, fields| {
        let ct = names.iter().position(|h| *h == "t_s").expect("t_s");
        let t: f64 = fields[ct].parse().expect("t_s");
        for (v, n) in fields.iter_mut().zip(names) {
            match v.parse::<f64>() {
                Ok(x) if change(t, n, x) != x => *v = format!("{:.6}", change(t, n, x)),
                _ => {}
            }
        }
    });
}

/// The (event, t_s, value) of the summary's clock and time events.
fn clock_time_events(json: &serde_json::Value) -> Vec<(String, f64, f64)> {
    common::integrity_events(json, |name| {
        matches!(
            name,
            "gnss_clock_jump" | "gnss_time_jump" | "gnss_time_backwards"
        )
    })
}

#[test]
fn clock_steps_and_time_tag_jumps_are_events() {
    let dir = scratch("ins_clock_time", "sim");
    let sim = dir.join("sim");
    let scenario = repo().join("examples/scenarios/gnss_raw.toml");
    common::simulate_seed(&scenario, &sim, 1);
    let clean = sim.join("gnss_raw.csv");
    let stepped = sim.join("clock_step.csv");
    edit(&clean, &stepped, |t, c, x| match c {
        "pseudorange_m" if t >= 120.0 => x + 1e-3 * C_M_S,
        _ => x,
    });
    let tagged = sim.join("time_jump.csv");
    edit(&clean, &tagged, |t, c, x| match c {
        "t_gps_s" if t >= 140.0 => x + 0.5,
        _ => x,
    });
    let nav = repo().join(NAV);
    let run = |raw: &Path| {
        json_of(&[
            "ins",
            "--imu",
            arg(&sim.join("imu.csv")),
            "--gnss-raw",
            arg(raw),
            "--nav",
            arg(&nav),
            "--coupling",
            "tight",
            "--profile",
            "car",
            "--json",
            "-o",
            arg(&sim.join("nav.csv")),
        ])
    };
    assert_eq!(clock_time_events(&run(&clean)), []);
    let e = clock_time_events(&run(&stepped));
    assert_eq!(e.len(), 1, "{e:?}");
    assert_eq!(e[0].0, "gnss_clock_jump");
    assert!((e[0].1 - 120.0).abs() < 1e-6, "{e:?}");
    assert!((e[0].2 - 1e-3 * C_M_S).abs() < 30.0, "{e:?}");
    let e = clock_time_events(&run(&tagged));
    assert!(!e.is_empty(), "{e:?}");
    assert_eq!(e[0].0, "gnss_time_jump");
    assert!(
        (e[0].1 - 140.0).abs() < 1e-6 && (e[0].2 - 0.5).abs() < 1e-5,
        "{e:?}"
    );
    assert!(e[1..].iter().all(|x| x.0 != "gnss_time_jump"), "{e:?}");
}

/// The RINEX observations with the epoch at `index` written twice.
fn repeat_epoch(src: &Path, dst: &Path, index: usize) {
    let text = std::fs::read_to_string(src).expect("obs.rnx");
    let mut out = String::new();
    let mut block = String::new();
    let mut k = 0;
    for line in text.lines() {
        if line.starts_with('>') {
            if k == index + 1 {
                out += &block;
            }
            k += 1;
            block.clear();
        }
        if k == index + 1 {
            block += line;
            block.push('\n');
        }
        out += line;
        out.push('\n');
    }
    std::fs::write(dst, out).expect("written");
}

#[test]
fn a_repeated_rinex_epoch_is_left_out_as_a_time_tag_going_backwards() {
    let dir = scratch("ins_clock_time", "walk");
    let walk = repo().join(WALK);
    let (obs, nav, repeated) = (
        dir.join("obs.rnx"),
        dir.join("obs.nav"),
        dir.join("repeated.rnx"),
    );
    stdout_of(&["convert", arg(&walk.join("gnss_1730.ubx")), "-o", arg(&obs)]);
    repeat_epoch(&obs, &repeated, 300);
    let run = |rinex: &Path| {
        json_of(&[
            "ins",
            "--imu",
            arg(&walk.join("sextant-csv/imu.csv")),
            "--obs",
            arg(rinex),
            "--nav",
            arg(&nav),
            "--profile",
            "pedestrian",
            "--json",
            "-o",
            arg(&dir.join("nav.csv")),
        ])
    };
    let (json, original) = (run(&repeated), run(&obs));
    assert_eq!(clock_time_events(&original), []);
    let e = clock_time_events(&json);
    assert_eq!(e.len(), 1, "{e:?}");
    assert_eq!((e[0].0.as_str(), e[0].2), ("gnss_time_backwards", 0.0));
    assert_eq!(json["raw"]["epochs"].as_u64(), Some(537));
    assert_eq!(json["raw"]["fixes"], original["raw"]["fixes"]);
}
