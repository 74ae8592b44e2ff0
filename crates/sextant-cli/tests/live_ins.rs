//! `sextant live --ins`: the real-time GNSS/INS on device byte streams made from a simulated
//! drive (`sextant simulate`, 73 s, 100 Hz IMU, 10 Hz GNSS; `sextant convert` to a VectorNav
//! binary IMU stream and NMEA GGA+RMC) gives the final position `sextant ins` gives on the
//! simulator's CSVs, is within a few metres of the truth, writes valid NMEA / `$VNINS` /
//! binary / CSV, replays bit for bit, and flags bad input without failing.
//!
//! The two device streams are played as recorded logs (`--replay`, as fast as possible) whose
//! host stamps are what a host would see: IMU packets at their sensor time, each GNSS epoch
//! 55 ms after its time of validity (receiver latency, `gnss_latency_s = 0.055`), on a host
//! clock 10⁵ s ahead of the IMU's `TimeStartup`, so the filter has to carry the NMEA GPS times
//! into the IMU clock through host time.

use std::fs;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use sextant_io::serial::RawRecorder;
use sextant_io::stream::{FrameKind, Splitter};
use sextant_io::vectornav::BinaryPacket;

const SCENARIO: &str = r#"
seed = 7
[trajectory]
start_lat_deg = 47.3769
start_lon_deg = 8.5417
start_alt_m = 410.0
start_heading_deg = 30.0
start_speed_m_s = 0.0
[limits]
max_accel_m_s2 = 2.0
max_jerk_m_s3 = 2.0
max_lateral_accel_m_s2 = 4.0
[imu]
grade = "industrial"
rate_hz = 100.0
[gnss]
rate_hz = 10.0
latency_s = 0.05
error_scale = 0.3
[[segment]]
type = "hold"
duration_s = 20.0
[[segment]]
type = "accelerate"
speed_m_s = 10.0
[[segment]]
type = "turn"
by_deg = 90.0
radius_m = 50.0
[[segment]]
type = "hold"
duration_s = 20.0
[[segment]]
type = "turn"
by_deg = -90.0
radius_m = 50.0
[[segment]]
type = "hold"
duration_s = 10.0
"#;

/// UTC of t = 0 of the simulation (`sextant convert --epoch`), and its GPS time (UTC + 18 s).
const EPOCH_UTC: &str = "2026-12-13T12:00:00Z";
const EPOCH_GPST_S: f64 = 1_797_163_200.0 + 18.0;
/// Host clock at IMU time 0, s.
///
/// Kept below 2⁵³ ns (104 days) so that ns → s → ns is exact: `RawReplay` hands the pipeline
/// `ns as f64 * 1e-9`, and re-recording a replay with Unix-sized stamps (1.7e18 ns) would move
/// them by a few hundred ns (a live run's own recording replays exactly at any size).
const HOST0_S: f64 = 1.0e5;
/// Receiver latency: GNSS epochs reach the host this long after their time of validity.
const LATENCY_S: f64 = 0.055;

