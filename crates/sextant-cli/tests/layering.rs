//! The command line is a front end: it reaches the algorithms only through the pipeline layer
//! (`sextant-pipeline`) and the formats (`sextant-io`), never the core crate directly, and it
//! stays small. See ARCHITECTURE.md.

use std::path::{Path, PathBuf};

fn manifest_dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn rust_sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

fn cli_sources() -> Vec<PathBuf> {
    let mut files = Vec::new();
    rust_sources(&manifest_dir().join("src"), &mut files);
    assert!(files.len() > 10, "CLI sources not found");
    files
}

/// The `[dependencies]` table of the CLI's Cargo.toml names no core crate.
#[test]
fn the_cli_depends_on_the_pipeline_not_the_core() {
    let text = std::fs::read_to_string(manifest_dir().join("Cargo.toml")).unwrap();
    let mut in_deps = false;
    let mut deps = Vec::new();
    for line in text.lines().map(str::trim) {
        if line.starts_with('[') {
            in_deps = line == "[dependencies]";
        } else if in_deps && !line.is_empty() && !line.starts_with('#') {
            deps.push(line.split(['=', '.', ' ']).next().unwrap().to_string());
        }
    }
    assert!(deps.iter().any(|d| d == "sextant-pipeline"), "{deps:?}");
    assert!(deps.iter().any(|d| d == "sextant-io"), "{deps:?}");
    assert!(
        !deps.iter().any(|d| d == "sextant"),
        "the CLI names the core crate: {deps:?}"
    );
}

/// No CLI source names a path in the core crate (`sextant::…`).
#[test]
fn no_cli_source_reaches_into_the_core() {
    for file in cli_sources() {
        let text = std::fs::read_to_string(&file).unwrap();
        for (i, line) in text.lines().enumerate() {
            let uses_core = line.match_indices("sextant::").any(|(k, _)| {
                let before = line[..k].chars().next_back();
                !before.is_some_and(|c| c.is_alphanumeric() || c == '_')
            });
            let doc = line.trim_start().starts_with("//");
            assert!(
                !uses_core || doc,
                "{}:{}: {}",
                file.display(),
                i + 1,
                line.trim()
            );
        }
    }
}

/// Every CLI source file is under 600 lines: argument parsing and printing only.
#[test]
fn cli_source_files_stay_small() {
    for file in cli_sources() {
        let lines = std::fs::read_to_string(&file).unwrap().lines().count();
        assert!(lines < 600, "{}: {lines} lines", file.display());
    }
}
