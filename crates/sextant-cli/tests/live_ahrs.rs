//! `sextant live --ahrs`: the real-time AHRS on a VectorNav binary stream gives exactly what
//! `sextant ahrs` gives on the same samples (the batch command is the judge: same filter,
//! same parameters, same time steps), its VectorNav ASCII ($VNYPR, $VNQTN), VectorNav binary
//! and NMEA ($GNHDT, $GNTHS) outputs carry the same attitude with valid checksums, a replay of the recorded raw
//! input reproduces every output bit for bit, and a recorded log played at recorded speed is
//! reported at its true sample rate (within 5 %).

mod live_support;

use std::fs;
use std::path::Path;
use std::time::Instant;

use live_support::{imu_packet, imu_stream, spawn, summary_value, true_yaw_rad, RATE_HZ};
use sextant_io::serial::RawRecorder;
use sextant_io::stream::Splitter;
use sextant_io::vectornav::{AsciiMessage, AsyncMessage, BinaryPacket};

fn sextant(args: &[&str]) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_sextant"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "sextant {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn p(dir: &Path, name: &str) -> String {
    dir.join(name).to_str().unwrap().to_string()
}

/// Rows of a CSV file (header dropped), parsed.
fn csv_rows(path: &str) -> Vec<Vec<f64>> {
    fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

#[test]
fn live_ahrs_equals_batch_ahrs_and_replays_bit_for_bit() {
    let dir = tempfile_dir("live_ahrs_batch");
    let vnb = p(&dir, "imu.vnb");
    fs::write(&vnb, imu_stream(2000)).unwrap();
    // The judge: `sextant convert` to sensor CSV, then the batch `sextant ahrs`.
    sextant(&["convert", &vnb, "-o", &p(&dir, "imu.csv")]);
    sextant(&["ahrs", &p(&dir, "imu.csv"), "-o", &p(&dir, "batch.csv")]);
    let outs = |tag: &str| {
        vec![
            format!("csv={}", p(&dir, &format!("{tag}.csv"))),
            format!("vn-ypr={}", p(&dir, &format!("{tag}.ypr"))),
            format!("vn-qtn={}", p(&dir, &format!("{tag}.qtn"))),
            format!("nmea={}", p(&dir, &format!("{tag}.nmea"))),
            format!("vn-binary={}", p(&dir, &format!("{tag}.vnb"))),
        ]
    };
    let mut args = vec![
        "live".to_string(),
        "-i".into(),
        format!("file:{vnb}"),
        "--ahrs".into(),
    ];
    for o in outs("live") {
        args.extend(["-o".to_string(), o]);
    }
    args.extend(["--record".to_string(), p(&dir, "rec.sxraw")]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    sextant(&args);

    let batch = fs::read(p(&dir, "batch.csv")).unwrap();
    let live = fs::read(p(&dir, "live.csv")).unwrap();
    assert!(batch == live, "live --ahrs CSV differs from sextant ahrs");
    let rows = csv_rows(&p(&dir, "batch.csv"));
    assert_eq!(rows.len(), 2000);

    // Every output line parses with a valid checksum and carries the batch attitude.
    let ypr = fs::read_to_string(p(&dir, "live.ypr")).unwrap();
    let qtn = fs::read_to_string(p(&dir, "live.qtn")).unwrap();
    assert_eq!(ypr.lines().count(), 2000);
    assert_eq!(qtn.lines().count(), 2000);
    for ((y, q), row) in ypr.lines().zip(qtn.lines()).zip(&rows) {
        assert!(y.starts_with("$VNYPR,") && y.len() == 36, "{y}");
        let Ok(AsciiMessage::Async(AsyncMessage::Ypr(m))) = AsciiMessage::parse(y.as_bytes())
        else {
            panic!("{y}")
        };
        for (got, want) in m.ypr_deg.iter().zip(&row[5..8]) {
            assert!((got - want).abs() <= 0.0005 + 1e-9, "{y} vs {row:?}");
        }
        let Ok(AsciiMessage::Async(AsyncMessage::Qtn(m))) = AsciiMessage::parse(q.as_bytes())
        else {
            panic!("{q}")
        };
        // Scalar last: (x, y, z, w) = columns q_x, q_y, q_z, q_w.
        let want = [row[2], row[3], row[4], row[1]];
        for (got, want) in m.quat_xyzw.iter().zip(&want) {
            assert!((got - want).abs() <= 5e-7 + 1e-12, "{q} vs {row:?}");
        }
    }
    // NMEA: magnetic heading → HDT + THS (mode A) per sample, heading in [0, 360).
    let nmea = fs::read_to_string(p(&dir, "live.nmea")).unwrap();
    let mut ths = 0;
    for (line, row) in nmea.lines().filter(|l| l.starts_with("$GNTHS")).zip(&rows) {
        let n = sextant_io::nmea::parse(line.as_bytes()).unwrap();
        let sextant_io::nmea::Sentence::Ths(t) = n.sentence else {
            panic!("{line}")
        };
        assert_eq!(t.mode, Some('A'));
        let h = t.heading_deg.unwrap();
        let want = row[5].rem_euclid(360.0);
        let d = (h - want + 180.0).rem_euclid(360.0) - 180.0;
        assert!(
            d.abs() <= 0.005 + 1e-9 && (0.0..360.0).contains(&h),
            "{line} vs {want}"
        );
        ths += 1;
    }
    assert_eq!(ths, 2000);
    assert_eq!(
        nmea.lines().filter(|l| l.starts_with("$GNHDT")).count(),
        2000
    );
    // VectorNav binary: one CRC-valid packet per sample (our splitter and parser), TimeStartup
    // = the sample time, YPR and quaternion = the batch values rounded to f32.
    let bin = fs::read(p(&dir, "live.vnb")).unwrap();
    let mut splitter = Splitter::new();
    splitter.push(&bin);
    splitter.finish();
    let mut packets = vec![];
    while let Some(frame) = splitter.next_frame() {
        packets.push(BinaryPacket::from_frame(&frame).unwrap());
    }
    assert_eq!(splitter.counters().rejected(), 0);
    assert_eq!(packets.len(), 2000);
    for (pk, row) in packets.iter().zip(&rows) {
        let c = &pk.common;
        assert_eq!(c.time_startup_ns, Some((row[0] * 1e9).round() as u64));
        let ypr = c.ypr_deg.unwrap();
        for (got, want) in ypr.iter().zip(&row[5..8]) {
            assert!((f64::from(*got) - want).abs() < 1e-4, "{ypr:?} vs {row:?}");
        }
        let q = c.quat_xyzw.unwrap();
        for (got, want) in q.iter().zip([row[2], row[3], row[4], row[1]]) {
            assert_eq!(*got, want as f32);
        }
    }
    // The filter tracks the true heading of the synthetic motion (within 2° at the end).
    let last = rows.last().unwrap();
    let truth = true_yaw_rad(last[0]).to_degrees();
    let d = (last[5] - truth + 180.0).rem_euclid(360.0) - 180.0;
    assert!(d.abs() < 2.0, "yaw {} vs true {truth}", last[5]);

    // Replay of the recording: every output identical.
    let mut args = vec![
        "live".to_string(),
        "--replay".into(),
        p(&dir, "rec.sxraw"),
        "--ahrs".into(),
    ];
    for o in outs("replay") {
        args.extend(["-o".to_string(), o]);
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    sextant(&args);
    for ext in ["csv", "ypr", "qtn", "nmea", "vnb"] {
        let a = fs::read(p(&dir, &format!("live.{ext}"))).unwrap();
        let b = fs::read(p(&dir, &format!("replay.{ext}"))).unwrap();
        assert!(a == b, "replay .{ext} differs");
    }
}

#[test]
fn live_reads_the_same_ahrs_config_as_sextant_ahrs() {
    let dir = tempfile_dir("live_ahrs_config");
    let vnb = p(&dir, "imu.vnb");
    fs::write(&vnb, imu_stream(500)).unwrap();
    let toml = p(&dir, "ahrs.toml");
    fs::write(
        &toml,
        "declination_deg = 10.0\ngyr_noise_deg_s_sqrt_hz = 0.02\n",
    )
    .unwrap();
    sextant(&["convert", &vnb, "-o", &p(&dir, "imu.csv")]);
    sextant(&[
        "ahrs",
        &p(&dir, "imu.csv"),
        "-o",
        &p(&dir, "batch.csv"),
        "--config",
        &toml,
    ]);
    let live = |extra: &[&str], out: &str| {
        let mut a = vec!["live", "-i"];
        let input = format!("file:{vnb}");
        let o = format!("csv={}", p(&dir, out));
        a.extend([input.as_str(), "--ahrs", "-o", o.as_str()]);
        a.extend(extra);
        sextant(&a);
        fs::read(p(&dir, out)).unwrap()
    };
    let with = live(&["--config", &toml], "live.csv");
    assert!(with == fs::read(p(&dir, "batch.csv")).unwrap());
    // The declination of the file shifts the heading by 10°.
    let without = live(&[], "default.csv");
    assert!(with != without);
    let last = |b: &[u8]| -> f64 {
        let t = String::from_utf8(b.to_vec()).unwrap();
        t.lines()
            .last()
            .unwrap()
            .split(',')
            .nth(5)
            .unwrap()
            .parse()
            .unwrap()
    };
    let d = (last(&with) - last(&without) + 180.0).rem_euclid(360.0) - 180.0;
    assert!((d - 10.0).abs() < 0.5, "heading shift {d}");
}

#[test]
fn recorded_log_plays_at_recorded_speed_and_reports_its_rate() {
    let dir = tempfile_dir("live_ahrs_rate");
    // 3 s at 100 Hz, one packet per chunk, recorded host stamps 10 ms apart; packet 150 has
    // a flipped payload bit (its CRC fails: rejected, counted, the run goes on).
    let log = p(&dir, "imu.sxraw");
    let mut rec = RawRecorder::new(fs::File::create(&log).unwrap()).unwrap();
    let n = 301u64;
    for k in 0..n {
        let mut packet = imu_packet(k);
        if k == 150 {
            packet[20] ^= 0x10;
        }
        rec.record_ns(1_000_000_000 + k * 10_000_000, &packet)
            .unwrap();
    }
    rec.flush().unwrap();
    drop(rec);
    let start = Instant::now();
    let run = spawn(&[
        "live",
        "-i",
        &format!("file:{log}"),
        "--ahrs",
        "-o",
        &format!("csv={}", p(&dir, "out.csv")),
        "--status",
    ]);
    let lines = run.finish(vec![]);
    let wall = start.elapsed().as_secs_f64();
    assert!(wall >= 2.9, "played in {wall} s, expected the recorded 3 s");
    let host_hz = summary_value(&lines, "imu_rate_hz");
    let sensor_hz = summary_value(&lines, "imu_rate_sensor_hz");
    assert!(
        (host_hz / RATE_HZ - 1.0).abs() < 0.05,
        "host rate {host_hz} Hz"
    );
    // Sensor clock: 300 samples delivered (one rejected) over 3 s of sensor time.
    assert!(
        (sensor_hz - 299.0 / 3.0).abs() < 1e-3, // printed with 3 decimals
        "sensor rate {sensor_hz} Hz"
    );
    assert_eq!(summary_value(&lines, "imu_samples"), (n - 1) as f64);
    assert_eq!(summary_value(&lines, "rejected"), 1.0);
    assert_eq!(summary_value(&lines, "solutions_written"), (n - 1) as f64);
    // Status lines (once a second): the IMU rate of the last interval, the filter state.
    let status: Vec<&String> = lines.iter().filter(|l| l.starts_with("in0 ")).collect();
    assert!(status.len() >= 2, "{lines:#?}");
    let full = status[1]; // the first may cover a partial second
    let hz: f64 = full
        .split("imu ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .unwrap()
        .parse()
        .unwrap();
    assert!((hz / RATE_HZ - 1.0).abs() < 0.1, "status rate {hz}: {full}");
    assert!(full.contains("AHRS magnetic heading"), "{full}");
    // The rejected packet shows in the status lines after t = 1.5 s.
    assert!(status.last().unwrap().contains(" rej 1 "), "{status:#?}");
    let latency = summary_value(&lines, "latency_mean_ms");
    eprintln!("measured: host rate {host_hz:.3} Hz, mean chunk-to-output latency {latency:.3} ms");
}

/// A fresh directory under the target dir's temp area.
fn tempfile_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("sextant_{name}_{}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}
