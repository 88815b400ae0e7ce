//! The compiled right-hand side against the hand-written one on the same
//! integrator, measured interleaved: on a shared machine whose speed drifts
//! between (and within) benchmark runs, a ratio of two criterion medians taken
//! minutes apart says little. Here each round times the hand-written and the
//! compiled system back to back, fifteen rounds per case, and the ratio of the
//! medians is printed.
//!
//! Cases as in `benches/sim.rs`: the unicycle 100 s and the 2-link arm 10 s from
//! the SciPy peer's start (q1 = 3π/4 from the vertical), DOPRI5 and DOP853 at
//! rtol = atol = 1e-9, and RK4 at dt = 1e-4 with every step recorded. Run with
//! `cargo bench -p kinodyn --bench sim_ratio`.

#![allow(missing_docs)]

#[path = "common/sim_systems.rs"]
mod sim_systems;

use kinodyn::compiled::{DynamicSystem, KinematicSystem};
use kinodyn::model::Model;
use kinodyn::sim::{Dop853Options, Dopri5Options, Method, System};
use sim_systems::{arm, mean_run_time, median, unicycle};
use std::f64::consts::FRAC_PI_4;

/// Median times of `hand` and `compiled` over `rounds` interleaved rounds.
fn interleaved<H: System, C: System>(
    (hand, compiled): (&H, &C),
    method: Method,
    (tf, x0, u): (f64, &[f64], &[f64]),
    rounds: usize,
    reps: usize,
) -> (f64, f64) {
    let (mut h, mut c) = (Vec::new(), Vec::new());
    for _ in 0..rounds {
        // µs per run
        h.push(mean_run_time(hand, method, (tf, x0, u), reps) * 1e6);
        c.push(mean_run_time(compiled, method, (tf, x0, u), reps) * 1e6);
    }
    (median(h), median(c))
}

fn main() {
    let (uni, arm) = (unicycle(), arm());
    let compiled_uni = KinematicSystem::from_model(&Model::load("unicycle").unwrap()).unwrap();
    let compiled_arm = DynamicSystem::from_model(&Model::load("planar_2link").unwrap()).unwrap();
    let tol = 1e-9;
    let methods = [
        (
            "DOPRI5 1e-9",
            Method::Dopri5(Dopri5Options {
                rtol: tol,
                atol: tol,
                ..Default::default()
            }),
        ),
        (
            "DOP853 1e-9",
            Method::Dop853(Dop853Options {
                rtol: tol,
                atol: tol,
                ..Default::default()
            }),
        ),
    ];
    let arm_start = [3.0 * FRAC_PI_4, 0.0, 0.0, 0.0];
    println!("case: hand-written, compiled (medians of 15 interleaved rounds), compiled / hand");
    for (name, method) in methods {
        let (h, c) = interleaved(
            (&uni, &compiled_uni),
            method,
            (100.0, &[0.0; 3], &[1.0, 0.5]),
            15,
            200,
        );
        println!("unicycle 100 s, {name}: {h:.1} µs, {c:.1} µs, {:.2}", c / h);
        let (h, c) = interleaved(
            (&arm, &compiled_arm),
            method,
            (10.0, &arm_start, &[0.0, 0.0]),
            15,
            30,
        );
        println!("2-link 10 s, {name}: {h:.0} µs, {c:.0} µs, {:.2}", c / h);
    }
    let (h, c) = interleaved(
        (&arm, &compiled_arm),
        Method::Rk4 { dt: 1e-4 },
        (10.0, &arm_start, &[0.0, 0.0]),
        7,
        1,
    );
    println!(
        "2-link 10 s, RK4 dt = 1e-4, every step recorded: {:.1} ms, {:.1} ms, {:.2}",
        h / 1e3,
        c / 1e3,
        c / h
    );
}
