//! Tight coupling on real raw GNSS: the rtklibexplorer walk's RXM-RAWX
//! (../shared/data/real/rtklibexplorer-walk_0827/), a reduced version of bench/tight/walk.py.
//!
//! `sextant convert gnss_1730.ubx -o obs.rnx` gives the RINEX both couplings read. The
//! benchmark's first window, 59–74 s after the first epoch (5 s after the alignment at
//! 1756402293.75, which the test checks), keeps only E26, E07 and G10: the 3 satellites highest
//! at the window's first epoch (80°, 67°, 65°, as bench/tight/walk.py computes them from the
//! broadcast orbits). The loosely coupled filter (single-point fixes of the same epochs) has no
//! fix there and coasts; the tightly coupled one keeps updating on the 3 satellites.
//!
//! Scored against the RTK fixed epochs of gnss_1730_sf.pos inside the window, the reference
//! moved by the mean offset of `sextant spp`'s fixes from it over the fixed epochs before the
//! alignment (5.9 m north, 5.9 m east: the RTK solution's datum; see docs/gnss_ins.md). The
//! benchmark measures 2.54 m loose and 0.42 m tight (ratio 0.17) in this window; asserted:
//! tight ≤ 0.5 × loose, the brief's bar, and tight below 1.5 m.

mod common;

use std::path::{Path, PathBuf};

use common::{arg, json_of, scratch, stdout_of, WALK_SETUP};

const DATA: &str = "../shared/data/real/rtklibexplorer-walk_0827";
/// The first RINEX epoch, GPST seconds since 1970.
const FIRST_EPOCH_S: f64 = 1_756_402_239.748;
const WINDOW_S: (f64, f64) = (FIRST_EPOCH_S + 59.0, FIRST_EPOCH_S + 74.0);
const KEEP: [&str; 3] = ["E26", "E07", "G10"];

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(DATA)
        .join(name)
}

/// GPST calendar fields (y, mo, d, h, mi, s) as seconds since 1970.
fn gpst_s(y: i64, mo: i64, d: i64, h: i64, mi: i64, s: f64) -> f64 {
    // Days from civil (proleptic Gregorian), H. Hinnant's algorithm.
    let (y, mo) = if mo <= 2 {
        (y - 1, mo + 9)
    } else {
        (y, mo - 3)
    };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let doy = (153 * mo + 2) / 5 + d - 1;
    let days = era * 146_097 + yoe * 365 + yoe / 4 - yoe / 100 + doy - 719_468;
    (days * 86_400 + h * 3600 + mi * 60) as f64 + s
}

/// The RINEX observations with only `KEEP` inside `WINDOW_S`.
fn cut(src: &Path, dst: &Path) {
    let text = std::fs::read_to_string(src).expect("obs.rnx");
    let marker = text.find("END OF HEADER").expect("header");
    let end = marker + text[marker..].find('\n').expect("header line") + 1;
    let (header, body) = text.split_at(end);
    let mut out = String::from(header);
    let mut epoch: Option<(String, Vec<&str>)> = None;
    let flush = |e: Option<(String, Vec<&str>)>, out: &mut String| {
        if let Some((line, sats)) = e {
            out.push_str(&format!("{}{:3}{}\n", &line[..32], sats.len(), &line[35..]));
            for s in sats {
                out.push_str(s);
                out.push('\n');
            }
        }
    };
    let mut inside = false;
    for line in body.lines() {
        if let Some(rest) = line.strip_prefix('>') {
            flush(epoch.take(), &mut out);
            let f: Vec<&str> = rest.split_whitespace().collect();
            let n = |i: usize| f[i].parse::<i64>().expect("epoch field");
            let t = gpst_s(n(0), n(1), n(2), n(3), n(4), f[5].parse().expect("seconds"));
            inside = (WINDOW_S.0..WINDOW_S.1).contains(&t);
            epoch = Some((line.to_string(), Vec::new()));
        } else if let Some((_, sats)) = epoch.as_mut() {
            if !inside || KEEP.contains(&&line[..3]) {
                sats.push(line);
            }
        }
    }
    flush(epoch, &mut out);
    std::fs::write(dst, out).expect("cut written");
}

/// The RTK fixed epochs of the .pos file: (t_s, lat °, lon °).
fn fixed_epochs() -> Vec<(f64, f64, f64)> {
    let text = std::fs::read_to_string(data("gnss_1730_sf.pos")).expect(".pos");
    text.lines()
        .filter(|l| !l.starts_with('%') && !l.trim().is_empty())
        .filter_map(|l| {
            let c: Vec<&str> = l.split_whitespace().collect();
            let d: Vec<i64> = c[0].split('/').map(|x| x.parse().expect("date")).collect();
            let hms: Vec<f64> = c[1].split(':').map(|x| x.parse().expect("time")).collect();
            let t = gpst_s(d[0], d[1], d[2], hms[0] as i64, hms[1] as i64, hms[2]);
            let q: f64 = c[5].parse().expect("Q");
            (q == 1.0).then(|| (t, c[2].parse().expect("lat"), c[3].parse().expect("lon")))
        })
        .collect()
}

