//! Generated (ahead-of-time) ẋ = f(x) + g(x)u beside the tape interpreter and the
//! hand-written right-hand side, in one sitting so that the ratios mean something:
//!
//! - per call, the 2-link arm and the 6-link chain, parameters folded in as
//!   constants and as inputs (targets: 2-link under 75 ns, 6-link under 1 µs);
//! - RK4 at dt = 1e-4 over 10 s (100,000 steps) of the 2-link arm from q0 = (π/4, 0)
//!   at rest, final state only (target: under 30 ms, within 1.5× of hand-written).
//!
//! The generated functions are committed in `benches/generated/` (kept fresh by
//! `cargo test -p kinodyn --test codegen_fresh`). Run with
//! `cargo bench -p kinodyn --bench codegen`.

// `criterion_group!` defines an undocumented public function.
#![allow(missing_docs)]

#[path = "../tests/mechanics_support/chain.rs"]
mod chain;
#[path = "generated/chain6.rs"]
mod chain6;
#[path = "generated/chain6_params.rs"]
mod chain6_params;
#[path = "generated/planar_2link.rs"]
mod planar_2link;
#[path = "generated/planar_2link_params.rs"]
mod planar_2link_params;
#[path = "common/two_link.rs"]
mod two_link;

use criterion::{Criterion, criterion_group, criterion_main};
use kinodyn::compiled::CompiledDynamics;
use kinodyn::model::Model;
use std::f64::consts::FRAC_PI_4;
use std::hint::black_box;
use std::time::Duration;
use two_link::RODS;

/// The state, input and parameter values of every per-call case.
fn point<const W: usize, const M: usize, const P: usize>(
    model: &Model,
) -> ([f64; W], [f64; M], [f64; P]) {
    (
        std::array::from_fn(|i| 0.3 + 0.17 * i as f64),
        std::array::from_fn(|i| 0.5 - 0.1 * i as f64),
        std::array::from_fn(|i| model.parameters()[i].value),
    )
}

fn per_call(c: &mut Criterion) {
    let two = Model::load("planar_2link").unwrap();
    let six = Model::from_str(&chain::chain_toml(6), "chain6.toml").unwrap();
    let mut g = c.benchmark_group("xdot");
    let (x, u, p) = point::<4, 2, 9>(&two);
    let tape = CompiledDynamics::from_model(&two).unwrap();
    let mut out = [0.0; 4];
    g.bench_function("2link/generated_folded", |b| {
        b.iter(|| planar_2link::xdot(black_box(&x), black_box(&u), &mut out).unwrap())
    });
    g.bench_function("2link/generated_parameter_inputs", |b| {
        b.iter(|| {
            planar_2link_params::xdot(black_box(&x), black_box(&u), black_box(&p), &mut out)
                .unwrap()
        })
    });
    g.bench_function("2link/hand_written", |b| {
        b.iter(|| RODS.rhs(black_box(&x), black_box(&u), &mut out))
    });
    g.bench_function("2link/tape_folded", |b| {
        b.iter(|| tape.xdot(black_box(&x), black_box(&u), &mut out).unwrap())
    });
    let (x, u, p) = point::<12, 6, 25>(&six);
    let tape = CompiledDynamics::from_model(&six).unwrap();
    let mut out = [0.0; 12];
    g.bench_function("6link/generated_folded", |b| {
        b.iter(|| chain6::xdot(black_box(&x), black_box(&u), &mut out).unwrap())
    });
    g.bench_function("6link/generated_parameter_inputs", |b| {
        b.iter(|| {
            chain6_params::xdot(black_box(&x), black_box(&u), black_box(&p), &mut out).unwrap()
        })
    });
    g.bench_function("6link/tape_folded", |b| {
        b.iter(|| tape.xdot(black_box(&x), black_box(&u), &mut out).unwrap())
    });
    g.finish();
}

/// 100,000 classical RK4 steps of 1e-4 s from q0 = (π/4, 0) at rest, u = 0; the
/// final state. The stages are written out, as a hand-written C loop would be.
fn rk4_final_state(rhs: impl Fn(&[f64; 4], &mut [f64; 4])) -> [f64; 4] {
    let h = 1e-4;
    let mut x = [FRAC_PI_4, 0.0, 0.0, 0.0];
    let (mut k1, mut k2, mut k3, mut k4) = ([0.0; 4], [0.0; 4], [0.0; 4], [0.0; 4]);
    let stage = |x: &[f64; 4], k: &[f64; 4], a: f64| std::array::from_fn(|i| x[i] + a * k[i]);
    for _ in 0..100_000 {
        rhs(&x, &mut k1);
        rhs(&stage(&x, &k1, 0.5 * h), &mut k2);
        rhs(&stage(&x, &k2, 0.5 * h), &mut k3);
        rhs(&stage(&x, &k3, h), &mut k4);
        for i in 0..4 {
            x[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
    }
    x
}

fn rk4(c: &mut Criterion) {
    let two = Model::load("planar_2link").unwrap();
    let tape = CompiledDynamics::from_model(&two).unwrap();
    let p: [f64; 9] = std::array::from_fn(|i| two.parameters()[i].value);
    let zero = [0.0; 2];
    let runs = [
        rk4_final_state(|x, dx| RODS.rhs(x, &zero, dx)),
        rk4_final_state(|x, dx| planar_2link::xdot(x, &zero, dx).unwrap()),
        rk4_final_state(|x, dx| planar_2link_params::xdot(x, &zero, &p, dx).unwrap()),
        rk4_final_state(|x, dx| tape.xdot(x, &zero, dx).unwrap()),
    ];
    let diff = runs[1..]
        .iter()
        .flat_map(|r| (0..4).map(|i| (r[i] - runs[0][i]).abs()))
        .fold(0.0, f64::max);
    println!(
        "RK4 final state (hand-written): {:?}; generated and tape differ by at most {diff:.2e}",
        runs[0]
    );
    let mut g = c.benchmark_group("rk4_2link_10s_dt1e-4_final_state");
    g.sample_size(20).measurement_time(Duration::from_secs(5));
    g.bench_function("hand_written", |b| {
        b.iter(|| black_box(rk4_final_state(|x, dx| RODS.rhs(x, &zero, dx))))
    });
    g.bench_function("generated_folded", |b| {
        b.iter(|| {
            black_box(rk4_final_state(|x, dx| {
                planar_2link::xdot(x, &zero, dx).unwrap()
            }))
        })
    });
    g.bench_function("generated_parameter_inputs", |b| {
        b.iter(|| {
            black_box(rk4_final_state(|x, dx| {
                planar_2link_params::xdot(x, &zero, black_box(&p), dx).unwrap()
            }))
        })
    });
    g.bench_function("tape_folded", |b| {
        b.iter(|| black_box(rk4_final_state(|x, dx| tape.xdot(x, &zero, dx).unwrap())))
    });
    g.finish();
}

criterion_group!(benches, per_call, rk4);
criterion_main!(benches);
