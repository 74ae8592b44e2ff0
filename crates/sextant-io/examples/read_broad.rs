//! Times reading every BROAD trial from disk: `cargo run --release -p sextant-io --example
//! read_broad [DIR]` (default: the shared data beside the repository, `../shared`).

use std::path::{Path, PathBuf};
use std::time::Instant;

use sextant_io::sensor_csv::{SensorCsvReader, SensorSample};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args_os().nth(1).map(PathBuf::from).or_else(|| {
        let beside = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/broad");
        [beside].into_iter().find(|p| p.is_dir())
    });
    let Some(dir) = dir else {
        eprintln!("BROAD data not found; pass its directory as the first argument");
        return Ok(());
    };
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .collect();
    files.sort();
    let start = Instant::now();
    let (mut rows, mut bytes) = (0u64, 0u64);
    let mut sample = SensorSample::default();
    for path in &files {
        bytes += std::fs::metadata(path)?.len();
        let mut reader = SensorCsvReader::open(path)?;
        while reader.read_sample(&mut sample)? {
            rows += 1;
        }
    }
    let s = start.elapsed().as_secs_f64();
    println!(
        "{} files, {rows} rows, {:.1} MB in {:.3} s: {:.0} MB/s, {:.2} M rows/s",
        files.len(),
        bytes as f64 / 1e6,
        s,
        bytes as f64 / 1e6 / s,
        rows as f64 / 1e6 / s
    );
    Ok(())
}
