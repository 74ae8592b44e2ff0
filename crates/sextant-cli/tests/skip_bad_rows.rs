//! `--skip-bad-rows` on every command that reads a sensor CSV (`ins`, `ahrs`, `allan`,
//! `calibrate mag`/`imu`, `convert`, `report`): a clean file has four bad rows put into it (a
//! NaN sensor field, a line of garbage, a short row, a time going backwards). Without the flag
//! the run fails naming the file, the first bad line and its column; with it the run succeeds,
//! a warning gives the count and the four line numbers, and the outputs are byte for byte those
//! of the run on the clean file. The reference outputs are the clean runs, side by side.
//! The `--json` summaries name the same four rows (`skipped_rows`: their lines, reasons and
//! columns, as put in below) and a count of 0 for the clean file, and the HTML reports show
//! a "Skipped rows" table only for the file with bad rows.

mod common;

use std::path::{Path, PathBuf};

use common::{arg as s, json_of, sextant, stderr_of_failure};

/// The rows put in, before the clean lines 10, 50, 100 and 150 (1-based, header = 1); each
/// `{t}` is the time of the clean row before it. They land on lines 10, 51, 102 and 153.
const BAD_LINES: [u64; 4] = [10, 51, 102, 153];

/// `clean` with the four bad rows; its time column is the first.
fn corrupt(clean: &str) -> String {
    let mut out = String::new();
    let mut previous_t = "0";
    for (k, line) in clean.lines().enumerate() {
        let fields = line.split(',').count();
        let bad = match k + 1 {
            10 => Some(format!("{previous_t},nan{}", ",0".repeat(fields - 2))),
            50 => Some("garbage from a serial glitch".to_string()),
            100 => Some(format!("{previous_t},1,2")),
            150 => Some(format!("-1{}", ",0".repeat(fields - 1))),
            _ => None,
        };
        if let Some(bad) = bad {
            out.push_str(&bad);
            out.push('\n');
        }
        out.push_str(line);
        out.push('\n');
        previous_t = line.split(',').next().unwrap_or("0");
    }
    out
}

/// Writes `clean` and its corrupted copy into `dir` as `clean.csv` and `bad.csv`.
fn files(dir: &Path, clean: &str) -> (PathBuf, PathBuf) {
    let (c, b) = (dir.join("clean.csv"), dir.join("bad.csv"));
    std::fs::write(&c, clean).unwrap();
    std::fs::write(&b, corrupt(clean)).unwrap();
    (c, b)
}

/// The summary warning of `bad.csv`.
fn summary() -> String {
    let lines: Vec<String> = BAD_LINES.iter().map(u64::to_string).collect();
    format!(
        "bad.csv: 4 bad rows skipped, at lines {};",
        lines.join(", ")
    )
}

/// Runs `args(input, output)` on the clean and the bad file: the bad one fails without the
/// flag with `first_error` (after the path) and, with it, warns with the summary and writes
/// the clean run's output. Returns the stderr of the run with the flag.
fn check(
    dir: &Path,
    clean: &str,
    out_name: &str,
    first_error: &str,
    args: impl Fn(&str, &str) -> Vec<String>,
) -> String {
    let (c, b) = files(dir, clean);
    let (out_c, out_b) = (dir.join(format!("c_{out_name}")), dir.join(out_name));
    let run = |input: &Path, out: &Path, extra: &[&str]| {
        let mut a = args(s(input), s(out));
        a.extend(extra.iter().map(|x| x.to_string()));
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        (
            a.iter().map(|x| x.to_string()).collect::<Vec<_>>(),
            sextant(&a),
        )
    };
    let (a, clean_run) = run(&c, &out_c, &[]);
    assert!(
        clean_run.status.success(),
        "{a:?}: {}",
        String::from_utf8_lossy(&clean_run.stderr)
    );
    let strict: Vec<String> = args(s(&b), s(&out_b));
    let strict: Vec<&str> = strict.iter().map(String::as_str).collect();
    let e = stderr_of_failure(&strict);
    let expected = format!("{}:{}", s(&b), first_error);
    assert!(
        e.contains(&expected),
        "{strict:?}: {e}\nexpected {expected}"
    );
    assert!(!out_b.exists(), "no output from a failed run");
    let (a, skipping) = run(&b, &out_b, &["--skip-bad-rows"]);
    let e = String::from_utf8_lossy(&skipping.stderr).into_owned();
    assert!(skipping.status.success(), "{a:?}: {e}");
    assert!(e.contains(&summary()), "{a:?}: {e}");
    assert_eq!(e.matches("bad rows skipped").count(), 1, "{a:?}: {e}");
    assert!(
        std::fs::read(&out_b).unwrap() == std::fs::read(&out_c).unwrap(),
        "{a:?}: the output differs from the clean run's"
    );
    e
}

