//! Serial-link (Table 4.1) and RF-chain budgets.

use sextant::budget::rf::{splitter_loss_db, Cable, CableRun, Connector, RfChain, GPS_L1_MHZ};
use sextant::budget::serial::{
    check_link, latency, nmea_sentence, rise_time_s, time_for_bytes_s, vectornav_binary_bytes,
    Framing, Message, Parity, Stream, VECTORNAV_ASCII,
};
use sextant::budget::BudgetError;

#[test]
fn table_4_1_regenerated_exactly() {
    // 100 bytes, 8-N-1, printed to 0.1 ms.
    let table = [
        (9600.0, "104.2"),
        (19200.0, "52.1"),
        (38400.0, "26.0"),
        (57600.0, "17.4"),
        (115200.0, "8.7"),
        (230400.0, "4.3"),
        (460800.0, "2.2"),
        (921600.0, "1.1"),
    ];
    for (baud, printed) in table {
        let t = time_for_bytes_s(100.0, baud, &Framing::EIGHT_N_ONE).unwrap();
        assert_eq!(format!("{:.1}", t * 1e3), printed, "{baud}");
    }
    assert!(
        (time_for_bytes_s(100.0, 9600.0, &Framing::EIGHT_N_ONE).unwrap() - 1000.0 / 9600.0).abs()
            < 1e-15
    );
}

#[test]
fn framings() {
    assert_eq!(Framing::parse("8N1").unwrap().bits_per_byte(), 10.0);
    assert_eq!(Framing::parse("8-E-1").unwrap().bits_per_byte(), 11.0);
    let f = Framing::parse("7o2").unwrap();
    assert_eq!(
        (f.data_bits, f.parity, f.bits_per_byte()),
        (7, Parity::Odd, 11.0)
    );
    assert_eq!(Framing::parse("8N1.5").unwrap().bits_per_byte(), 10.5);
    for bad in ["", "8X1", "4N1", "8N3", "N81"] {
        let err = Framing::parse(bad).unwrap_err();
        assert!(err.to_string().contains("e.g. 8N1"), "{bad}: {err}");
    }
}

/// The catalog's VectorNav ASCII sizes are the byte counts of the lines in
/// tests/data/budget_vectornav_ascii_lines.txt (copied from the project's shared VectorNav
/// protocol vectors) plus CR LF.
#[test]
fn vectornav_ascii_sizes_are_counted_from_device_lines() {
    let text = include_str!("data/budget_vectornav_ascii_lines.txt");
    let mut checked = 0;
    for line in text.lines().filter(|l| l.starts_with("$VN")) {
        let name = &line[1..6];
        let on_wire = line.len() + 2;
        let crc16 = line.len() >= 5 && line.as_bytes()[line.len() - 5] == b'*';
        let lookup = if crc16 {
            format!("{name}-CRC")
        } else {
            name.to_string()
        };
        let want = Message::named(&lookup).unwrap().bytes;
        assert_eq!(on_wire, want, "{line}");
        // The 8-bit checksum is the XOR between '$' and '*'.
        if !crc16 {
            let star = line.rfind('*').unwrap();
            let ck = line[1..star].bytes().fold(0u8, |a, b| a ^ b);
            assert_eq!(format!("{ck:02X}"), &line[star + 1..], "{line}");
        }
        checked += 1;
    }
    assert_eq!(checked, 14);
    assert_eq!(VECTORNAV_ASCII.len(), 9);
}

#[test]
fn vectornav_binary_sizes_match_the_test_stream_packets() {
    // The two valid binary packets of the shared mixed_stream.bin (at byte offsets 1051 and
    // 1155): groups 0x01 with mask 0x11F9 (104 bytes) and groups 0x05 with masks 0x0009 and
    // 0x0030 (36 bytes).
    assert_eq!(vectornav_binary_bytes(&[(1, 0x11F9)]).unwrap(), 104);
    assert_eq!(
        vectornav_binary_bytes(&[(1, 0x0009), (3, 0x0030)]).unwrap(),
        36
    );
    let m = Message::named("bin[1=0x11F9]").unwrap();
    assert_eq!((m.bytes, m.binary), (104, true));
    assert!(Message::named("BIN[2=0001]").is_err());
    assert!(Message::named("BIN[1=8000]").is_err());
    assert!(Message::named("BIN[1=0001;1=0002]").is_err());
}

