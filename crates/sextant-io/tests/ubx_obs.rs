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
