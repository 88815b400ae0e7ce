//! Simulation benchmarks beside the peers' figures (`reference/peers.md`):
//!
//! - the kinematic unicycle, v = 1, ω = 0.5, 100 s, DOPRI5 at rtol = atol = 1e-9
//!   (SciPy RK45: 28.6 ms, 1892 RHS evaluations, final error 1.5e-9);
//! - the 2-link arm of uniform rods, q̇0 = 0, u = 0, 10 s, DOPRI5 at rtol = atol =
//!   1e-9 (SciPy RK45: 184 ms, 9014 evaluations, energy drift 1.8e-7 J), from the
//!   start of `peers/scipy_sim.py`: q0 = (π/4, 0) from the horizontal there, so
//!   q1 = 3π/4 from the downward vertical of `planar_2link`;
//! - the same arm with RK4 at dt = 1e-4 over 10 s (hand-written C: 20–23 ms);
//! - the unicycle and the arm with DOP853 at rtol = atol = 1e-9 (`…_dop853_1e-9`;
//!   SciPy's DOP853 is measured by `peers/scipy_sim.py` beside its RK45).
//!
//! Each case runs on the same integrator with a hand-written Rust right-hand side
//! (`common/two_link.rs`, `hand/…`), with the model derived and compiled by kinodyn
//! at run time (`compiled/…`: `KinematicSystem` of `unicycle`, `DynamicSystem` of
//! `planar_2link`, whose parameters are the same rods) and, for the arm, with the
//! Rust code kinodyn generates ahead of time (`generated/…`). Before timing, each case
//! prints its RHS evaluations and its error or energy drift. Run with
//! `cargo bench -p kinodyn --bench sim`.

// `criterion_group!` defines an undocumented public function.
#![allow(missing_docs)]

#[path = "common/sim_systems.rs"]
mod sim_systems;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, black_box, criterion_group, criterion_main};
use kinodyn::compiled::{DynamicSystem, KinematicSystem};
use kinodyn::model::Model;
use kinodyn::sim::{
    Dop853Options, Dopri5Options, Input, Method, Options, System, Trajectory, simulate,
};
use sim_systems::two_link::RODS;
use sim_systems::{
    arm, arm_states_only, generated_arm, generated_arm_states_only, planar_2link, unicycle,
};
use std::f64::consts::FRAC_PI_4;
use std::time::Duration;

fn dopri5_1e9() -> Method {
    Method::Dopri5(Dopri5Options {
        rtol: 1e-9,
        atol: 1e-9,
        ..Default::default()
    })
}

fn dop853_1e9() -> Method {
    Method::Dop853(Dop853Options {
        rtol: 1e-9,
        atol: 1e-9,
        ..Default::default()
    })
}

fn compiled_unicycle() -> KinematicSystem {
    KinematicSystem::from_model(&Model::load("unicycle").unwrap()).unwrap()
}

fn compiled_arm() -> DynamicSystem {
    DynamicSystem::from_model(&Model::load("planar_2link").unwrap()).unwrap()
}

fn run_unicycle<S: System + ?Sized>(sys: &S, method: Method) -> Trajectory {
    let opts = Options::new(0.0, 100.0, method);
    simulate(sys, &mut Input::constant(&[1.0, 0.5]), &[0.0; 3], &opts).unwrap()
}

/// q1 of the start of `peers/scipy_sim.py`: π/4 from the horizontal there is
/// 3π/4 from the downward vertical of `planar_2link`.
const SCIPY_Q1: f64 = 3.0 * FRAC_PI_4;

/// The arm at rest from q0 = (3π/4, 0) for 10 s.
fn run_arm<S: System + ?Sized>(sys: &S, method: Method) -> Trajectory {
    let opts = Options::new(0.0, 10.0, method);
    let x0 = [SCIPY_Q1, 0.0, 0.0, 0.0];
    simulate(sys, &mut Input::constant(&[0.0, 0.0]), &x0, &opts).unwrap()
}

