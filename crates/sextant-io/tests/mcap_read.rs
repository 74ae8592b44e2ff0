//! MCAP read back: what `McapWriter` writes (each chunk compression) is what `McapRosReader`
//! and the `ins` sources return, bit for bit, in file order; corrupt and foreign input give
//! errors, never a panic. (The outside readers, Foxglove's `mcap-ros2-support` and PyPI
//! `rosbags`, read our files in `.ci/export_test.sh`.)

use std::io::Cursor;

use sextant_io::export::mcap::{
    ImuMsg, McapCompression, McapWriter, NavSatFixMsg, OdometryMsg, COVARIANCE_TYPE_DIAGONAL_KNOWN,
    NAV_SAT_STATUS_FIX, NAV_SAT_STATUS_NO_FIX,
};
use sextant_io::export::mcap_read::{McapRosReader, RosMessage};
use sextant_io::nav_input::{GnssQuality, ImuData, McapGnssReader, McapImuReader, RecordSource};

fn imu(k: u32) -> ImuMsg {
    let x = f64::from(k);
    ImuMsg {
        t_s: 1.7e9 + 0.01 * x,
        orientation_xyzw: None,
        angular_velocity_rad_s: [0.1 * x, -0.2, 0.3],
        linear_acceleration_m_s2: [1.0, 2.0 + x, 9.81],
    }
}

fn fix(k: u32, status: i8) -> NavSatFixMsg {
    NavSatFixMsg {
        t_s: 1.7e9 + f64::from(k),
        status,
        service: 1,
        lat_deg: 47.1 + 1e-6 * f64::from(k),
        lon_deg: 8.5,
        alt_m: 500.25,
        position_covariance_enu_m2: [4.0, 0.0, 0.0, 0.0, 9.0, 0.0, 0.0, 0.0, 16.0],
        position_covariance_type: COVARIANCE_TYPE_DIAGONAL_KNOWN,
    }
}

/// Writes an MCAP with 30 IMU messages, 3 fixes (one without a fix) and an Odometry to a
/// temporary file; returns its path.
fn sample_file(compression: McapCompression) -> std::path::PathBuf {
    static FILES: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
    let n = FILES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let path = std::env::temp_dir().join(format!(
        "sextant_mcap_read_{}_{n}_{}.mcap",
        std::process::id(),
        compression.name()
    ));
    let f = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
    let mut w = McapWriter::new(f, compression).unwrap();
    for k in 0..30 {
        w.write_imu(&imu(k)).unwrap();
        if k % 10 == 0 {
            let status = if k == 10 {
                NAV_SAT_STATUS_NO_FIX
            } else {
                NAV_SAT_STATUS_FIX
            };
            w.write_nav_sat_fix(&fix(k / 10, status)).unwrap();
        }
    }
    w.write_odometry(&OdometryMsg {
        t_s: 1.7e9,
        position_enu_m: [1.0, 2.0, 3.0],
        orientation_xyzw: [0.0, 0.0, 0.0, 1.0],
        linear_flu_m_s: [0.0; 3],
        angular_flu_rad_s: [0.0; 3],
        pose_covariance: [1.0; 36],
        twist_covariance: [2.0; 36],
    })
    .unwrap();
    let stats = w.finish().unwrap();
    assert_eq!(
        (stats.imu.count, stats.fix.count, stats.odom.count),
        (30, 3, 1)
    );
    path
}

#[test]
fn every_compression_reads_back_bit_for_bit() {
    let mut sizes = vec![];
    for c in [
        McapCompression::None,
        McapCompression::Zstd,
        McapCompression::Lz4,
    ] {
        let path = sample_file(c);
        let bytes = std::fs::read(&path).unwrap();
        sizes.push(bytes.len());
        let mut r = McapRosReader::new(Cursor::new(bytes));
        let (mut imus, mut fixes) = (vec![], vec![]);
        while let Some(m) = r.next_message().unwrap() {
            match m {
                RosMessage::Imu(m) => imus.push(m),
                RosMessage::NavSatFix(m) => fixes.push(m),
            }
        }
        assert_eq!(r.skipped(), 1, "{c}: the Odometry is passed over");
        assert_eq!(imus.len(), 30, "{c}");
        for (k, m) in (0..).zip(&imus) {
            let want = imu(k);
            // Stamps keep whole nanoseconds.
            assert!(
                (m.t_s - want.t_s).abs() < 1e-6,
                "{c}: {} {}",
                m.t_s,
                want.t_s
            );
            assert_eq!(m.angular_velocity_rad_s, want.angular_velocity_rad_s, "{c}");
            assert_eq!(
                m.linear_acceleration_m_s2, want.linear_acceleration_m_s2,
                "{c}"
            );
        }
        assert_eq!(fixes.len(), 3, "{c}");
        let want = fix(2, NAV_SAT_STATUS_FIX);
        assert_eq!(fixes[1].status, NAV_SAT_STATUS_NO_FIX);
        assert_eq!(
            (fixes[2].lat_deg, fixes[2].lon_deg, fixes[2].alt_m),
            (want.lat_deg, want.lon_deg, want.alt_m)
        );
        assert_eq!(
            fixes[2].position_covariance_enu_m2,
            want.position_covariance_enu_m2
        );
        assert_eq!(
            fixes[2].position_covariance_type,
            COVARIANCE_TYPE_DIAGONAL_KNOWN
        );
        let _ = std::fs::remove_file(&path);
    }
    // Compression does something: the repetitive test messages shrink.
    assert!(sizes[1] < sizes[0] && sizes[2] < sizes[0], "{sizes:?}");
}