#[test]
fn nmea_sentences() {
    // Checksum of a classic example body.
    assert!(nmea_sentence("GPGLL,4916.45,N,12311.12,W,225444,A").starts_with("$GPGLL"));
    assert_eq!(
        nmea_sentence("GPGLL,4916.45,N,12311.12,W,225444,A"),
        "$GPGLL,4916.45,N,12311.12,W,225444,A*31\r\n"
    );
    for name in ["GGA", "RMC", "VTG", "GSA", "GST", "HDT", "ZDA"] {
        let m = Message::named(name).unwrap();
        // NMEA 0183 caps a sentence at 82 characters including '$' and CR LF.
        assert!(m.bytes <= 82 && m.bytes > 15, "{name}: {}", m.bytes);
        assert!(!m.binary);
        assert_eq!(Message::named(&format!("gp{name}")).unwrap().bytes, m.bytes);
    }
    // "$GPGGA,123519.00,4807.03812,N,01131.00000,E,1,08,0.9,545.400,M,46.900,M,,*hh\r\n".
    assert_eq!(Message::named("GGA").unwrap().bytes, 78);
    assert_eq!(Message::named("RMC").unwrap().bytes, 73);
    let err = Message::named("VNXYZ").unwrap_err();
    assert!(err.to_string().contains("VNINS"), "{err}");
}

fn streams(list: &[(&str, f64)]) -> Vec<Stream> {
    list.iter()
        .map(|(n, r)| Stream {
            message: Message::named(n).unwrap(),
            rate_hz: *r,
        })
        .collect()
}

#[test]
fn link_check_says_what_to_drop_or_which_baud() {
    // VNINS@50 + VNIMU@200 at 115200 8-N-1: (142·50 + 110·200)·10 = 291 000 bit/s: 253 %.
    let s = streams(&[("VNINS", 50.0), ("VNIMU", 200.0)]);
    let r = check_link(115200.0, Framing::EIGHT_N_ONE, &s, 1.0).unwrap();
    assert!((r.utilization - 291_000.0 / 115_200.0).abs() < 1e-12);
    assert!(!r.fits());
    assert_eq!(r.required_standard_baud, Some(460800));
    assert_eq!(r.drop, vec!["VNIMU@200Hz".to_string()]);
    let advice = r.advice();
    assert!(advice.contains("use at least 460800 baud"), "{advice}");
    assert!(advice.contains("drop VNIMU@200Hz"), "{advice}");
    // VNINS alone: 71 000 bit/s fits; VNIMU could run at up to (115200 − 71000)/1100 Hz.
    assert!((r.streams[1].max_rate_hz - 44_200.0 / 1100.0).abs() < 1e-9);
    assert!((r.streams[0].time_per_message_s - 1420.0 / 115_200.0).abs() < 1e-15);
    // At 460800 it fits.
    let ok = check_link(460800.0, Framing::EIGHT_N_ONE, &s, 1.0).unwrap();
    assert!(ok.fits() && ok.drop.is_empty());
    assert!(ok.advice().starts_with("fits"));
    // Too much for any standard rate.
    let huge = streams(&[("VNISL", 1000.0), ("VNQMR", 800.0)]);
    let r = check_link(921600.0, Framing::EIGHT_N_ONE, &huge, 1.0).unwrap();
    assert_eq!(r.required_standard_baud, None);
    assert!(
        r.advice().contains("even 921600 baud is too slow"),
        "{}",
        r.advice()
    );
}

#[test]
fn link_errors() {
    let bin = streams(&[("BIN[1=11F9]", 100.0)]);
    let err = check_link(115200.0, Framing::parse("7E1").unwrap(), &bin, 1.0).unwrap_err();
    assert!(
        err.to_string().contains("binary messages need 8-bit bytes"),
        "{err}"
    );
    assert!(check_link(0.0, Framing::EIGHT_N_ONE, &bin, 1.0).is_err());
    assert!(check_link(9600.0, Framing::EIGHT_N_ONE, &bin, 1.5).is_err());
    let mut neg = bin.clone();
    neg[0].rate_hz = -1.0;
    assert!(matches!(
        check_link(9600.0, Framing::EIGHT_N_ONE, &neg, 1.0),
        Err(BudgetError::OutOfRange { value, .. }) if value == -1.0
    ));
}

