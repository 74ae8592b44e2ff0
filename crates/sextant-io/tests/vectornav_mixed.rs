//! The VectorNav parsers against VectorNav's own Programming Library (1.2.0.0): the listing
//! `tests/data/vectornav/mixed_stream.vnproglib.txt` (copied from
//! `shared/data/protocols/vectornav/`) is what its PacketFinder and CompositeData decoded from
//! `mixed_stream.bin`. We must find the same packets at the same offsets with the same values,
//! and reject the corrupted binary packet (and the ASCII line with a 3-digit checksum) it skips.

use sextant_io::stream::{FrameKind, Splitter};
use sextant_io::vectornav::{AsciiMessage, AsyncMessage, BinaryPacket};

const STREAM: &[u8] = include_bytes!("data/vectornav/mixed_stream.bin");
const LISTING: &str = include_str!("data/vectornav/mixed_stream.vnproglib.txt");

struct Expected {
    offset: u64,
    binary: bool,
    async_type: Option<u8>,
    groups: Option<u8>,
    /// (key, values as printed)
    fields: Vec<(String, Vec<String>)>,
}

fn parse_listing() -> Vec<Expected> {
    let mut out: Vec<Expected> = Vec::new();
    for line in LISTING.lines() {
        if let Some(rest) = line.strip_prefix("packet@") {
            let mut it = rest.split_whitespace();
            let offset = it.next().unwrap().parse().unwrap();
            let mut e = Expected {
                offset,
                binary: false,
                async_type: None,
                groups: None,
                fields: vec![],
            };
            for kv in it {
                let (k, v) = kv.split_once('=').unwrap();
                match k {
                    "type" => e.binary = v == "BINARY",
                    "valid" => assert_eq!(v, "1"),
                    "asyncType" => e.async_type = Some(v.parse().unwrap()),
                    "groups" => e.groups = Some(u8::from_str_radix(&v[2..], 16).unwrap()),
                    _ => panic!("unknown key {k}"),
                }
            }
            out.push(e);
        } else if let Some(body) = line.strip_prefix("  ") {
            // Either "key=v1 v2 v3 [unit]" or several "k=v" pairs on one line.
            let e = out.last_mut().unwrap();
            let tokens: Vec<&str> = body.split_whitespace().collect();
            if tokens.iter().filter(|t| t.contains('=')).count() > 1 {
                for t in tokens {
                    let (k, v) = t.split_once('=').unwrap();
                    e.fields.push((k.to_string(), vec![v.to_string()]));
                }
            } else {
                let (k, first) = tokens[0].split_once('=').unwrap();
                let mut vals = vec![first.to_string()];
                vals.extend(
                    tokens[1..]
                        .iter()
                        .filter(|t| t.parse::<f64>().is_ok())
                        .map(|t| t.to_string()),
                );
                e.fields.push((k.to_string(), vals));
            }
        }
    }
    out
}

fn v3(a: [f64; 3]) -> Vec<f64> {
    a.to_vec()
}
fn f3(a: [f32; 3]) -> Vec<f64> {
    a.iter().map(|&x| f64::from(x)).collect()
}

/// Our decoded values under the listing's keys.
fn ascii_fields(m: &AsyncMessage) -> Vec<(&'static str, Vec<f64>)> {
    use AsyncMessage as A;
    let ins_common = |tow: f64, week: u16, status: u16| {
        vec![
            ("tow", vec![tow]),
            ("week", vec![f64::from(week)]),
            ("insStatus", vec![f64::from(status)]),
        ]
    };
    match m {
        A::Ymr(m) => vec![
            ("ypr", v3(m.ypr_deg)),
            ("mag", v3(m.mag_gauss)),
            ("accel", v3(m.accel_m_s2)),
            ("gyro", v3(m.gyro_rad_s)),
        ],
        A::Ypr(m) => vec![("ypr", v3(m.ypr_deg))],
        A::Qtn(m) => vec![("quat(x,y,z,w)", m.quat_xyzw.to_vec())],
        A::Qmr(m) => vec![
            ("quat(x,y,z,w)", m.quat_xyzw.to_vec()),
            ("mag", v3(m.mag_gauss)),
            ("accel", v3(m.accel_m_s2)),
            ("gyro", v3(m.gyro_rad_s)),
        ],
        A::Ins(m) => {
            let mut v = ins_common(m.tow_s, m.week, m.status);
            v.extend([
                ("ypr", v3(m.ypr_deg)),
                ("insLLA", vec![m.lat_deg, m.lon_deg, m.alt_m]),
                ("insVelNED", v3(m.vel_ned_m_s)),
                ("attU", vec![m.att_u_deg; 3]),
                ("posU", vec![m.pos_u_m]),
                ("velU", vec![m.vel_u_m_s]),
            ]);
            v
        }
        A::Ine(m) => {
            let mut v = ins_common(m.tow_s, m.week, m.status);
            v.extend([
                ("ypr", v3(m.ypr_deg)),
                ("attU", vec![m.att_u_deg; 3]),
                ("posU", vec![m.pos_u_m]),
                ("velU", vec![m.vel_u_m_s]),
            ]);
            v
        }
        A::Isl(m) => vec![
            ("ypr", v3(m.ypr_deg)),
            ("accel", v3(m.accel_m_s2)),
            ("gyro", v3(m.gyro_rad_s)),
            ("insLLA", vec![m.lat_deg, m.lon_deg, m.alt_m]),
            ("insVelNED", v3(m.vel_ned_m_s)),
        ],
        A::Imu(m) => vec![
            ("magUncomp", v3(m.mag_uncomp_gauss)),
            ("accelUncomp", v3(m.accel_uncomp_m_s2)),
            ("gyroUncomp", v3(m.gyro_uncomp_rad_s)),
            ("temp", vec![m.temp_c]),
            ("pres", vec![m.pressure_kpa]),
        ],
        A::Gps(m) => vec![
            ("gpsLLA", vec![m.lat_deg, m.lon_deg, m.alt_m]),
            ("gpsVelNED", v3(m.vel_ned_m_s)),
            ("numSats", vec![f64::from(m.num_sats)]),
            ("fix", vec![f64::from(m.fix)]),
        ],
        other => panic!("unexpected message {other:?}"),
    }
}

