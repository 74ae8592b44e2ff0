//! End-to-end tests of `sextant ins`: a short drive simulated by `sextant simulate` (exact
//! truth, an industrial-grade IMU, 10 Hz GNSS with a 25 s outage) is navigated by the filter
//! and the smoother and scored against the simulator's truth; the input adapters run on the
//! fixtures cut from the shared data (tools/gen_nav_input_fixtures.py); bad input fails with
//! the file, line and field named.

mod common;

use std::path::{Path, PathBuf};

use common::{sextant, stderr_of_failure, stdout_of};

const SCENARIO: &str = r#"
seed = 7
[trajectory]
start_lat_deg = 47.3769
start_lon_deg = 8.5417
start_alt_m = 410.0
start_heading_deg = 30.0
[imu]
grade = "industrial"
rate_hz = 100.0
[gnss]
rate_hz = 10.0
error_scale = 0.3
outages_s = [[60.0, 85.0]]
[[segment]]
type = "hold"
duration_s = 5.0
[[segment]]
type = "accelerate"
speed_m_s = 15.0
[[segment]]
type = "hold"
duration_s = 20.0
[[segment]]
type = "turn"
by_deg = 90.0
radius_m = 100.0
[[segment]]
type = "hold"
duration_s = 40.0
[[segment]]
type = "turn"
by_deg = -60.0
radius_m = 120.0
[[segment]]
type = "hold"
duration_s = 10.0
"#;

const CONFIG: &str = "nhc_enabled = true\ngyro_arw_deg_per_sqrt_hr = 0.2\naccel_vrw_m_s_per_sqrt_hr = 0.1\n\
gyro_bias_instability_deg_per_hr = 10.0\ngyro_bias_corr_time_s = 100.0\naccel_bias_instability_mg = 1.0\n\
accel_bias_corr_time_s = 100.0\n";

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sextant-ins-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Simulates the scenario into `dir`/sim and writes the INS configuration.
fn simulate(dir: &Path) -> (PathBuf, PathBuf) {
    let scenario = dir.join("scenario.toml");
    std::fs::write(&scenario, SCENARIO).unwrap();
    std::fs::write(dir.join("ins.toml"), CONFIG).unwrap();
    let sim = dir.join("sim");
    stdout_of(&[
        "simulate",
        scenario.to_str().unwrap(),
        "-o",
        sim.to_str().unwrap(),
    ]);
    (sim, dir.join("ins.toml"))
}

