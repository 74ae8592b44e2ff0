//! Readers that take a whole file into memory refuse one over their cap
//! (`sextant_io::whole_file`) with an error naming the file and the cap, before reading it:
//! the files here are sparse, so the test writes almost nothing.

use std::path::{Path, PathBuf};

use sextant_io::whole_file::{MAX_CONFIG_BYTES, MAX_TRACK_BYTES};
use sextant_pipeline::convert::{read_input, InputFormat, ReadOptions};

/// A sparse file of `len` bytes named `name` in `dir`.
fn sparse(dir: &Path, name: &str, len: u64) -> PathBuf {
    let path = dir.join(name);
    std::fs::File::create(&path).unwrap().set_len(len).unwrap();
    path
}

fn assert_names_file_and_cap(e: &anyhow::Error, path: &Path, cap_bytes: u64) {
    let text = format!("{e:#}");
    assert!(text.contains(&path.display().to_string()), "{text}");
    assert!(
        text.contains(&format!("more than the {cap_bytes} bytes")),
        "{text}"
    );
}

#[test]
fn tracks_and_configurations_over_their_cap_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let gpx = sparse(dir.path(), "huge.gpx", MAX_TRACK_BYTES + 1);
    let e = read_input(&gpx, InputFormat::Gpx, &ReadOptions::default()).unwrap_err();
    assert_names_file_and_cap(&e, &gpx, MAX_TRACK_BYTES);

    let toml = sparse(dir.path(), "huge.toml", MAX_CONFIG_BYTES + 1);
    let e = sextant_pipeline::ins::config::load_with(Some(&toml), &Default::default()).unwrap_err();
    assert_names_file_and_cap(&e, &toml, MAX_CONFIG_BYTES);

    let scenario = sextant_pipeline::simulate::Config {
        scenario: Some(toml.clone()),
        ..Default::default()
    };
    let e = sextant_pipeline::simulate::Plan::load(&scenario)
        .err()
        .unwrap();
    assert_names_file_and_cap(&e, &toml, MAX_CONFIG_BYTES);

    let yaml = sparse(dir.path(), "huge.yaml", MAX_CONFIG_BYTES + 1);
    let e = sextant_io::nav_input::KfGinsConfig::from_file(&yaml).unwrap_err();
    let e = anyhow::Error::from(e);
    assert_names_file_and_cap(&e, &yaml, MAX_CONFIG_BYTES);
}
