//! Runs that end early: a finite-time blow-up (step underflow), non-finite
//! values, a singular mass matrix, and setups that are refused.

use kinodyn::sim::{
    Dopri5Options, ExpressionInput, FnSystem, Input, Method, Options, Piecewise, Segment, SimError,
    Status, SystemError, simulate,
};

fn dopri5(tol: f64) -> Method {
    Method::Dopri5(Dopri5Options {
        rtol: tol,
        atol: tol,
        ..Default::default()
    })
}

#[test]
fn blow_up_ends_in_step_underflow_near_t_1() {
    // ẋ = x², x(0) = 1: x = 1/(1 − t), infinite at t = 1
    let sys = FnSystem::new(1, 0, |_t, x: &[f64], _u: &[f64], dx: &mut [f64]| {
        dx[0] = x[0] * x[0];
    });
    let opts = Options::new(0.0, 2.0, dopri5(1e-8));
    let traj = simulate(&sys, &mut Input::Constant(vec![]), &[1.0], &opts).unwrap();
    assert_eq!(traj.status, Status::StepUnderflow);
    assert!(!traj.status.is_success());
    // the pole of the numerical solution lies within the global error of t = 1
    let (t, x) = traj.last().unwrap();
    assert!((t - 1.0).abs() < 1e-6, "{t}");
    assert!(x[0].is_finite() && x[0] > 1e9, "{}", x[0]);
    // the trajectory so far follows the closed form
    let mut checked = 0;
    for (&s, y) in traj.t.iter().zip(&traj.x).take_while(|(s, _)| **s < 0.999) {
        assert!((y[0] - 1.0 / (1.0 - s)).abs() < 1e-5 * y[0], "{s}");
        checked += 1;
    }
    assert!(checked > 10);
    assert_eq!(
        serde_json::from_str::<serde_json::Value>(&traj.to_json()).unwrap()["status"],
        "step_underflow"
    );
}

#[test]
fn nan_in_the_right_hand_side_ends_in_non_finite() {
    // ẋ = 1 until t = 0.3, NaN after: the run stops at t = 0.3 with x = t
    let sys = FnSystem::new(1, 0, |t, _x: &[f64], _u: &[f64], dx: &mut [f64]| {
        dx[0] = if t > 0.3 { f64::NAN } else { 1.0 };
    });
    let opts = Options::new(0.0, 1.0, dopri5(1e-8));
    let traj = simulate(&sys, &mut Input::Constant(vec![]), &[0.0], &opts).unwrap();
    assert_eq!(traj.status, Status::NonFinite);
    let (t, x) = traj.last().unwrap();
    assert!(t <= 0.3 && t > 0.3 - 1e-9, "{t}");
    assert!((x[0] - t).abs() < 1e-12);
    assert!(traj.x.iter().flatten().all(|v| v.is_finite()));

    let opts = Options::new(0.0, 1.0, Method::Rk4 { dt: 0.01 });
    let traj = simulate(&sys, &mut Input::Constant(vec![]), &[0.0], &opts).unwrap();
    assert_eq!(traj.status, Status::NonFinite);
    let (t, x) = traj.last().unwrap();
    assert!((0.28..=0.3).contains(&t), "{t}");
    assert!((x[0] - t).abs() < 1e-12);
}

#[test]
fn non_finite_initial_state_is_reported() {
    let sys = FnSystem::new(1, 0, |_t, _x: &[f64], _u: &[f64], dx: &mut [f64]| {
        dx[0] = 1.0
    });
    for m in [dopri5(1e-6), Method::Rk4 { dt: 0.1 }] {
        let traj = simulate(
            &sys,
            &mut Input::Constant(vec![]),
            &[f64::INFINITY],
            &Options::new(0.0, 1.0, m),
        )
        .unwrap();
        assert_eq!(traj.status, Status::NonFinite);
        assert_eq!(traj.len(), 1);
    }
}

