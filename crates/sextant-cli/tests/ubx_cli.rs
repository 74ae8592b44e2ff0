//! The command line on u-blox logs: `spp --obs log.ubx` without `--nav`, `convert log.ubx -o
//! obs.rnx`, and the errors when a run has no navigation data.

mod common;

use common::{arg, json_of, scratch, stderr_of_failure};

fn walk_log() -> Option<std::path::PathBuf> {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/real/rtklibexplorer-walk_0827/gnss_1730.ubx");
    p.is_file().then_some(p).or_else(|| {
        eprintln!("note: shared walk log not found; skipped");
        None
    })
}

#[test]
fn spp_and_convert_read_a_ubx_log_without_navigation_files() {
    let Some(log) = walk_log() else { return };
    let dir = scratch("ubx", "spp_convert");
    let pos = dir.join("pos.csv");
    let summary = json_of(&["spp", "--obs", arg(&log), "-o", arg(&pos), "--json"]);
    assert_eq!(summary["epochs"], 536, "{summary}");
    assert_eq!(summary["fixes"], 536, "{summary}");
    let rnx = dir.join("walk.rnx");
    let r = json_of(&["convert", arg(&log), "-o", arg(&rnx), "--json"]);
    assert_eq!(
        (r["epochs"].as_u64(), r["ephemerides"].as_u64()),
        (Some(536), Some(11))
    );
    let nav = dir.join("walk.nav");
    assert!(std::fs::read_to_string(&nav)
        .unwrap()
        .contains("N: GNSS NAV DATA"));
    let pos2 = dir.join("pos2.csv");
    let again = json_of(&[
        "spp",
        "--obs",
        arg(&rnx),
        "--nav",
        arg(&nav),
        "-o",
        arg(&pos2),
        "--json",
    ]);
    assert_eq!(again["fixes"], 536, "{again}");
}

#[test]
fn spp_of_a_rinex_file_without_nav_names_the_missing_input() {
    let obs = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/gnss/gsi-0759-3040-2005/07590920.05o");
    if !obs.is_file() {
        eprintln!("note: {} not found; skipped", obs.display());
        return;
    }
    let dir = scratch("ubx", "no_nav");
    let out = dir.join("p.csv");
    let e = stderr_of_failure(&["spp", "--obs", arg(&obs), "-o", arg(&out)]);
    assert!(e.contains("no navigation file given (--nav)"), "{e}");
    assert!(e.contains("07590920.05o"), "{e}");
    assert!(!out.exists());
}