/// (t_s, lat °, lon °) rows of a CSV with those as its first three columns (nav.csv) or at
/// `t_s`, `lat_deg`, `lon_deg` of its header (spp's output).
fn track(path: &Path) -> Vec<(f64, f64, f64)> {
    let text = std::fs::read_to_string(path).expect("csv");
    let mut lines = text.lines();
    let names: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |n: &str| names.iter().position(|h| *h == n).expect(n);
    let (ct, ca, co) = (col("t_s"), col("lat_deg"), col("lon_deg"));
    lines
        .filter_map(|l| {
            let v: Vec<f64> = l
                .split(',')
                .map(|f| f.parse().unwrap_or(f64::NAN))
                .collect();
            v[ca].is_finite().then_some((v[ct], v[ca], v[co]))
        })
        .collect()
}

/// North/east error (m) of `track` interpolated to each reference epoch in [t0, t1].
fn errors(
    track: &[(f64, f64, f64)],
    reference: &[(f64, f64, f64)],
    t0: f64,
    t1: f64,
) -> Vec<(f64, f64)> {
    let r_m = 6_371_000.0;
    reference
        .iter()
        .filter(|r| r.0 >= t0 && r.0 <= t1)
        .filter_map(|&(t, lat, lon)| {
            let k = track.partition_point(|s| s.0 < t);
            let (a, b) = (track.get(k.checked_sub(1)?)?, track.get(k)?);
            if b.0 - a.0 > 1.0 {
                return None;
            }
            let w = (t - a.0) / (b.0 - a.0);
            let (la, lo) = (a.1 + w * (b.1 - a.1), a.2 + w * (b.2 - a.2));
            Some((
                (la - lat).to_radians() * r_m,
                (lo - lon).to_radians() * r_m * lat.to_radians().cos(),
            ))
        })
        .collect()
}

fn rms(e: &[(f64, f64)], shift: (f64, f64)) -> f64 {
    let s: f64 = e
        .iter()
        .map(|(n, ea)| (n - shift.0).powi(2) + (ea - shift.1).powi(2))
        .sum();
    (s / e.len() as f64).sqrt()
}

#[test]
fn tight_coupling_bridges_three_satellites_on_the_real_walk() {
    let dir = scratch("tight_walk", "window");
    let (obs, nav, canyon) = (
        dir.join("obs.rnx"),
        dir.join("obs.nav"),
        dir.join("canyon.rnx"),
    );
    stdout_of(&["convert", arg(&data("gnss_1730.ubx")), "-o", arg(&obs)]);
    cut(&obs, &canyon);
    let reference = fixed_epochs();

    let spp = dir.join("spp.csv");
    let spp_args = [
        "--constellations",
        "G,E",
        "--elevation-mask-deg",
        "10",
        "--iono",
        "off",
    ];
    stdout_of(
        &[
            &[
                "spp",
                "--obs",
                arg(&obs),
                "--nav",
                arg(&nav),
                "-o",
                arg(&spp),
            ],
            &spp_args[..],
        ]
        .concat(),
    );

    let mut bridged = Vec::new();
    for coupling in ["loose", "tight"] {
        let out = dir.join(format!("nav_{coupling}.csv"));
        let imu = data("sextant-csv/imu.csv");
        let head = [
            "ins",
            "--imu",
            arg(&imu),
            "--obs",
            arg(&canyon),
            "--nav",
            arg(&nav),
            "--coupling",
            coupling,
            "--json",
            "-o",
            arg(&out),
        ];
        let json = json_of(&[&head[..], &WALK_SETUP[..]].concat());
        let aligned = json["aligned"]["t_s"].as_f64().expect("aligned");
        assert!(
            (aligned - (WINDOW_S.0 - 5.0)).abs() < 0.1,
            "{coupling}: aligned at {aligned}"
        );
        if coupling == "tight" {
            let by_sats = &json["raw"]["epochs_by_satellites_used"];
            assert!(by_sats[3].as_u64() >= Some(55), "{by_sats}");
        }
        bridged.push(errors(&track(&out), &reference, WINDOW_S.0, WINDOW_S.1));
    }
    let at_rest = errors(&track(&spp), &reference, 0.0, WINDOW_S.0 - 5.0);
    assert!(at_rest.len() > 200, "{} static fixed epochs", at_rest.len());
    let n = at_rest.len() as f64;
    let shift = (
        at_rest.iter().map(|e| e.0).sum::<f64>() / n,
        at_rest.iter().map(|e| e.1).sum::<f64>() / n,
    );
    assert_eq!(bridged[0].len(), 60, "RTK fixed epochs in the window");
    let (loose, tight) = (rms(&bridged[0], shift), rms(&bridged[1], shift));
    assert!(
        tight <= 0.5 * loose && tight < 1.5,
        "loose {loose:.2} m, tight {tight:.2} m (datum {shift:?})"
    );
}