/// A file of the shared data (`../shared/data` from the repository root).
fn shared(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data")
        .join(path)
}

/// The first 1000 samples of a shared phone recording (gyroscope, accelerometer,
/// magnetometer and reference columns).
fn phone_record() -> String {
    let path = shared("broad/01_undisturbed_slow_rotation_A.csv");
    let text = std::fs::read_to_string(path).expect("the shared broad data");
    text.lines().take(1001).map(|l| format!("{l}\n")).collect()
}

const NAN_ERROR: &str = "10: column 'gyr_x_rad_s': value \"nan\" is not finite";

/// Checks the `skipped_rows` entry `v` of `file`: the four rows put in by [`corrupt`] — a NaN
/// in `nan_column` (the second), garbage in the time column `time`, a short row, a time going
/// backwards — each on its own line, so four runs of one line.
fn assert_injected(v: &serde_json::Value, file: &Path, nan_column: &str, time: &str) {
    assert_eq!(v["file"], s(file), "{v}");
    assert_eq!(v["count"], 4, "{v}");
    let rows: Vec<(u64, &str, Option<&str>)> = v["rows"]
        .as_array()
        .expect("rows")
        .iter()
        .map(|r| {
            let line = r["line"].as_u64().expect("line");
            (
                line,
                r["reason"].as_str().expect("reason"),
                r["field"].as_str(),
            )
        })
        .collect();
    assert_eq!(
        rows,
        [
            (BAD_LINES[0], "not_finite", Some(nan_column)),
            (BAD_LINES[1], "non_numeric", Some(time)),
            (BAD_LINES[2], "field_count", None),
            (BAD_LINES[3], "time_backwards", Some(time)),
        ],
        "{v}"
    );
    let ranges: Vec<[u64; 2]> = BAD_LINES.iter().map(|&l| [l, l]).collect();
    assert_eq!(v["ranges"], serde_json::json!(ranges), "{v}");
    assert_eq!(v["range_count"], 4, "{v}");
    assert!(v["first_problem"]
        .as_str()
        .is_some_and(|p| p.contains(":10: ")));
}

/// Checks that `v` is the `skipped_rows` entry of `file` with no row skipped.
fn assert_none_skipped(v: &serde_json::Value, file: &Path) {
    let expected = serde_json::json!({
        "file": s(file), "count": 0, "rows": [], "ranges": [], "range_count": 0,
        "first_problem": null,
    });
    assert_eq!(*v, expected);
}

/// Runs `args(input, output)` with `--json` on `clean.csv` and, with `--skip-bad-rows`, on
/// `bad.csv` in `dir` (written by [`files`]), and checks the `skipped_rows` entry of `role`.
fn check_json(dir: &Path, role: &str, nan_column: &str, args: impl Fn(&str, &str) -> Vec<String>) {
    let (c, b) = (dir.join("clean.csv"), dir.join("bad.csv"));
    let run = |input: &Path, name: &str, extra: &[&str]| {
        let out = dir.join(name);
        let mut a = args(s(input), s(&out));
        a.extend(extra.iter().map(|x| x.to_string()));
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        json_of(&a)["skipped_rows"][role].clone()
    };
    let time = "t_s";
    let skipped = run(&b, "json_bad.out", &["--json", "--skip-bad-rows"]);
    assert_injected(&skipped, &b, nan_column, time);
    assert_none_skipped(&run(&c, "json_clean.out", &["--json"]), &c);
    // The clean file with the flag: the object is there, with nothing in it.
    let flagged = run(&c, "json_flag.out", &["--json", "--skip-bad-rows"]);
    assert_none_skipped(&flagged, &c);
}

