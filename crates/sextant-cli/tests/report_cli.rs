//! End-to-end tests of the HTML reports on the shared walk (skipped without `../shared`):
//! `sextant ins --html` and `sextant report` write one self-contained file whose embedded
//! document has every INS panel, whose rejected-fix count is the run's own, and which stays
//! under 5 MB; a navigation file without the navigation columns is refused with its name.
//! That the pages draw in a browser is checked by `.ci/report_test.sh`.

mod common;

use std::path::{Path, PathBuf};

use common::{sextant, stderr_of_failure};

/// The shared walk's project CSVs, when present (`../shared` beside the repository).
fn walk() -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/real/rtklibexplorer-walk_0827/sextant-csv");
    if p.exists() {
        Some(p)
    } else {
        eprintln!("skipped: {} not present", p.display());
        None
    }
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// `sextant ins` on the walk (`dir`) writing `nav`, with `extra` arguments.
fn ins_on_walk(dir: &Path, nav: &Path, extra: &[&str]) -> std::process::Output {
    let (imu, gnss) = (dir.join("imu.csv"), dir.join("gnss.csv"));
    let mut args = vec![
        "ins",
        "--profile",
        "pedestrian",
        "--imu",
        s(&imu),
        "--gnss",
        s(&gnss),
        "-o",
        s(nav),
    ];
    args.extend_from_slice(extra);
    sextant(&args)
}

/// The JSON document embedded in a report page.
fn embedded(html: &str) -> serde_json::Value {
    let start = html
        .find("<script id=\"report-data\" type=\"application/json\">")
        .expect("the report's data element")
        + "<script id=\"report-data\" type=\"application/json\">".len();
    let end = start + html[start..].find("</script>").expect("its end");
    serde_json::from_str(&html[start..end].replace("<\\/", "</")).expect("valid JSON")
}

fn titles(doc: &serde_json::Value) -> Vec<String> {
    doc["panels"]
        .as_array()
        .expect("panels")
        .iter()
        .map(|p| p["title"].as_str().expect("a title").to_string())
        .collect()
}

#[test]
fn ins_and_report_write_self_contained_reports_of_the_walk() {
    let Some(w) = walk() else { return };
    let dir = tempfile::tempdir().unwrap();
    let (nav, html) = (dir.path().join("nav.csv"), dir.path().join("run.html"));
    let (imu, gnss) = (w.join("imu.csv"), w.join("gnss.csv"));
    let out = ins_on_walk(&w, &nav, &["--smooth", "--html", s(&html)]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary = String::from_utf8_lossy(&out.stderr).into_owned();
    let page = std::fs::read_to_string(&html).unwrap();
    assert!(page.len() <= 5_000_000, "{} bytes", page.len());
    assert!(
        !page.contains("<script src") && !page.contains("<link"),
        "all inline"
    );
    let doc = embedded(&page);
    let t = titles(&doc);
    for want in [
        "Run summary",
        "Track (local ENU)",
        "Position (local ENU) with ±3σ",
        "Velocity (NED) with ±3σ",
        "Attitude (3-2-1) with ±3σ",
        "GNSS innovations: NIS against the χ² gate",
        "Gyroscope bias with ±3σ",
        "Accelerometer bias with ±3σ",
        "Events",
    ] {
        assert!(t.iter().any(|x| x == want), "no panel {want:?} in {t:?}");
    }
    assert!(t.iter().any(|x| x.starts_with("IMU mounting")), "{t:?}");
    // The NIS panel counts the run's rejections as its summary does ("…, N rejected").
    let nis = doc["panels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["title"] == "GNSS innovations: NIS against the χ² gate")
        .unwrap();
    let rejected = summary
        .split(" rejected")
        .next()
        .and_then(|head| head.rsplit(' ').next())
        .expect("the summary's rejected count");
    assert!(
        nis["note"]
            .as_str()
            .unwrap()
            .contains(&format!("{rejected} rejected")),
        "{} vs {summary}",
        nis["note"]
    );
    // Every time series is reduced to at most 2 × 1200 points.
    for p in doc["panels"].as_array().unwrap() {
        if let Some(x) = p["x"].as_array() {
            assert!(x.len() <= 2400, "{}: {} points", p["title"], x.len());
        }
    }

    // From the files alone: no NIS (only the run has it), the IMU panels added.
    let from_files = dir.path().join("files.html");
    let out = sextant(&[
        "report",
        "--nav",
        s(&nav),
        "--gnss",
        s(&gnss),
        "--imu",
        s(&imu),
        "-o",
        s(&from_files),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let t = titles(&embedded(&std::fs::read_to_string(&from_files).unwrap()));
    assert!(
        !t.iter().any(|x| x.starts_with("GNSS innovations:")),
        "{t:?}"
    );
    // … and a note says where they are.
    assert!(
        t.iter()
            .any(|x| x == "GNSS innovations and calibration states"),
        "{t:?}"
    );
    assert!(
        t.iter().any(|x| x == "IMU angular rate") && t.iter().any(|x| x == "Track (local ENU)")
    );

    // `--summary` with `ins --json` output: its leaves become the summary table's rows.
    let json = dir.path().join("run.json");
    let out = ins_on_walk(&w, &dir.path().join("nav2.csv"), &["--json"]);
    assert!(out.status.success());
    std::fs::write(&json, &out.stdout).unwrap();
    let run: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let with_summary = dir.path().join("summary.html");
    let out = sextant(&[
        "report",
        "--nav",
        s(&nav),
        "--summary",
        s(&json),
        "-o",
        s(&with_summary),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc = embedded(&std::fs::read_to_string(&with_summary).unwrap());
    let rows = doc["panels"][0]["rows"].as_array().unwrap();
    let row = |key: &str| {
        rows.iter()
            .find(|r| r[0] == key)
            .map(|r| r[1].as_str().unwrap().to_string())
    };
    assert_eq!(
        row("gnss.rejected"),
        Some(run["gnss"]["rejected"].to_string())
    );
    assert_eq!(
        row("aligned.method").as_deref(),
        run["aligned"]["method"].as_str()
    );
}

#[test]
fn a_file_without_the_navigation_columns_is_refused_by_name() {
    let Some(w) = walk() else { return };
    let dir = tempfile::tempdir().unwrap();
    let gnss = w.join("gnss.csv");
    let err = stderr_of_failure(&[
        "report",
        "--nav",
        s(&gnss),
        "-o",
        s(&dir.path().join("r.html")),
    ]);
    assert!(
        err.contains("gnss.csv") && err.contains("navigation CSV"),
        "{err}"
    );
    assert!(!dir.path().join("r.html").exists());
}