fn sextant(args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_sextant"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "sextant {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sextant_live_ins_{name}_{}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

fn p(dir: &Path, name: &str) -> String {
    dir.join(name).to_str().unwrap().to_string()
}

/// Header and rows of a numeric CSV.
fn csv(path: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

/// Horizontal and vertical distance between two positions (degrees, metres), m.
fn distance_m(a: (f64, f64, f64), b: (f64, f64, f64)) -> (f64, f64) {
    let r = 6_371_000.0;
    let dn = (a.0 - b.0).to_radians() * r;
    let de = (a.1 - b.1).to_radians() * r * a.0.to_radians().cos();
    (dn.hypot(de), (a.2 - b.2).abs())
}

fn record(path: &str, chunks: &[(f64, Vec<u8>)]) {
    let mut r = RawRecorder::new(BufWriter::new(fs::File::create(path).unwrap())).unwrap();
    for (t, bytes) in chunks {
        r.record_ns((t * 1e9).round() as u64, bytes).unwrap();
    }
    r.flush().unwrap();
}

/// The IMU stream as host-stamped chunks: one VectorNav binary packet each, at its sensor time.
fn imu_chunks(vnb: &[u8]) -> Vec<(f64, Vec<u8>)> {
    let mut s = Splitter::new();
    s.push(vnb);
    let mut out = vec![];
    while let Some(f) = s.next_frame() {
        assert_eq!(f.kind, FrameKind::VnBinary);
        let pkt = BinaryPacket::from_frame(&f).unwrap();
        let t = pkt.common.time_startup_ns.unwrap() as f64 * 1e-9;
        out.push((HOST0_S + t, f.bytes.to_vec()));
    }
    out
}

/// The NMEA stream as chunks: one GGA+RMC epoch each, `LATENCY_S` after its time of validity
/// (the simulator's `t_s` of the same row). `convert` also writes VTG with a velocity; it is
/// left out, so that each epoch is the two sentences the receiver-split tests cut.
fn gnss_chunks(nmea: &str, t_valid: &[f64]) -> Vec<(f64, Vec<u8>)> {
    let lines: Vec<&str> = nmea
        .lines()
        .filter(|l| l.get(3..6) != Some("VTG"))
        .collect();
    assert_eq!(lines.len(), 2 * t_valid.len());
    lines
        .chunks(2)
        .zip(t_valid)
        .map(|(l, t)| {
            (
                HOST0_S + t + LATENCY_S,
                format!("{}\r\n{}\r\n", l[0], l[1]).into_bytes(),
            )
        })
        .collect()
}

struct Scenario {
    dir: PathBuf,
}

/// Simulates, converts to device streams, writes the recorded logs and the INS config.
fn scenario(name: &str) -> Scenario {
    let dir = tempdir(name);
    fs::write(dir.join("drive.toml"), SCENARIO).unwrap();
    sextant(&["simulate", &p(&dir, "drive.toml"), "-o", &p(&dir, "sim")]);
    sextant(&[
        "convert",
        &p(&dir, "sim/imu.csv"),
        "-o",
        &p(&dir, "imu.vnb"),
    ]);
    // The receiver's fixes as a navigation CSV with velocity, so RMC carries speed and course.
    let (h, rows) = csv(&p(&dir, "sim/gnss.csv"));
    let c = |n: &str| col(&h, n);
    let (t, la, lo, al, vn, ve) = (
        c("t_s"),
        c("lat_deg"),
        c("lon_deg"),
        c("alt_m"),
        c("vn_m_s"),
        c("ve_m_s"),
    );
    let mut nav = String::from("t_s,lat_deg,lon_deg,alt_m,vel_n_m_s,vel_e_m_s,vel_d_m_s\n");
    // The judge's GNSS input: what GGA + RMC carry (position, horizontal velocity; no σ, so
    // the defaults `sextant live` uses: 3 m N/E, 5 m D, 0.1 m/s, and 100 m/s down velocity).
    let mut judge = String::from(
        "t_s,lat_deg,lon_deg,alt_m,vn_m_s,ve_m_s,vd_m_s,sigma_n_m,sigma_e_m,sigma_d_m,sigma_vn_m_s,sigma_ve_m_s,sigma_vd_m_s\n",
    );
    for r in &rows {
        nav += &format!(
            "{},{},{},{},{},{},0\n",
            r[t], r[la], r[lo], r[al], r[vn], r[ve]
        );
        judge += &format!(
            "{},{},{},{},{},{},0,3,3,5,0.1,0.1,100\n",
            r[t], r[la], r[lo], r[al], r[vn], r[ve]
        );
    }
    fs::write(dir.join("fixes.csv"), nav).unwrap();
    fs::write(dir.join("gnss_judge.csv"), judge).unwrap();
    sextant(&[
        "convert",
        &p(&dir, "fixes.csv"),
        "-o",
        &p(&dir, "gnss.nmea"),
        "--to",
        "nmea",
        "--epoch",
        EPOCH_UTC,
    ]);
    let t_valid: Vec<f64> = rows.iter().map(|r| r[t]).collect();
    record(
        &p(&dir, "imu.sxraw"),
        &imu_chunks(&fs::read(dir.join("imu.vnb")).unwrap()),
    );
    record(
        &p(&dir, "gnss.sxraw"),
        &gnss_chunks(
            &fs::read_to_string(dir.join("gnss.nmea")).unwrap(),
            &t_valid,
        ),
    );
    fs::write(
        dir.join("ins.toml"),
        format!("gnss_latency_s = {LATENCY_S}\n"),
    )
    .unwrap();
    Scenario { dir }
}

fn live(s: &Scenario, tag: &str, inputs: &[&str]) -> String {
    let d = &s.dir;
    let out = Command::new(env!("CARGO_BIN_EXE_sextant"))
        .args(live_args(s, tag, inputs))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "sextant live: {stderr}");
    let _ = d;
    stderr
}

fn live_args(s: &Scenario, tag: &str, inputs: &[&str]) -> Vec<String> {
    let d = &s.dir;
    let mut args: Vec<String> = vec!["live".into()];
    args.extend(inputs.iter().map(|x| x.to_string()));
    args.extend(["--ins", "--config"].map(String::from));
    args.push(p(d, "ins.toml"));
    for (fmt, ext) in [
        ("csv", "csv"),
        ("nmea", "nmea"),
        ("vn-ascii", "vn"),
        ("vn-binary", "bin"),
    ] {
        args.push("-o".into());
        args.push(format!("{fmt}={}", p(d, &format!("{tag}.{ext}"))));
    }
    args
}

#[test]
fn live_ins_agrees_with_sextant_ins_and_truth_and_replays() {
    let s = scenario("main");
    let d = &s.dir;
    let imu_log = p(d, "imu.sxraw");
    let gnss_log = p(d, "gnss.sxraw");
    let rec = p(d, "rec.sxraw");
    let stderr = live(
        &s,
        "live",
        &["--replay", &imu_log, &gnss_log, "--record", &rec],
    );
    assert!(stderr.contains("INS aligned"), "{stderr}");

    // The judge: the post-processing command on the simulator's CSVs, same configuration.
    sextant(&[
        "ins",
        "--imu",
        &p(d, "sim/imu.csv"),
        "--gnss",
        &p(d, "gnss_judge.csv"),
        "--config",
        &p(d, "ins.toml"),
        "-o",
        &p(d, "ins.csv"),
    ]);
    let (jh, jrows) = csv(&p(d, "ins.csv"));
    let jl = jrows.last().unwrap();
    let judge_end = (
        jl[col(&jh, "lat_deg")],
        jl[col(&jh, "lon_deg")],
        jl[col(&jh, "alt_m")],
    );

    let (lh, lrows) = csv(&p(d, "live.csv"));
    assert!(lrows.len() > 5000, "{} live solutions", lrows.len());
    let ll = lrows.last().unwrap();
    let live_end = (
        ll[col(&lh, "lat_deg")],
        ll[col(&lh, "lon_deg")],
        ll[col(&lh, "alt_m")],
    );
    let t_end = ll[col(&lh, "t_s")] - EPOCH_GPST_S;
    assert!(
        (t_end - jl[col(&jh, "t_s")]).abs() < 1e-3,
        "live ends at {t_end}, ins at {}",
        jl[0]
    );
    let (dh, dv) = distance_m(live_end, judge_end);
    eprintln!("live vs sextant ins, final position: horizontal {dh:.6} m, vertical {dv:.6} m");
    assert!(
        dh < 0.01 && dv < 0.01,
        "live {live_end:?} vs ins {judge_end:?}: {dh} m, {dv} m"
    );

    // Every live epoch against the judge's row at the same time: position, velocity, attitude.
    let judge_at = |t: f64| {
        jrows
            .iter()
            .find(|r| (r[0] - t).abs() < 1e-4)
            .unwrap_or_else(|| panic!("no judge row at {t}"))
    };
    let names = [
        "vn_m_s",
        "ve_m_s",
        "vd_m_s",
        "roll_deg",
        "pitch_deg",
        "yaw_deg",
    ];
    let (mut max_h, mut max_v, mut max_vel, mut max_att) = (0f64, 0f64, 0f64, 0f64);
    let first = jrows
        .iter()
        .position(|r| r[col(&jh, "aligned")] == 1.0)
        .unwrap();
    let t_first_live = lrows[0][col(&lh, "t_s")] - EPOCH_GPST_S;
    assert!(
        (t_first_live - jrows[first][0]).abs() < 1e-4,
        "aligned at {t_first_live} vs {}",
        jrows[first][0]
    );
    for r in lrows.iter().step_by(10) {
        let j = judge_at(r[col(&lh, "t_s")] - EPOCH_GPST_S);
        let pos = |row: &[f64], h: &[String]| {
            (
                row[col(h, "lat_deg")],
                row[col(h, "lon_deg")],
                row[col(h, "alt_m")],
            )
        };
        let (dh, dv) = distance_m(pos(r, &lh), pos(j, &jh));
        max_h = max_h.max(dh);
        max_v = max_v.max(dv);
        for (k, n) in names.iter().enumerate() {
            let d = (r[col(&lh, n)] - j[col(&jh, n)]).abs();
            if k < 3 {
                max_vel = max_vel.max(d);
            } else {
                max_att = max_att.max((d + 180.0).rem_euclid(360.0) - 180.0);
            }
        }
    }
    eprintln!("live vs sextant ins, whole run: position {max_h:.6} m / {max_v:.6} m, velocity {max_vel:.6} m/s, attitude {max_att:.6} deg");
    // Tolerances: the live filter sees the fixes through NMEA (GGA lat/lon to 1e-7 arcmin =
    // 0.2 mm, heights to 1 mm, RMC speed to 0.001 kn = 0.5 mm/s, course to 0.01°) and the IMU
    // through VectorNav binary f32 (7 digits); just after the alignment (yaw σ still degrees)
    // the filter amplifies that rounding to ≈ 1 mm, 3.4 mm/s, 0.016° (measured), which then
    // decays (< 0.001° after 40 s). Limits: 1 cm, 1 cm/s, 0.05°.
    assert!(
        max_h < 0.01 && max_v < 0.01 && max_vel < 0.01 && max_att < 0.05,
        "{max_h} {max_v} {max_vel} {max_att}"
    );

    // Truth at the end.
    let (th, trows) = csv(&p(d, "sim/truth.csv"));
    let tr = trows
        .iter()
        .min_by(|a, b| (a[0] - t_end).abs().total_cmp(&(b[0] - t_end).abs()))
        .unwrap();
    let truth_end = (
        tr[col(&th, "lat_deg")],
        tr[col(&th, "lon_deg")],
        tr[col(&th, "alt_m")],
    );
    let (th_m, tv_m) = distance_m(live_end, truth_end);
    eprintln!("live vs truth, final position: horizontal {th_m:.3} m, vertical {tv_m:.3} m");
    assert!(
        th_m < 3.0 && tv_m < 5.0,
        "live {live_end:?} vs truth {truth_end:?}"
    );

    // Every NMEA sentence parses (checksum) and the last GGA is the last CSV position.
    let nmea = fs::read_to_string(p(d, "live.nmea")).unwrap();
    // Per solution: GGA, RMC, VTG, HDT, each with a valid checksum, carrying the CSV's position
    // (within the GGA digits), speed and course (RMC/VTG digits) and yaw (HDT, 0.01°); a
    // computed solution invents no satellite count or HDOP.
    use sextant_io::nmea::Sentence;
    let lines: Vec<&str> = nmea.lines().collect();
    assert_eq!(lines.len(), 4 * lrows.len());
    let wrap = |d: f64| (d + 180.0).rem_euclid(360.0) - 180.0;
    for (group, r) in lines.chunks(4).zip(&lrows).step_by(7) {
        let parsed: Vec<Sentence> = group
            .iter()
            .map(|l| {
                sextant_io::nmea::parse(l.as_bytes())
                    .unwrap_or_else(|e| panic!("{l}: {e}"))
                    .sentence
            })
            .collect();
        let [Sentence::Gga(g), Sentence::Rmc(m), Sentence::Vtg(v), Sentence::Hdt(h)] = &parsed[..]
        else {
            panic!("{group:?}")
        };
        assert_eq!((g.num_sats, g.hdop), (None, None), "{group:?}");
        let gga = (
            g.lat_deg.unwrap(),
            g.lon_deg.unwrap(),
            g.alt_msl_m.unwrap() + g.geoid_sep_m.unwrap(),
        );
        let (dh, dv) = distance_m(
            gga,
            (
                r[col(&lh, "lat_deg")],
                r[col(&lh, "lon_deg")],
                r[col(&lh, "alt_m")],
            ),
        );
        assert!(dh < 0.001 && dv < 0.002, "GGA vs CSV: {dh} m, {dv} m");
        let (vn, ve) = (r[col(&lh, "vn_m_s")], r[col(&lh, "ve_m_s")]);
        let course = ve.atan2(vn).to_degrees();
        for (speed, c) in [
            (m.speed_m_s, m.course_deg),
            (v.speed_m_s, v.course_true_deg),
        ] {
            assert!((speed.unwrap() - vn.hypot(ve)).abs() < 0.001, "{group:?}");
            if vn.hypot(ve) > 1.0 {
                assert!(wrap(c.unwrap() - course).abs() < 0.006, "{group:?}");
            }
        }
        assert!(
            wrap(h.heading_deg.unwrap() - r[col(&lh, "yaw_deg")]).abs() < 0.006,
            "{group:?}"
        );
    }
    let vn = fs::read_to_string(p(d, "live.vn")).unwrap();
    assert_eq!(vn.lines().count(), lrows.len());
    for line in vn.lines() {
        assert!(line.starts_with("$VNINS,"), "{line}");
        sextant_io::vectornav::AsciiMessage::parse(line.as_bytes())
            .unwrap_or_else(|e| panic!("{line}: {e}"));
    }
    let mut sp = Splitter::new();
    sp.push(&fs::read(p(d, "live.bin")).unwrap());
    let mut packets = 0;
    while let Some(f) = sp.next_frame() {
        let pkt = BinaryPacket::from_frame(&f).unwrap();
        assert!(pkt.common.position_lla.is_some() && pkt.common.ypr_deg.is_some());
        packets += 1;
    }
    assert_eq!(packets, lrows.len());
    assert_eq!(sp.counters().rejected(), 0);

    // Replay of the run's own recording (input 0 → rec.sxraw, input 1 → rec.sxraw.1) gives the
    // same bytes for every output.
    live(&s, "again", &["--replay", &rec, &format!("{rec}.1")]);
    for ext in ["csv", "nmea", "vn", "bin"] {
        assert!(
            fs::read(p(d, &format!("live.{ext}"))).unwrap()
                == fs::read(p(d, &format!("again.{ext}"))).unwrap(),
            "replay differs: {ext}"
        );
    }
}

/// The NMEA stream with GGA and RMC of each epoch in separate reads (RMC 5 ms after its GGA),
/// as a serial line delivers them.
fn split_gnss_chunks(chunks: &[(f64, Vec<u8>)]) -> Vec<(f64, Vec<u8>)> {
    let mut out = vec![];
    for (t, bytes) in chunks {
        let text = String::from_utf8(bytes.clone()).unwrap();
        for (k, line) in text.split_inclusive('\n').enumerate() {
            out.push((t + 0.005 * k as f64, line.as_bytes().to_vec()));
        }
    }
    out
}

#[test]
fn gga_and_rmc_in_separate_reads_align_as_one_epoch() {
    let s = scenario("split");
    let d = &s.dir;
    let gnss = fs::read_to_string(d.join("gnss.nmea")).unwrap();
    let (h, rows) = csv(&p(d, "sim/gnss.csv"));
    let t_valid: Vec<f64> = rows.iter().map(|r| r[col(&h, "t_s")]).collect();
    record(
        &p(d, "split.sxraw"),
        &split_gnss_chunks(&gnss_chunks(&gnss, &t_valid)),
    );
    let together = live(
        &s,
        "together",
        &["--replay", &p(d, "imu.sxraw"), &p(d, "gnss.sxraw")],
    );
    let split = live(
        &s,
        "split",
        &["--replay", &p(d, "imu.sxraw"), &p(d, "split.sxraw")],
    );
    assert!(split.contains("INS aligned"), "{split}");
    assert!(together.contains("INS aligned"), "{together}");
    let end = |tag: &str| {
        let (h, rows) = csv(&p(d, &format!("{tag}.csv")));
        let l = rows.last().unwrap().clone();
        (
            l[col(&h, "lat_deg")],
            l[col(&h, "lon_deg")],
            l[col(&h, "alt_m")],
        )
    };
    // The epoch now completes 5 ms later, and the time mapping sees that arrival: the time of
    // validity moves by 5 ms (5 cm at 10 m/s), nothing more.
    let (dh, dv) = distance_m(end("split"), end("together"));
    assert!(dh < 0.1 && dv < 0.02, "split vs together: {dh} m, {dv} m");
}

/// NMEA sentence with its checksum.
fn sentence(body: &str) -> String {
    let mut s = String::new();
    sextant_io::nmea::write_sentence(&mut s, "GN", body).unwrap();
    s
}

#[test]
fn bad_input_is_flagged_not_fatal() {
    let s = scenario("bad");
    let d = &s.dir;
    // A GNSS stream without fixes (GGA quality 0, RMC status V): no solution, a warning.
    let nofix: Vec<(f64, Vec<u8>)> = (0..700)
        .map(|k| {
            let t = HOST0_S + k as f64 * 0.1 + LATENCY_S;
            let text = sentence("GGA,120000.00,,,,,0,00,99.9,,M,,M,,")
                + &sentence("RMC,120000.00,V,,,,,,,131226,,,N");
            (t, text.into_bytes())
        })
        .collect();
    record(&p(d, "nofix.sxraw"), &nofix);
    let stderr = live(
        &s,
        "nofix",
        &["--replay", &p(d, "imu.sxraw"), &p(d, "nofix.sxraw")],
    );
    assert!(
        stderr.contains("warning: the INS never aligned (7285 IMU samples, 0 GNSS fixes"),
        "{stderr}"
    );
    assert!(stderr.contains("frames_nmea=1400"), "{stderr}");
    assert_eq!(fs::read(p(d, "nofix.csv")).unwrap().len(), 0);

    // RMC only (no altitude): the fixes are counted and not used.
    let (h, rows) = csv(&p(d, "sim/gnss.csv"));
    let rmc: Vec<(f64, Vec<u8>)> = fs::read_to_string(d.join("gnss.nmea"))
        .unwrap()
        .lines()
        .filter(|l| l.starts_with("$GNRMC"))
        .zip(&rows)
        .map(|(l, r)| {
            (
                HOST0_S + r[col(&h, "t_s")] + LATENCY_S,
                format!("{l}\r\n").into_bytes(),
            )
        })
        .collect();
    record(&p(d, "rmc.sxraw"), &rmc);
    let stderr = live(
        &s,
        "rmc",
        &["--replay", &p(d, "imu.sxraw"), &p(d, "rmc.sxraw")],
    );
    assert!(
        stderr.contains("729 fixes without height (RMC only) ignored"),
        "{stderr}"
    );
    assert!(
        stderr.contains("warning: the INS never aligned"),
        "{stderr}"
    );

    // A NaN in a sensor CSV: `sextant convert` and `sextant ins` refuse it with file:line.
    let csv_text = fs::read_to_string(p(d, "sim/imu.csv")).unwrap();
    let bad: Vec<String> = csv_text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 3000 {
                let mut f: Vec<&str> = l.split(',').collect();
                f[2] = "NaN";
                f.join(",")
            } else {
                l.to_string()
            }
        })
        .collect();
    fs::write(d.join("bad.csv"), bad.join("\n") + "\n").unwrap();
    for args in [
        vec!["convert", "bad.csv", "-o", "bad.vnb"],
        vec![
            "ins",
            "--imu",
            "bad.csv",
            "--gnss",
            "gnss_judge.csv",
            "-o",
            "bad_ins.csv",
        ],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_sextant"))
            .current_dir(d)
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success()
                && err.contains("bad.csv:3001")
                && err.contains("gyr_y_rad_s")
                && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }

    // The same NaN inside the device stream (a CRC-valid VectorNav packet with a NaN rate):
    // `sextant live --ins` counts and skips that sample and still navigates.
    let mut chunks = imu_chunks(&fs::read(d.join("imu.vnb")).unwrap());
    let mut nan = BinaryPacket::parse(&chunks[2999].1).unwrap();
    nan.common.angular_rate_rad_s = Some([f32::NAN, 0.0, 0.0]);
    chunks[2999].1.clear();
    nan.write(&mut chunks[2999].1).unwrap();
    record(&p(d, "imu_nan.sxraw"), &chunks);
    let stderr = live(
        &s,
        "nan",
        &["--replay", &p(d, "imu_nan.sxraw"), &p(d, "gnss.sxraw")],
    );
    assert!(
        stderr.contains("1 bad samples (non-finite or non-increasing) ignored"),
        "{stderr}"
    );
    assert!(stderr.contains("INS aligned"), "{stderr}");
    let (_, rows) = csv(&p(d, "nan.csv"));
    assert!(rows.len() > 5000 && rows.iter().all(|r| r.iter().all(|v| v.is_finite())));

    // The IMU restarts (TimeStartup back to 0 at packet 4000, sample 40 s): bridged, the run
    // carries on and ends within a few metres of the truth.
    let mut chunks = imu_chunks(&fs::read(d.join("imu.vnb")).unwrap());
    for (_, bytes) in chunks.iter_mut().skip(4000) {
        let mut pkt = BinaryPacket::parse(bytes).unwrap();
        pkt.common.time_startup_ns = pkt.common.time_startup_ns.map(|ns| ns - 39_990_000_000);
        bytes.clear();
        pkt.write(bytes).unwrap();
    }
    record(&p(d, "imu_restart.sxraw"), &chunks);
    let stderr = live(
        &s,
        "restart",
        &["--replay", &p(d, "imu_restart.sxraw"), &p(d, "gnss.sxraw")],
    );
    assert!(stderr.contains("1 IMU clock restarts bridged"), "{stderr}");
    let (h, rows) = csv(&p(d, "restart.csv"));
    let last = rows.last().unwrap();
    let t_end = last[col(&h, "t_s")] - EPOCH_GPST_S;
    let (th, trows) = csv(&p(d, "sim/truth.csv"));
    let tr = trows
        .iter()
        .min_by(|a, b| (a[0] - t_end).abs().total_cmp(&(b[0] - t_end).abs()))
        .unwrap();
    assert!((t_end - 72.85).abs() < 0.01, "ends at {t_end}");
    let pos = |r: &[f64], h: &[String]| {
        (
            r[col(h, "lat_deg")],
            r[col(h, "lon_deg")],
            r[col(h, "alt_m")],
        )
    };
    let (dh, dv) = distance_m(pos(last, &h), pos(tr, &th));
    assert!(dh < 3.0 && dv < 5.0, "{dh} {dv}");
}

