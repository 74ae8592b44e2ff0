//! RTK on the GSI 0759 (rover) / 3040 (base) pair of the shared data (3.3 km, 120 epochs at
//! 30 s, GPS L1 + L2): fixed epochs and the horizontal / vertical RMS against the reference
//! position of `../shared/data/gnss/README.md` (fixed static RTK, within 0.2 m of GSI's
//! published coordinates), in kinematic, static and combined (forward + backward) modes. The
//! thresholds are those of RTKLIB 2.4.3 b34 on the same files (`rnx2rtkp -p 2|3 -m 15`, the
//! solutions in `rtklib/` beside the data: 115/115 fixed, H 5.3 mm / V 10.6 mm kinematic;
//! H 1.3 mm / V 3.2 mm static); `bench/rtk/run.sh` runs both side by side.

use std::path::{Path, PathBuf};

use sextant::earth::local::c_enu_e;
use sextant::earth::Ecef;
use sextant_pipeline::rtk::{Rtk, RtkConfig, RtkEpoch, RtkMode, Solution};

/// Reference position of 0759 (ECEF m), from the data README.
const REFERENCE: [f64; 3] = [-3976219.1880, 3382371.6059, 3652511.1427];
/// Position of the base 3040 (ECEF m), from the data README.
const BASE: [f64; 3] = [-3978241.958, 3382840.234, 3649900.853];

fn data() -> Option<PathBuf> {
    let p =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/gnss/gsi-0759-3040-2005");
    if p.exists() {
        Some(p)
    } else {
        eprintln!("skipped: {} not present", p.display());
        None
    }
}

fn config(dir: &Path, mode: RtkMode) -> RtkConfig {
    let mut c = RtkConfig::new(
        dir.join("07590920.05o"),
        dir.join("30400920.05o"),
        Some(BASE),
        vec![dir.join("30400920.05n")],
    );
    c.mode = mode;
    c
}

/// Horizontal and vertical RMS (m) of positions against the reference.
fn rms(positions: &[Ecef]) -> (f64, f64) {
    let reference = Ecef::new(REFERENCE[0], REFERENCE[1], REFERENCE[2]);
    let c = c_enu_e(&reference.to_lla().unwrap());
    let (mut h2, mut v2) = (0.0, 0.0);
    for p in positions {
        let d = c * (p.vector() - reference.vector());
        h2 += d[0] * d[0] + d[1] * d[1];
        v2 += d[2] * d[2];
    }
    let n = positions.len().max(1) as f64;
    ((h2 / n).sqrt(), (v2 / n).sqrt())
}

/// (fixed epochs, epochs, horizontal RMS, vertical RMS of the fixed epochs) in m.
fn score(epochs: &[RtkEpoch]) -> (usize, usize, f64, f64) {
    let fixed: Vec<Ecef> = epochs
        .iter()
        .filter_map(|e| match &e.solution {
            Solution::Fixed(s) => Some(s.position),
            _ => None,
        })
        .collect();
    let (h, v) = rms(&fixed);
    (fixed.len(), epochs.len(), h, v)
}

/// RTKLIB's RMS on the same data, from its solution file beside the data (ECEF columns).
fn rtklib_rms(dir: &Path, file: &str) -> (f64, f64) {
    let text = std::fs::read_to_string(dir.join("rtklib").join(file)).unwrap();
    let positions: Vec<Ecef> = text
        .lines()
        .filter(|l| !l.starts_with('%'))
        .map(|l| {
            let f: Vec<f64> = l
                .split_whitespace()
                .skip(2)
                .take(3)
                .map(|v| v.parse().unwrap())
                .collect();
            Ecef::new(f[0], f[1], f[2])
        })
        .collect();
    assert_eq!(positions.len(), 115);
    rms(&positions)
}