/// The bare RK4 loop, 100,000 steps of 1e-4 s from q0 = (3π/4, 0) at rest, keeping
/// only the final state.
fn rk4_final_state(rhs: impl Fn(&[f64], &mut [f64])) -> [f64; 4] {
    let mut rk = kinodyn::sim::Rk4::new(4);
    let mut x = [SCIPY_Q1, 0.0, 0.0, 0.0];
    let mut y = [0.0; 4];
    for k in 0..100_000 {
        rk.step(
            |_t, x: &[f64], dx: &mut [f64]| {
                rhs(x, dx);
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
    x
}

fn report() {
    for (label, sys) in [
        ("hand", &unicycle() as &dyn System),
        ("compiled", &compiled_unicycle()),
    ] {
        for (name, method, scipy) in [
            ("DOPRI5 1e-9", dopri5_1e9(), "SciPy RK45: 1892, 1.5e-9"),
            (
                "DOP853 1e-9",
                dop853_1e9(),
                "SciPy DOP853: peers/scipy_sim.py",
            ),
        ] {
            let tr = run_unicycle(sys, method);
            let (t, x) = tr.last().unwrap();
            let exact = [
                2.0 * (0.5 * t).sin(),
                2.0 * (1.0 - (0.5 * t).cos()),
                0.5 * t,
            ];
            let err = (0..3).map(|i| (x[i] - exact[i]).abs()).fold(0.0, f64::max);
            println!(
                "{label}: unicycle 100 s, {name}: {} RHS evaluations ({} accepted, {} rejected), final error {err:.2e} ({scipy})",
                tr.stats.rhs_evaluations, tr.stats.accepted_steps, tr.stats.rejected_steps
            );
        }
    }
    for (label, sys) in [
        ("hand", &arm() as &dyn System),
        ("compiled", &compiled_arm()),
        ("generated", &generated_arm()),
    ] {
        for (name, method) in [
            ("DOPRI5 1e-9", dopri5_1e9()),
            ("DOP853 1e-9", dop853_1e9()),
            ("RK4 dt=1e-4", Method::Rk4 { dt: 1e-4 }),
        ] {
            let tr = run_arm(sys, method);
            let e = tr.energy.as_ref().unwrap();
            let drift = e.iter().map(|v| (v - e[0]).abs()).fold(0.0, f64::max);
            println!(
                "{label}: 2-link 10 s, {name}: {} RHS evaluations ({} accepted, {} rejected), energy drift {drift:.2e} J ({:.2e} relative) (SciPy RK45 1e-9: 9014, 1.8e-7 J)",
                tr.stats.rhs_evaluations,
                tr.stats.accepted_steps,
                tr.stats.rejected_steps,
                drift / e[0].abs()
            );
        }
    }
    let arm = compiled_arm();
    let (hand, compiled) = (
        rk4_final_state(|x, dx| RODS.rhs(x, &[0.0, 0.0], dx)),
        rk4_final_state(|x, dx| arm.dynamics().xdot(x, &[0.0, 0.0], dx).unwrap()),
    );
    let diff = (0..4)
        .map(|i| (hand[i] - compiled[i]).abs())
        .fold(0.0, f64::max);
    println!("RK4 final states, hand-written vs compiled: max difference {diff:.2e}");
    let generated = rk4_final_state(generated_rhs);
    let diff = (0..4)
        .map(|i| (hand[i] - generated[i]).abs())
        .fold(0.0, f64::max);
    println!("RK4 final states, hand-written vs generated: max difference {diff:.2e}");
}

/// ẋ of the generated code at u = 0.
fn generated_rhs(x: &[f64], dx: &mut [f64]) {
    let mut out = [0.0; 4];
    let x: &[f64; 4] = x.try_into().expect("4 states");
    planar_2link::xdot(x, &[0.0, 0.0], &mut out).expect("M is positive definite");
    dx.copy_from_slice(&out);
}

/// The unicycle cases of one system, called as a Rust user would: through its own
/// type, so that the integrator is compiled for it.
fn bench_unicycle<S: System>(g: &mut BenchmarkGroup<'_, WallTime>, label: &str, u: &S) {
    g.bench_function(format!("{label}/unicycle_100s_dopri5_1e-9"), |b| {
        b.iter(|| black_box(run_unicycle(u, dopri5_1e9())))
    });
    g.bench_function(format!("{label}/unicycle_100s_dop853_1e-9"), |b| {
        b.iter(|| black_box(run_unicycle(u, dop853_1e9())))
    });
}

/// The arm's cases of one system (`suffix` names what is recorded).
fn bench_arm<S: System>(
    g: &mut BenchmarkGroup<'_, WallTime>,
    label: &str,
    suffix: &str,
    a: &S,
    rk4: bool,
) {
    g.bench_function(format!("{label}/two_link_10s_dopri5_1e-9{suffix}"), |b| {
        b.iter(|| black_box(run_arm(a, dopri5_1e9())))
    });
    g.bench_function(format!("{label}/two_link_10s_dop853_1e-9{suffix}"), |b| {
        b.iter(|| black_box(run_arm(a, dop853_1e9())))
    });
    if rk4 {
        g.bench_function(format!("{label}/two_link_10s_rk4_dt1e-4{suffix}"), |b| {
            b.iter(|| black_box(run_arm(a, Method::Rk4 { dt: 1e-4 })))
        });
    }
}

fn bench(c: &mut Criterion) {
    report();
    let mut g = c.benchmark_group("simulate");
    g.sample_size(20).measurement_time(Duration::from_secs(5));
    bench_unicycle(&mut g, "hand", &unicycle());
    bench_unicycle(&mut g, "compiled", &compiled_unicycle());
    // every step recorded with its energy, as `kinodyn simulate` records it
    let arm_compiled = compiled_arm();
    bench_arm(&mut g, "hand", "", &arm(), true);
    bench_arm(&mut g, "compiled", "", &arm_compiled, true);
    bench_arm(&mut g, "generated", "", &generated_arm(), true);
    // t, x and u at every step, as SciPy's solve_ivp records t and y
    bench_arm(&mut g, "hand", "_states", &arm_states_only(), false);
    bench_arm(
        &mut g,
        "generated",
        "_states",
        &generated_arm_states_only(),
        false,
    );
    // the bare RK4 step loop keeping only the final state
    g.bench_function("hand/two_link_10s_rk4_dt1e-4_final_state", |b| {
        b.iter(|| black_box(rk4_final_state(|x, dx| RODS.rhs(x, &[0.0, 0.0], dx))))
    });
    let dynamics = arm_compiled.dynamics();
    g.bench_function("compiled/two_link_10s_rk4_dt1e-4_final_state", |b| {
        b.iter(|| {
            black_box(rk4_final_state(|x, dx| {
                dynamics.xdot(x, &[0.0, 0.0], dx).unwrap()
            }))
        })
    });
    g.bench_function("generated/two_link_10s_rk4_dt1e-4_final_state", |b| {
        b.iter(|| black_box(rk4_final_state(generated_rhs)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