fn binary_fields(p: &BinaryPacket) -> Vec<(&'static str, Vec<f64>)> {
    let mut v = vec![];
    let c = &p.common;
    if let Some(t) = c.time_startup_ns {
        v.push(("timeStartup", vec![t as f64]));
    }
    if let Some(s) = c.ins_status {
        v.push(("insStatus", vec![f64::from(s)]));
    }
    if let Some(a) = c.ypr_deg {
        v.push(("ypr", f3(a)));
    }
    if let Some(q) = c.quat_xyzw {
        v.push(("quat(x,y,z,w)", q.iter().map(|&x| f64::from(x)).collect()));
    }
    if let Some(a) = c.accel_m_s2 {
        v.push(("accel", f3(a)));
    }
    if let Some(a) = c.angular_rate_rad_s {
        v.push(("gyro", f3(a)));
    }
    if let Some(a) = c.position_lla {
        v.push(("insLLA", a.to_vec()));
    }
    if let Some(a) = c.vel_ned_m_s {
        v.push(("insVelNED", f3(a)));
    }
    if let Some(t) = p.imu.temp_c {
        v.push(("temp", vec![f64::from(t)]));
    }
    if let Some(t) = p.imu.pres_kpa {
        v.push(("pres", vec![f64::from(t)]));
    }
    v
}

/// Compares a printed value with ours: equal to within half a unit of the last printed digit.
fn check_value(ctx: &str, printed: &str, ours: f64) {
    let expected = if let Some(hex) = printed.strip_prefix("0x") {
        f64::from(u32::from_str_radix(hex, 16).unwrap())
    } else {
        printed.parse::<f64>().unwrap()
    };
    let decimals = printed.split_once('.').map_or(0, |(_, d)| d.len());
    let tol = 0.5 * 10f64.powi(-(decimals as i32)) * (1.0 + 1e-9) + 1e-12 * expected.abs();
    assert!(
        (ours - expected).abs() <= tol,
        "{ctx}: printed {printed}, ours {ours}"
    );
}

fn run(chunk: usize) -> (Vec<(u64, FrameKind, Vec<u8>)>, sextant_io::stream::Counters) {
    let mut s = Splitter::new();
    let mut frames = vec![];
    for c in STREAM.chunks(chunk) {
        s.push(c);
        while let Some(f) = s.next_frame() {
            frames.push((f.offset, f.kind, f.bytes.to_vec()));
        }
    }
    s.finish();
    while let Some(f) = s.next_frame() {
        frames.push((f.offset, f.kind, f.bytes.to_vec()));
    }
    (frames, *s.counters())
}