#[test]
fn singular_mass_matrix_ends_the_run() {
    // m(q) q̈ = 0 with m(q) = 1 − q: q = t from (q, q̇) = (0, 1); M is singular at
    // q = 1 and not positive beyond (where a Cholesky factorisation fails)
    let sys = FnSystem::fallible(2, 0, |_t, x: &[f64], _u: &[f64], dx: &mut [f64]| {
        let m = 1.0 - x[0];
        if m < 1e-6 {
            return Err(SystemError::SingularMassMatrix);
        }
        dx[0] = x[1];
        dx[1] = 0.0 / m;
        Ok(())
    });
    for m in [dopri5(1e-8), Method::Rk4 { dt: 0.01 }] {
        let traj = simulate(
            &sys,
            &mut Input::Constant(vec![]),
            &[0.0, 1.0],
            &Options::new(0.0, 2.0, m),
        )
        .unwrap();
        assert_eq!(traj.status, Status::SingularMassMatrix);
        let (t, x) = traj.last().unwrap();
        assert!(t > 0.98 && t < 1.0, "{t}");
        assert!((x[0] - t).abs() < 1e-12);
        assert!(
            traj.to_json()
                .contains("\"status\":\"singular_mass_matrix\"")
        );
    }
}

#[test]
fn bad_setups_are_refused() {
    let sys = FnSystem::new(1, 1, |_t, _x: &[f64], u: &[f64], dx: &mut [f64]| {
        dx[0] = u[0]
    });
    let mut u = Input::constant(&[1.0]);
    let ok = Options::new(0.0, 1.0, Method::Rk4 { dt: 0.1 });
    assert_eq!(
        simulate(&sys, &mut u, &[0.0, 0.0], &ok).unwrap_err(),
        SimError::StateLength {
            expected: 1,
            got: 2
        }
    );
    assert_eq!(
        simulate(&sys, &mut Input::constant(&[]), &[0.0], &ok).unwrap_err(),
        SimError::InputLength {
            expected: 1,
            got: 0
        }
    );
    let bad = [
        Options::new(0.0, 1.0, Method::Rk4 { dt: 0.0 }),
        Options::new(1.0, 0.0, Method::Rk4 { dt: 0.1 }),
        Options::new(0.0, f64::NAN, Method::Rk4 { dt: 0.1 }),
        Options::new(0.0, 1.0, dopri5(-1.0)),
    ];
    for o in bad {
        assert!(
            matches!(
                simulate(&sys, &mut u, &[0.0], &o),
                Err(SimError::Option(..))
            ),
            "{o:?}"
        );
    }
}

#[test]
fn expressions_in_too_few_state_names_are_refused() {
    // ẋ₁ = u, ẋ₂ = 0 with u written in the one name `a`: the state has 2 values
    let sys = FnSystem::new(2, 1, |_t, _x: &[f64], u: &[f64], dx: &mut [f64]| {
        dx[0] = u[0];
        dx[1] = 0.0;
    });
    let ok = Options::new(0.0, 1.0, Method::Rk4 { dt: 0.25 });
    let short = ExpressionInput::parse(&["a"], &["a"], &[]).unwrap();
    assert_eq!(short.n_states(), 1);
    let refused = SimError::InputStateLength {
        expected: 2,
        got: 1,
    };
    let mut u = Input::Expression(short.clone());
    assert_eq!(
        simulate(&sys, &mut u, &[1.0, 0.0], &ok).unwrap_err(),
        refused
    );
    // also inside a piecewise segment
    let mut p = Input::Piecewise(Piecewise::new(
        0.0,
        vec![
            Segment {
                duration: 0.5,
                input: Input::constant(&[1.0]),
            },
            Segment {
                duration: 0.5,
                input: Input::Expression(short),
            },
        ],
    ));
    assert_eq!(
        simulate(&sys, &mut p, &[1.0, 0.0], &ok).unwrap_err(),
        refused
    );
    // with both names the run goes: ẋ₁ = x₁ from 1 gives e¹ ≈ 2.71828 (RK4 at h = 1/4)
    let full = ExpressionInput::parse(&["a"], &["a", "b"], &[]).unwrap();
    let traj = simulate(&sys, &mut Input::Expression(full), &[1.0, 0.0], &ok).unwrap();
    let (_, x) = traj.last().unwrap();
    let step: f64 =
        1.0 + 0.25 + 0.25f64.powi(2) / 2.0 + 0.25f64.powi(3) / 6.0 + 0.25f64.powi(4) / 24.0;
    assert!((x[0] - step.powi(4)).abs() < 1e-12, "{}", x[0]);
}