/// The simulator's fixes as UBX NAV-PVT frames (UTC date and time valid, 1e-7° positions, mm
/// heights, mm/s velocity, hAcc/vAcc/sAcc from the simulator's σ), each `LATENCY_S` after its
/// time of validity; and the judge's CSV with exactly those values and the σ `sextant live`
/// derives from them (hAcc/√2 per horizontal axis, vAcc, sAcc per velocity axis).
fn ubx_chunks(gnss_csv: &str) -> (Vec<(f64, Vec<u8>)>, String) {
    use sextant_io::ubx::{NavPvt, UbxMessage};
    let (h, rows) = csv(gnss_csv);
    let c = |n: &str| col(&h, n);
    let mut judge = String::from(
        "t_s,lat_deg,lon_deg,alt_m,vn_m_s,ve_m_s,vd_m_s,sigma_n_m,sigma_e_m,sigma_d_m,sigma_vn_m_s,sigma_ve_m_s,sigma_vd_m_s\n",
    );
    let mut chunks = vec![];
    for r in &rows {
        let t = r[c("t_s")];
        let ms = (t * 1000.0).round() as i64;
        let mm = |v: f64| (v * 1000.0).round() as i32;
        let h_acc = (r[c("sigma_n_m")].hypot(r[c("sigma_e_m")]) * 1000.0).round() as u32;
        let v_acc = (r[c("sigma_d_m")] * 1000.0).round() as u32;
        let s_acc = (r[c("sigma_vn_m_s")] * 1000.0).round() as u32;
        let pvt = NavPvt {
            i_tow_ms: (ms % 604_800_000) as u32,
            year: 2026,
            month: 12,
            day: 13,
            hour: 12,
            min: (ms / 60_000) as u8,
            sec: ((ms / 1000) % 60) as u8,
            nano_ns: ((ms % 1000) * 1_000_000) as i32,
            valid: 3,
            fix_type: 3,
            flags: 1,
            num_sv: 11,
            lat_1e7_deg: (r[c("lat_deg")] * 1e7).round() as i32,
            lon_1e7_deg: (r[c("lon_deg")] * 1e7).round() as i32,
            height_mm: mm(r[c("alt_m")]),
            h_acc_mm: h_acc,
            v_acc_mm: v_acc,
            vel_n_mm_s: mm(r[c("vn_m_s")]),
            vel_e_mm_s: mm(r[c("ve_m_s")]),
            vel_d_mm_s: mm(r[c("vd_m_s")]),
            s_acc_mm_s: s_acc,
            ..Default::default()
        };
        let mut bytes = vec![];
        UbxMessage::NavPvt(pvt).write(&mut bytes).unwrap();
        chunks.push((HOST0_S + t + LATENCY_S, bytes));
        let ne = h_acc as f64 * 1e-3 / std::f64::consts::SQRT_2;
        let sv = s_acc as f64 * 1e-3;
        judge += &format!(
            "{t},{},{},{},{},{},{},{ne},{ne},{},{sv},{sv},{sv}\n",
            pvt.lat_deg(),
            pvt.lon_deg(),
            pvt.height_m(),
            pvt.vel_n_mm_s as f64 * 1e-3,
            pvt.vel_e_mm_s as f64 * 1e-3,
            pvt.vel_d_mm_s as f64 * 1e-3,
            v_acc as f64 * 1e-3,
        );
    }
    (chunks, judge)
}

