//! Criterion benchmarks for the RTS smoother's backward pass: the cost per node for the
//! 15-state and 27-state GNSS/INS error states, alone ([`RtsBackward::step`]) and over a store
//! in memory or in a temporary file (reported per node through the element throughput).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use nalgebra::{SMatrix, SVector};
use sextant::estimate::rts::{smooth, MemoryStore, RtsBackward, TempFileStore};
use sextant::estimate::{RtsNode, RtsStore};

const NODES: usize = 200;

/// Node k of a synthetic run: a dense Φ near identity, P⁻ = ΦP⁺Φᵀ + Q and an injected
/// correction, the same at every node except the time.
fn node<const N: usize>(k: usize) -> RtsNode<N> {
    let a = SMatrix::<f64, N, N>::from_fn(|i, j| ((i * 7 + j * 3) % 11) as f64 * 0.01);
    let p_post = a * a.transpose() + SMatrix::identity() * 0.5;
    let phi =
        SMatrix::<f64, N, N>::identity() + SMatrix::from_fn(|i, j| ((i + 2 * j) % 5) as f64 * 1e-3);
    let q = SMatrix::<f64, N, N>::identity() * 1e-3;
    let p_prior = phi * p_post * phi.transpose() + q;
    RtsNode {
        t_s: 0.1 * k as f64,
        phi_from_prev: phi,
        p_prior: (p_prior + p_prior.transpose()) * 0.5,
        dx_injected: SVector::from_fn(|i, _| (i as f64 - 3.0) * 1e-2),
        p_post,
    }
}

fn bench_n<const N: usize>(c: &mut Criterion) {
    let nodes: Vec<RtsNode<N>> = (0..NODES).map(node).collect();

    let mut group = c.benchmark_group("rts_step");
    group.throughput(Throughput::Elements(1));
    let mut primed = RtsBackward::new();
    primed.step(NODES - 1, &nodes[NODES - 1]).unwrap();
    group.bench_function(BenchmarkId::from_parameter(N), |b| {
        b.iter(|| {
            let mut pass = primed;
            black_box(pass.step(NODES - 2, black_box(&nodes[NODES - 2])).unwrap())
        })
    });
    group.finish();

    let mut group = c.benchmark_group("rts_smooth_memory");
    group.throughput(Throughput::Elements(NODES as u64));
    let mut memory = MemoryStore::new();
    for n in &nodes {
        memory.push(n).unwrap();
    }
    group.bench_function(BenchmarkId::from_parameter(N), |b| {
        b.iter(|| {
            let mut sum = 0.0;
            smooth(&mut memory, |_, s| sum += s.dx_smoothed[0]).unwrap();
            black_box(sum)
        })
    });
    group.finish();

    let mut group = c.benchmark_group("rts_smooth_file");
    group.throughput(Throughput::Elements(NODES as u64));
    let mut file = TempFileStore::new().unwrap();
    for n in &nodes {
        file.push(n).unwrap();
    }
    group.bench_function(BenchmarkId::from_parameter(N), |b| {
        b.iter(|| {
            let mut sum = 0.0;
            smooth(&mut file, |_, s| sum += s.dx_smoothed[0]).unwrap();
            black_box(sum)
        })
    });
    group.finish();
}

fn benches(c: &mut Criterion) {
    bench_n::<15>(c);
    bench_n::<27>(c);
}

criterion_group!(rts, benches);
criterion_main!(rts);
