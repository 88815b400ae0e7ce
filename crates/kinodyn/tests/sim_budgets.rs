//! Bounded runs: the step and sample budgets end every method's run with a
//! status (adaptive ones included), a value that overflows ends it with
//! `non_finite` at the last finite sample, and a streamed batch keeps a bounded
//! number of runs alive in run order.

use kinodyn::sim::batch::{self, BatchSpec, Nominal};
use kinodyn::sim::{
    Budget, Dop853Options, Dopri5Options, FnSystem, Input, Method, Options, Output, Status, System,
    Trajectory, simulate,
};
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicUsize, Ordering};

fn dopri5() -> Method {
    Method::Dopri5(Dopri5Options {
        rtol: 1e-10,
        atol: 1e-10,
        ..Default::default()
    })
}

fn dop853() -> Method {
    Method::Dop853(Dop853Options {
        rtol: 1e-10,
        atol: 1e-10,
        ..Default::default()
    })
}

/// ẋ = −k (x − cos t): stiff for large k, its solution within O(1/k) of cos t
/// once the initial layer has decayed.
fn stiff(k: f64) -> impl System {
    FnSystem::new(1, 0, move |t, x: &[f64], _u: &[f64], dx: &mut [f64]| {
        dx[0] = -k * (x[0] - t.cos());
    })
}

fn budget(max_steps: u64, max_samples: usize) -> Budget {
    Budget {
        max_steps,
        max_samples,
    }
}

#[test]
fn adaptive_runs_on_a_stiff_system_end_at_the_step_budget() {
    // k = 10⁶ needs about 10⁶ explicit steps per unit of time; 300 end it early
    for method in [dopri5(), dop853()] {
        let opts = Options::new(0.0, 10.0, method).with_budget(budget(300, 1_000_000));
        let traj = simulate(&stiff(1e6), &mut Input::constant(&[]), &[1.0], &opts).unwrap();
        assert_eq!(traj.status, Status::StepBudget, "{method:?}");
        assert!(!traj.status.is_success());
        let st = traj.stats;
        assert_eq!(st.accepted_steps + st.rejected_steps, 300, "{st:?}");
        // the trajectory so far is the solution: x within 10⁻⁵ of cos t
        let (t, x) = traj.last().unwrap();
        assert!(t > 0.0 && t < 1e-2, "{t}");
        for (s, y) in traj.t.iter().zip(&traj.x) {
            assert!((y[0] - s.cos()).abs() < 1e-5, "x({s}) = {}", y[0]);
        }
        assert!((x[0] - t.cos()).abs() < 1e-5);
        assert_eq!(
            serde_json::from_str::<serde_json::Value>(&traj.to_json()).unwrap()["status"],
            "step_budget"
        );
    }
}

#[test]
fn rk4_ends_at_the_step_budget_on_its_grid() {
    let sys = FnSystem::new(1, 0, |_t, _x: &[f64], _u: &[f64], dx: &mut [f64]| {
        dx[0] = 2.0
    });
    let opts = Options::new(0.0, 1.0, Method::Rk4 { dt: 0.01 }).with_budget(budget(25, 1000));
    let traj = simulate(&sys, &mut Input::constant(&[]), &[0.0], &opts).unwrap();
    assert_eq!(traj.status, Status::StepBudget);
    assert_eq!(traj.stats.accepted_steps, 25);
    assert_eq!(traj.len(), 26);
    let (t, x) = traj.last().unwrap();
    assert!(
        (t - 0.25).abs() < 1e-12 && (x[0] - 2.0 * t).abs() < 1e-12,
        "{t} {x:?}"
    );
}