/// The columns of a nav.csv compared between the UBX and the RINEX run, with the tolerance
/// of each: the RINEX file rounds pseudoranges, phases and Dopplers to 1 mm (and 1 mm/s)
/// where RXM-RAWX carries them in double precision, which moves the solution by about 1 mm
/// (measured: 1e-8° in latitude and longitude, 2 mm in height, 1 mm/s in velocity); the
/// tolerances are ten times that. Flag columns must be equal.
const SAME_WITHIN: [(&str, f64); 10] = [
    ("lat_deg", 1e-7),
    ("lon_deg", 1e-7),
    ("alt_m", 0.02),
    ("vn_m_s", 0.01),
    ("ve_m_s", 0.01),
    ("vd_m_s", 0.01),
    ("aligned", 0.0),
    ("gnss_used", 0.0),
    ("gnss_rejected", 0.0),
    ("gnss_outage", 0.0),
];

/// `ins --coupling tight --gnss-raw gnss_1730.ubx` without `--nav` (RXM-RAWX epochs, the
/// ephemerides of the log's RXM-SFRBX) gives the solution of the same log converted to RINEX
/// (`sextant convert`, what bench/tight/walk.py runs), within the rounding of the RINEX file.
#[test]
fn tight_coupling_from_the_ubx_log_equals_its_rinex_conversion() {
    let dir = scratch("tight_walk", "ubx");
    let (obs, nav) = (dir.join("obs.rnx"), dir.join("obs.nav"));
    stdout_of(&["convert", arg(&data("gnss_1730.ubx")), "-o", arg(&obs)]);
    let imu = data("sextant-csv/imu.csv");
    let setup = [&WALK_SETUP[..], &["--coupling", "tight", "--json"]].concat();
    let run = |gnss: &[&str], out: &Path| {
        let head = ["ins", "--imu", arg(&imu), "-o", arg(out)];
        json_of(&[&head[..], gnss, &setup[..]].concat())
    };
    let (from_rinex, from_ubx) = (dir.join("rinex.csv"), dir.join("ubx.csv"));
    let json_rinex = run(&["--obs", arg(&obs), "--nav", arg(&nav)], &from_rinex);
    let json_ubx = run(&["--gnss-raw", arg(&data("gnss_1730.ubx"))], &from_ubx);
    assert_eq!(json_ubx["raw"]["epochs"].as_u64(), Some(536));
    assert!(json_ubx["raw"]["tight_epochs"].as_u64() > Some(300));
    for key in [
        "epochs",
        "fixes",
        "tight_epochs",
        "epochs_by_satellites_used",
    ] {
        assert_eq!(json_ubx["raw"][key], json_rinex["raw"][key], "{key}");
    }
    assert_eq!(json_ubx["aligned"], json_rinex["aligned"]);

    let table = |p: &Path| {
        let text = std::fs::read_to_string(p).expect("nav.csv");
        let mut lines = text.lines();
        let names: Vec<String> = lines
            .next()
            .expect("header")
            .split(',')
            .map(String::from)
            .collect();
        let rows: Vec<Vec<f64>> = lines
            .map(|l| {
                l.split(',')
                    .map(|f| f.parse().unwrap_or(f64::NAN))
                    .collect()
            })
            .collect();
        (names, rows)
    };
    let ((names, rinex), (_, ubx)) = (table(&from_rinex), table(&from_ubx));
    assert_eq!(rinex.len(), ubx.len(), "rows");
    assert!(rinex.len() > 20_000, "{} rows", rinex.len());
    for (name, tolerance) in SAME_WITHIN {
        let c = names.iter().position(|n| n == name).expect(name);
        let worst = rinex
            .iter()
            .zip(&ubx)
            .map(|(a, b)| (a[c] - b[c]).abs())
            .filter(|d| !d.is_nan())
            .fold(0.0, f64::max);
        assert!(
            worst <= tolerance,
            "{name}: differs by {worst} (tolerance {tolerance})"
        );
    }
}

/// A gnss_raw.csv carries no ephemerides: without `--nav` the run fails and says so.
#[test]
fn simulated_raw_gnss_needs_a_navigation_file() {
    let dir = scratch("tight_walk", "no_nav");
    let csv = dir.join("gnss_raw.csv");
    std::fs::write(&csv, "t_s,sat\n").expect("written");
    let err = common::stderr_of_failure(&[
        "ins",
        "--imu",
        arg(&data("sextant-csv/imu.csv")),
        "--coupling",
        "tight",
        "--gnss-raw",
        arg(&csv),
        "-o",
        arg(&dir.join("nav.csv")),
    ]);
    assert!(
        err.contains("gnss_raw.csv") && err.contains("--nav"),
        "{err}"
    );
}
