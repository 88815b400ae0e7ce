//! The pendulum θ̈ = −(g/l) sin θ (hand-written right-hand side): energy kept by
//! DOPRI5, the quarter period located as an event against the arithmetic-
//! geometric-mean formula, and a falling body hitting the ground at its
//! closed-form time.

use kinodyn::sim::{
    Direction, Dopri5Options, Event, FnSystem, Input, Method, Options, Status, System, simulate,
};
use std::f64::consts::PI;

const G: f64 = 9.81;
const L: f64 = 1.0;

/// x = (θ, θ̇); energy per unit mass E = ½ l² θ̇² − g l cos θ [J/kg].
fn pendulum() -> impl System {
    FnSystem::new(2, 0, |_t, x: &[f64], _u: &[f64], dx: &mut [f64]| {
        dx[0] = x[1];
        dx[1] = -(G / L) * x[0].sin();
    })
    .with_state_names(&["theta", "theta_dot"])
    .with_energy(|x| 0.5 * L * L * x[1] * x[1] - G * L * x[0].cos())
}

fn dopri5(tol: f64) -> Method {
    Method::Dopri5(Dopri5Options {
        rtol: tol,
        atol: tol,
        ..Default::default()
    })
}

#[test]
fn energy_drift_is_below_1e_8_relative() {
    let opts = Options::new(0.0, 10.0, dopri5(1e-10));
    let traj = simulate(
        &pendulum(),
        &mut Input::Constant(vec![]),
        &[1.0, 0.0],
        &opts,
    )
    .unwrap();
    assert_eq!(traj.status, Status::Finished);
    let e = traj.energy.as_ref().unwrap();
    assert_eq!(e.len(), traj.len());
    let e0 = -G * L * 1.0f64.cos();
    assert_eq!(e[0], e0);
    let drift = e.iter().map(|v| (v - e0).abs()).fold(0.0, f64::max) / e0.abs();
    assert!(drift < 1e-8, "relative drift {drift}");
    assert!(drift > 0.0);
    let json: serde_json::Value = serde_json::from_str(&traj.to_json()).unwrap();
    assert_eq!(json["energy"].as_array().unwrap().len(), traj.len());
}

/// The arithmetic-geometric mean of a and b (quadratic convergence: 10
/// iterations are far more than double precision needs).
fn agm(mut a: f64, mut b: f64) -> f64 {
    for _ in 0..10 {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    a
}

#[test]
fn quarter_period_from_the_event_matches_the_agm_formula() {
    // from rest at θ₀ the pendulum first passes θ = 0 at T/4 = (π/2)√(l/g) / AGM(1, cos(θ₀/2))
    let theta0: f64 = 1.0;
    let quarter = PI / 2.0 * (L / G).sqrt() / agm(1.0, (theta0 / 2.0).cos());
    let event = Event::new(|_t, x: &[f64]| x[0], Direction::Falling);
    let opts = Options::new(0.0, 10.0, dopri5(1e-12)).with_event(event.clone());
    let traj = simulate(
        &pendulum(),
        &mut Input::Constant(vec![]),
        &[theta0, 0.0],
        &opts,
    )
    .unwrap();
    assert_eq!(traj.status, Status::Event);
    let (te, xe) = traj.last().unwrap();
    assert!((te - quarter).abs() < 1e-9, "{te} vs {quarter}");
    assert!(xe[0].abs() < 1e-9);
    // at θ = 0 all the energy is kinetic: θ̇ = −√(2g(1 − cos θ₀)/l)
    let speed = (2.0 * G * (1.0 - theta0.cos()) / L).sqrt();
    assert!((xe[1] + speed).abs() < 1e-8, "{}", xe[1]);
    // RK4 with its Hermite interpolant finds the same time to its accuracy
    let opts = Options::new(0.0, 10.0, Method::Rk4 { dt: 1e-3 }).with_event(event);
    let traj = simulate(
        &pendulum(),
        &mut Input::Constant(vec![]),
        &[theta0, 0.0],
        &opts,
    )
    .unwrap();
    assert_eq!(traj.status, Status::Event);
    assert!((traj.last().unwrap().0 - quarter).abs() < 1e-9);
}

#[test]
fn rising_events_ignore_falling_crossings() {
    // θ first rises through 0 at 3T/4
    let theta0: f64 = 0.5;
    let period = 2.0 * PI * (L / G).sqrt() / agm(1.0, (theta0 / 2.0).cos());
    let event = Event::new(|_t, x: &[f64]| x[0], Direction::Rising);
    let opts = Options::new(0.0, 10.0, dopri5(1e-12)).with_event(event);
    let traj = simulate(
        &pendulum(),
        &mut Input::Constant(vec![]),
        &[theta0, 0.0],
        &opts,
    )
    .unwrap();
    assert_eq!(traj.status, Status::Event);
    assert!((traj.last().unwrap().0 - 0.75 * period).abs() < 1e-9);
}

#[test]
fn falling_body_hits_the_ground_at_the_closed_form_time() {
    // y = y0 + v0 t − g t²/2 = 0 at t* = (v0 + √(v0² + 2 g y0)) / g
    let (y0, v0) = (10.0, 2.0);
    let body = FnSystem::new(2, 0, |_t, x: &[f64], _u: &[f64], dx: &mut [f64]| {
        dx[0] = x[1];
        dx[1] = -G;
    });
    let t_star = (v0 + (v0 * v0 + 2.0 * G * y0).sqrt()) / G;
    let ground = Event::new(|_t, x: &[f64]| x[0], Direction::Falling);
    for method in [dopri5(1e-8), Method::Rk4 { dt: 0.01 }] {
        let opts = Options::new(0.0, 100.0, method).with_event(ground.clone());
        let traj = simulate(&body, &mut Input::Constant(vec![]), &[y0, v0], &opts).unwrap();
        assert_eq!(traj.status, Status::Event);
        let (te, xe) = traj.last().unwrap();
        assert!((te - t_star).abs() < 1e-9, "{method:?}: {te} vs {t_star}");
        assert!(xe[0].abs() < 1e-9);
        assert!((xe[1] - (v0 - G * t_star)).abs() < 1e-9);
        // samples are in time order and stop at the event
        assert!(traj.t.windows(2).all(|w| w[0] < w[1]));
    }
}
