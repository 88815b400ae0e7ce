//! Derivation of M, b, f, g for the n-link planar chain given as bodies, with every
//! parameter symbolic (masses mk, inertias Ik, lengths lk, lck, gravity g).
//! Targets: n = 7 under 10 ms, n = 12 under 100 ms; n = 20 measured (its own group,
//! fewer samples). `derive_chain_with_coriolis` also builds C(q, q̇), which the
//! derivation leaves until it is asked for.

// `criterion_group!` defines an undocumented public function.
#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use kinodyn::mechanics::{control_form, equations_of_motion};
use kinodyn::model::Model;
use std::hint::black_box;
use std::time::Duration;

#[path = "../tests/mechanics_support/chain.rs"]
mod chain;

fn model(n: usize) -> Model {
    Model::from_str(&chain::chain_toml(n), "chain.toml").unwrap()
}

fn derive(c: &mut Criterion) {
    let mut group = c.benchmark_group("derive_chain");
    group.sample_size(10);
    group.warm_up_time(Duration::from_millis(500));
    group.measurement_time(Duration::from_secs(2));
    for n in 2..=12 {
        group.bench_with_input(BenchmarkId::from_parameter(n), &model(n), |b, model| {
            b.iter(|| {
                let eom = equations_of_motion(black_box(model)).unwrap();
                black_box(control_form(&eom))
            })
        });
    }
    group.finish();
}

fn derive_large(c: &mut Criterion) {
    let mut group = c.benchmark_group("derive_chain_large");
    group.sample_size(10);
    group.warm_up_time(Duration::from_millis(100));
    group.measurement_time(Duration::from_secs(10));
    group.bench_with_input(BenchmarkId::from_parameter(20), &model(20), |b, model| {
        b.iter(|| {
            let eom = equations_of_motion(black_box(model)).unwrap();
            black_box(control_form(&eom))
        })
    });
    group.finish();
}

fn derive_with_coriolis(c: &mut Criterion) {
    let mut group = c.benchmark_group("derive_chain_with_coriolis");
    group.sample_size(10);
    group.warm_up_time(Duration::from_millis(500));
    group.measurement_time(Duration::from_secs(2));
    for n in [7, 12] {
        group.bench_with_input(BenchmarkId::from_parameter(n), &model(n), |b, model| {
            b.iter(|| {
                let eom = equations_of_motion(black_box(model)).unwrap();
                black_box(eom.coriolis.matrix().len());
                black_box(control_form(&eom))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, derive, derive_large, derive_with_coriolis);
criterion_main!(benches);
