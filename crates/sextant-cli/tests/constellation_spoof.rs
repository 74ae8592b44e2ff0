//! Spoofing of one constellation in tight coupling, end to end: a reduced version of
//! bench/constellation/run.py (docs/gnss_ins.md, "Spoofing and jamming").
//!
//! * bench/constellation/galileo_drag.toml: a car with raw GPS + Galileo (the sky of the shared
//!   walk: 4 GPS and 6 Galileo satellites), the Galileo signals dragged east at 0.5 m/s from
//!   100 s to 160 s by `[[gnss_raw.spoofing]]`. Five seeds (the benchmark runs 20): each one
//!   raises `gnss_constellation_inconsistent_galileo` within 10 s of the spoof's start and
//!   nothing before it, and the rows after it carry `gnss_spoofing_suspected`. The benchmark
//!   measures 1–2 s in its 20 seeds (docs/gnss_ins.md).
//! * The same seeds without the spoofer: no constellation event.
//! * `--spoofing-policy exclude` leaves Galileo out while suspected: the largest horizontal
//!   error over the spoof stays below a third of the flag-only run's (the benchmark: about
//!   15 m flagged, 1–2 m excluded).
//! * The shared walk's RXM-RAWX (4 GPS and 4–6 Galileo range rates an epoch), tight as
//!   tight_walk.rs runs it: no constellation event (skipped without ../shared).

mod common;

use std::path::{Path, PathBuf};

use common::{
    arg, integrity_events, json_of, numeric_table, scratch, stderr_of_failure, stdout_of,
    WALK_SETUP,
};

const SEEDS: usize = 5;
const SPOOF_S: (f64, f64) = (100.0, 160.0);

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `sextant ins --coupling tight` on a simulated run folder: nav.csv and the JSON summary.
fn ins(dir: &Path, name: &str, extra: &[&str]) -> (PathBuf, serde_json::Value) {
    let nav = dir.join(format!("nav_{name}.csv"));
    let (imu, raw) = (dir.join("imu.csv"), dir.join("gnss_raw.csv"));
    let nav_file = repo().join("bench/constellation/walk_0827.nav");
    let head = [
        "ins",
        "--coupling",
        "tight",
        "--nav",
        arg(&nav_file),
        "--gnss-raw",
        arg(&raw),
        "--imu",
        arg(&imu),
        "--profile",
        "car",
        "--rate-hz",
        "10",
        "--json",
        "-o",
        arg(&nav),
    ];
    let json = json_of(&[&head[..], extra].concat());
    (nav, json)
}

fn constellation_events(json: &serde_json::Value) -> Vec<(String, f64, f64)> {
    integrity_events(json, |n| n.starts_with("gnss_constellation_"))
}

/// The largest horizontal error (m) of nav.csv against truth.csv over [t0, t1].
fn max_horizontal_error(nav: &Path, truth: &Path, t0: f64, t1: f64) -> f64 {
    let (nh, nr) = numeric_table(nav);
    let (th, tr) = numeric_table(truth);
    let col = |h: &[String], n: &str| h.iter().position(|x| x == n).expect(n);
    let (nt, na, no) = (col(&nh, "t_s"), col(&nh, "lat_deg"), col(&nh, "lon_deg"));
    let (tt, ta, to) = (col(&th, "t_s"), col(&th, "lat_deg"), col(&th, "lon_deg"));
    let mut worst: f64 = 0.0;
    let mut n = 0;
    for r in nr.iter().filter(|r| r[nt] >= t0 && r[nt] <= t1) {
        let k = tr.partition_point(|x| x[tt] < r[nt] - 1e-6);
        let Some(t) = tr.get(k).filter(|x| (x[tt] - r[nt]).abs() < 1e-6) else {
            continue;
        };
        let dn = (r[na] - t[ta]).to_radians() * 6_371_000.0;
        let de = (r[no] - t[to]).to_radians() * 6_371_000.0 * t[ta].to_radians().cos();
        worst = worst.max(dn.hypot(de));
        n += 1;
    }
    assert!(n > 100, "{}: {n} rows in [{t0}, {t1}]", nav.display());
    worst
}

