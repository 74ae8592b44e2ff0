//! The shared u-blox walk log read as observations and navigation data: every RXM-RAWX is an
//! epoch, every GPS LNAV subframe passes its parity and every Galileo I/NAV page its CRC, and
//! the ephemerides decoded from RXM-SFRBX put the satellites on their orbits.

use std::path::{Path, PathBuf};

use sextant::gnss::ephemeris::Ephemeris;
use sextant::gnss::{Constellation, ObsCode};
use sextant_io::ubx::UbxObsReader;

fn walk_log() -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/real/rtklibexplorer-walk_0827/gnss_1730.ubx");
    if p.is_file() {
        Some(p)
    } else {
        eprintln!("note: {} not found; skipped", p.display());
        None
    }
}

#[test]
fn walk_log_epochs_signals_and_ephemerides() {
    let Some(path) = walk_log() else { return };
    let mut reader = UbxObsReader::open(&path).expect("UBX log");
    let header = reader.header().clone();
    let code = |c: &str| ObsCode::parse_v3(c).unwrap();
    assert!(header.codes_for(Constellation::Gps).contains(&code("C1C")));
    assert!(header.codes_for(Constellation::Gps).contains(&code("L2L")));
    assert!(header
        .codes_for(Constellation::Galileo)
        .contains(&code("C5Q")));
    assert_eq!(header.interval_s, Some(0.25));
    let c = reader.nav_counters();
    // 80 GPS L1 C/A subframes and 396 Galileo E1-B pages are in the log (counted by sigId).
    assert_eq!((c.lnav_subframes, c.lnav_rejected), (80, 0));
    assert_eq!((c.inav_pages, c.inav_rejected), (396, 0));
    let nav = reader.nav().clone();
    let n_sys = |s| nav.ephemerides.iter().filter(|e| e.sat.system == s).count();
    assert_eq!(
        (n_sys(Constellation::Gps), n_sys(Constellation::Galileo)),
        (4, 7)
    );
    // Subframe 4 page 18 comes once every 12.5 min: the 134 s log has none.
    assert_eq!(nav.klobuchar, None);
    assert_eq!(nav.leap_seconds, Some(18));
    let mut epochs = 0;
    let mut first = None;
    while let Some(e) = reader.next_epoch().expect("epoch") {
        first.get_or_insert(e.time);
        epochs += 1;
    }
    assert_eq!(epochs, 536);
    let t = first.unwrap();
    for eph in &nav.ephemerides {
        let age = t.diff(&eph.toe).abs();
        assert!(age < 4.0 * 3600.0, "{}: toe {age} s away", eph.sat);
        let r_km = Ephemeris::from(*eph).state(&t).pos.norm() / 1e3;
        // Semi-major axis ± eccentricity (E14 is on the eccentric orbit of its failed
        // launch, e = 0.16, and broadcasts itself out of service).
        let a_km = eph.sqrt_a * eph.sqrt_a / 1e3;
        let (lo, hi) = (a_km * (1.0 - eph.e) - 1.0, a_km * (1.0 + eph.e) + 1.0);
        let nominal_km = match eph.sat.system {
            Constellation::Galileo => 29_600.0,
            _ => 26_560.0,
        };
        assert!(
            (a_km - nominal_km).abs() < 2_000.0,
            "{}: a {a_km} km",
            eph.sat
        );
        let unhealthy = eph.sat.to_string() == "E14";
        assert_eq!(
            eph.health != 0,
            unhealthy,
            "{}: health {}",
            eph.sat,
            eph.health
        );
        assert!(
            (lo..hi).contains(&r_km),
            "{}: orbit radius {r_km} km",
            eph.sat
        );
    }
}

