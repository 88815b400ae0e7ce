//! Benchmark: the Fourier normal form of the n-link planar chain's mass matrix M(q),
//! built from link positions, n = 2..12.
#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use kinodyn_sym::normal::convert;
use std::hint::black_box;
use std::time::Duration;

mod chain_common;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("normal_form_chain_M");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(300));
    for n in [2, 3, 4, 5, 6, 7, 8, 10, 12] {
        let m = chain_common::chain_mass_matrix(n);
        // The first pass meets new monomials and frequency vectors (cold product caches).
        let first = std::time::Instant::now();
        let terms: usize = m
            .iter()
            .map(|e| convert::from_expr(e).num.terms.len())
            .sum();
        let first = first.elapsed();
        eprintln!("n = {n}: {terms} terms in the upper triangle of M (first pass {first:.2?})");
        group.bench_with_input(BenchmarkId::from_parameter(n), &m, |b, m| {
            b.iter(|| {
                for e in m {
                    black_box(convert::from_expr(e));
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