#[test]
fn a_dragged_galileo_is_named_within_10_s_a_clean_sky_and_the_real_walk_raise_nothing() {
    let dir = scratch("constellation_spoof", "drag");
    let scenario = repo().join("bench/constellation/galileo_drag.toml");
    let text = std::fs::read_to_string(&scenario).expect("scenario");
    // The same scenario without its spoofer, beside its navigation file.
    let start = text.find("[[gnss_raw.spoofing]]").expect("spoofing table");
    let end = start + text[start..].find("[[segment]]").expect("segments");
    let clean = dir.join("clean.toml");
    std::fs::write(&clean, format!("{}{}", &text[..start], &text[end..])).expect("clean");
    std::fs::copy(
        repo().join("bench/constellation/walk_0827.nav"),
        dir.join("walk_0827.nav"),
    )
    .expect("navigation file copied");
    let runs = SEEDS.to_string();
    for (toml, out) in [(&scenario, "drag"), (&clean, "clean")] {
        let out = dir.join(out);
        let simulate = [
            "simulate",
            arg(toml),
            "-o",
            arg(&out),
            "--runs",
            &runs,
            "--seed",
            "1",
            "--quiet",
        ];
        stdout_of(&simulate);
    }

    for k in 0..SEEDS {
        let run = format!("run_{k:03}");
        let drag = dir.join("drag").join(&run);
        let (nav, json) = ins(&drag, "flag", &[]);
        let events = constellation_events(&json);
        let first = events.first().expect("an event");
        assert_eq!(
            first.0, "gnss_constellation_inconsistent_galileo",
            "{run}: {events:?}"
        );
        assert!(
            first.1 >= SPOOF_S.0 && first.1 <= SPOOF_S.0 + 10.0,
            "{run}: detected at {} s",
            first.1
        );
        let (h, rows) = numeric_table(&nav);
        let (ct, cf) = (
            h.iter().position(|x| x == "t_s").expect("t_s"),
            h.iter()
                .position(|x| x == "gnss_spoofing_suspected")
                .expect("flag"),
        );
        let flagged = |r: &Vec<f64>| r[cf] == 1.0;
        assert!(rows
            .iter()
            .filter(|r| r[ct] < SPOOF_S.0)
            .all(|r| !flagged(r)));
        assert!(rows
            .iter()
            .filter(|r| r[ct] > first.1 + 0.5 && r[ct] < SPOOF_S.1)
            .all(flagged));
        let (_, json) = ins(&dir.join("clean").join(&run), "clean", &[]);
        assert_eq!(constellation_events(&json), vec![], "{run} clean");
        if k == 0 {
            let truth = drag.join("truth.csv");
            let (excluded, json) = ins(&drag, "exclude", &["--spoofing-policy", "exclude"]);
            assert!(json["spoofing_excluded"].as_u64() > Some(40), "{json}");
            let e_flag = max_horizontal_error(&nav, &truth, SPOOF_S.0, SPOOF_S.1);
            let e_excl = max_horizontal_error(&excluded, &truth, SPOOF_S.0, SPOOF_S.1);
            assert!(
                e_excl < e_flag / 3.0,
                "exclude {e_excl:.2} m, flag {e_flag:.2} m"
            );
        }
    }

    let walk = repo().join("../shared/data/real/rtklibexplorer-walk_0827");
    if !walk.is_dir() {
        eprintln!("note: {} absent, real walk skipped", walk.display());
        return;
    }
    let (imu, ubx, out) = (
        walk.join("sextant-csv/imu.csv"),
        walk.join("gnss_1730.ubx"),
        dir.join("walk_nav.csv"),
    );
    let head = [
        "ins",
        "--coupling",
        "tight",
        "--imu",
        arg(&imu),
        "--gnss-raw",
        arg(&ubx),
        "--json",
        "-o",
        arg(&out),
    ];
    let json = json_of(&[&head[..], &WALK_SETUP[..]].concat());
    assert!(json["raw"]["tight_epochs"].as_u64() > Some(300), "{json}");
    assert_eq!(constellation_events(&json), vec![], "real walk");
}