/// The log written as RINEX 3.04 and read back by the project's RINEX readers: every epoch,
/// value (to the format's 1 mm / 0.001 cycle) and loss-of-lock flag, and every ephemeris
/// (to the D19.12 format's 13 significant digits) come back.
#[test]
fn walk_log_round_trips_through_rinex() {
    use sextant_io::rinex::ObsReader;
    use sextant_io::rinex::{read_nav_from, write_nav, write_obs_epoch, write_obs_header};
    let Some(path) = walk_log() else { return };
    let mut ubx = UbxObsReader::open(&path).expect("UBX log");
    let mut epochs = Vec::new();
    while let Some(e) = ubx.next_epoch().expect("epoch") {
        epochs.push(e);
    }
    let mut text = Vec::new();
    write_obs_header(&mut text, ubx.header(), &epochs[0].time, "test").unwrap();
    for e in &epochs {
        write_obs_epoch(&mut text, e).unwrap();
    }
    let mut rinex = ObsReader::from_reader(std::io::Cursor::new(text), "round.rnx").unwrap();
    assert_eq!(rinex.header().codes, ubx.header().codes);
    assert_eq!(rinex.header().interval_s, Some(0.25));
    let mut n = 0;
    let mut lli_set = 0;
    for e in &epochs {
        let r = rinex.next_epoch().unwrap().expect("as many epochs");
        assert!(
            r.time.diff(&e.time).abs() < 1e-7,
            "{:?} {:?}",
            r.time,
            e.time
        );
        assert_eq!(r.sats.len(), e.sats.len());
        for (a, b) in r.sats.iter().zip(&e.sats) {
            assert_eq!(a.sat, b.sat);
            assert_eq!(a.lli, b.lli, "{} at {:?}", a.sat, e.time);
            lli_set += a.lli.iter().filter(|l| **l != 0).count();
            for (x, y) in a.values.iter().zip(&b.values) {
                match (x, y) {
                    (Some(x), Some(y)) => assert!((x - y).abs() <= 0.0005 + 1e-9, "{x} {y}"),
                    (None, None) => {}
                    _ => panic!("{}: {x:?} vs {y:?}", a.sat),
                }
            }
        }
        n += 1;
    }
    assert!(rinex.next_epoch().unwrap().is_none());
    assert_eq!(n, 536);
    assert!(lli_set > 0, "some phases carry a loss-of-lock flag");

    let nav = ubx.nav();
    let mut text = Vec::new();
    let (written, skipped) = write_nav(
        &mut text,
        &nav.ephemerides,
        nav.klobuchar.as_ref(),
        nav.leap_seconds,
        "t",
    )
    .unwrap();
    assert_eq!((written, skipped), (11, 0));
    let back = read_nav_from(std::io::Cursor::new(text), "round.nav").unwrap();
    assert_eq!(back.leap_seconds, Some(18));
    assert_eq!(back.ephemerides.len(), nav.ephemerides.len());
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()) + 1e-300;
    for (a, b) in back.ephemerides.iter().zip(&nav.ephemerides) {
        assert_eq!(
            (a.sat, a.toe, a.toc, a.iode, a.health),
            (b.sat, b.toe, b.toc, b.iode, b.health)
        );
        assert_eq!(a.data_source, b.data_source);
        for (x, y) in [
            (a.af0_s, b.af0_s),
            (a.af1_s_s, b.af1_s_s),
            (a.m0_rad, b.m0_rad),
            (a.e, b.e),
            (a.sqrt_a, b.sqrt_a),
            (a.omega0_rad, b.omega0_rad),
            (a.i0_rad, b.i0_rad),
            (a.omega_rad, b.omega_rad),
            (a.omega_dot_rad_s, b.omega_dot_rad_s),
            (a.idot_rad_s, b.idot_rad_s),
            (a.delta_n_rad_s, b.delta_n_rad_s),
            (a.crs_m, b.crs_m),
            (a.cic_rad, b.cic_rad),
            (a.tgd_s[0], b.tgd_s[0]),
            (a.tgd_s[1], b.tgd_s[1]),
            (a.accuracy_m, b.accuracy_m),
        ] {
            assert!(close(x, y), "{}: {x} vs {y}", a.sat);
        }
    }
}

/// Every GPS and Galileo pseudorange of the walk's RXM-RAWX epochs comes with the C/N0 of the
/// same signal (RXM-RAWX `cno`, the `S` observation of its band and attribute), at a level a
/// tracking receiver reports (u-blox tracks down to about 10 dB-Hz, at most 63).
#[test]
fn walk_log_carries_the_c_n0_of_every_signal() {
    use sextant_io::rinex::{measurements, signal_cn0};
    let Some(path) = walk_log() else { return };
    let mut reader = UbxObsReader::open(&path).expect("UBX log");
    let header = reader.header().clone();
    let systems = [Constellation::Gps, Constellation::Galileo];
    let (mut epochs, mut signals) = (0, 0);
    while let Some(e) = reader.next_epoch().expect("epoch") {
        let cn0 = signal_cn0(&header, &e, &systems);
        for m in measurements(&header, &e, &systems, false) {
            let band = match m.signal {
                sextant::gnss::spp::SignalKind::Single { band } => band,
                other => panic!("{other:?}"),
            };
            assert!(
                cn0.iter().any(|c| c.sat == m.sat && c.band == band),
                "{:?} band {band} has no C/N0 at byte {}",
                m.sat,
                e.line
            );
        }
        assert!(
            cn0.iter().all(|c| (10.0..=63.0).contains(&c.cn0_dbhz)),
            "{cn0:?}"
        );
        signals += cn0.len();
        epochs += 1;
    }
    assert_eq!(epochs, 536);
    assert!(signals > 536 * 10, "{signals} signals");
}
