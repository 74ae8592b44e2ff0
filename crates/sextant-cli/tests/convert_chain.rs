//! `sextant convert` in a workflow: `simulate` and `ins` output (the navigation schema, with
//! the empty rows `ins` writes before alignment) converted to CSV, GPX, KML, GeoJSON and NMEA
//! and back, with velocity and heights kept where the format carries them; GPX and KML heights
//! above mean sea level; RTKLIB `.pos` input; errors that name the input format; outputs that
//! are replaced only when complete.

mod common;

use std::path::{Path, PathBuf};

use common::{
    numeric_table as table, sextant, stderr_of_failure, stdout_of, SHORT_DRIVE as SCENARIO,
};
use sextant_pipeline::convert::undulation;

const EPOCH: &str = "2024-08-27T17:30:00Z";

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sextant-convert-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn col(h: &[String], name: &str) -> usize {
    h.iter()
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no column {name} in {h:?}"))
}

/// Simulates the scenario and navigates it with `ins`: (truth.csv, nav.csv).
fn simulate_and_navigate(dir: &Path) -> (PathBuf, PathBuf) {
    let scenario = dir.join("scenario.toml");
    std::fs::write(&scenario, SCENARIO).unwrap();
    let sim = dir.join("sim");
    stdout_of(&["simulate", s(&scenario), "-o", s(&sim)]);
    let nav = dir.join("nav.csv");
    let imu = sim.join("imu.csv");
    let gnss = sim.join("gnss.csv");
    stdout_of(&["ins", "--imu", s(&imu), "--gnss", s(&gnss), "-o", s(&nav)]);
    (sim.join("truth.csv"), nav)
}