#[test]
fn adaptive_runs_without_an_output_grid_end_at_the_sample_budget() {
    // the oscillator x = cos t from the accepted steps only: 40 samples at most
    let osc = FnSystem::new(2, 0, |_t, x: &[f64], _u: &[f64], dx: &mut [f64]| {
        dx[0] = x[1];
        dx[1] = -x[0];
    });
    for method in [dopri5(), dop853()] {
        let opts = Options::new(0.0, 1e4, method).with_budget(budget(1_000_000, 40));
        let traj = simulate(&osc, &mut Input::constant(&[]), &[1.0, 0.0], &opts).unwrap();
        assert_eq!(traj.status, Status::SampleBudget, "{method:?}");
        assert_eq!(traj.len(), 40);
        // one sample per accepted step after the initial one; the step that would
        // have made the 41st sample was taken but not recorded
        assert_eq!(traj.stats.accepted_steps, 40);
        for (s, y) in traj.t.iter().zip(&traj.x) {
            assert!((y[0] - s.cos()).abs() < 1e-7, "x({s})");
        }
    }
}

#[test]
fn an_output_grid_ends_at_the_sample_budget() {
    let sys = FnSystem::new(1, 0, |_t, _x: &[f64], _u: &[f64], dx: &mut [f64]| {
        dx[0] = 1.0
    });
    for method in [dopri5(), dop853(), Method::Rk4 { dt: 0.001 }] {
        let opts = Options::new(0.0, 1.0, method)
            .with_output(Output::Every(0.01))
            .with_budget(budget(1_000_000, 10));
        let traj = simulate(&sys, &mut Input::constant(&[]), &[0.0], &opts).unwrap();
        assert_eq!(traj.status, Status::SampleBudget, "{method:?}");
        assert_eq!(traj.len(), 10);
        let (t, x) = traj.last().unwrap();
        assert!((t - 0.09).abs() < 1e-12 && (x[0] - t).abs() < 1e-12, "{t}");
    }
}

#[test]
fn a_budget_of_zero_is_refused() {
    let sys = FnSystem::new(1, 0, |_t, _x: &[f64], _u: &[f64], dx: &mut [f64]| {
        dx[0] = 1.0
    });
    for b in [budget(0, 10), budget(10, 0)] {
        let opts = Options::new(0.0, 1.0, dopri5()).with_budget(b);
        assert!(simulate(&sys, &mut Input::constant(&[]), &[0.0], &opts).is_err());
    }
}

/// Every value of a trajectory's columns is finite.
fn all_finite(traj: &Trajectory) -> bool {
    let diagnostics = [&traj.energy, &traj.constraint_residual];
    traj.t.iter().all(|v| v.is_finite())
        && traj.x.as_flat().iter().all(|v| v.is_finite())
        && traj.u.as_flat().iter().all(|v| v.is_finite())
        && diagnostics
            .into_iter()
            .flatten()
            .all(|d| d.iter().all(|v| v.is_finite()))
}

#[test]
fn an_energy_that_overflows_ends_the_run_in_non_finite() {
    // ẋ = x from 10¹⁵⁰: x = 10¹⁵⁰ eᵗ stays finite, but E = x² overflows once
    // x > √(f64::MAX) ≈ 1.34·10¹⁵⁴, at t* = ln(√MAX / 10¹⁵⁰) ≈ 9.50
    let sys = FnSystem::new(1, 0, |_t, x: &[f64], _u: &[f64], dx: &mut [f64]| {
        dx[0] = x[0]
    })
    .with_energy(|x| x[0] * x[0]);
    let t_star = (f64::MAX.sqrt() / 1e150).ln();
    for method in [dopri5(), Method::Rk4 { dt: 0.01 }] {
        let opts = Options::new(0.0, 20.0, method);
        let traj = simulate(&sys, &mut Input::constant(&[]), &[1e150], &opts).unwrap();
        assert_eq!(traj.status, Status::NonFinite, "{method:?}");
        assert!(all_finite(&traj), "a non-finite value was recorded");
        let (t, x) = traj.last().unwrap();
        assert!(t < t_star && t > t_star - 0.5, "{t} vs {t_star}");
        assert!((x[0] / (1e150 * t.exp()) - 1.0).abs() < 1e-7);
    }
}

