//! The unrolled recursive algorithms per call: the generated Rust of the UR5 and
//! the Panda arm (fingers locked), ABA (q̈), RNEA (τ) and CRBA (M, both triangles),
//! beside their tapes and the numeric spatial algorithms, in one sitting.
//!
//! Targets against Pinocchio 4.1 in C++ (-O3 -march=native) on this machine:
//! UR5 aba < 1.1 µs, rnea < 0.98 µs, crba < 0.46 µs; Panda aba < 1.3 µs,
//! rnea < 1.10 µs, crba < 0.55 µs. Pinocchio itself, and the generated C, are
//! measured by `benches/pinocchio/run.sh` (which also runs this bench).
//!
//! The generated functions are committed in `benches/generated/` (kept fresh by
//! `cargo test -p kinodyn --test unrolled_fresh`). Run with
//! `cargo bench -p kinodyn --bench unrolled`.

// `criterion_group!` defines an undocumented public function.
#![allow(missing_docs)]

#[path = "generated/panda_dynamics.rs"]
mod panda;
#[path = "../tests/unrolled_support/robots.rs"]
mod robots;
#[path = "generated/ur5_dynamics.rs"]
mod ur5;

use criterion::{Criterion, criterion_group, criterion_main};
use kinodyn::spatial::{forward_dynamics, inverse_dynamics, mass_matrix};
use kinodyn::unrolled::{Algorithm, unroll};
use nalgebra::DVector;
use std::hint::black_box;
use std::time::Duration;

/// 64 states of `robot` from its reference file (q, v, τ; the reference's a as q̈).
fn states<const N: usize>(robot: &str) -> Vec<[[f64; N]; 4]> {
    let data = robots::load(robot);
    let s = data["states"].as_array().unwrap();
    let arr = |v: &serde_json::Value| -> [f64; N] {
        let x = robots::numbers(v);
        std::array::from_fn(|i| x[i])
    };
    (0..64)
        .map(|k| {
            let s = &s[k % s.len()];
            [arr(&s["q"]), arr(&s["v"]), arr(&s["tau"]), arr(&s["a"])]
        })
        .collect()
}

type Forward<const N: usize> = fn(&[f64; N], &[f64; N], &[f64; N], &mut [f64; N]);

fn robot<const N: usize, const NN: usize>(
    c: &mut Criterion,
    name: &str,
    aba: Forward<N>,
    rnea: Forward<N>,
    crba: fn(&[f64; N], &mut [f64; NN]),
) {
    let x = states::<N>(name);
    let tree = robots::tree(&robots::load(name));
    let mut g = c.benchmark_group(format!("unrolled/{name}"));
    let mut out = [0.0; N];
    let mut m = [0.0; NN];
    let mut k = 0usize;
    let mut next = || {
        k = (k + 1) & 63;
        &x[k]
    };
    g.bench_function("aba/generated", |b| {
        b.iter(|| {
            let s = next();
            aba(
                black_box(&s[0]),
                black_box(&s[1]),
                black_box(&s[2]),
                &mut out,
            );
            black_box(out[0])
        })
    });
    g.bench_function("rnea/generated", |b| {
        b.iter(|| {
            let s = next();
            rnea(
                black_box(&s[0]),
                black_box(&s[1]),
                black_box(&s[3]),
                &mut out,
            );
            black_box(out[0])
        })
    });
    g.bench_function("crba/generated", |b| {
        b.iter(|| {
            let s = next();
            crba(black_box(&s[0]), &mut m);
            black_box(m[0])
        })
    });
    for (alg, parts) in [
        (Algorithm::ForwardDynamics, [0usize, 1, 2]),
        (Algorithm::InverseDynamics, [0, 1, 3]),
    ] {
        let tape = unroll(&tree, alg).tape();
        let mut ws = tape.workspace();
        let inputs: Vec<Vec<f64>> = x
            .iter()
            .map(|s| parts.iter().flat_map(|&p| s[p]).collect())
            .collect();
        let mut i = 0usize;
        g.bench_function(format!("{}/tape", alg.short_name()), |b| {
            b.iter(|| {
                i = (i + 1) & 63;
                tape.eval(black_box(&inputs[i]), &mut out, &mut ws);
                black_box(out[0])
            })
        });
    }
    let dv: Vec<[DVector<f64>; 4]> = x
        .iter()
        .map(|s| s.map(|p| DVector::from_column_slice(&p)))
        .collect();
    let mut i = 0usize;
    g.bench_function("aba/numeric", |b| {
        b.iter(|| {
            i = (i + 1) & 63;
            let s = &dv[i];
            black_box(forward_dynamics(&tree, &s[0], &s[1], &s[2]))
        })
    });
    g.bench_function("rnea/numeric", |b| {
        b.iter(|| {
            i = (i + 1) & 63;
            let s = &dv[i];
            black_box(inverse_dynamics(&tree, &s[0], &s[1], &s[3]))
        })
    });
    g.bench_function("crba/numeric", |b| {
        b.iter(|| {
            i = (i + 1) & 63;
            black_box(mass_matrix(&tree, &dv[i][0]))
        })
    });
    g.finish();
}

fn per_call(c: &mut Criterion) {
    robot::<6, 36>(c, "ur5", ur5::ur5_aba, ur5::ur5_rnea, ur5::ur5_crba);
    robot::<7, 49>(
        c,
        "panda",
        panda::panda_aba,
        panda::panda_rnea,
        panda::panda_crba,
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(30)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = per_call
}
criterion_main!(benches);