/// Within the target numbers (RTKLIB's, rounded) at their stated 0.1 mm precision and within 1 % of RTKLIB's
/// own RMS computed here from its solution file.
fn check(label: &str, (h, v): (f64, f64), limits_mm: (f64, f64), rtklib: (f64, f64)) {
    eprintln!(
        "{label}: H {:.4} mm V {:.4} mm; RTKLIB H {:.4} mm V {:.4} mm",
        h * 1e3,
        v * 1e3,
        rtklib.0 * 1e3,
        rtklib.1 * 1e3
    );
    let tenth_mm = |x: f64| (x * 1e4).round() / 10.0;
    assert!(
        tenth_mm(h) <= limits_mm.0 && tenth_mm(v) <= limits_mm.1,
        "{label}: H {h} V {v}"
    );
    assert!(
        h <= 1.01 * rtklib.0 && v <= 1.01 * rtklib.1,
        "{label}: H {h} V {v}"
    );
}

fn forward(c: &RtkConfig) -> Vec<RtkEpoch> {
    let mut run = Rtk::open(c, &mut |_| {}).unwrap();
    let mut out = Vec::new();
    while let Some(e) = run.next_epoch().unwrap() {
        out.push(e);
    }
    out
}

#[test]
fn kinematic_fixes_as_many_epochs_as_rtklib_within_its_rms() {
    let Some(dir) = data() else { return };
    let (n, total, h, v) = score(&forward(&config(&dir, RtkMode::Kinematic)));
    assert_eq!(total, 120);
    assert!(n >= 115, "{n} fixed");
    let rtklib = rtklib_rms(&dir, "A_kin_0759_3040.pos");
    check("kinematic", (h, v), (5.3, 10.6), rtklib);
}

#[test]
fn static_mode_within_rtklib_rms() {
    let Some(dir) = data() else { return };
    let (n, _, h, v) = score(&forward(&config(&dir, RtkMode::Static)));
    assert!(n >= 115, "{n} fixed");
    let rtklib = rtklib_rms(&dir, "A_static_0759_3040.pos");
    check("static", (h, v), (1.3, 3.2), rtklib);
}

#[test]
fn combined_kinematic_validates_fixes_across_directions() {
    let Some(dir) = data() else { return };
    let mut c = config(&dir, RtkMode::Kinematic);
    c.combined = true;
    let mut run = Rtk::open(&c, &mut |_| {}).unwrap();
    let (n, total, h, v) = score(&run.combined().unwrap());
    assert_eq!(total, 120);
    assert!(n >= 115, "{n} fixed");
    let rtklib = rtklib_rms(&dir, "A_kin_0759_3040.pos");
    check("combined", (h, v), (5.3, 10.6), rtklib);
    let summary = run.summary();
    assert_eq!(summary.n_fixed, n);
    assert_eq!(
        summary.failures.iter().map(|f| f.1).sum::<usize>(),
        5,
        "{summary:?}"
    );
}

#[test]
fn moving_base_baseline_agrees_with_the_fixed_base_one() {
    let Some(dir) = data() else { return };
    let mut c = config(&dir, RtkMode::MovingBase);
    c.base_position_ecef_m = None;
    let moving = forward(&c);
    let fixed_base = forward(&config(&dir, RtkMode::Kinematic));
    let (mut n, mut sum2) = (0, 0.0);
    for (m, k) in moving.iter().zip(&fixed_base) {
        if let (Solution::Fixed(sm), Solution::Fixed(sk)) = (&m.solution, &k.solution) {
            // The base's own fix is metres off; the baseline changes only by that error over
            // the range to the satellites (~1e-7 of it, 0.3 mm over 3.3 km), amplified by the
            // geometry: 1.6 cm at the last epoch (five satellites, PDOP near 20).
            let bm = sm.position.vector() - m.base_position.vector();
            let bk = sk.position.vector() - k.base_position.vector();
            let err = (bm - bk).norm();
            assert!(err < 0.02, "{}: {err} m", m.time.to_calendar());
            sum2 += err * err;
            assert!((m.base_position.vector() - k.base_position.vector()).norm() > 0.1);
            n += 1;
        }
    }
    assert!(n >= 110, "{n} fixed");
    let rms = (sum2 / n as f64).sqrt();
    assert!(rms < 0.003, "{rms} m");
}
