//! Numeric CSV write throughput on rows shaped like `sextant ins` output: 38 columns (time,
//! position to 1e-8°, velocity, attitude, σ, biases, flags) with the decimals that command
//! uses, the σ and biases changing every tenth row (a filter update at 10 Hz with a 100 Hz
//! IMU), into `io::sink` so that only the formatting is measured. Reports rows/s.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use sextant_io::sensor_csv::NumericCsvWriter;

const ROWS: usize = 10_000;
const DECIMALS: [usize; 38] = [
    4, 8, 8, 3, 3, 3, 3, 4, 4, 4, 3, 3, 3, 3, 3, 3, 4, 4, 4, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 0,
    0, 0, 0, 0, 0, 0,
];

fn rows() -> Vec<[f64; 38]> {
    (0..ROWS)
        .map(|k| {
            let t = 1000.0 + k as f64 * 0.01;
            let slow = (k / 10) as f64;
            let mut r = [0.0; 38];
            r[0] = t;
            r[1] = 32.0 + 1e-6 * k as f64 + 1.234_567e-9;
            r[2] = 120.0 - 7e-7 * k as f64;
            r[3] = 25.0 + (t * 0.1).sin();
            for (i, v) in r.iter_mut().enumerate().take(10).skip(4) {
                *v = 10.0 * (t * 0.01 * i as f64).cos();
            }
            for (i, v) in r.iter_mut().enumerate().take(31).skip(10) {
                *v = 0.05 + 0.001 * i as f64 + 1e-5 * slow;
            }
            r[31] = 1.0;
            r[37] = f64::from(u8::from(k % 100 < 50));
            r
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let names: Vec<String> = (0..38).map(|i| format!("c{i}")).collect();
    let data = rows();
    let mut group = c.benchmark_group("csv_write");
    group.throughput(Throughput::Elements(ROWS as u64));
    group.bench_function("nav_rows_38_columns", |b| {
        b.iter(|| {
            let mut w = NumericCsvWriter::new(std::io::sink(), "sink", &names)
                .expect("valid columns")
                .with_decimals(&DECIMALS)
                .expect("valid decimals");
            for r in &data {
                w.write_row(black_box(r)).expect("sink accepts everything");
            }
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