/// The cells of the error-table row `name`, as numbers.
fn row(table: &str, name: &str) -> Vec<f64> {
    let line = table
        .lines()
        .find(|l| l.starts_with(&format!("| {name} |")))
        .unwrap_or_else(|| panic!("no row {name} in\n{table}"));
    line.split('|')
        .skip(2)
        .filter(|c| !c.trim().is_empty())
        .map(|c| c.trim().parse::<f64>().unwrap_or(f64::NAN))
        .collect()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn filter_and_smoother_navigate_a_simulated_drive_through_an_outage() {
    let dir = scratch("drive");
    let (sim, cfg) = simulate(&dir);
    let (out, filt, kml) = (
        dir.join("smoothed.csv"),
        dir.join("filter.csv"),
        dir.join("track.kml"),
    );
    let text = stdout_of(&[
        "ins",
        "--imu",
        s(&sim.join("imu.csv")),
        "--gnss",
        s(&sim.join("gnss.csv")),
        "--config",
        s(&cfg),
        "--smooth",
        "--filter-output",
        s(&filt),
        "-o",
        s(&out),
        "--kml",
        s(&kml),
        "--truth",
        s(&sim.join("truth.csv")),
    ]);
    // Columns: horizontal RMS, with GNSS, 95 %, max, vertical, velocity, roll, pitch, yaw,
    // outage peak, outage end.
    let f = row(&text, "filter");
    let sm = row(&text, "smoother");
    // The GNSS error (30 % of Table 3.3, mostly slowly varying) is ~1–2 m; the 25 s outage
    // with an industrial IMU stays within a few metres; the smoother bridges it better.
    assert!(
        f[1] < 3.0,
        "filter horizontal RMS with GNSS {} m\n{text}",
        f[1]
    );
    assert!(f[9] < 8.0, "filter peak in the outage {} m\n{text}", f[9]);
    assert!(
        sm[9] < f[9] && sm[0] < f[0],
        "smoother not better than the filter\n{text}"
    );
    assert!(
        f[8] < 0.5 && f[5] < 0.2,
        "filter yaw {}° / velocity {} m/s\n{text}",
        f[8],
        f[5]
    );
    // One output row per IMU sample, in the documented columns.
    let imu_rows = std::fs::read_to_string(sim.join("imu.csv"))
        .unwrap()
        .lines()
        .count();
    for p in [&out, &filt] {
        let csv = std::fs::read_to_string(p).unwrap();
        let header = csv.lines().next().unwrap();
        assert!(header.starts_with("t_s,lat_deg,lon_deg,alt_m,vn_m_s,ve_m_s,vd_m_s,roll_deg,pitch_deg,yaw_deg,sigma_n_m"), "{header}");
        assert!(
            header.ends_with(
                "aligned,gnss_used,gnss_rejected,gnss_outage,zupt,static,heading_observable,\
                 gnss_pos_used,gnss_pos_downweighted,gnss_pos_rejected,\
                 gnss_vel_used,gnss_vel_downweighted,gnss_vel_rejected,\
                 odometer_used,odometer_downweighted,odometer_rejected,\
                 airspeed_used,airspeed_downweighted,airspeed_rejected,\
                 dvl_used,dvl_downweighted,dvl_rejected,\
                 baro_used,baro_downweighted,baro_rejected,gnss_spoofing_suspected,gnss_jamming"
            ),
            "{header}"
        );
        assert_eq!(csv.lines().count(), imu_rows, "{}", p.display());
    }
    // The outage is flagged in the filter's rows.
    let csv = std::fs::read_to_string(&filt).unwrap();
    let outage_rows = csv
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(34) == Some("1"))
        .count();
    assert!(
        outage_rows > 2000,
        "{outage_rows} rows flagged gnss_outage for a 25 s outage at 100 Hz"
    );
    let kml_text = std::fs::read_to_string(&kml).unwrap();
    assert!(
        kml_text.contains("<gx:Track>") || kml_text.contains("<LineString>"),
        "{kml_text}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn dropped_gnss_windows_and_output_rate_are_honoured() {
    let dir = scratch("drop");
    let (sim, cfg) = simulate(&dir);
    let out = dir.join("nav.csv");
    let run = sextant(&[
        "ins",
        "--imu",
        s(&sim.join("imu.csv")),
        "--gnss",
        s(&sim.join("gnss.csv")),
        "--config",
        s(&cfg),
        "--drop-gnss",
        "30:40",
        "--drop-gnss",
        "100:101.05",
        "--rate-hz",
        "10",
        "-o",
        s(&out),
        "--verbose",
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let summary = String::from_utf8_lossy(&run.stderr);
    // 10 Hz fixes: 101 in [30, 40] and 11 in [100, 101.05].
    assert!(summary.contains("112 dropped"), "{summary}");
    let rows = std::fs::read_to_string(&out).unwrap().lines().count() - 1;
    let duration_s = 5.0 + 15.0 / 2.0 + 20.0; // at least the first three segments
    assert!(
        rows as f64 > duration_s * 10.0 && rows < 1500,
        "{rows} rows at 10 Hz"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The fixtures of the input readers (cut from the shared data sets).
fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../sextant-io/tests/data/nav_input")
}

#[test]
fn adapters_read_gnss_ins_sim_kf_gins_and_rtklib_files_as_they_are() {
    let dir = scratch("adapters");
    let f = fixtures();
    let out = dir.join("a.csv");
    // gnss-ins-sim folder: one output row per IMU sample. The fixtures are too short to
    // align in; a run without a solution fails unless a partial one is accepted.
    let folder = f.join("gnss_ins_sim");
    let gis = ["ins", "--gnss-ins-sim", s(&folder), "-o", s(&out)];
    let e = stderr_of_failure(&gis);
    assert!(
        e.contains("never aligned: ") && e.contains("--allow-partial"),
        "{e}"
    );
    stdout_of(&[&gis[..], &["--allow-partial"]].concat());
    let time_rows = std::fs::read_to_string(f.join("gnss_ins_sim/time.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    assert_eq!(
        std::fs::read_to_string(&out).unwrap().lines().count() - 1,
        time_rows
    );
    // KF-GINS configuration with its text files.
    let yaml = f.join("kf_gins/kf-gins.yaml");
    if yaml.exists() {
        stdout_of(&[
            "ins",
            "--kf-gins",
            s(&yaml),
            "-o",
            s(&out),
            "--allow-partial",
        ]);
        assert!(std::fs::read_to_string(&out).unwrap().lines().count() > 1);
    }
    // RTKLIB .pos as the GNSS input with the project IMU CSV.
    stdout_of(&[
        "ins",
        "--imu",
        s(&f.join("walk_imu.csv")),
        "--gnss",
        s(&f.join("walk.pos")),
        "-o",
        s(&out),
        "--allow-partial",
    ]);
    let imu_rows = std::fs::read_to_string(f.join("walk_imu.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    assert_eq!(
        std::fs::read_to_string(&out).unwrap().lines().count() - 1,
        imu_rows
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_names_the_file_line_and_field() {
    let dir = scratch("bad");
    let (sim, cfg) = simulate(&dir);
    let imu = std::fs::read_to_string(sim.join("imu.csv")).unwrap();
    let gnss = sim.join("gnss.csv");
    let out = dir.join("o.csv");
    let run_with = |imu_text: &str, gnss_path: &Path| {
        let p = dir.join("imu_bad.csv");
        std::fs::write(&p, imu_text).unwrap();
        stderr_of_failure(&[
            "ins",
            "--imu",
            s(&p),
            "--gnss",
            s(gnss_path),
            "--config",
            s(&cfg),
            "-o",
            s(&out),
        ])
    };
    let mut lines: Vec<String> = imu.lines().map(str::to_string).collect();
    // Times going backwards at line 11 (the header is line 1).
    let mut unsorted = lines.clone();
    unsorted.swap(9, 10);
    let e = run_with(&(unsorted.join("\n") + "\n"), &gnss);
    assert!(e.contains("imu_bad.csv:11") && e.contains("t_s"), "{e}");
    // NaN in a gyroscope field at line 21.
    let mut fields: Vec<String> = lines[20].split(',').map(str::to_string).collect();
    fields[1] = "NaN".into();
    lines[20] = fields.join(",");
    let e = run_with(&(lines.join("\n") + "\n"), &gnss);
    assert!(e.contains("imu_bad.csv:21") && e.contains("gyr_x"), "{e}");
    // A missing accelerometer column.
    let no_acc: Vec<String> = imu
        .lines()
        .map(|l| {
            l.split(',')
                .enumerate()
                .filter(|(i, _)| ![4, 5, 6].contains(i))
                .map(|(_, f)| f)
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect();
    let e = run_with(&(no_acc.join("\n") + "\n"), &gnss);
    assert!(e.contains("imu_bad.csv") && e.contains("acc"), "{e}");
    // A GNSS file from another day: every time 3 days later.
    let shifted: Vec<String> = std::fs::read_to_string(&gnss)
        .unwrap()
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                return l.to_string();
            }
            let mut f: Vec<String> = l.split(',').map(str::to_string).collect();
            for k in [0, 1] {
                f[k] = (f[k].parse::<f64>().unwrap() + 3.0 * 86400.0).to_string();
            }
            f.join(",")
        })
        .collect();
    let other_day = dir.join("gnss_other_day.csv");
    std::fs::write(&other_day, shifted.join("\n") + "\n").unwrap();
    let e = run_with(&imu, &other_day);
    assert!(
        e.contains("GNSS line 2") && e.contains("not cover the same time"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The evaluation interface on a log with the IMU upside down and turned 90°: no mounting
/// given, only the profile, the datasheet noise and the lever arm. The mounting must be found
/// (reported in `--json` with its σ) and the drive navigated through the outage.
#[test]
fn profile_and_datasheet_only_find_the_mounting_of_an_upside_down_imu() {
    let dir = scratch("mounting");
    let scenario = dir.join("scenario.toml");
    std::fs::write(
        &scenario,
        SCENARIO.replace(
            "grade = \"industrial\"",
            "grade = \"industrial\"\nmounting_rpy_deg = [180.0, 0.0, 90.0]",
        ),
    )
    .unwrap();
    let sim = dir.join("sim");
    stdout_of(&["simulate", s(&scenario), "-o", s(&sim)]);
    let out = dir.join("nav.csv");
    let json = stdout_of(&[
        "ins",
        "--imu",
        s(&sim.join("imu.csv")),
        "--gnss",
        s(&sim.join("gnss.csv")),
        "--profile",
        "car",
        "--lever-arm-m=0,0,0",
        "--gyro-noise",
        "0.2deg/rthr",
        "--accel-noise",
        "0.1m/s/rthr",
        "--imu-grade",
        "industrial",
        "--smooth",
        "--truth",
        s(&sim.join("truth.csv")),
        "--json",
        "-o",
        s(&out),
    ]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let m = &v["mounting"];
    assert_eq!(m["estimated"], true, "{v}");
    let rpy: Vec<f64> = (0..3)
        .map(|i| m["imu_mounting_rpy_deg"][i].as_f64().unwrap())
        .collect();
    let arr: Vec<f64> = (0..3)
        .map(|i| m["nearest_arrangement_rpy_deg"][i].as_f64().unwrap())
        .collect();
    // (180, 0, 90) and its equivalent Euler forms: compare the arrangement's axes.
    let dcm = |a: &[f64]| {
        let (r, p, y) = (a[0].to_radians(), a[1].to_radians(), a[2].to_radians());
        let (sr, cr, sp, cp, sy, cy) = (r.sin(), r.cos(), p.sin(), p.cos(), y.sin(), y.cos());
        [
            [cp * cy, cp * sy, -sp],
            [sr * sp * cy - cr * sy, sr * sp * sy + cr * cy, sr * cp],
            [cr * sp * cy + sr * sy, cr * sp * sy - sr * cy, cr * cp],
        ]
    };
    let (want, got) = (dcm(&[180.0, 0.0, 90.0]), dcm(&arr));
    for i in 0..3 {
        for j in 0..3 {
            assert!(
                (want[i][j] - got[i][j]).abs() < 1e-6,
                "arrangement {arr:?}, found {rpy:?}"
            );
        }
    }
    let off = m["off_arrangement_deg"].as_f64().unwrap();
    assert!(off < 1.0, "{off}° from the arrangement: {v}");
    // Smoother through the 25 s outage, 0.3 × the industrial GNSS error model: metres.
    let h = v["tables"]["smoother"]["horizontal_rms_m"]
        .as_f64()
        .unwrap();
    let f = v["tables"]["filter"]["horizontal_rms_m"].as_f64().unwrap();
    println!("mounting {rpy:?} ({off:.2}° off), filter {f:.3} m, smoother {h:.3} m");
    assert!(f < 3.0 && h < 2.0, "{v}");
}
