//! Simulation benchmarks beside the peers' figures (`reference/peers.md`):
//!
//! - the kinematic unicycle, v = 1, ω = 0.5, 100 s, DOPRI5 at rtol = atol = 1e-9
//!   (SciPy RK45: 28.6 ms, 1892 RHS evaluations, final error 1.5e-9);
//! - the 2-link arm of uniform rods, q0 = (π/4, 0), q̇0 = 0, u = 0, 10 s, DOPRI5 at
//!   rtol = atol = 1e-9 (SciPy RK45: 184 ms, 9014 evaluations, energy drift 1.8e-7 J);
//! - the same arm with RK4 at dt = 1e-4 over 10 s (hand-written C: 20–23 ms).
//!
//! Right-hand sides are hand-written Rust (`common/two_link.rs`). Before timing,
//! each case prints its RHS evaluations and its error or energy drift. Run with
//! `cargo bench -p kinodyn --bench sim`.

// `criterion_group!` defines an undocumented public function.
#![allow(missing_docs)]

#[path = "common/two_link.rs"]
mod two_link;

use criterion::{Criterion, black_box, criterion_group, criterion_main};
use kinodyn::sim::{Dopri5Options, FnSystem, Input, Method, Options, System, Trajectory, simulate};
use std::f64::consts::FRAC_PI_4;
use std::time::Duration;
use two_link::RODS;

fn unicycle() -> impl System {
    FnSystem::new(3, 2, |_t, x: &[f64], u: &[f64], dx: &mut [f64]| {
        let (s, c) = x[2].sin_cos();
        dx[0] = u[0] * c;
        dx[1] = u[0] * s;
        dx[2] = u[1];
    })
}

fn arm() -> impl System {
    FnSystem::new(4, 2, |_t, x: &[f64], u: &[f64], dx: &mut [f64]| {
        RODS.rhs(x, u, dx)
    })
    .with_energy(|x| RODS.energy(x))
}

fn dopri5_1e9() -> Method {
    Method::Dopri5(Dopri5Options {
        rtol: 1e-9,
        atol: 1e-9,
        ..Default::default()
    })
}

fn run_unicycle() -> Trajectory {
    let opts = Options::new(0.0, 100.0, dopri5_1e9());
    simulate(
        &unicycle(),
        &mut Input::constant(&[1.0, 0.5]),
        &[0.0; 3],
        &opts,
    )
    .unwrap()
}

fn run_arm(method: Method) -> Trajectory {
    let opts = Options::new(0.0, 10.0, method);
    let x0 = [FRAC_PI_4, 0.0, 0.0, 0.0];
    simulate(&arm(), &mut Input::constant(&[0.0, 0.0]), &x0, &opts).unwrap()
}

fn report() {
    let tr = run_unicycle();
    let (t, x) = tr.last().unwrap();
    let exact = [
        2.0 * (0.5 * t).sin(),
        2.0 * (1.0 - (0.5 * t).cos()),
        0.5 * t,
    ];
    let err = (0..3).map(|i| (x[i] - exact[i]).abs()).fold(0.0, f64::max);
    println!(
        "unicycle 100 s, DOPRI5 1e-9: {} RHS evaluations ({} accepted, {} rejected), final error {err:.2e} (SciPy: 1892, 1.5e-9)",
        tr.stats.rhs_evaluations, tr.stats.accepted_steps, tr.stats.rejected_steps
    );
    for (name, method) in [
        ("DOPRI5 1e-9", dopri5_1e9()),
        ("RK4 dt=1e-4", Method::Rk4 { dt: 1e-4 }),
    ] {
        let tr = run_arm(method);
        let e = tr.energy.as_ref().unwrap();
        let drift = e.iter().map(|v| (v - e[0]).abs()).fold(0.0, f64::max);
        println!(
            "2-link 10 s, {name}: {} RHS evaluations ({} accepted, {} rejected), energy drift {drift:.2e} J ({:.2e} relative) (SciPy RK45 1e-9: 9014, 1.8e-7 J)",
            tr.stats.rhs_evaluations,
            tr.stats.accepted_steps,
            tr.stats.rejected_steps,
            drift / e[0].abs()
        );
    }
}

fn bench(c: &mut Criterion) {
    report();
    let mut g = c.benchmark_group("simulate");
    g.sample_size(20).measurement_time(Duration::from_secs(5));
    g.bench_function("unicycle_100s_dopri5_1e-9", |b| {
        b.iter(|| black_box(run_unicycle()))
    });
    g.bench_function("two_link_10s_dopri5_1e-9", |b| {
        b.iter(|| black_box(run_arm(dopri5_1e9())))
    });
    g.bench_function("two_link_10s_rk4_dt1e-4", |b| {
        b.iter(|| black_box(run_arm(Method::Rk4 { dt: 1e-4 })))
    });
    // the bare RK4 step loop without recording, for the cost of the recorder
    g.bench_function("two_link_10s_rk4_dt1e-4_no_output", |b| {
        b.iter(|| {
            let mut rk = kinodyn::sim::Rk4::new(4);
            let mut x = [FRAC_PI_4, 0.0, 0.0, 0.0];
            let mut y = [0.0; 4];
            let u = [0.0, 0.0];
            for k in 0..100_000 {
                rk.step(
                    |_t, x: &[f64], dx: &mut [f64]| {
                        RODS.rhs(x, &u, dx);
                        Ok::<(), ()>(())
                    },
                    k as f64 * 1e-4,
                    &x,
                    1e-4,
                    &mut y,
                )
                .unwrap();
                x = y;
            }
            black_box(x)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