/// The spoofed measurements are the clean ones (same seed: same noise) seen from the false
/// position: a Galileo row's pseudorange changes by `−eᵀ δr` and its Doppler by `eᵀ δv / λ`
/// (`e` from the row's elevation and azimuth, `δr = 0.5 m/s · (t − 100 s)` east), a GPS row
/// not at all, and `truth_spoofed` says which; bad tables name their line and key.
#[test]
fn the_spoofer_moves_only_its_constellation_and_bad_tables_name_their_line() {
    let dir = scratch("constellation_spoof", "physics");
    let text = std::fs::read_to_string(repo().join("bench/constellation/galileo_drag.toml"))
        .expect("scenario");
    std::fs::copy(
        repo().join("bench/constellation/walk_0827.nav"),
        dir.join("walk_0827.nav"),
    )
    .expect("navigation file copied");
    let start = text.find("[[gnss_raw.spoofing]]").expect("spoofing table");
    let end = start + text[start..].find("[[segment]]").expect("segments");
    let write = |name: &str, spoof: &str| {
        let p = dir.join(name);
        std::fs::write(&p, format!("{}{spoof}{}", &text[..start], &text[end..])).expect("toml");
        p
    };
    let table = &text[start..end];
    let outs: Vec<PathBuf> = [("drag.toml", table), ("clean.toml", "")]
        .iter()
        .map(|(name, spoof)| {
            let out = dir.join(name.trim_end_matches(".toml"));
            stdout_of(&[
                "simulate",
                arg(&write(name, spoof)),
                "-o",
                arg(&out),
                "--quiet",
            ]);
            out.join("gnss_raw.csv")
        })
        .collect();
    let (h, drag) = numeric_table(&outs[0]);
    let (hc, clean) = numeric_table(&outs[1]);
    assert_eq!(h.last().map(String::as_str), Some("truth_spoofed"));
    assert!(!hc.contains(&"truth_spoofed".to_string()), "{hc:?}");
    assert_eq!(drag.len(), clean.len());
    let col = |n: &str| h.iter().position(|x| x == n).expect(n);
    let (t, el, az, pr, dop, f, spoofed) = (
        col("t_s"),
        col("elevation_deg"),
        col("azimuth_deg"),
        col("pseudorange_m"),
        col("doppler_hz"),
        col("frequency_hz"),
        col("truth_spoofed"),
    );
    let sats = std::fs::read_to_string(&outs[0]).expect("csv");
    let galileo: Vec<bool> = sats.lines().skip(1).map(|l| l.contains(",E")).collect();
    let mut checked = 0;
    for ((d, c), is_galileo) in drag.iter().zip(&clean).zip(galileo) {
        let on = is_galileo && d[t] >= SPOOF_S.0 && d[t] <= SPOOF_S.1;
        assert_eq!(d[spoofed], f64::from(u8::from(on)), "row at {} s", d[t]);
        let (e, a) = (d[el].to_radians(), d[az].to_radians());
        let east = e.cos() * a.sin();
        let (dr, dv) = if on {
            (0.5 * (d[t] - SPOOF_S.0), 0.5)
        } else {
            (0.0, 0.0)
        };
        let lambda = 299_792_458.0 / d[f];
        assert!(
            (d[pr] - c[pr] + east * dr).abs() < 1e-6,
            "pseudorange at {} s",
            d[t]
        );
        assert!(
            (d[dop] - c[dop] - east * dv / lambda).abs() < 1e-6,
            "Doppler at {} s",
            d[t]
        );
        checked += usize::from(on);
    }
    assert!(checked > 300, "{checked} spoofed rows");

    let bad = [
        (
            "constellations = [\"Galileo\"]",
            "constellations = [\"GLONASS\"]",
            "GLONASS",
        ),
        ("end_s = 160.0", "end_s = 90.0", "before start_s"),
        ("drift_m_s = 0.5", "drift_m_s = -0.5", "drift_m_s"),
    ];
    for (from, to, says) in bad {
        let p = write("bad.toml", &table.replace(from, to));
        let line =
            text[..start].lines().count() + 1 + table.lines().position(|l| l == from).expect(from);
        let e = stderr_of_failure(&["simulate", arg(&p), "-o", arg(&dir.join("bad")), "--quiet"]);
        assert!(
            e.contains(&format!("bad.toml:{line}:"))
                && e.contains("gnss_raw.spoofing")
                && e.contains(says),
            "{e}"
        );
    }
    let gps_only = text.replace(
        "constellations = [\"GPS\", \"Galileo\"]",
        "constellations = [\"GPS\"]",
    );
    let p = dir.join("gps_only.toml");
    std::fs::write(&p, gps_only).expect("toml");
    let e = stderr_of_failure(&["simulate", arg(&p), "-o", arg(&dir.join("bad")), "--quiet"]);
    assert!(e.contains("not simulated"), "{e}");
}