#[test]
fn an_input_that_overflows_ends_the_run_in_non_finite() {
    // u = 10³⁰⁰ eᵗ overflows past t* = ln(f64::MAX / 10³⁰⁰) ≈ 19.0; the system
    // ignores u (ẋ = 0), so only the recorded input tells
    let sys = FnSystem::new(1, 1, |_t, _x: &[f64], _u: &[f64], dx: &mut [f64]| {
        dx[0] = 0.0
    });
    let t_star = (f64::MAX / 1e300).ln();
    for method in [dopri5(), Method::Rk4 { dt: 0.1 }] {
        let mut input = Input::closure(1, |t, _x: &[f64], u: &mut [f64]| u[0] = 1e300 * t.exp());
        let opts = Options::new(0.0, 30.0, method).with_output(Output::Every(0.1));
        let traj = simulate(&sys, &mut input, &[0.0], &opts).unwrap();
        assert_eq!(traj.status, Status::NonFinite, "{method:?}");
        assert!(all_finite(&traj));
        let (t, _) = traj.last().unwrap();
        assert!(t < t_star && t > t_star - 0.1 - 1e-9, "{t} vs {t_star}");
    }
}

#[test]
fn a_streamed_batch_hands_runs_in_order_with_few_alive() {
    // the pendulum θ̈ = −(g/l) sin θ; run i is handed on after runs 0..i, and at
    // most two runs per thread exist between their start and their hand-off
    let made = AtomicUsize::new(0);
    let handed = AtomicUsize::new(0);
    let most_alive = AtomicUsize::new(0);
    let make = |p: &[(String, f64)]| {
        let alive = made.fetch_add(1, Ordering::SeqCst) + 1 - handed.load(Ordering::SeqCst);
        most_alive.fetch_max(alive, Ordering::SeqCst);
        let l = p[0].1;
        FnSystem::new(2, 0, move |_t, x: &[f64], _u: &[f64], dx: &mut [f64]| {
            dx[0] = x[1];
            dx[1] = -(9.81 / l) * x[0].sin();
        })
    };
    let spec = BatchSpec {
        runs: 64,
        seed: 7,
        vary: vec!["l=0.5..2".parse().unwrap(), "theta=-1..1".parse().unwrap()],
    };
    let nominal = Nominal {
        states: vec!["theta".into(), "theta_dot".into()],
        x0: vec![0.0, 0.0],
        params: vec!["l".into()],
    };
    let opts = Options::new(0.0, 1.0, dopri5());
    let input = Input::constant(&[]);
    let mut order = Vec::new();
    let mut lasts = Vec::new();
    let summary = batch::run_each(
        &spec,
        &nominal,
        &opts,
        &input,
        make,
        &|_, _| {},
        &mut |i, _draw, traj| {
            handed.fetch_add(1, Ordering::SeqCst);
            order.push(i);
            lasts.push(traj.last().unwrap().1.to_vec());
            ControlFlow::Continue(())
        },
    )
    .unwrap();
    assert_eq!(order, (0..64).collect::<Vec<_>>());
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    assert!(most_alive.load(Ordering::SeqCst) <= 2 * threads);
    // the same runs, one by one from the same draws
    let draws = batch::draws(&spec, &nominal).unwrap();
    for (d, last) in draws.iter().zip(&lasts) {
        let seq = simulate(&make(&d.params), &mut input.clone(), &d.x0, &opts).unwrap();
        assert_eq!(seq.last().unwrap().1, &last[..]);
    }
    assert_eq!(summary.runs, 64);
    assert_eq!(summary.status.get(&Status::Finished), Some(&64));
    // a consumer that stops ends the batch: the summary counts what it was given
    let mut given = 0;
    let summary = batch::run_each(
        &spec,
        &nominal,
        &opts,
        &input,
        make,
        &|_, _| {},
        &mut |i, _, _| {
            given += 1;
            if i == 4 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        },
    )
    .unwrap();
    assert_eq!((given, summary.runs), (5, 5));
}
