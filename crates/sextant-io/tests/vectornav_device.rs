//! Real device lines (`tests/data/vectornav/device_lines.txt`, copied from
//! `shared/data/protocols/vectornav/`, public captures of VN-100/VN-200 output) decode and are
//! written back byte for byte from the decoded values; writers round-trip through the parser.

use proptest::prelude::*;
use sextant_io::vectornav::ascii::{Ins, Ymr};
use sextant_io::vectornav::binary::{
    AttitudeGroup, CommonGroup, GnssGroup, ImuGroup, InsGroup, TimeGroup, UtcTime,
};
use sextant_io::vectornav::{AsciiMessage, AsyncMessage, BinaryPacket, Checksum, VnError};

const LINES: &str = include_str!("data/vectornav/device_lines.txt");

#[test]
fn device_lines_reproduce_byte_for_byte() {
    let mut n = 0;
    for line in LINES.lines() {
        let msg = AsciiMessage::parse(line.as_bytes()).unwrap();
        assert!(matches!(
            msg,
            AsciiMessage::Async(AsyncMessage::Ins(_) | AsyncMessage::Ymr(_))
        ));
        let out = msg.to_line(Checksum::Xor8);
        assert_eq!(out.trim_end(), line);
        n += 1;
    }
    assert_eq!(n, 5);
}

#[test]
fn device_values_decode() {
    let first = LINES.lines().next().unwrap();
    let AsciiMessage::Async(AsyncMessage::Ins(ins)) =
        AsciiMessage::parse(first.as_bytes()).unwrap()
    else {
        panic!()
    };
    assert_eq!(ins.week, 2048);
    assert_eq!(ins.status, 0x8085);
    assert_eq!(ins.tow_s, 224159.474991);
    assert_eq!(ins.lon_deg, -88.20139124);
    assert_eq!(ins.vel_u_m_s, 0.2);
}

#[test]
fn checksum_errors_are_reported() {
    let line = LINES.lines().next().unwrap();
    let mut bad = line.as_bytes().to_vec();
    bad[10] = b'9';
    assert!(matches!(
        AsciiMessage::parse(&bad),
        Err(VnError::BadChecksum { .. })
    ));
    let crc_line = AsciiMessage::parse(line.as_bytes())
        .unwrap()
        .to_line(Checksum::Crc16);
    assert!(AsciiMessage::parse(crc_line.as_bytes()).is_ok());
    let unchecked = AsciiMessage::parse(line.as_bytes())
        .unwrap()
        .to_line(Checksum::Unchecked);
    assert!(unchecked.ends_with("*XX\r\n"));
    assert!(AsciiMessage::parse(unchecked.as_bytes()).is_ok());
    assert!(matches!(
        AsciiMessage::parse(b"$VNYPR,+1.0,+2.0*6"),
        Err(VnError::MalformedChecksum(_))
    ));
    assert!(matches!(
        AsciiMessage::parse(b"$VNXYZ,1*XX"),
        Err(VnError::UnknownMessage(_))
    ));
    assert!(matches!(
        AsciiMessage::parse(b"$VNYPR,1,2*XX"),
        Err(VnError::MissingField { index: 3 })
    ));
    assert!(matches!(
        AsciiMessage::parse(b"$VNYPR,1,2,3,4*XX"),
        Err(VnError::TooManyFields { expected: 3 })
    ));
}

#[test]
fn register_commands_round_trip() {
    for line in [
        "$VNRRG,5,115200",
        "$VNWRG,6,14",
        "$VNASY,0",
        "$VNERR,03",
        "$VNRRG,1,VN-200T-CR",
    ] {
        let body = &line[1..];
        let ck = body.bytes().fold(0u8, |a, b| a ^ b);
        let full = format!("{line}*{ck:02X}\r\n");
        let msg = AsciiMessage::parse(full.as_bytes()).unwrap();
        assert_eq!(msg.to_line(Checksum::Xor8), full);
    }
    assert_eq!(
        AsciiMessage::parse(b"$VNERR,0C*XX").unwrap(),
        AsciiMessage::Error { code: 12 }
    );
}

fn arb_f32() -> impl Strategy<Value = f32> {
    -1.0e6f32..1.0e6
}