#[test]
fn matches_vnproglib_packet_for_packet() {
    let expected = parse_listing();
    assert_eq!(expected.len(), 11, "listing has 9 ASCII + 2 binary packets");
    let (frames, counters) = run(STREAM.len());
    assert_eq!(
        frames.len(),
        expected.len(),
        "frames: {:?}",
        frames.iter().map(|f| f.0).collect::<Vec<_>>()
    );
    for (e, (offset, kind, bytes)) in expected.iter().zip(&frames) {
        assert_eq!(*offset, e.offset);
        let ours = if e.binary {
            assert_eq!(*kind, FrameKind::VnBinary);
            let p = BinaryPacket::parse(bytes).unwrap();
            assert_eq!(Some(p.groups()), e.groups);
            binary_fields(&p)
        } else {
            assert_eq!(*kind, FrameKind::VnAscii);
            let AsciiMessage::Async(m) = AsciiMessage::parse(bytes).unwrap() else {
                panic!("not an async message at {offset}")
            };
            assert_eq!(Some(m.async_type()), e.async_type, "at {offset}");
            ascii_fields(&m)
        };
        // Every field the library printed is one we decoded, with the same values.
        for (key, printed) in &e.fields {
            let (_, vals) = ours
                .iter()
                .find(|(k, _)| k == key)
                .unwrap_or_else(|| panic!("packet@{offset}: we lack {key}"));
            assert_eq!(vals.len(), printed.len(), "packet@{offset} {key}");
            for (p, v) in printed.iter().zip(vals) {
                check_value(&format!("packet@{offset} {key}"), p, *v);
            }
        }
        assert_eq!(
            ours.len(),
            e.fields.len(),
            "packet@{offset}: field sets differ"
        );
    }
    // The corrupted binary packet fails its CRC; the last YPR line has a 3-digit checksum.
    assert_eq!(counters.rejected_checksum, 1);
    assert!(counters.rejected_malformed >= 1);
    assert_eq!(counters.accepted, [9, 2, 0, 0]);
    let accepted: u64 = frames.iter().map(|f| f.2.len() as u64).sum();
    assert_eq!(counters.skipped_bytes + accepted, STREAM.len() as u64);
}

#[test]
fn chunking_does_not_matter() {
    let (whole, c_whole) = run(STREAM.len());
    for chunk in [1, 2, 3, 7, 64, 100] {
        let (f, c) = run(chunk);
        assert_eq!(f, whole, "chunk {chunk}");
        assert_eq!(c, c_whole, "chunk {chunk}");
    }
}

/// Fields of `mixed_stream.bin` (a synthesized stream) printed in other formats than real
/// devices use (see `vectornav_published.rs`): message, field indices (0-based after the
/// name), the device format. Our writer prints the device format; everything else is equal.
const SYNTHETIC_FORMATS: [(&str, &[usize], &str); 3] = [
    (
        "VNINE",
        &[6, 7, 8],
        "ECEF position %+012.3f (stream: %+010.1f)",
    ),
    ("VNIMU", &[9], "temperature %+05.1f (stream: %+06.1f)"),
    ("VNGPS", &[14], "time accuracy %.2E (stream: %.1E)"),
];

#[test]
fn ascii_messages_write_back_byte_for_byte() {
    let (frames, _) = run(STREAM.len());
    let mut exact = 0;
    let mut reformatted = 0;
    for (offset, _, bytes) in frames.iter().filter(|f| f.1 == FrameKind::VnAscii) {
        let msg = AsciiMessage::parse(bytes).unwrap();
        let ck = if bytes[bytes.len() - 7] == b'*' {
            sextant_io::vectornav::Checksum::Crc16
        } else {
            sextant_io::vectornav::Checksum::Xor8
        };
        let line = msg.to_line(ck);
        let original = std::str::from_utf8(bytes).unwrap();
        let name = &original[1..6];
        match SYNTHETIC_FORMATS.iter().find(|(n, _, _)| *n == name) {
            None => {
                assert_eq!(line, original, "packet@{offset}");
                exact += 1;
            }
            Some((_, idx, what)) => {
                let split = |l: &str| -> Vec<String> {
                    let body = &l[7..l.rfind('*').unwrap()];
                    body.split(',').map(str::to_string).collect()
                };
                let (a, b) = (split(&line), split(original));
                assert_eq!(a.len(), b.len(), "packet@{offset}");
                for i in 0..a.len() {
                    if idx.contains(&i) {
                        let (x, y): (f64, f64) = (a[i].parse().unwrap(), b[i].parse().unwrap());
                        assert_eq!(x, y, "packet@{offset} field {i} ({what})");
                        assert_ne!(a[i], b[i], "packet@{offset} field {i}: expected {what}");
                    } else {
                        assert_eq!(a[i], b[i], "packet@{offset} field {i}");
                    }
                }
                reformatted += 1;
            }
        }
    }
    assert_eq!((exact, reformatted), (6, 3));
}

#[test]
fn binary_packets_write_back_byte_for_byte() {
    let (frames, _) = run(STREAM.len());
    for (offset, _, bytes) in frames.iter().filter(|f| f.1 == FrameKind::VnBinary) {
        let p = BinaryPacket::parse(bytes).unwrap();
        let mut out = vec![];
        p.write(&mut out).unwrap();
        assert_eq!(&out, bytes, "packet@{offset}");
    }
}

#[test]
fn corrupted_packet_is_a_crc_error() {
    // The third binary packet (offset 1191) differs from the second in one payload byte.
    let corrupted = &STREAM[1191..1227];
    match BinaryPacket::parse(corrupted) {
        Err(sextant_io::vectornav::VnError::BadCrc { .. }) => {}
        other => panic!("expected a CRC error, got {other:?}"),
    }
}
