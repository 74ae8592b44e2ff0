//! What a new user meets first: `sextant spp`'s solution chains into `ins --gnss` and
//! `convert`, a missing input is reported once and plainly, `ins --help` names the document
//! that holds its keys, and no tracked file names an absolute path to the checkout or the
//! shared data.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{sextant, stderr_of_failure};
use sextant_io::nav_input::{GnssCsvReader, RecordSource};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("the checkout")
}

/// The GSI 0759 fixtures shipped with the RINEX reader's tests.
fn gsi(name: &str) -> String {
    repo()
        .join("crates/sextant-io/tests/data")
        .join(name)
        .to_str()
        .expect("utf-8 path")
        .to_string()
}

/// `sextant spp` on GSI 0759 into `dir/pos.csv`, with `extra` options.
fn spp(dir: &Path, extra: &[&str]) -> PathBuf {
    let pos = dir.join("pos.csv");
    let mut args = vec!["spp", "--obs"];
    let (obs, nav) = (gsi("07590920.05o"), gsi("07590920.05n"));
    args.extend([
        obs.as_str(),
        "--nav",
        nav.as_str(),
        "-o",
        pos.to_str().unwrap(),
    ]);
    args.extend(extra);
    let out = sextant(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    pos
}

#[test]
fn spp_solution_is_read_by_the_ins_gnss_reader() {
    let tmp = tempfile::tempdir().unwrap();
    let pos = spp(tmp.path(), &[]);
    let mut reader = GnssCsvReader::open(&pos).expect("ins --gnss accepts the spp CSV");
    let mut records = Vec::new();
    while let Some(r) = reader.next_record().expect("every row reads") {
        records.push(r);
    }
    // 120 epochs, the last five without a fix (GDOP > 30): skipped by their `fix` = 0.
    assert_eq!(records.len(), 115);
    // 2005-04-02 00:00:00 GPST in seconds since 1970 (CONVENTIONS.md), then 30 s epochs.
    assert_eq!(records[0].t_s, 1_112_400_000.0);
    assert_eq!(records[1].t_s - records[0].t_s, 30.0);
    assert!((records[0].lat_deg - 35.16087).abs() < 1e-4);
    assert!(records[0].sigma_ned_m.is_some());
}

#[test]
fn spp_solution_converts_to_gpx_and_nmea() {
    let tmp = tempfile::tempdir().unwrap();
    // Every epoch with a fix (rows without one are convert's own concern).
    let pos = spp(tmp.path(), &["--max-gdop", "100"]);
    let gpx = tmp.path().join("pos.gpx");
    let nmea = tmp.path().join("pos.nmea");
    for out in [&gpx, &nmea] {
        let run = sextant(&[
            "convert",
            pos.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
    }
    assert_eq!(
        std::fs::read_to_string(&gpx)
            .unwrap()
            .matches("<trkpt")
            .count(),
        120
    );
    // GPST 00:00:00 is 23:59:47 UTC on 2005-04-01: the UTC stamp comes from `t_s`.
    let text = std::fs::read_to_string(&nmea).unwrap();
    assert!(
        text.starts_with("$GNGGA,235947.00,3509.65")
            || text.starts_with("$GPGGA,235947.00,3509.65"),
        "{text:.80}"
    );
}

#[test]
fn a_missing_rinex_file_is_reported_once_without_a_line() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("pos.csv");
    let nav = gsi("07590920.05n");
    let err = stderr_of_failure(&[
        "spp",
        "--obs",
        "07590920.05o",
        "--nav",
        &nav,
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(err.contains("07590920.05o: "), "{err}");
    assert!(!err.contains(":0:"), "{err}");
    assert_eq!(err.matches("No such file or directory").count(), 1, "{err}");
    assert!(!out.exists());
}

#[test]
fn ins_help_names_the_document_with_the_keys() {
    let out = sextant(&["ins", "--help"]);
    let help = String::from_utf8_lossy(&out.stdout);
    let docs: Vec<&str> = help
        .split(|c: char| c.is_whitespace() || "(),;".contains(c))
        .filter(|w| w.starts_with("docs/") && w.ends_with(".md"))
        .collect();
    assert!(!docs.is_empty(), "{help}");
    for doc in docs {
        let text =
            std::fs::read_to_string(repo().join(doc)).unwrap_or_else(|e| panic!("{doc}: {e}"));
        for key in [
            "gyro_arw_deg_per_sqrt_hr",
            "align_min_speed_m_s",
            "gnss_lever_arm_b_m",
        ] {
            assert!(text.contains(key), "{doc} does not list {key}");
        }
    }
}

/// Tracked text files must not name the checkout's or the shared data's absolute path (use
/// `../shared` from the repository root).
#[test]
fn no_tracked_file_names_an_absolute_path() {
    let root = repo();
    let listing = Command::new("git")
        .args(["ls-files", "-z"])
        .current_dir(&root)
        .output()
        .expect("git runs");
    assert!(listing.status.success(), "git ls-files failed");
    // The machine's own locations, when they are specific enough not to match a relative
    // path by accident (at least two components: not "/src").
    let mut patterns = vec![concat!("/", "work/").to_string()];
    let here = [Ok(root.clone()), root.join("../shared").canonicalize()];
    for dir in here.into_iter().flatten() {
        if dir.components().count() > 2 {
            patterns.push(format!("{}/", dir.display()));
        }
    }
    let mut offenders = Vec::new();
    for name in listing.stdout.split(|b| *b == 0).filter(|n| !n.is_empty()) {
        let name = String::from_utf8_lossy(name);
        let Ok(bytes) = std::fs::read(root.join(name.as_ref())) else {
            continue; // deleted in the work tree
        };
        let Ok(text) = std::str::from_utf8(&bytes) else {
            continue; // binary
        };
        for (i, line) in text.lines().enumerate() {
            if let Some(p) = patterns.iter().find(|p| line.contains(p.as_str())) {
                offenders.push(format!("{name}:{}: names {p}", i + 1));
            }
        }
    }
    assert!(
        offenders.is_empty(),
        "absolute paths in tracked files:\n{}",
        offenders.join("\n")
    );
}

/// The Rust version the README names is the workspace's `rust-version`, and the install step is
/// there.
#[test]
fn readme_names_the_workspace_rust_version_and_the_install_step() {
    let root = repo();
    let cargo = std::fs::read_to_string(root.join("Cargo.toml")).unwrap();
    let version = cargo
        .lines()
        .find_map(|l| l.strip_prefix("rust-version = "))
        .expect("workspace rust-version")
        .trim_matches('"');
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    assert!(
        readme.contains(&format!("Rust {version} or newer")),
        "README does not name Rust {version}"
    );
    assert!(readme.contains("cargo install --path crates/sextant-cli"));
}

/// Output folders the README's examples write stay out of git.
#[test]
fn out_is_ignored() {
    let status = Command::new("git")
        .args(["check-ignore", "-q", "out/car/nav.csv"])
        .current_dir(repo())
        .status()
        .expect("git runs");
    assert!(status.success(), "out/ is not in .gitignore");
}

/// Every third-party module a script under bench/ or tools/ imports is pinned in
/// bench/requirements.txt (standard-library modules and the scripts' own siblings aside).
#[test]
fn python_imports_are_in_the_requirements() {
    const STDLIB: &[&str] = &[
        "argparse",
        "ast",
        "bisect",
        "collections",
        "concurrent",
        "contextlib",
        "csv",
        "dataclasses",
        "datetime",
        "functools",
        "glob",
        "gzip",
        "hashlib",
        "io",
        "itertools",
        "json",
        "calendar",
        "math",
        "os",
        "pathlib",
        "random",
        "tomllib",
        "re",
        "resource",
        "shutil",
        "statistics",
        "struct",
        "subprocess",
        "sys",
        "tempfile",
        "textwrap",
        "time",
        "typing",
        "urllib",
        "warnings",
        "zipfile",
        "__future__",
    ];
    let root = repo();
    // bench/python/ measures the Python package: its peers are pinned with the package's
    // test requirements.
    let pinned_in = |file: &str| -> Vec<String> {
        std::fs::read_to_string(root.join(file))
            .expect(file)
            .lines()
            .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
            .map(|l| {
                let name = l.split("==").next().unwrap();
                name.split('[').next().unwrap().trim().to_lowercase()
            })
            .collect()
    };
    let pinned = pinned_in("bench/requirements.txt");
    let pinned_python = pinned_in("python/requirements-test.txt");
    assert!(pinned.iter().all(|p| !p.is_empty()));
    let listing = Command::new("git")
        .args(["ls-files", "bench/*.py", "tools/*.py"])
        .current_dir(&root)
        .output()
        .expect("git runs");
    let listing = String::from_utf8_lossy(&listing.stdout).into_owned();
    let script_names: Vec<String> = listing
        .lines()
        .filter_map(|l| l.rsplit('/').next().map(str::to_string))
        .collect();
    let mut missing = Vec::new();
    for script in listing.lines() {
        let path = root.join(script);
        let text = std::fs::read_to_string(&path).unwrap();
        for line in text.lines() {
            let words: Vec<&str> = line.split_whitespace().collect();
            let module = match words.as_slice() {
                ["import", m, ..] | ["from", m, "import", ..] => {
                    m.split('.').next().unwrap().trim_end_matches(',')
                }
                _ => continue,
            };
            // A bench or tool module (beside the script, or put on sys.path by it), the
            // repository's own Python package (python/sextant) and example modules.
            let own = script_names.contains(&format!("{module}.py"))
                || root.join("python").join(module).is_dir()
                || root.join(format!("examples/python/{module}.py")).exists();
            if STDLIB.contains(&module) || own || module.is_empty() {
                continue;
            }
            let pins = if script.starts_with("bench/python/") {
                &pinned_python
            } else {
                &pinned
            };
            if !pins.iter().any(|p| p == &module.to_lowercase()) {
                missing.push(format!("{script}: {module}"));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "not in bench/requirements.txt:\n{}",
        missing.join("\n")
    );
}
