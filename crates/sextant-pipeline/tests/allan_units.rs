//! `sextant allan`'s curve table is in each column's own unit: on a record in deg/s and g the
//! overlapping Allan deviation of all six columns matches allantools (`oadev`, data in the
//! file's units) to 1e-6 relative. Reference: `tools/gen_allan_units_vectors.py`.

use std::path::PathBuf;

use sextant_pipeline::allan::{self, AllanConfig};
use sextant_pipeline::progress::Silent;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

#[test]
fn curve_table_matches_allantools_in_deg_s_and_g() {
    let reference: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(data("allan_deg_g_ref.json")).unwrap())
            .unwrap();
    let config = AllanConfig::new(data("allan_deg_g.csv"));
    let selection = allan::select(&config).unwrap();
    let labels: Vec<&str> = selection.units.iter().map(|u| u.label).collect();
    assert_eq!(labels, ["deg/s", "deg/s", "deg/s", "g", "g", "g"]);
    let result = allan::run(&config, selection, &Silent, &Silent).unwrap();
    let table = result.curve_table();
    let columns = reference["columns"].as_object().unwrap();
    assert_eq!(columns.len(), 6);
    let mut compared = 0;
    for (name, r) in columns {
        let j = table
            .header
            .iter()
            .position(|h| *h == format!("{name}_adev"))
            .unwrap_or_else(|| panic!("no {name}_adev in {:?}", table.header));
        let cell = (j - 1) / 3;
        let taus = r["tau_s"].as_array().unwrap();
        let devs = r["adev"].as_array().unwrap();
        assert!(taus.len() >= 30, "{name}: {} reference points", taus.len());
        for (tau, dev) in taus.iter().zip(devs) {
            let (tau, dev) = (tau.as_f64().unwrap(), dev.as_f64().unwrap());
            let row = table
                .rows
                .iter()
                .find(|row| (row.tau_s / tau - 1.0).abs() < 1e-9)
                .unwrap_or_else(|| panic!("{name}: no row at τ = {tau} s"));
            let (ours, lo, hi) = row.cells[cell].expect("a point at every reference τ");
            assert!(
                (ours / dev - 1.0).abs() < 1e-6,
                "{name} at τ = {tau} s: {ours} vs allantools {dev}"
            );
            assert!(
                lo < ours && ours < hi,
                "{name} at τ = {tau} s: band {lo} … {hi}"
            );
            compared += 1;
        }
    }
    assert!(compared >= 180, "{compared} points compared");
}