#[test]
fn ubx_nav_pvt_fixes_with_their_accuracies() {
    let s = scenario("ubx");
    let d = &s.dir;
    let (chunks, judge) = ubx_chunks(&p(d, "sim/gnss.csv"));
    record(&p(d, "ubx.sxraw"), &chunks);
    fs::write(d.join("ubx_judge.csv"), judge).unwrap();
    let stderr = live(
        &s,
        "ubx",
        &["--replay", &p(d, "imu.sxraw"), &p(d, "ubx.sxraw")],
    );
    assert!(
        stderr.contains("frames_ubx=729") && stderr.contains("INS aligned"),
        "{stderr}"
    );
    sextant(&[
        "ins",
        "--imu",
        &p(d, "sim/imu.csv"),
        "--gnss",
        &p(d, "ubx_judge.csv"),
        "--config",
        &p(d, "ins.toml"),
        "-o",
        &p(d, "ubx_ins.csv"),
    ]);
    let (jh, jrows) = csv(&p(d, "ubx_ins.csv"));
    let (lh, lrows) = csv(&p(d, "ubx.csv"));
    let pos = |row: &[f64], h: &[String]| {
        (
            row[col(h, "lat_deg")],
            row[col(h, "lon_deg")],
            row[col(h, "alt_m")],
        )
    };
    let (jl, ll) = (jrows.last().unwrap(), lrows.last().unwrap());
    assert!((ll[col(&lh, "t_s")] - EPOCH_GPST_S - jl[0]).abs() < 1e-3);
    let (dh, dv) = distance_m(pos(ll, &lh), pos(jl, &jh));
    eprintln!("UBX: live vs sextant ins, final position: horizontal {dh:.6} m, vertical {dv:.6} m");
    // Same values on both sides (the judge reads the NAV-PVT numbers); what differs is the
    // f32 IMU and the time carried through host time (< 1 µs): 1 cm.
    assert!(dh < 0.01 && dv < 0.01, "{dh} {dv}");
    let (th, trows) = csv(&p(d, "sim/truth.csv"));
    let t_end = ll[col(&lh, "t_s")] - EPOCH_GPST_S;
    let tr = trows
        .iter()
        .min_by(|a, b| (a[0] - t_end).abs().total_cmp(&(b[0] - t_end).abs()))
        .unwrap();
    let (th_m, tv_m) = distance_m(pos(ll, &lh), pos(tr, &th));
    eprintln!("UBX: live vs truth, final position: horizontal {th_m:.3} m, vertical {tv_m:.3} m");
    assert!(th_m < 3.0 && tv_m < 5.0);
}