#[test]
fn ins_sources_give_frd_gps_time_records_and_skip_no_fix() {
    let path = sample_file(McapCompression::Zstd);
    let mut imu_src = McapImuReader::open(&path).unwrap();
    let first = imu_src.next_record().unwrap().unwrap();
    let mut n = 1;
    while imu_src.next_record().unwrap().is_some() {
        n += 1;
    }
    assert_eq!(n, 30);
    // UTC stamp 1.7e9 s (2023-11-14) is GPS time + 18 leap seconds.
    assert!((first.t_s - (1.7e9 + 18.0)).abs() < 1e-6, "{}", first.t_s);
    let ImuData::Rates {
        gyr_rad_s,
        acc_m_s2,
    } = first.data
    else {
        panic!("rates expected");
    };
    // FLU (0, -0.2, 0.3) and (1, 2, 9.81) → FRD.
    assert_eq!((gyr_rad_s.y, gyr_rad_s.z), (0.2, -0.3));
    assert_eq!((acc_m_s2.x, acc_m_s2.y, acc_m_s2.z), (1.0, -2.0, -9.81));
    let mut gnss = McapGnssReader::open(&path).unwrap();
    let a = gnss.next_record().unwrap().unwrap();
    let b = gnss.next_record().unwrap().unwrap();
    assert!(
        gnss.next_record().unwrap().is_none(),
        "the no-fix message is skipped"
    );
    assert_eq!(a.quality, GnssQuality::Single);
    // ENU diagonal (4, 9, 16) m² → σ north 3, east 2, down 4 m.
    let s = b.sigma_ned_m.unwrap();
    assert_eq!((s.x, s.y, s.z), (3.0, 2.0, 4.0));
    assert!((b.t_s - a.t_s - 2.0).abs() < 1e-6);
    let _ = std::fs::remove_file(&path);
}

#[test]
fn corrupt_and_foreign_input_are_errors() {
    let path = sample_file(McapCompression::Zstd);
    let bytes = std::fs::read(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    // Not MCAP at all.
    let mut r = McapRosReader::new(Cursor::new(b"t_s,gyr_x\n1,2\n".to_vec()));
    assert!(r.next_message().is_err());
    // Truncated in the middle of the data: an error, after whatever came before.
    let mut r = McapRosReader::new(Cursor::new(bytes[..bytes.len() / 2].to_vec()));
    let mut got_error = false;
    for _ in 0..100 {
        match r.next_message() {
            Ok(Some(_)) => {}
            Ok(None) => break,
            Err(_) => {
                got_error = true;
                break;
            }
        }
    }
    assert!(got_error, "a truncated file must not end quietly");
    // Every byte flipped in turn (a sample of positions): never a panic.
    for i in (8..bytes.len()).step_by(97) {
        let mut b = bytes.clone();
        b[i] ^= 0x5a;
        let mut r = McapRosReader::new(Cursor::new(b));
        for _ in 0..100 {
            if !matches!(r.next_message(), Ok(Some(_))) {
                break;
            }
        }
    }
}

/// Three files the `mcap_read` fuzz target found are errors, not a crash: a chunk header whose
/// compression name claims about 4 GiB (mcap 0.24 asked for that much at once: out of memory at
/// 1.3 GB), a chunk that decompresses past its declared size (an integer underflow inside mcap
/// 0.24: a panic with overflow checks, a wrapped count without) — both checked by mcap 0.26 —
/// and an uncompressed chunk whose record runs past the chunk's end (the same underflow in
/// mcap 0.26, caught by our framing check). A short attachment record, whose parse in mcap
/// 0.26 panics on a slice, is passed over: the reader parses schemas, channels and messages
/// only. Inputs kept as `fuzz/corpus/mcap_read/found_*`.
#[test]
fn corrupt_chunk_lengths_are_errors_not_crashes() {
    let bytes = include_bytes!("../../../fuzz/corpus/mcap_read/found_short_attachment");
    let mut r = McapRosReader::new(Cursor::new(bytes.to_vec()));
    for _ in 0..1000 {
        if !matches!(r.next_message(), Ok(Some(_))) {
            break;
        }
    }
    let files: [&[u8]; 3] = [
        include_bytes!("../../../fuzz/corpus/mcap_read/found_huge_read_request"),
        include_bytes!("../../../fuzz/corpus/mcap_read/found_decompressed_past_its_size"),
        include_bytes!(
            "../../../fuzz/corpus/mcap_read/found_uncompressed_chunk_record_past_its_end"
        ),
    ];
    for (k, bytes) in files.into_iter().enumerate() {
        let mut r = McapRosReader::new(Cursor::new(bytes.to_vec()));
        let failed = (0..1000).any(|_| match r.next_message() {
            Ok(Some(_)) => false,
            Ok(None) => panic!("file {k}: read to a valid end"),
            Err(_) => true,
        });
        assert!(failed, "file {k}: no error after 1000 messages");
    }
}
