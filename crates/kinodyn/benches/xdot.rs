//! Per-call cost of the compiled ẋ = f(x) + g(x)u (tape evaluation of M, b, B and a
//! Cholesky solve) for the 2-link arm and the 6-link chain, with the parameters
//! folded in as constants and with the parameters as tape inputs, each with the
//! tapes run as machine code (`jit`, the default backend) and by the interpreter
//! (`interpreter`); and the time the JIT takes to compile the tapes of a system
//! (`jit_compile/…`), beside the derivation's (`derive/…`).
//! Targets: JIT'd 2-link within 1.3× of the generated Rust (`--bench codegen`),
//! JIT'd 6-link under 600 ns.

// `criterion_group!` defines an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use kinodyn::compiled::{Backend, CompiledDynamics, with_backend};
use kinodyn::mechanics::equations_of_motion;
use kinodyn::model::Model;
use kinodyn_sym::compile::compile_with_jacobian;
use std::hint::black_box;

#[path = "../tests/mechanics_support/chain.rs"]
mod chain;

fn bench_model(c: &mut Criterion, label: &str, model: &Model) {
    for backend in [Backend::Jit, Backend::Interpreter] {
        with_backend(backend, || {
            bench_backend(c, &format!("{label}/{backend}"), model)
        });
    }
    let eom = equations_of_motion(model).unwrap();
    c.bench_function(&format!("derive/{label}"), |b| {
        b.iter(|| equations_of_motion(black_box(model)).unwrap())
    });
    let folded = with_backend(Backend::Interpreter, || {
        CompiledDynamics::from_model(model).unwrap()
    });
    let tape = folded.values_tape().clone();
    c.bench_function(&format!("jit_compile/{label}/values_tape"), |b| {
        b.iter(|| kinodyn_jit::compile(black_box(&tape)).unwrap())
    });
    // The Jacobian tape of [M, b] with the parameters as inputs (what
    // `jacobians` compiles on its first call, to the parameters folded).
    let wrt: Vec<_> = eom.q.iter().chain(&eom.qdot).copied().collect();
    let mut exprs: Vec<_> = eom.mass_matrix.iter().flatten().cloned().collect();
    exprs.extend(eom.b.iter().cloned());
    let params: Vec<_> = model.parameters().iter().map(|p| p.symbol).collect();
    let inputs: Vec<_> = wrt.iter().chain(&params).copied().collect();
    let jac = compile_with_jacobian(&exprs, &inputs, &wrt).unwrap();
    c.bench_function(&format!("tape_compile/{label}/jacobian_tape"), |b| {
        b.iter(|| compile_with_jacobian(black_box(&exprs), &inputs, &wrt).unwrap())
    });
    c.bench_function(&format!("jit_compile/{label}/jacobian_tape"), |b| {
        b.iter(|| kinodyn_jit::compile(black_box(&jac)).unwrap())
    });
}

fn bench_backend(c: &mut Criterion, label: &str, model: &Model) {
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
