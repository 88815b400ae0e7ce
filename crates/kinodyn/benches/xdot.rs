//! Per-call cost of the compiled ẋ = f(x) + g(x)u (tape evaluation of M, b, B and a
//! Cholesky solve) for the 2-link arm and the 6-link chain, with the parameters
//! folded in as constants and with the parameters as tape inputs.
//! Targets: 2-link under 75 ns, 6-link under 1 µs.

// `criterion_group!` defines an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use kinodyn::compiled::CompiledDynamics;
use kinodyn::mechanics::equations_of_motion;
use kinodyn::model::Model;
use std::hint::black_box;

#[path = "../tests/mechanics_support/chain.rs"]
mod chain;

fn bench_model(c: &mut Criterion, label: &str, model: &Model) {
    let eom = equations_of_motion(model).unwrap();
    let n = eom.q.len();
    let folded = CompiledDynamics::from_model(model).unwrap();
    let params: Vec<_> = model.parameters().iter().map(|p| p.symbol).collect();
    let values: Vec<f64> = model.parameters().iter().map(|p| p.value).collect();
    let inputs = CompiledDynamics::with_parameter_inputs(&eom, &params, &values).unwrap();
    let x: Vec<f64> = (0..2 * n).map(|i| 0.3 + 0.17 * i as f64).collect();
    let u: Vec<f64> = (0..eom.inputs.len())
        .map(|i| 0.5 - 0.1 * i as f64)
        .collect();
    let mut out = vec![0.0; 2 * n];
    c.bench_function(&format!("xdot/{label}/folded"), |b| {
        b.iter(|| folded.xdot(black_box(&x), black_box(&u), &mut out).unwrap())
    });
    c.bench_function(&format!("xdot/{label}/parameter_inputs"), |b| {
        b.iter(|| inputs.xdot(black_box(&x), black_box(&u), &mut out).unwrap())
    });
    let (mut a, mut bu) = (vec![0.0; 4 * n * n], vec![0.0; 2 * n * eom.inputs.len()]);
    c.bench_function(&format!("jacobians/{label}/folded"), |b| {
        b.iter(|| {
            folded
                .jacobians(black_box(&x), black_box(&u), &mut a, &mut bu)
                .unwrap()
        })
    });
}

fn xdot(c: &mut Criterion) {
    bench_model(c, "2link", &Model::load("planar_2link").unwrap());
    bench_model(
        c,
        "6link",
        &Model::from_str(&chain::chain_toml(6), "chain6.toml").unwrap(),
    );
}

criterion_group!(benches, xdot);
criterion_main!(benches);