/// `convert` of `input` to `output`, returning stderr.
fn convert(args: &[&str]) -> String {
    let out = sextant(&[&["convert"], args].concat());
    assert!(
        out.status.success(),
        "convert {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Compares two navigation CSVs row by row: time and position always, velocity when `vel`
/// (north and east only when `horizontal`), within the given tolerances.
fn assert_same_track(a: &Path, b: &Path, what: &str, vel: Option<bool>, tol_m: f64) {
    let (ha, ra) = table(a);
    let (hb, rb) = table(b);
    assert_eq!(ra.len(), rb.len(), "{what}: rows");
    let names = [
        "t_s", "lat_deg", "lon_deg", "alt_m", "vn_m_s", "ve_m_s", "vd_m_s",
    ];
    let n = match vel {
        None => 4,
        Some(true) => 6,
        Some(false) => 7,
    };
    for (k, name) in names[..n].iter().enumerate() {
        let tol = match k {
            0 => 2e-3,
            1 | 2 => tol_m / 111_000.0,
            3 => tol_m,
            _ => 5e-3,
        };
        let (ia, ib) = (col(&ha, name), col(&hb, name));
        for (i, (x, y)) in ra.iter().zip(&rb).enumerate() {
            assert!(
                (x[ia] - y[ib]).abs() <= tol,
                "{what}: row {i} {name}: {} vs {}",
                x[ia],
                y[ib]
            );
        }
    }
}

#[test]
fn ins_and_simulate_output_round_trip_through_every_track_format() {
    let dir = scratch("chain");
    let (truth, nav) = simulate_and_navigate(&dir);
    let (hn, rn) = table(&nav);
    let unsolved = rn
        .iter()
        .filter(|r| r[col(&hn, "lat_deg")].is_nan())
        .count();
    assert!(unsolved > 0, "ins wrote no rows before alignment");
    for (name, input) in [("truth", &truth), ("ins", &nav)] {
        // Into the navigation CSV with absolute times: the schema's names, velocity kept.
        let csv = dir.join(format!("{name}.csv"));
        let err = convert(&[s(input), "-o", s(&csv), "--epoch", EPOCH]);
        let (hi, ri) = table(input);
        let (hc, rc) = table(&csv);
        assert_eq!(
            &hc[..10],
            &hi[..10],
            "{name}: the navigation schema's columns"
        );
        let solved: Vec<&Vec<f64>> = ri.iter().filter(|r| r[1].is_finite()).collect();
        assert_eq!(rc.len(), solved.len(), "{name}: one row per solution");
        if name == "ins" {
            assert!(
                err.contains(&format!("skipped {unsolved} rows without a solution")),
                "{err}"
            );
        }
        for (x, y) in solved.iter().zip(&rc) {
            for c in 1..10 {
                assert!(
                    (x[c] - y[c]).abs() < 1e-9,
                    "{name}: {} {} vs {}",
                    hc[c],
                    x[c],
                    y[c]
                );
            }
        }
        // Through each track format and back.
        for (ext, vel, tol_m) in [
            ("gpx", None, 1e-3),
            ("kml", None, 1e-3),
            ("geojson", None, 1e-3),
            ("nmea", Some(true), 2e-2),
        ] {
            let track = dir.join(format!("{name}.{ext}"));
            let back = dir.join(format!("{name}.{ext}.csv"));
            convert(&[s(&csv), "-o", s(&track)]);
            convert(&[s(&track), "-o", s(&back)]);
            assert_same_track(&csv, &back, &format!("{name} via {ext}"), vel, tol_m);
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn gpx_and_kml_heights_are_above_mean_sea_level() {
    let dir = scratch("msl");
    let csv = dir.join("p.csv");
    std::fs::write(
        &csv,
        "t_s,lat_deg,lon_deg,alt_m\n1724779818,47.3769,8.5417,460.0\n",
    )
    .unwrap();
    let n = undulation(47.3769f64.to_radians(), 8.5417f64.to_radians()).unwrap();
    assert!(n > 40.0, "EGM96 N in Zurich is about 47 m, got {n}");
    let msl = format!("{:.4}", 460.0 - n);
    for (ext, note, value) in [
        (
            "gpx",
            "<desc>ele: height above mean sea level (EGM96 geoid), m</desc>",
            format!("<ele>{msl}</ele>"),
        ),
        (
            "kml",
            "above mean sea level (EGM96 geoid)",
            format!(" {msl}</gx:coord>"),
        ),
        ("geojson", "", "460.0000]".to_string()),
    ] {
        let out = dir.join(format!("p.{ext}"));
        convert(&[s(&csv), "-o", s(&out)]);
        let text = std::fs::read_to_string(&out).unwrap();
        assert!(
            text.contains(note) && text.contains(&value),
            "{ext}: {text}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn failures_name_the_format_and_leave_the_old_output() {
    let dir = scratch("fail");
    // Only rows without a solution.
    let nan = dir.join("nan.csv");
    std::fs::write(
        &nan,
        "t_s,lat_deg,lon_deg,alt_m,vn_m_s,ve_m_s,vd_m_s\n0.0,,,,,,\n0.01,NaN,NaN,NaN,,,\n",
    )
    .unwrap();
    let gpx = dir.join("out.gpx");
    std::fs::write(&gpx, "old").unwrap();
    let e = stderr_of_failure(&["convert", s(&nan), "-o", s(&gpx)]);
    assert!(
        e.contains("read as a navigation CSV") && e.contains("all 2 rows lack a solution"),
        "{e}"
    );
    // A raw log with no positions.
    let raw = dir.join("junk.bin");
    std::fs::write(&raw, b"no frames here\n").unwrap();
    let e = stderr_of_failure(&["convert", s(&raw), "-o", s(&gpx)]);
    assert!(
        e.contains("read as a raw device log") && e.contains("no position messages"),
        "{e}"
    );
    // A point that cannot be written fails after some output was produced.
    let bad = dir.join("bad.csv");
    std::fs::write(
        &bad,
        "t_s,lat_deg,lon_deg,alt_m\n1724779818,47.0,8.0,400\n1724779819,95.0,8.0,400\n",
    )
    .unwrap();
    let e = stderr_of_failure(&["convert", s(&bad), "-o", s(&gpx)]);
    assert!(e.contains("point 1: lat_deg = 95"), "{e}");
    // A GPX with a bad number: file, line and field.
    let broken = dir.join("broken.gpx");
    std::fs::write(
        &broken,
        "<gpx>\n<trk><trkseg>\n<trkpt lat=\"47.1\" lon=\"x8\"/></trkseg></trk></gpx>\n",
    )
    .unwrap();
    let e = stderr_of_failure(&["convert", s(&broken), "-o", s(&dir.join("b.csv"))]);
    assert!(e.contains("broken.gpx:3: trkpt lon"), "{e}");
    assert_eq!(std::fs::read_to_string(&gpx).unwrap(), "old");
    let mut left: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(
        left,
        ["bad.csv", "broken.gpx", "junk.bin", "nan.csv", "out.gpx"]
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn rtklib_pos_and_old_velocity_names_are_read() {
    let dir = scratch("pos");
    let pos = dir.join("fix.pos");
    std::fs::write(
        &pos,
        "% program   : RTKPOST ver.demo5\n\
         %  GPST                  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   sde(m)   sdu(m)  sdne(m)  sdeu(m)  sdun(m) age(s)  ratio    vn(m/s)    ve(m/s)    vu(m/s)\n\
         2025/08/28 17:30:39.749   40.096691600 -105.147166500  1601.4350   1  25   0.0099   0.0099   0.0100   0.0000   0.0000   0.0000   0.00    0.0   1.0000   2.0000   0.5000\n",
    )
    .unwrap();
    let out = dir.join("fix.csv");
    convert(&[s(&pos), "-o", s(&out)]);
    let (h, r) = table(&out);
    assert_eq!(r.len(), 1);
    assert!((r[0][col(&h, "t_s")] - 1_756_402_239.749).abs() < 1e-6);
    assert_eq!(r[0][col(&h, "alt_m")], 1601.435);
    let v = [col(&h, "vn_m_s"), col(&h, "ve_m_s"), col(&h, "vd_m_s")].map(|c| r[0][c]);
    assert_eq!(v, [1.0, 2.0, -0.5]);
    // Sea-level heights, with the receiver's stated separation.
    convert(&[
        s(&pos),
        "-o",
        s(&out),
        "--pos-heights",
        "msl",
        "--geoid-separation-m",
        "-21.387",
    ]);
    let (h, r) = table(&out);
    assert!((r[0][col(&h, "alt_m")] - 1580.048).abs() < 1e-9);
    // The names `convert` used to write are still read.
    let old = dir.join("old.csv");
    std::fs::write(
        &old,
        "t_s,lat_deg,lon_deg,alt_m,vel_n_m_s,vel_e_m_s,vel_d_m_s\n5,47,8,400,1.5,-2.5,0.25\n",
    )
    .unwrap();
    convert(&[s(&old), "-o", s(&out)]);
    let (h, r) = table(&out);
    let v = [col(&h, "vn_m_s"), col(&h, "ve_m_s"), col(&h, "vd_m_s")].map(|c| r[0][c]);
    assert_eq!(v, [1.5, -2.5, 0.25]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn epoch_stamps_imu_messages_in_utc() {
    let dir = scratch("epoch");
    let scenario = dir.join("scenario.toml");
    std::fs::write(&scenario, SCENARIO).unwrap();
    let sim = dir.join("sim");
    stdout_of(&["simulate", s(&scenario), "-o", s(&sim)]);
    let bag = dir.join("bag");
    let imu = sim.join("imu.csv");
    convert(&[s(&imu), "-o", s(&bag), "--to", "ros2bag", "--epoch", EPOCH]);
    let meta = std::fs::read_to_string(bag.join("metadata.yaml")).unwrap();
    let start: f64 = meta
        .split("nanoseconds_since_epoch: ")
        .nth(1)
        .and_then(|t| t.split_whitespace().next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("no starting time in\n{meta}"));
    // 2024-08-27T17:30:00Z is Unix 1 724 779 800 s; the first sample is within 1 s of it.
    let t0 = start * 1e-9 - 1_724_779_800.0;
    assert!(
        (0.0..1.0).contains(&t0),
        "first /imu stamp {t0} s after the epoch"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The filter's horizontal RMS error against truth from `ins --truth`'s table.
fn filter_horizontal_rms_m(stdout: &str) -> f64 {
    stdout
        .lines()
        .find_map(|l| l.strip_prefix("| filter | "))
        .and_then(|l| l.split(" |").next())
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or_else(|| panic!("no filter row in\n{stdout}"))
}

#[test]
fn ins_navigates_from_mcap_imu_and_fixes() {
    let dir = scratch("mcap-ins");
    let scenario = dir.join("scenario.toml");
    std::fs::write(&scenario, SCENARIO).unwrap();
    let sim = dir.join("sim");
    stdout_of(&["simulate", s(&scenario), "-o", s(&sim)]);
    let (imu, gnss, truth) = (
        sim.join("imu.csv"),
        sim.join("gnss.csv"),
        sim.join("truth.csv"),
    );
    let (imu_mcap, gnss_bag) = (dir.join("imu.mcap"), dir.join("gnss_bag"));
    convert(&[s(&imu), "-o", s(&imu_mcap)]);
    convert(&[
        s(&gnss),
        "-o",
        s(&gnss_bag),
        "--to",
        "ros2bag",
        "--mcap-compression",
        "lz4",
    ]);
    let run = |imu: &Path, gnss: &Path, out: &str| {
        let nav = dir.join(out);
        let args = [
            "ins",
            "--imu",
            s(imu),
            "--gnss",
            s(gnss),
            "--truth",
            s(&truth),
            "-o",
            s(&nav),
        ];
        filter_horizontal_rms_m(&stdout_of(&args))
    };
    let from_csv = run(&imu, &gnss, "nav_csv.csv");
    let from_mcap = run(&imu_mcap, &gnss_bag, "nav_mcap.csv");
    // NavSatFix has no velocity, so the MCAP run has positions (with their σ) only: it
    // navigates, a little worse than with the CSV's velocities (about 3.8 m against 2.7 m).
    assert!(from_csv < 4.0, "CSV run: {from_csv} m");
    assert!(
        from_mcap < 2.0 * from_csv,
        "MCAP run {from_mcap} m, CSV run {from_csv} m"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
