//! Greenhall & Riley's EDF of the overlapping Allan variance against allantools'
//! `edf_greenhall` (d = 2, overlapping, unmodified) over every branch of the algorithm.
//! Reference: `tools/gen_allan_edf_vectors.py` → `tests/data/calib/allan_edf_greenhall.json`.

use sextant::sensors::allan::{edf_greenhall, NoiseExponent};

fn noise(alpha: i64) -> NoiseExponent {
    match alpha {
        2 => NoiseExponent::WhitePhase,
        1 => NoiseExponent::FlickerPhase,
        0 => NoiseExponent::WhiteRate,
        -1 => NoiseExponent::FlickerRate,
        _ => NoiseExponent::RandomWalkRate,
    }
}

#[test]
fn greenhall_edf_matches_allantools() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/calib/allan_edf_greenhall.json");
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let rows = r["edf_greenhall"].as_array().unwrap();
    assert!(rows.len() > 100);
    for row in rows {
        let v = row.as_array().unwrap();
        let (n, m, alpha) = (
            v[0].as_u64().unwrap() as usize,
            v[1].as_u64().unwrap() as usize,
            v[2].as_i64().unwrap(),
        );
        let want = v[3].as_f64().unwrap();
        let got = edf_greenhall(n, m, noise(alpha));
        // F = m filters lose digits to cancellation at large m (as in the reference).
        let tol = if alpha == 1 { 1e-6 } else { 1e-9 };
        assert!(
            (got / want - 1.0).abs() < tol,
            "N = {n}, m = {m}, α = {alpha}: {got} vs allantools {want}"
        );
    }
}