/// The report's "Skipped rows" table, if the HTML page has one: the row of its one input.
fn skipped_table(html: &Path) -> Option<String> {
    let text = std::fs::read_to_string(html).expect("the report");
    let start = text.find("{\"kind\":\"table\",\"title\":\"Skipped rows\"")?;
    let end = start + text[start..].find("]]}").expect("the table's end");
    Some(text[start..end].to_string())
}

/// Checks the table of a report on the bad file: its count, lines and first reason.
fn assert_table(table: Option<String>) {
    let table = table.expect("a Skipped rows table");
    assert!(table.contains("\"4\",\"10, 51, 102, 153\""), "{table}");
    assert!(table.contains("10 not_finite ("), "{table}");
}

#[test]
fn ahrs_allan_and_convert_skip_and_count_bad_rows() {
    let dir = common::scratch("skip_bad_rows", "ahrs");
    let clean = phone_record();
    check(&dir, &clean, "att.csv", NAN_ERROR, |i, o| {
        vec!["ahrs".into(), i.into(), "-o".into(), o.into()]
    });
    check(&dir, &clean, "allan.csv", NAN_ERROR, |i, o| {
        vec!["allan".into(), i.into(), "-o".into(), o.into()]
    });
    let convert = |i: &str, o: &str| {
        let to = ["--to", "vn-binary"].map(String::from);
        [
            vec!["convert".into(), i.into(), "-o".into(), o.into()],
            to.to_vec(),
        ]
        .concat()
    };
    check(&dir, &clean, "imu.vnb", NAN_ERROR, convert);
    let ahrs = |i: &str, o: &str| ["ahrs", i, "-o", o].map(String::from).to_vec();
    check_json(&dir, "input", "gyr_x_rad_s", ahrs);
    check_json(&dir, "input", "gyr_x_rad_s", |i, o| {
        let mut a = vec!["allan".into(), i.into(), "-o".into(), o.into()];
        a.extend(["--columns", "gyr_z_rad_s"].map(String::from));
        a
    });
    check_json(&dir, "input", "gyr_x_rad_s", convert);
    // The AHRS report: the table for the bad file only.
    let html = |input: &str, flag: &[&str]| {
        let page = dir.join(format!("{input}.html"));
        let (input, out) = (dir.join(input), dir.join("html_att.csv"));
        let mut a = vec!["ahrs", s(&input), "-o", s(&out), "--html", s(&page)];
        a.extend(flag);
        common::stdout_of(&a);
        skipped_table(&page)
    };
    assert_table(html("bad.csv", &["--skip-bad-rows"]));
    assert_eq!(html("clean.csv", &["--skip-bad-rows"]), None);
}

