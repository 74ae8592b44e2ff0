//! Navigation input throughput: the gnss-ins-sim three-file IMU reader and the KF-GINS
//! `imu.txt` reader over a whole scenario (files in the page cache), in IMU records/s; and the
//! `NumericCsvWriter` in fields/s (and the sensor-CSV IMU reader on the walk data), shortest round-trip vs fixed decimals. The readers skip with
//! a message when the shared data is absent.

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use sextant_io::nav_input::{GnssInsSim, ImuCsvReader, KfGinsImuReader, RecordSource};
use sextant_io::sensor_csv::NumericCsvWriter;

fn scenario() -> Option<PathBuf> {
    let beside_repo =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/gnss-ins-sim");
    [beside_repo]
        .into_iter()
        .map(|d| d.join("dev_city_outage"))
        .find(|p| p.join("time.csv").is_file())
}

fn drain<R: RecordSource>(mut reader: R) -> u64 {
    let mut n = 0;
    while let Some(r) = reader.next_record().expect("valid record") {
        black_box(&r);
        n += 1;
    }
    n
}

/// Nanoseconds this thread has run on a CPU (Linux `/proc/thread-self/schedstat`), to tell the
/// code's speed from the machine's load.
fn on_cpu_ns() -> Option<u64> {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// Reads whole files repeatedly for about a second; prints records/s by wall clock and by
/// on-CPU time.
fn whole_file(name: &str, mut read: impl FnMut() -> u64) {
    let (wall0, cpu0) = (std::time::Instant::now(), on_cpu_ns());
    let mut n = 0;
    while wall0.elapsed().as_secs_f64() < 1.5 {
        n += read();
    }
    let wall = wall0.elapsed().as_secs_f64();
    let cpu = cpu0.zip(on_cpu_ns()).map(|(a, b)| (b - a) as f64 * 1e-9);
    let cpu_text = cpu.map_or(String::new(), |c| {
        format!(", {:.2} M/s on-CPU", n as f64 / c / 1e6)
    });
    eprintln!(
        "whole-file {name}: {:.2} M records/s wall{cpu_text}",
        n as f64 / wall / 1e6
    );
}

fn readers(c: &mut Criterion) {
    let Some(dir) = scenario() else {
        eprintln!("nav_input: gnss-ins-sim data not found; reader benchmarks skipped");
        return;
    };
    let sim = GnssInsSim::new(&dir);
    let imu_txt = dir.join("kf-gins/imu.txt");
    let n_sim = drain(sim.imu().expect("opens"));
    let n_kf = drain(KfGinsImuReader::open(&imu_txt).expect("opens"));
    for scenario in ["dev_city_outage", "dev_climb_turns"] {
        let d = dir.with_file_name(scenario);
        let s = GnssInsSim::new(&d);
        whole_file(&format!("{scenario} gnss-ins-sim IMU"), || {
            drain(s.imu().expect("opens"))
        });
        let s3 = s.clone().without_magnetometer();
        whole_file(&format!("{scenario} gnss-ins-sim IMU without mag"), || {
            drain(s3.imu().expect("opens"))
        });
        whole_file(&format!("{scenario} gnss-ins-sim truth"), || {
            drain(s.truth().expect("opens"))
        });
        let txt = d.join("kf-gins/imu.txt");
        whole_file(&format!("{scenario} KF-GINS imu.txt"), || {
            drain(KfGinsImuReader::open(&txt).expect("opens"))
        });
    }
    let mut group = c.benchmark_group("nav_input_imu_records");
    group.sample_size(20);
    group.throughput(Throughput::Elements(n_sim));
    group.bench_function("gnss_ins_sim_time_gyro_accel_mag", |b| {
        b.iter(|| drain(sim.imu().expect("opens")))
    });
    group.throughput(Throughput::Elements(n_kf));
    group.bench_function("kf_gins_imu_txt", |b| {
        b.iter(|| drain(KfGinsImuReader::open(&imu_txt).expect("opens")))
    });
    // The walk's IMU in the sensor CSV schema (g and deg/s), through `sensor_csv`.
    let walk = &Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/real/rtklibexplorer-walk_0827/sextant-csv/imu.csv");
    if walk.is_file() {
        let n = drain(ImuCsvReader::open(walk).expect("opens"));
        group.throughput(Throughput::Elements(n));
        group.bench_function("sensor_csv_walk_imu", |b| {
            b.iter(|| drain(ImuCsvReader::open(walk).expect("opens")))
        });
    }
    group.finish();
}

/// Nav-output-like rows: 19 columns (time, position, velocity, attitude, σ and flags).
fn nav_rows(n: usize) -> Vec<[f64; 19]> {
    (0..n)
        .map(|i| {
            let t = i as f64 * 0.01;
            let mut row = [0.0; 19];
            row[0] = 100_000.0 + t;
            row[1] = 47.3769 + 1e-6 * t.sin();
            row[2] = 8.5417 + 1e-6 * t.cos();
            row[3] = 410.0 + 0.3 * t.sin();
            for (k, v) in row[4..16].iter_mut().enumerate() {
                *v = (t * (k + 1) as f64).sin() * 10f64.powi(k as i32 % 3);
            }
            row[16] = (i % 2) as f64;
            row[17] = 0.0;
            row[18] = 1.0;
            row
        })
        .collect()
}

fn writer(c: &mut Criterion) {
    let rows = nav_rows(10_000);
    let names: Vec<String> = (0..19).map(|i| format!("c{i}")).collect();
    let decimals = [3, 9, 9, 3, 3, 3, 3, 4, 4, 4, 3, 3, 3, 3, 3, 3, 0, 0, 0];
    for fixed in [false, true] {
        let label = if fixed { "fixed decimals" } else { "shortest" };
        whole_file(&format!("writer {label} (M fields)"), || {
            let mut w = NumericCsvWriter::new(std::io::sink(), "sink", &names).expect("header");
            if fixed {
                w = w.with_decimals(&decimals).expect("one per column");
            }
            for r in &rows {
                w.write_row(r).expect("row");
            }
            (rows.len() * 19) as u64
        });
    }
    let mut group = c.benchmark_group("nav_output_fields");
    group.sample_size(20);
    group.throughput(Throughput::Elements((rows.len() * 19) as u64));
    group.bench_function("shortest_round_trip", |b| {
        b.iter(|| {
            let mut w = NumericCsvWriter::new(std::io::sink(), "sink", &names).expect("header");
            for r in &rows {
                w.write_row(r).expect("row");
            }
        })
    });
    group.bench_function("fixed_decimals", |b| {
        b.iter(|| {
            let mut w = NumericCsvWriter::new(std::io::sink(), "sink", &names)
                .expect("header")
                .with_decimals(&decimals)
                .expect("one per column");
            for r in &rows {
                w.write_row(r).expect("row");
            }
        })
    });
    group.finish();
}

criterion_group!(benches, readers, writer);
criterion_main!(benches);
