//! Sensor CSV read throughput on a BROAD trial (about 8 MB, 57 000 rows), parsed from memory so
//! the disk is not measured. Reports MB/s (bytes) and rows/s (elements). Skips with a message
//! when the shared data is absent.

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use sextant_io::sensor_csv::{SensorCsvReader, SensorSample};

const FILE: &str = "01_undisturbed_slow_rotation_A.csv";

fn broad_file() -> Option<PathBuf> {
    let beside_repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/broad");
    [beside_repo]
        .into_iter()
        .map(|d| d.join(FILE))
        .find(|p| p.is_file())
}

fn read_all(bytes: &[u8]) -> usize {
    let mut reader = SensorCsvReader::new(bytes, FILE).expect("valid header");
    let mut sample = SensorSample::default();
    let mut rows = 0;
    while reader.read_sample(&mut sample).expect("valid row") {
        rows += 1;
    }
    black_box(&sample);
    rows
}

fn bench(c: &mut Criterion) {
    let Some(path) = broad_file() else {
        eprintln!("csv_read: BROAD data not found beside the repository; benchmark skipped");
        return;
    };
    let bytes = std::fs::read(&path).expect("readable BROAD file");
    let rows = read_all(&bytes) as u64;
    for (name, throughput) in [
        ("bytes", Throughput::Bytes(bytes.len() as u64)),
        ("rows", Throughput::Elements(rows)),
    ] {
        let mut group = c.benchmark_group(format!("csv_read_{name}"));
        group.throughput(throughput);
        group.sample_size(20);
        group.bench_function(FILE, |b| b.iter(|| read_all(black_box(&bytes))));
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
