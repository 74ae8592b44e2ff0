//! `sextant live` without a filter passes the receiver's fields through unchanged: its time and
//! date, fix quality, satellites, HDOP, sea-level height and geoid separation, speed, course,
//! heading, and (for NMEA) its sentences byte for byte, however the stream is cut into reads.
//! Reference fields: pyubx2 and pynmea2 (tools/gen_live_vectors.py →
//! tests/data/live/expected.json). Plain files play stamped by their own time tags, so every
//! live mode runs on the shared walk log.

mod common;

use std::fs;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use serde_json::Value;
use sextant_io::nmea::{parse, Sentence, M_S_PER_KNOT};
use sextant_io::serial::RawRecorder;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/live")
        .join(name)
}

fn expected(file: &str) -> Vec<Value> {
    let text = fs::read_to_string(data("expected.json")).unwrap();
    let v: Value = serde_json::from_str(&text).unwrap();
    v[file].as_array().unwrap().clone()
}

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sextant_live_pt_{name}_{}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Runs `sextant live ARGS -o nmea=DIR/out.nmea -o csv=DIR/out.csv`; returns (NMEA, CSV rows).
fn live(dir: &Path, args: &[&str]) -> (String, Vec<Vec<f64>>) {
    let nmea = dir.join("out.nmea");
    let csv = dir.join("out.csv");
    let mut all: Vec<String> = vec!["live".into()];
    all.extend(args.iter().map(|a| a.to_string()));
    all.extend([
        "-o".into(),
        format!("nmea={}", s(&nmea)),
        "-o".into(),
        format!("csv={}", s(&csv)),
    ]);
    let refs: Vec<&str> = all.iter().map(String::as_str).collect();
    let out = common::sextant(&refs);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = fs::read_to_string(&csv)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (fs::read_to_string(&nmea).unwrap(), rows)
}

fn f(v: &Value, k: &str) -> f64 {
    v[k].as_f64().unwrap_or_else(|| panic!("{k} in {v}"))
}

/// GPS time (s since 1970) of a UTC ISO date `yyyy-mm-dd` and time `hh:mm:ss[.ffffff][+00:00]`.
fn gpst(date: &str, time: &str) -> f64 {
    let d: Vec<i64> = date.split('-').map(|x| x.parse().unwrap()).collect();
    let time = time.split('+').next().unwrap();
    let t: Vec<f64> = time.split(':').map(|x| x.parse().unwrap()).collect();
    // Days from civil (Howard Hinnant's algorithm).
    let (y, m) = if d[1] <= 2 {
        (d[0] - 1, d[1] + 9)
    } else {
        (d[0], d[1] - 3)
    };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let doy = (153 * m + 2) / 5 + d[2] - 1;
    let days = era * 146_097 + yoe * 365 + yoe / 4 - yoe / 100 + doy - 719_468;
    days as f64 * 86_400.0 + t[0] * 3600.0 + t[1] * 60.0 + t[2] + 18.0
}

