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
//! * gnss_raw.toml seeds 1–20 with the receiver clock drift 3 m/s larger from 120 s on
//!   (pseudoranges growing 3 m/s more, Doppler and carrier to match; the bias stays under the
//!   1 km jump threshold for 333 s): one `gnss_clock_drift_jump` within 10 s of 120 s, of 3 m/s
//!   within 0.6 m/s (3 σ of the simulated TCXO's random-walk drift over two epochs), loosely coupled in 20 of 20 seeds and tightly coupled in seeds 1–3; the
//!   clean seeds and the walk's log (loose and tight): none;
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

/// `sextant ins --json` of the simulated car in `sim` on its raw GNSS `raw`, `coupling`.
fn car(sim: &Path, raw: &Path, coupling: &str) -> serde_json::Value {
    json_of(&[
        "ins",
        "--imu",
        arg(&sim.join("imu.csv")),
        "--gnss-raw",
        arg(raw),
        "--nav",
        arg(&repo().join(NAV)),
        "--coupling",
        coupling,
        "--profile",
        "car",
        "--json",
        "-o",
        arg(&sim.join("nav.csv")),
    ])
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
    let run = |raw: &Path| car(&sim, raw, "tight");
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

/// The drift step of the drift test, m/s, and when it starts, s.
const DRIFT_STEP: (f64, f64) = (3.0, 120.0);

/// gnss_raw.csv with the receiver clock drift [`DRIFT_STEP`] larger from its start: the
/// pseudorange and carrier grow by the step × the time since, the Doppler falls by the step
/// in Hz (`D = −ρ̇ f / c`).
fn drift_step(src: &Path, dst: &Path) {
    let (step_m_s, from_s) = DRIFT_STEP;
    common::edit_csv_rows(src, dst, |names, f| {
        let col = |n: &str| names.iter().position(|h| *h == n).expect(n);
        let t: f64 = f[col("t_s")].parse().expect("t_s");
        if t < from_s {
            return;
        }
        let freq_hz: f64 = f[col("frequency_hz")].parse().expect("frequency_hz");
        let shift = |v: &mut String, by: f64| {
            if let Ok(x) = v.parse::<f64>() {
                *v = format!("{:.6}", x + by);
            }
        };
        let grown_m = step_m_s * (t - from_s);
        shift(&mut f[col("pseudorange_m")], grown_m);
        shift(&mut f[col("carrier_cycles")], grown_m * freq_hz / C_M_S);
        shift(&mut f[col("doppler_hz")], -step_m_s * freq_hz / C_M_S);
    });
}

/// The (t_s, value) of a summary's `gnss_clock_drift_jump` events.
fn drift_jumps(json: &serde_json::Value) -> Vec<(f64, f64)> {
    let e = common::integrity_events(json, |name| name == "gnss_clock_drift_jump");
    e.into_iter().map(|(_, t, v)| (t, v)).collect()
}

#[test]
fn a_small_clock_drift_step_is_found_within_10_s_in_20_of_20_seeds() {
    let dir = scratch("ins_clock_time", "drift");
    let scenario = repo().join("examples/scenarios/gnss_raw.toml");
    let mut detected = 0;
    for seed in 1..=20u64 {
        let sim = dir.join(format!("sim_{seed}"));
        common::simulate_seed(&scenario, &sim, seed);
        let (clean, stepped) = (sim.join("gnss_raw.csv"), sim.join("drift_step.csv"));
        drift_step(&clean, &stepped);
        let couplings: &[&str] = if seed <= 3 {
            &["loose", "tight"]
        } else {
            &["loose"]
        };
        for coupling in couplings {
            let e = drift_jumps(&car(&sim, &clean, coupling));
            assert_eq!(e, [], "seed {seed} {coupling}: false alarm");
            let e = drift_jumps(&car(&sim, &stepped, coupling));
            assert_eq!(e.len(), 1, "seed {seed} {coupling}: {e:?}");
            let (t, step) = e[0];
            assert!(
                (DRIFT_STEP.1..=DRIFT_STEP.1 + 10.0).contains(&t),
                "seed {seed} {coupling}: found at {t}"
            );
            // The simulated TCXO's drift walks 0.19 m/s per √s: 3 σ over the two epochs.
            assert!((step - DRIFT_STEP.0).abs() < 0.6, "seed {seed}: {step}");
            detected += usize::from(*coupling == "loose");
        }
    }
    assert_eq!(detected, 20);
    // The walk's own log: no drift step, tight or loose.
    let walk = repo().join(WALK);
    for coupling in ["loose", "tight"] {
        let json = json_of(&[
            "ins",
            "--imu",
            arg(&walk.join("sextant-csv/imu.csv")),
            "--gnss-raw",
            arg(&walk.join("gnss_1730.ubx")),
            "--coupling",
            coupling,
            "--profile",
            "pedestrian",
            "--lever-arm-m=0,0,0",
            "--json",
            "-o",
            arg(&dir.join("walk.csv")),
        ]);
        assert_eq!(drift_jumps(&json), [], "walk {coupling}");
    }
}