#[test]
fn calibrate_skips_and_counts_bad_rows() {
    let dir = common::scratch("skip_bad_rows", "calibrate");
    let mag = std::fs::read_to_string(shared("real/hmc5883l-full-sphere/mag.csv"))
        .expect("the shared magnetometer record");
    check(
        &dir,
        &mag,
        "mag.toml",
        "10: column 'mag_x_gauss': value \"nan\" is not finite",
        |i, o| {
            vec![
                "calibrate".into(),
                "mag".into(),
                i.into(),
                "-o".into(),
                o.into(),
            ]
        },
    );
    let mag = |i: &str, o: &str| ["calibrate", "mag", i, "-o", o].map(String::from).to_vec();
    check_json(&dir, "input", "mag_x_gauss", mag);
    let page = dir.join("mag.html");
    let mut a = mag(s(&dir.join("bad.csv")), s(&dir.join("html_mag.toml")));
    a.extend(["--skip-bad-rows", "--html", s(&page)].map(String::from));
    common::stdout_of(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_table(skipped_table(&page));
    // The IMU calibration reads through the same column reader: a record without a tumble
    // fails at the fit, after a read that skipped the rows (the bad file then fails exactly
    // as the clean one does, apart from the warning).
    let (c, b) = files(&dir, &phone_record());
    let calibrate = |input: &Path, flag: &[&str]| {
        let toml = dir.join("imu.toml");
        let mut a = vec!["calibrate", "imu", s(input), "-o", s(&toml)];
        a.extend(flag);
        stderr_of_failure(&a).replace(s(input), "IN")
    };
    let e = calibrate(&b, &[]);
    assert!(e.contains(&format!("IN:{NAN_ERROR}")), "{e}");
    let skipping = calibrate(&b, &["--skip-bad-rows"]);
    assert!(
        skipping.contains(&summary().replace("bad.csv", "IN")),
        "{skipping}"
    );
    let fit_error = |e: &str| {
        e.lines()
            .filter(|l| !l.starts_with("warning:"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(fit_error(&skipping), fit_error(&calibrate(&c, &[])));
}

#[test]
fn ins_and_report_skip_and_count_bad_imu_rows() {
    let dir = common::scratch("skip_bad_rows", "ins");
    let (imu, gnss) =
        common::simulated_drive(&dir, &common::drive_scenario(3, "rate_hz = 5.0", true, 5.0));
    let clean = std::fs::read_to_string(&imu).unwrap();
    let header = clean.lines().next().unwrap().to_string();
    let gyr_x = header.split(',').nth(1).unwrap().to_string();
    let gnss = s(&gnss).to_string();
    let e = check(
        &dir,
        &clean,
        "nav.csv",
        &format!("10: field '{gyr_x}': value \"nan\" is not finite"),
        |i, o| {
            ["ins", "--imu", i, "--gnss", &gnss, "-o", o]
                .map(String::from)
                .to_vec()
        },
    );
    assert!(!e.contains("error"), "{e}");
    // `report --imu` draws the IMU panels from the file: the same rows are skipped.
    let (nav, bad) = (dir.join("nav.csv"), dir.join("bad.csv"));
    let html = dir.join("report.html");
    let report = |flag: &[&str]| {
        let mut a = vec!["report", "--nav", s(&nav), "--imu", s(&bad), "-o", s(&html)];
        a.extend(flag);
        sextant(&a)
    };
    let strict = report(&[]);
    assert!(!strict.status.success());
    assert!(String::from_utf8_lossy(&strict.stderr).contains(":10: column"));
    let skipping = report(&["--skip-bad-rows"]);
    let e = String::from_utf8_lossy(&skipping.stderr);
    assert!(skipping.status.success(), "{e}");
    assert!(e.contains(&summary()), "{e}");
    assert_table(skipped_table(&html));
    // The run's JSON and its summary line count the rows, and so does its own report.
    let ins = |i: &str, o: &str| {
        ["ins", "--imu", i, "--gnss", &gnss, "-o", o]
            .map(String::from)
            .to_vec()
    };
    check_json(&dir, "imu", &gyr_x, ins);
    let page = dir.join("ins.html");
    let mut a = ins(s(&bad), s(&dir.join("html_nav.csv")));
    a.extend(["--skip-bad-rows", "--html", s(&page)].map(String::from));
    let out = sextant(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{e}");
    assert!(e.contains(" IMU samples (4 rows skipped) in "), "{e}");
    assert_table(skipped_table(&page));
    let mut a = ins(s(&dir.join("clean.csv")), s(&dir.join("html_nav.csv")));
    a.extend(["--skip-bad-rows", "--html", s(&page)].map(String::from));
    let out = sextant(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(!String::from_utf8_lossy(&out.stderr).contains("rows skipped"));
    assert_eq!(skipped_table(&page), None);
    // The time-offset estimate reads the file in a pre-pass: its summary still comes once.
    let mut a = ins(s(&bad), s(&dir.join("offset_nav.csv")));
    a.extend(["--skip-bad-rows", "--estimate-time-offset"].map(String::from));
    let out = sextant(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{e}");
    assert_eq!(e.matches("bad rows skipped").count(), 1, "{e}");
    // Skipping is for sensor CSVs: a gnss-ins-sim folder with the flag is refused.
    let e = stderr_of_failure(&[
        "ins",
        "--gnss-ins-sim",
        s(&shared("gnss-ins-sim/dev_climb_turns")),
        "-o",
        s(&dir.join("sim_nav.csv")),
        "--skip-bad-rows",
    ]);
    assert!(
        e.contains("skipping bad rows applies to an IMU CSV input only"),
        "{e}"
    );
}
