//! SPP straight from the shared u-blox walk log (`--obs gnss_1730.ubx`, no navigation file:
//! the log's own RXM-SFRBX ephemerides) against the receiver's own fixes (NAV-PVT) in the same
//! log, and against the same run from the log converted to RINEX 3.04.
//!
//! Reference: NAV-PVT of every epoch. Its fixes are the receiver's RTK solution (carrSoln
//! fixed or float at all 536 epochs, hAcc ≈ 1.4 cm), i.e. relative to the base coordinates the
//! receiver was given. `bench/ubx/run.sh` shows that RTKLIB 2.4.3's SPP of the same
//! observations (from our RINEX files) sits on the same ≈ 8 m horizontal offset from NAV-PVT as
//! ours (and within 0.2 m RMS of ours), so the offset is the RTK reference's, not the SPP's:
//! the test holds the offset to its measured size and the epoch-to-epoch scatter about it to
//! the SPP's own σ.

use std::path::{Path, PathBuf};

use sextant_io::stream::Splitter;
use sextant_io::ubx::UbxMessage;
use sextant_pipeline::spp::{Iono, Spp, SppConfig};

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

/// NAV-PVT of the log by time of week (ms): latitude, longitude (deg), ellipsoidal height (m).
fn nav_pvt(path: &Path) -> std::collections::HashMap<u32, (f64, f64, f64)> {
    let mut s = Splitter::new();
    s.push(&std::fs::read(path).unwrap());
    s.finish();
    let mut out = std::collections::HashMap::new();
    while let Some(f) = s.next_frame() {
        if let Ok(UbxMessage::NavPvt(p)) = UbxMessage::parse(f.bytes) {
            out.insert(p.i_tow_ms, (p.lat_deg(), p.lon_deg(), p.height_m()));
        }
    }
    out
}

/// Runs SPP and returns per epoch the north, east, up difference from NAV-PVT (m) and the
/// horizontal and vertical 1-σ of the fix (m).
fn differences(
    config: &SppConfig,
    pvt: &std::collections::HashMap<u32, (f64, f64, f64)>,
) -> Vec<[f64; 5]> {
    let mut run = Spp::open(config, &mut |_| {}).expect("SPP opens");
    let mut out = Vec::new();
    while let Some(e) = run.next_epoch().unwrap() {
        let fix = e.fix.expect("every epoch has a fix");
        // NAV-PVT is tagged on the rounded epoch; RXM-RAWX carries the receiver clock offset.
        let itow = ((e.time.sow() * 4.0).round() * 250.0) as u32;
        let (lat, lon, h) = pvt[&itow];
        let (a, e2) = (6_378_137.0, 6.694_379_990_14e-3);
        let phi = lat.to_radians();
        let rn = a / (1.0 - e2 * phi.sin().powi(2)).sqrt();
        let rm = rn * (1.0 - e2) / (1.0 - e2 * phi.sin().powi(2));
        let dn = (fix.lla.lat_deg() - lat).to_radians() * (rm + h);
        let de = (fix.lla.lon_deg() - lon).to_radians() * (rn + h) * phi.cos();
        let du = fix.lla.alt_m() - h;
        let c = fix.covariance_ned_m2;
        out.push([dn, de, du, (c[(0, 0)] + c[(1, 1)]).sqrt(), c[(2, 2)].sqrt()]);
    }
    out
}

fn mean(v: &[[f64; 5]], k: usize) -> f64 {
    v.iter().map(|x| x[k]).sum::<f64>() / v.len() as f64
}

fn rms_about_mean(v: &[[f64; 5]], k: usize) -> f64 {
    let m = mean(v, k);
    (v.iter().map(|x| (x[k] - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
}

#[test]
fn spp_of_the_walk_log_against_nav_pvt() {
    let Some(log) = walk_log() else { return };
    let pvt = nav_pvt(&log);
    let mut config = SppConfig::new(&log, Vec::new());
    config.iono = Iono::Off; // the 134 s log carries no Klobuchar page
    let d = differences(&config, &pvt);
    assert_eq!(d.len(), 536);
    let (n, e, u) = (mean(&d, 0), mean(&d, 1), mean(&d, 2));
    let sigma_h = (d.iter().map(|x| x[3] * x[3]).sum::<f64>() / d.len() as f64).sqrt();
    let sigma_v = (d.iter().map(|x| x[4] * x[4]).sum::<f64>() / d.len() as f64).sqrt();
    let scatter_h = rms_about_mean(&d, 0).hypot(rms_about_mean(&d, 1));
    let scatter_v = rms_about_mean(&d, 2);
    eprintln!(
        "mean N {n:.2} E {e:.2} U {u:.2} m; scatter H {scatter_h:.2} V {scatter_v:.2} m; \
         SPP 1-σ H {sigma_h:.2} V {sigma_v:.2} m"
    );
    // The reference's offset, as measured (bench/ubx/run.sh): 8.1 m horizontal.
    assert!((n.hypot(e) - 8.1).abs() < 0.5, "offset N {n} E {e}");
    assert!(u.abs() < 10.0, "offset U {u}");
    // About it, the fixes scatter within their own 1-σ.
    assert!(scatter_h < sigma_h, "{scatter_h} vs {sigma_h}");
    assert!(scatter_v < sigma_v, "{scatter_v} vs {sigma_v}");

    // The same from the log converted to RINEX 3.04 (observation and navigation files).
    let dir = std::env::temp_dir().join(format!("sextant-spp-ubx-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let obs = dir.join("walk.rnx");
    let report = sextant_pipeline::convert::to_rinex(&log, &obs).unwrap();
    assert_eq!((report.epochs, report.ephemerides), (536, 11));
    let mut rinex = SppConfig::new(&obs, vec![report.nav_path.clone().unwrap()]);
    rinex.iono = Iono::Off;
    let r = differences(&rinex, &pvt);
    std::fs::remove_dir_all(&dir).unwrap();
    let worst = d
        .iter()
        .zip(&r)
        .map(|(a, b)| (0..3).map(|k| (a[k] - b[k]).abs()).fold(0.0, f64::max))
        .fold(0.0, f64::max);
    // The RINEX values are rounded to 1 mm and 0.001 cycle.
    assert!(worst < 0.01, "RINEX and UBX runs differ by up to {worst} m");
}
