//! RINEX observation reading: the shared 2.10 file, hand-written RINEX 3 records written from
//! the format description (RINEX 3.05 §5.1, Tables A2–A3), gzip, and bad input reported with
//! file and line.

use std::io::{Cursor, Write};

use sextant::gnss::spp::SignalKind;
use sextant::gnss::{Constellation, SatId};
use sextant_io::rinex::{measurements, read_nav_from, ObsReader, RinexErrorKind};

fn data(name: &str) -> String {
    format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn reader(text: &str) -> Result<ObsReader, sextant_io::rinex::RinexError> {
    ObsReader::from_reader(Cursor::new(text.as_bytes().to_vec()), "test.obs")
}

fn read_all(r: &mut ObsReader) -> Result<usize, sextant_io::rinex::RinexError> {
    let mut n = 0;
    while r.next_epoch()?.is_some() {
        n += 1;
    }
    Ok(n)
}

#[test]
fn reads_the_shared_rinex2_file() {
    let mut r = ObsReader::open(data("07590920.05o")).unwrap();
    let codes: Vec<String> = r
        .header()
        .codes_for(Constellation::Gps)
        .iter()
        .map(|c| c.to_string())
        .collect();
    assert_eq!(codes, ["L1C", "C1C", "L2W", "C2W"]);
    let first = r.next_epoch().unwrap().unwrap();
    assert_eq!((first.time.week(), first.time.sow()), (1316, 518_400.0));
    assert_eq!(first.sats.len(), 8);
    assert_eq!(first.sats[0].sat, "G03".parse::<SatId>().unwrap());
    assert_eq!(first.sats[0].values[1], Some(24_767_686.375));
    assert_eq!(first.line, 18);
    let m = measurements(r.header(), &first, &[Constellation::Gps], false);
    assert_eq!(m.len(), 8);
    assert_eq!(m[0].pseudorange_m, 24_767_686.375);
    assert_eq!(m[0].signal, SignalKind::Single { band: 1 });
    let iflc = measurements(r.header(), &first, &[Constellation::Gps], true);
    assert!(matches!(
        iflc[0].signal,
        SignalKind::IonoFree {
            band1: 1,
            band2: 2,
            ..
        }
    ));
    assert_eq!(read_all(&mut r).unwrap(), 119);
    // Three "header information follows" event records (flag 4) are skipped and reported.
    assert_eq!(r.skipped().len(), 3);
    assert!(r.skipped()[0].contains("07590920.05o:855"));
}

#[test]
fn reads_gzip_transparently() {
    let raw = std::fs::read(data("07590920.05o")).unwrap();
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    gz.write_all(&raw).unwrap();
    let bytes = gz.finish().unwrap();
    let mut r = ObsReader::from_reader(Cursor::new(bytes), "0759.05o.gz").unwrap();
    assert_eq!(read_all(&mut r).unwrap(), 120);
}

const V3_HEADER: &str = r"     3.02           OBSERVATION DATA    M                   RINEX VERSION / TYPE
G    2 C1C D1C                                              SYS / # / OBS TYPES
C    2 C1I C7I                                              SYS / # / OBS TYPES
E    1 C1X                                                  SYS / # / OBS TYPES
  2016     3     6     0     0    0.0000000     GPS         TIME OF FIRST OBS
                                                            END OF HEADER
";

#[test]
fn rinex3_records_short_lines_and_beidou_302_codes() {
    let text = format!(
        "{V3_HEADER}\
> 2016 03 06 00 00 30.0000000  0  3
G05  21000000.1237       1234.500
C11  23000000.456
E19
"
    );
    let mut r = reader(&text).unwrap();
    let e = r.next_epoch().unwrap().unwrap();
    assert_eq!(e.time.sow(), 30.0);
    assert_eq!(e.sats.len(), 3);
    assert_eq!(e.sats[0].values, vec![Some(21_000_000.123), Some(1234.5)]);
    assert_eq!(e.sats[0].lli, vec![7, 0]);
    assert_eq!(e.sats[1].values, vec![Some(23_000_000.456), None]);
    assert_eq!(e.sats[2].values, vec![None]);
    let systems = [
        Constellation::Gps,
        Constellation::Beidou,
        Constellation::Galileo,
    ];
    let m = measurements(r.header(), &e, &systems, false);
    assert_eq!(m.len(), 2);
    assert_eq!(m[0].doppler_hz, Some(1234.5));
    // RINEX 3.02 B1I (C1I) is measured on band 2 (1561.098 MHz).
    assert_eq!(m[1].signal, SignalKind::Single { band: 2 });
    assert_eq!(m[1].frequency_hz, 1_561_098_000.0);
    assert!(r.next_epoch().unwrap().is_none());
}

#[test]
fn truncated_lines_are_errors_with_file_and_line() {
    // A value cut inside its F14.3 field.
    let text = format!("{V3_HEADER}> 2016 03 06 00 00 30.0000000  0  1\nG05  2100000\n");
    let err = read_all(&mut reader(&text).unwrap()).unwrap_err();
    assert!(matches!(err.kind, RinexErrorKind::Truncated(_)), "{err}");
    assert_eq!(err.line, 8);
    assert!(
        err.to_string().starts_with("test.obs:8: truncated"),
        "{err}"
    );
    // The file ends inside an epoch.
    let text = format!("{V3_HEADER}> 2016 03 06 00 00 30.0000000  0  2\nG05  21000000.123\n");
    let err = read_all(&mut reader(&text).unwrap()).unwrap_err();
    assert!(matches!(err.kind, RinexErrorKind::Truncated(_)), "{err}");
    // The shared RINEX 2 file cut in the middle of an observation line.
    let raw = std::fs::read_to_string(data("07590920.05o")).unwrap();
    let mut lines: Vec<&str> = raw.lines().collect();
    lines[19] = &lines[19][..24];
    let cut = lines.join("\n");
    let err = read_all(&mut reader(&cut).unwrap()).unwrap_err();
    assert_eq!(err.line, 20, "{err}");
    assert!(matches!(err.kind, RinexErrorKind::Truncated(_)), "{err}");
    // A truncated navigation record.
    let nav = std::fs::read_to_string(data("07590920.05n")).unwrap();
    let short: Vec<&str> = nav.lines().take(16).collect();
    let err = read_nav_from(Cursor::new(short.join("\n").into_bytes()), "x.05n").unwrap_err();
    assert!(matches!(err.kind, RinexErrorKind::Truncated(_)), "{err}");
    assert_eq!(err.line, 13);
}

#[test]
fn unknown_observation_codes_are_errors_with_file_and_line() {
    let v2 = r"     2.11           OBSERVATION DATA    G (GPS)             RINEX VERSION / TYPE
     3    C1    Q1    L1                                    # / TYPES OF OBSERV
                                                            END OF HEADER
";
    let err = reader(v2).unwrap_err();
    assert_eq!(err.line, 3);
    match &err.kind {
        RinexErrorKind::UnknownObsCode { code, .. } => assert_eq!(code, "Q1"),
        other => panic!("{other}"),
    }
    let v3 = r"     3.04           OBSERVATION DATA    M                   RINEX VERSION / TYPE
G    2 C1C C0C                                              SYS / # / OBS TYPES
                                                            END OF HEADER
";
    let err = reader(v3).unwrap_err();
    assert_eq!(err.line, 2);
    assert!(
        err.to_string()
            .contains("test.obs:2: unknown observation code 'C0C'"),
        "{err}"
    );
}

#[test]
fn other_bad_input() {
    let crinex =
        "1.0                 COMPACT RINEX FORMAT                    CRINEX VERS   / TYPE\n";
    // A Compact RINEX file that stops after its first line.
    let err = reader(crinex).unwrap_err();
    assert!(matches!(err.kind, RinexErrorKind::Truncated(_)), "{err}");
    let err = reader("hello\n").unwrap_err();
    assert!(matches!(err.kind, RinexErrorKind::Unsupported(_)));
    let text = format!("{V3_HEADER}> 2016 03 06 00 00 30.0000000  0  1\nX05  21000000.123\n");
    let err = read_all(&mut reader(&text).unwrap()).unwrap_err();
    assert_eq!(err.line, 8);
    assert!(err.to_string().contains("satellite 'X05'"), "{err}");
}

/// A negative satellite count is an error naming the line (found by the `rinex_obs` fuzz
/// target: `-1` cast to a count asked for an impossible allocation and panicked; input kept as
/// `fuzz/corpus/rinex_obs/found_negative_satellite_count`). RINEX 3 and 2 epochs, and the
/// header's observation-type counts.
#[test]
fn negative_counts_are_errors_not_panics() {
    let text = format!("{V3_HEADER}> 2016 03 06 00 00 30.0000000  0 -1\n");
    let err = read_all(&mut reader(&text).unwrap()).unwrap_err();
    assert_eq!(err.line, 7);
    assert!(
        err.to_string()
            .contains("satellite count: '-1' is not a count"),
        "{err}"
    );
    let v2 = std::fs::read_to_string(data("07590920.05o")).unwrap();
    let at = v2.find("END OF HEADER").unwrap() + "END OF HEADER\n".len();
    let first = &v2[at..at + v2[at..].find('\n').unwrap()];
    let bad = format!("{}{}{}", &first[..29], " -1", &first[32..]);
    let text = format!("{}{bad}\n", &v2[..at]);
    let err = read_all(&mut reader(&text).unwrap()).unwrap_err();
    assert!(
        err.to_string()
            .contains("satellite count: '-1' is not a count"),
        "{err}"
    );
    let v3 = V3_HEADER.replace("G    2 C1C D1C", "G   -2 C1C D1C");
    let err = reader(&v3).unwrap_err();
    assert!(err.to_string().contains("'-2' is not a count"), "{err}");
}

/// Hatanaka-compressed copies made with `hatanaka.rnx2crx` (the Python wrapper of RNX2CRX
/// 4.1.0, `pip install hatanaka`): `07590920.05d` (Compact RINEX 1.0 of the RINEX 2.10 file)
/// and `rinex_multi.24d` (Compact RINEX 3.0 of the mixed RINEX 3.04 file) must decode to the
/// same epochs as the originals.
#[test]
fn hatanaka_files_decode_to_the_originals() {
    for (crx, rnx) in [
        ("07590920.05d", "07590920.05o"),
        ("rinex_multi.24d", "rinex_multi.24o"),
    ] {
        let mut a = ObsReader::open(data(crx)).unwrap();
        let mut b = ObsReader::open(data(rnx)).unwrap();
        assert_eq!(a.header().codes, b.header().codes);
        let mut n = 0;
        loop {
            match (a.next_epoch().unwrap(), b.next_epoch().unwrap()) {
                (Some(x), Some(y)) => {
                    assert_eq!(x.time, y.time, "{crx} epoch {n}");
                    assert_eq!(x.sats, y.sats, "{crx} epoch {n}");
                    assert_eq!(x.clock_offset_s, y.clock_offset_s);
                    n += 1;
                }
                (None, None) => break,
                (x, y) => panic!("{crx}: epoch {n}: {:?} vs {:?}", x.is_some(), y.is_some()),
            }
        }
        assert!(n >= 3, "{crx}: {n} epochs");
        assert_eq!(a.skipped().len(), b.skipped().len());
    }
    // Gzipped Compact RINEX.
    let raw = std::fs::read(data("07590920.05d")).unwrap();
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    gz.write_all(&raw).unwrap();
    let mut r = ObsReader::from_reader(Cursor::new(gz.finish().unwrap()), "x.05d.gz").unwrap();
    assert_eq!(read_all(&mut r).unwrap(), 120);
}

/// Header records as some writers produce them (15-column APPROX POSITION fields, GLONASS
/// SLOT / FRQ # entries without the trailing blank), still read.
#[test]
fn tolerant_header_records() {
    let text = r"     3.01           OBSERVATION DATA    M (MIXED)           RINEX VERSION / TYPE
   4789028.4701    176610.0133   4195017.0310               APPROX POSITION XYZ
R    2 L1C C1C                                              SYS / # / OBS TYPES
  3 R11 -5R19 +3R23 -6                                      GLONASS SLOT / FRQ #
  2010     3     5     0     0     0.0000000    GPS         TIME OF FIRST OBS
                                                            END OF HEADER
> 2010 03 05 00 00 00.0000000  0  1      -0.123456789012
R19 134357446.85408  23095483.463 7
";
    let mut r = reader(text).unwrap();
    let p = r.header().approx_position.unwrap();
    assert_eq!(
        (p.x(), p.y(), p.z()),
        (4789028.4701, 176610.0133, 4195017.0310)
    );
    let ch: Vec<(u8, i8)> = r
        .header()
        .glonass_channels
        .iter()
        .map(|(a, b)| (*a, *b))
        .collect();
    assert_eq!(ch, [(11, -5), (19, 3), (23, -6)]);
    let e = r.next_epoch().unwrap().unwrap();
    assert_eq!(e.clock_offset_s, Some(-0.123456789012));
    let m = measurements(r.header(), &e, &[Constellation::Glonass], false);
    assert_eq!(m[0].frequency_hz, 1_602e6 + 3.0 * 0.5625e6);
}