/// Every GGA, RMC, VTG and HDT of `nmea` against pynmea2's fields of `file`.
fn same_fields_as_pynmea2(nmea: &str, file: &str) {
    let want = expected(file);
    let got: Vec<Sentence> = nmea
        .lines()
        .filter(|l| ["GGA", "RMC", "VTG", "HDT"].contains(&&l[3..6]))
        .map(|l| parse(l.as_bytes()).unwrap().sentence)
        .collect();
    assert_eq!(got.len(), want.len());
    let opt = |v: &Value, k: &str| v[k].as_f64();
    for (g, w) in got.iter().zip(&want) {
        match g {
            Sentence::Gga(g) => {
                assert_eq!(g.quality as i64, w["quality"].as_i64().unwrap(), "{w}");
                assert_eq!(g.num_sats.map(i64::from), w["num_sats"].as_i64(), "{w}");
                assert_eq!(g.hdop, opt(w, "hdop"), "{w}");
                assert_eq!(g.alt_msl_m, opt(w, "alt_msl_m"), "{w}");
                assert_eq!(g.geoid_sep_m, opt(w, "geoid_sep_m"), "{w}");
                assert!((g.lat_deg.unwrap() - f(w, "lat_deg")).abs() < 1e-9, "{w}");
                assert!((g.lon_deg.unwrap() - f(w, "lon_deg")).abs() < 1e-9, "{w}");
            }
            Sentence::Rmc(r) => {
                let kn = |v: Option<f64>| v.map(|x| (x / M_S_PER_KNOT * 1e3).round() / 1e3);
                assert_eq!(kn(r.speed_m_s), opt(w, "speed_kn"), "{w}");
                assert_eq!(r.course_deg, opt(w, "course_deg"), "{w}");
                let d = r.date.unwrap();
                let iso = format!("{:04}-{:02}-{:02}", d.year, d.month, d.day);
                assert_eq!(iso, w["date"].as_str().unwrap(), "{w}");
            }
            Sentence::Vtg(v) => assert_eq!(v.course_true_deg, opt(w, "course_deg"), "{w}"),
            Sentence::Hdt(h) => assert_eq!(h.heading_deg, opt(w, "heading_deg"), "{w}"),
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn nmea_passes_through_byte_for_byte_with_the_receivers_time_and_heights() {
    let dir = tempdir("nmea");
    for file in ["rtk.nmea", "walk_head.nmea"] {
        let input = fs::read_to_string(data(file)).unwrap();
        let (nmea, rows) = live(&dir, &["-i", &format!("file:{}", s(&data(file)))]);
        assert_eq!(nmea, input, "{file}");
        same_fields_as_pynmea2(&nmea, file);
        // CSV: one row per epoch, t_s the receiver's GPS time (its date, never the host's),
        // the height the sea-level height plus the receiver's own geoid separation.
        let want = expected(file);
        let ggas: Vec<&Value> = want.iter().filter(|w| w["type"] == "GGA").collect();
        let rmcs: Vec<&Value> = want.iter().filter(|w| w["type"] == "RMC").collect();
        assert_eq!(rows.len(), ggas.len(), "{file}");
        for ((r, g), m) in rows.iter().zip(&ggas).zip(&rmcs) {
            let t = gpst(m["date"].as_str().unwrap(), g["time"].as_str().unwrap());
            assert!((r[1] - t).abs() < 1e-6, "{file}: t_s {} vs {t}", r[1]);
            let h = f(g, "alt_msl_m") + f(g, "geoid_sep_m");
            assert!((r[5] - h).abs() < 1e-9, "{file}: alt {} vs {h}", r[5]);
        }
    }
}

#[test]
fn sentences_of_one_epoch_in_separate_reads_make_one_fix() {
    // Every sentence of rtk.nmea in its own read, the host a second ahead of the GPS clock;
    // the first GGA precedes its RMC (the date).
    let dir = tempdir("reads");
    let input = fs::read_to_string(data("rtk.nmea")).unwrap();
    let log = dir.join("split.sxraw");
    let mut r = RawRecorder::new(BufWriter::new(fs::File::create(&log).unwrap())).unwrap();
    for (k, line) in input.split_inclusive('\n').enumerate() {
        // Cut each sentence in two reads as well.
        let (a, b) = line.split_at(line.len() / 2);
        for (j, part) in [a, b].iter().enumerate() {
            let t_ns = 1_000_000_000 + (k as u64 * 2 + j as u64) * 1_000_000;
            r.record_ns(t_ns, part.as_bytes()).unwrap();
        }
    }
    r.flush().unwrap();
    drop(r);
    let (nmea, rows) = live(&dir, &["--replay", s(&log)]);
    assert_eq!(nmea, input);
    assert_eq!(rows.len(), 4);
    let t0 = gpst("2024-08-27", "17:30:01");
    for (k, r) in rows.iter().enumerate() {
        assert!((r[1] - (t0 + k as f64)).abs() < 1e-6, "t_s {}", r[1]);
    }
}

#[test]
fn ubx_nav_pvt_becomes_nmea_with_the_receivers_fields() {
    let dir = tempdir("ubx");
    let (nmea, rows) = live(
        &dir,
        &["-i", &format!("file:{}", s(&data("walk_head.ubx")))],
    );
    let want = expected("walk_head.ubx");
    let ggas: Vec<_> = nmea.lines().filter(|l| l.starts_with("$GNGGA")).collect();
    let rmcs: Vec<_> = nmea.lines().filter(|l| l.starts_with("$GNRMC")).collect();
    assert_eq!((ggas.len(), rmcs.len(), rows.len()), (8, 8, 8));
    for ((g, m), w) in ggas.iter().zip(&rmcs).zip(&want) {
        let Sentence::Gga(g) = parse(g.as_bytes()).unwrap().sentence else {
            panic!()
        };
        let Sentence::Rmc(m) = parse(m.as_bytes()).unwrap().sentence else {
            panic!()
        };
        // carrSoln 2 (fixed) → quality 4; numSV as given; no HDOP in NAV-PVT: left empty.
        assert_eq!(w["carrSoln"], 2);
        assert_eq!(g.quality, 4, "{w}");
        assert_eq!(g.num_sats.map(i64::from), w["numSV"].as_i64());
        assert_eq!(g.hdop, None);
        assert!(
            (g.alt_msl_m.unwrap() - f(w, "hMSL_mm") * 1e-3).abs() < 1e-9,
            "{w}"
        );
        let sep = (f(w, "height_mm") - f(w, "hMSL_mm")) * 1e-3;
        assert!((g.geoid_sep_m.unwrap() - sep).abs() < 1e-9, "{w}");
        // The receiver's UTC time (to the centisecond written) and date.
        let t = g.time.unwrap();
        let utc = f(w, "hour") * 3600.0 + f(w, "min") * 60.0 + f(w, "second") + f(w, "nano") * 1e-9;
        assert!((t.seconds_of_day() - utc).abs() < 0.011, "{t:?} vs {w}");
        let d = m.date.unwrap();
        assert_eq!(
            (d.year as i64, d.month as i64, d.day as i64),
            (
                w["year"].as_i64().unwrap(),
                w["month"].as_i64().unwrap(),
                w["day"].as_i64().unwrap()
            )
        );
        let speed = f(w, "gSpeed_mm_s") * 1e-3;
        assert!(
            (m.speed_m_s.unwrap() - speed).abs() < 0.001 * M_S_PER_KNOT,
            "{w}"
        );
        assert!(
            (m.course_deg.unwrap() - f(w, "headMot_deg")).abs() < 0.006,
            "{w}"
        );
    }
}

/// The shared walk log, when present (`../shared` beside the repository).
fn walk() -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/real/rtklibexplorer-walk_0827");
    if p.exists() {
        Some(p)
    } else {
        eprintln!("skipped: {} not present", p.display());
        None
    }
}

#[test]
fn every_live_mode_runs_on_the_shared_walk_files() {
    let Some(w) = walk() else { return };
    let dir = tempdir("walk");
    let ubx = w.join("gnss_1730.ubx");
    let vnb = dir.join("imu.vnb");
    common::stdout_of(&["convert", s(&w.join("sextant-csv/imu.csv")), "-o", s(&vnb)]);
    // Pass-through: 536 NAV-PVT epochs, t_s on the receiver's clock from the first row.
    let (_, rows) = live(&dir, &["--replay", s(&ubx)]);
    assert_eq!(rows.len(), 536);
    assert!(
        (rows[0][1] - 1_756_402_239.75).abs() < 0.01,
        "{}",
        rows[0][1]
    );
    assert!(rows.windows(2).all(|r| r[1][1] - r[0][1] < 1.0));
    // The walk as NMEA (live's own NMEA of the UBX log), then --ins on both, and --ahrs.
    let nmea = dir.join("walk.nmea");
    fs::copy(dir.join("out.nmea"), &nmea).unwrap();
    let cfg = dir.join("walk.toml");
    fs::write(&cfg, "align_min_speed_m_s = 0.8\n").unwrap();
    for gnss in [&ubx, &nmea] {
        let out = common::sextant(&[
            "live",
            "--ins",
            "--config",
            s(&cfg),
            "--replay",
            s(&vnb),
            s(gnss),
            "-o",
            &format!("csv={}", s(&dir.join("ins.csv"))),
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success() && err.contains("INS aligned"), "{err}");
    }
    let out = common::sextant(&[
        "live",
        "--ahrs",
        "--replay",
        s(&vnb),
        s(&ubx),
        "-o",
        &format!("csv={}", s(&dir.join("ahrs.csv"))),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success() && err.contains("20455 samples"),
        "{err}"
    );
}

#[test]
fn json_summary_on_stdout() {
    let dir = tempdir("json");
    let rtk = data("rtk.nmea");
    let out_nmea = format!("nmea={}", s(&dir.join("o.nmea")));
    let v = common::json_of(&["live", "--replay", s(&rtk), "-o", &out_nmea, "--json"]);
    assert_eq!(v["solutions_written"], 4, "{v}");
    assert_eq!(v["inputs"][0]["fixes"], 4, "{v}");
    assert_eq!(v["inputs"][0]["frames_nmea"], 20, "{v}");
    assert_eq!(v["inputs"][0]["bytes"], 1104, "{v}");
    assert!(v["warning"].is_null(), "{v}");
    assert!(v["filter"].as_str().unwrap().starts_with("pass-through"));
    // The INS that never aligns says so in the JSON too.
    let v = common::json_of(&["live", "--ins", "--replay", s(&rtk), "--json"]);
    assert!(
        v["warning"].as_str().unwrap().contains("never aligned"),
        "{v}"
    );
    // JSON and a stream on stdout would mix: refused.
    let err = common::stderr_of_failure(&["live", "--replay", s(&rtk), "-o", "nmea=-", "--json"]);
    assert!(err.contains("--json prints on stdout"), "{err}");
}

#[test]
fn a_file_without_time_tags_plays_as_read_and_replay_says_why_not() {
    let dir = tempdir("untimed");
    let mut text = String::new();
    for _ in 0..3 {
        sextant_io::nmea::write_sentence(&mut text, "GP", "GSV,1,1,01,05,40,083,46").unwrap();
    }
    let path = dir.join("gsv.nmea");
    fs::write(&path, &text).unwrap();
    let out = common::sextant(&["live", "-i", &format!("file:{}", s(&path))]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success() && err.contains("frames_nmea=3"),
        "{err}"
    );
    let err = common::stderr_of_failure(&["live", "--replay", s(&path)]);
    assert!(err.contains("gsv.nmea: no time tag"), "{err}");
}