proptest! {
    #[test]
    fn binary_round_trip(
        t in any::<u64>(), ypr in prop::array::uniform3(arb_f32()), lla in prop::array::uniform3(-1e3f64..1e3),
        status in any::<u16>(), temp in arb_f32(), week in any::<u16>(), fix in 0u8..4,
        q in prop::array::uniform4(arb_f32()), which in 0u8..64,
    ) {
        let mut p = BinaryPacket {
            common: CommonGroup {
                time_startup_ns: Some(t),
                ypr_deg: Some(ypr),
                ..Default::default()
            },
            ..Default::default()
        };
        if which & 1 != 0 { p.time = TimeGroup { gps_week: Some(week), time_utc: Some(UtcTime { year: 24, month: 5, day: 1, hour: 2, minute: 3, second: 4, ms: 999 }), ..Default::default() }; }
        if which & 2 != 0 { p.imu = ImuGroup { temp_c: Some(temp), sens_sat: Some(status), ..Default::default() }; }
        if which & 4 != 0 { p.gnss = GnssGroup { fix: Some(fix), pos_lla: Some(lla), ..Default::default() }; }
        if which & 8 != 0 { p.attitude = AttitudeGroup { quat_xyzw: Some(q), ..Default::default() }; }
        if which & 16 != 0 { p.ins = InsGroup { ins_status: Some(status), pos_u_m: Some(temp), ..Default::default() }; }
        if which & 32 != 0 { p.gnss2 = GnssGroup { week: Some(week), ..Default::default() }; }
        let mut bytes = vec![];
        p.write(&mut bytes).unwrap();
        prop_assert_eq!(BinaryPacket::parse(&bytes).unwrap(), p);
        // Any single flipped bit is caught.
        let i = (t as usize) % bytes.len();
        bytes[i] ^= 1 << (week % 8);
        prop_assert!(BinaryPacket::parse(&bytes).is_err());
    }

    #[test]
    fn ascii_round_trip_to_printed_precision(
        ypr in prop::array::uniform3(-180.0f64..180.0), mag in prop::array::uniform3(-9.0f64..9.0),
        acc in prop::array::uniform3(-99.0f64..99.0), gyr in prop::array::uniform3(-9.0f64..9.0),
        lat in -90.0f64..90.0, lon in -180.0f64..180.0, status in any::<u16>(), crc in any::<bool>(),
    ) {
        let ck = if crc { Checksum::Crc16 } else { Checksum::Xor8 };
        let ymr = AsciiMessage::Async(AsyncMessage::Ymr(Ymr { ypr_deg: ypr, mag_gauss: mag, accel_m_s2: acc, gyro_rad_s: gyr }));
        let line = ymr.to_line(ck);
        let AsciiMessage::Async(AsyncMessage::Ymr(back)) = AsciiMessage::parse(line.as_bytes()).unwrap() else { panic!() };
        for i in 0..3 {
            prop_assert!((back.ypr_deg[i] - ypr[i]).abs() <= 0.0005 + 1e-12);
            prop_assert!((back.mag_gauss[i] - mag[i]).abs() <= 0.00005 + 1e-12);
            prop_assert!((back.accel_m_s2[i] - acc[i]).abs() <= 0.0005 + 1e-12);
            prop_assert!((back.gyro_rad_s[i] - gyr[i]).abs() <= 0.0000005 + 1e-12);
        }
        // Writing the parsed values again gives the same line.
        prop_assert_eq!(AsciiMessage::Async(AsyncMessage::Ymr(back)).to_line(ck), line);
        let ins = AsciiMessage::Async(AsyncMessage::Ins(Ins { tow_s: 1234.5, week: 2300, status, ypr_deg: ypr, lat_deg: lat, lon_deg: lon, alt_m: 12.0, vel_ned_m_s: [0.0; 3], att_u_deg: 1.5, pos_u_m: 2.5, vel_u_m_s: 0.1 }));
        let line = ins.to_line(ck);
        let back = AsciiMessage::parse(line.as_bytes()).unwrap();
        prop_assert_eq!(back.to_line(ck), line);
        let AsciiMessage::Async(AsyncMessage::Ins(b)) = back else { panic!() };
        prop_assert_eq!(b.status, status);
        prop_assert!((b.lat_deg - lat).abs() <= 0.5e-8 + 1e-12);
    }
}