#[test]
fn latency_contributions() {
    // First-order 10-90 % rise time ln 9 / (2π f): 0.35/f.
    let r = rise_time_s(100.0).unwrap();
    assert!((r - 9f64.ln() / (200.0 * std::f64::consts::PI)).abs() < 1e-15);
    assert!((r - 0.0035).abs() < 1e-5);
    let l = latency(100.0, 142, 115200.0, &Framing::EIGHT_N_ONE).unwrap();
    assert!((l.total_s - r - 1420.0 / 115200.0).abs() < 1e-15);
    assert!(rise_time_s(0.0).is_err());
}

#[test]
fn rf_chain() {
    assert_eq!(splitter_loss_db(1).unwrap(), 0.0);
    assert_eq!(splitter_loss_db(2).unwrap(), 3.0);
    assert_eq!(splitter_loss_db(4).unwrap(), 6.0);
    assert_eq!(splitter_loss_db(3).unwrap(), 6.0);
    assert_eq!(splitter_loss_db(8).unwrap(), 9.0);
    assert!(splitter_loss_db(0).is_err());
    // LMR-400 at 450 MHz: 2.7 dB / 100 ft in Times Microwave's table.
    let a450 = Cable::Lmr400.db_per_m(450.0).unwrap() * 30.48;
    assert!((a450 - 2.7).abs() < 0.05, "{a450}");
    let a = Cable::Lmr240.db_per_m(150.0).unwrap() * 30.48;
    assert!((a - 3.0).abs() < 0.05, "{a}");
    let l1 = Cable::Lmr400.db_per_m(GPS_L1_MHZ).unwrap();
    assert!((l1 - 0.173).abs() < 1e-3, "{l1}");
    let cables = [
        CableRun {
            cable: Cable::Lmr240,
            length_m: 10.0,
        },
        CableRun {
            cable: Cable::from_name("0.5").unwrap(),
            length_m: 1.0,
        },
    ];
    let connectors = [Connector::Sma, Connector::Sma, Connector::Mmcx];
    let b = RfChain {
        lna_gain_db: 28.0,
        cables: &cables,
        connectors: &connectors,
        splitter_outputs: 2,
        freq_mhz: GPS_L1_MHZ,
        min_net_gain_db: 0.0,
    }
    .evaluate()
    .unwrap();
    let cable = 10.0 * Cable::Lmr240.db_per_m(GPS_L1_MHZ).unwrap() + 0.5;
    assert!((b.cable_loss_db - cable).abs() < 1e-12);
    assert!((b.connector_loss_db - 0.64).abs() < 1e-12);
    assert!((b.net_gain_db - (28.0 - 3.0 - cable - 0.64)).abs() < 1e-12);
    assert_eq!(b.margin_db, b.net_gain_db);
    assert!(Cable::from_name("rg999").is_err());
    assert!(Connector::from_name("-1").is_err());
    assert_eq!(Connector::from_name("SMA").unwrap(), Connector::Sma);
}

#[test]
fn drop_suggestion_prefers_the_smallest_sufficient_message() {
    // 114-byte binary at 100 Hz (99.0 %) plus GGA at 5 Hz (3.4 %): dropping GGA suffices.
    let s = streams(&[("BIN[1=11F9;3=0030]", 100.0), ("GGA", 5.0)]);
    let r = check_link(115200.0, Framing::EIGHT_N_ONE, &s, 1.0).unwrap();
    assert!(!r.fits());
    assert_eq!(r.drop, vec!["GGA@5Hz".to_string()]);
    // Nothing single suffices: the largest goes first, then the smallest sufficient one.
    let s = streams(&[("VNISL", 100.0), ("VNQMR", 100.0), ("VNYPR", 10.0)]);
    let r = check_link(115200.0, Framing::EIGHT_N_ONE, &s, 0.5).unwrap();
    assert_eq!(
        r.drop,
        vec!["VNISL@100Hz".to_string(), "VNQMR@100Hz".to_string()]
    );
}
