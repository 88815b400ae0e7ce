//! DOP853 against closed forms: its order 8 at fixed steps (the Riccati equation
//! ẋ = 1 + x², x = tan t, and the rotation ẍ = −x), the seventh-order dense
//! output, adaptive runs of the unicycle's arc x = (v/ω) sin ωt,
//! y = (v/ω)(1 − cos ωt), θ = ωt (accuracy, evaluation counts against DOPRI5, an
//! event), a finite-time blow-up, and the energy of the derived 2-link arm.

use kinodyn::compiled::DynamicSystem;
use kinodyn::model::Model;
use kinodyn::sim::{
    Direction, Dop853, Dop853Options, Dopri5Options, Event, FnSystem, Input, Method, Options,
    Output, SimError, Status, System, Trajectory, simulate,
};
use std::f64::consts::{FRAC_PI_4, PI};

const V: f64 = 1.0;
const W: f64 = 0.5;

fn unicycle() -> impl System {
    FnSystem::new(3, 2, |_t, x: &[f64], u: &[f64], dx: &mut [f64]| {
        dx[0] = u[0] * x[2].cos();
        dx[1] = u[0] * x[2].sin();
        dx[2] = u[1];
    })
}

fn arc(t: f64) -> [f64; 3] {
    [V / W * (W * t).sin(), V / W * (1.0 - (W * t).cos()), W * t]
}

fn max_error(traj: &Trajectory) -> f64 {
    traj.t
        .iter()
        .zip(&traj.x)
        .flat_map(|(&t, x)| {
            let e = arc(t);
            (0..3).map(move |i| (x[i] - e[i]).abs())
        })
        .fold(0.0, f64::max)
}

fn dop853(tol: f64) -> Method {
    Method::Dop853(Dop853Options {
        rtol: tol,
        atol: tol,
        ..Default::default()
    })
}

fn run_unicycle(method: Method, tf: f64) -> Trajectory {
    let opts = Options::new(0.0, tf, method);
    simulate(&unicycle(), &mut Input::constant(&[V, W]), &[0.0; 3], &opts).unwrap()
}

type Rhs = fn(f64, &[f64], &mut [f64]) -> Result<(), ()>;

/// ẋ = f from x(0) = x0 with its closed-form solution (n ≤ 2 values).
struct Problem {
    f: Rhs,
    x0: &'static [f64],
    exact: fn(f64) -> [f64; 2],
}

/// ẋ = 1 + x², x(0) = 0: x = tan t.
const RICCATI: Problem = Problem {
    f: |_t, x, dx| {
        dx[0] = 1.0 + x[0] * x[0];
        Ok(())
    },
    x0: &[0.0],
    exact: |t| [t.tan(), 0.0],
};

/// ẍ = −x from (1, 0): (cos t, −sin t).
const ROTATION: Problem = Problem {
    f: |_t, x, dx| {
        dx[0] = x[1];
        dx[1] = -x[0];
        Ok(())
    },
    x0: &[1.0, 0.0],
    exact: |t| [t.cos(), -t.sin()],
};

/// ẋ = x², x(0) = 1: x = 1/(1 − t).
const SQUARE: Problem = Problem {
    f: |_t, x, dx| {
        dx[0] = x[0] * x[0];
        Ok(())
    },
    x0: &[1.0],
    exact: |t| [1.0 / (1.0 - t), 0.0],
};

/// The final error of `steps` fixed DOP853 steps of the problem over [0, tf].
fn fixed_step_error(p: &Problem, tf: f64, steps: usize) -> f64 {
    let (f, n) = (p.f, p.x0.len());
    let mut dp = Dop853::new(n);
    let mut x = p.x0.to_vec();
    let h = tf / steps as f64;
    dp.first_stage(f, 0.0, &x).unwrap();
    for k in 0..steps {
        let t = k as f64 * h;
        dp.step(f, t, &x, h).unwrap();
        dp.last_stage(f, t, h).unwrap();
        x.copy_from_slice(dp.solution());
        dp.accept();
    }
    let exact = (p.exact)(tf);
    (0..n).map(|i| (x[i] - exact[i]).abs()).fold(0.0, f64::max)
}

/// log₂ of the ratios of successive errors at halved steps.
fn slopes(errs: &[f64]) -> Vec<f64> {
    errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn global_error_falls_as_h_to_the_eighth() {
    for (p, tf, steps) in [(&RICCATI, 1.0, [4, 8, 16]), (&ROTATION, 10.0, [10, 20, 40])] {
        let errs: Vec<f64> = steps.iter().map(|&s| fixed_step_error(p, tf, s)).collect();
        // well above rounding, so that the slope is the method's
        assert!(errs[2] > 1e-13, "{errs:?}");
        for q in slopes(&errs) {
            assert!((7.5..8.5).contains(&q), "slope {q}, errors {errs:?}");
        }
    }
}

/// The largest error of the dense output over θ = 0.1 … 0.9 in one step h of
/// the problem from t = 0.
fn dense_error(p: &Problem, h: f64) -> f64 {
    let (f, x0, n) = (p.f, p.x0, p.x0.len());
    let mut dp = Dop853::new(n);
    dp.first_stage(f, 0.0, x0).unwrap();
    dp.step(f, 0.0, x0, h).unwrap();
    dp.last_stage(f, 0.0, h).unwrap();
    dp.prepare_dense(f, 0.0, x0, h).unwrap();
    let mut out = vec![0.0; n];
    // the ends of the interpolant are the step's ends
    dp.dense(0.0, h, 0.0, &mut out);
    assert_eq!(out, x0);
    dp.dense(0.0, h, h, &mut out);
    for i in 0..n {
        assert!((out[i] - dp.solution()[i]).abs() < 1e-15);
    }
    let mut err: f64 = 0.0;
    for j in 1..10 {
        let s = 0.1 * j as f64 * h;
        dp.dense(0.0, h, s, &mut out);
        let e = (p.exact)(s);
        for i in 0..n {
            err = err.max((out[i] - e[i]).abs());
        }
    }
    err
}

#[test]
fn dense_output_is_of_order_seven() {
    // a continuous extension of order 7 errs by O(h⁸) inside one step (the
    // step's own end by O(h⁹)). On the rotation the slope is 8 already at
    // h = 0.8; on ẋ = x², whose pole one time unit away makes the h⁹, h¹⁰, …
    // terms large, it approaches 8 from above.
    for (p, hs, most) in [
        (&ROTATION, [0.8, 0.4, 0.2], 8.5),
        (&SQUARE, [0.2, 0.1, 0.05], 9.0),
    ] {
        let errs: Vec<f64> = hs.iter().map(|&h| dense_error(p, h)).collect();
        assert!(errs[2] > 1e-14, "{errs:?}");
        for q in slopes(&errs) {
            assert!((7.5..most).contains(&q), "slope {q}, errors {errs:?}");
        }
    }
}

#[test]
fn adaptive_run_matches_the_arc_with_fewer_evaluations_than_dopri5() {
    let traj = run_unicycle(dop853(1e-10), 100.0);
    assert_eq!(traj.status, Status::Finished);
    assert_eq!(traj.last().unwrap().0, 100.0);
    let err = max_error(&traj);
    assert!(err < 1e-9, "{err}");
    let s = traj.stats;
    assert_eq!(traj.len(), s.accepted_steps + 1);
    // 11 evaluations per step attempted, the FSAL stage per step accepted, plus
    // the first stage and HINIT's
    assert_eq!(
        s.rhs_evaluations,
        11 * (s.accepted_steps + s.rejected_steps) + s.accepted_steps + 2
    );
    let dopri5 = run_unicycle(
        Method::Dopri5(Dopri5Options {
            rtol: 1e-10,
            atol: 1e-10,
            ..Default::default()
        }),
        100.0,
    );
    assert!(max_error(&dopri5) < 1e-7);
    assert!(
        2 * s.rhs_evaluations < dopri5.stats.rhs_evaluations,
        "dop853 {:?}, dopri5 {:?}",
        s,
        dopri5.stats
    );
}

#[test]
fn error_follows_the_tolerance() {
    let (e6, e10) = (
        max_error(&run_unicycle(dop853(1e-6), 10.0)),
        max_error(&run_unicycle(dop853(1e-10), 10.0)),
    );
    assert!(e6 < 1e-5 && e10 < 1e-9, "{e6} {e10}");
    assert!(e6 / e10 > 1e3, "{e6} {e10}");
}

#[test]
fn dense_output_on_a_grid_matches_the_arc() {
    let opts = Options::new(0.0, 10.0, dop853(1e-10)).with_output(Output::Every(0.01));
    let traj = simulate(&unicycle(), &mut Input::constant(&[V, W]), &[0.0; 3], &opts).unwrap();
    assert_eq!(traj.status, Status::Finished);
    assert_eq!(traj.len(), 1001);
    let s = traj.stats;
    assert!(s.accepted_steps < 100, "{s:?}");
    // three more evaluations per step accepted for the dense output
    assert_eq!(
        s.rhs_evaluations,
        11 * (s.accepted_steps + s.rejected_steps) + 4 * s.accepted_steps + 2
    );
    for (k, &t) in traj.t.iter().enumerate() {
        assert!((t - 0.01 * k as f64).abs() < 1e-12);
    }
    let err = max_error(&traj);
    assert!(err < 1e-9, "{err}");
}

#[test]
fn event_is_located_where_y_reaches_one() {
    // y = (v/ω)(1 − cos ωt) = 1 first at ωt = π/3: t = 2π/3 s
    let event = Event::new(|_t, x: &[f64]| x[1] - 1.0, Direction::Rising);
    let opts = Options::new(0.0, 10.0, dop853(1e-10)).with_event(event);
    let traj = simulate(&unicycle(), &mut Input::constant(&[V, W]), &[0.0; 3], &opts).unwrap();
    assert_eq!(traj.status, Status::Event);
    let (t, x) = traj.last().unwrap();
    assert!((t - 2.0 * PI / 3.0).abs() < 1e-9, "{t}");
    assert!((x[1] - 1.0).abs() < 1e-9, "{}", x[1]);
    assert!((x[0] - arc(t)[0]).abs() < 1e-9);
    // the event ended the run early, inside a step
    assert!(traj.t.iter().all(|&s| s <= t));
}

#[test]
fn blow_up_ends_in_a_failure_status_with_the_trajectory_so_far() {
    // ẋ = x², x(0) = 1: x = 1/(1 − t), infinite at t = 1
    let sys = FnSystem::new(1, 0, |_t, x: &[f64], _u: &[f64], dx: &mut [f64]| {
        dx[0] = x[0] * x[0];
    });
    let opts = Options::new(0.0, 2.0, dop853(1e-8));
    let traj = simulate(&sys, &mut Input::Constant(vec![]), &[1.0], &opts).unwrap();
    assert!(
        matches!(traj.status, Status::StepUnderflow | Status::NonFinite),
        "{:?}",
        traj.status
    );
    let (t, x) = traj.last().unwrap();
    assert!((t - 1.0).abs() < 1e-6, "{t}");
    assert!(x[0].is_finite() && x[0] > 1e6, "{}", x[0]);
    let mut checked = 0;
    for (&s, y) in traj.t.iter().zip(&traj.x).take_while(|(s, _)| **s < 0.999) {
        assert!((y[0] - 1.0 / (1.0 - s)).abs() < 1e-5 * y[0], "{s}");
        checked += 1;
    }
    assert!(checked > 5, "{checked}");
}

#[test]
fn nan_in_the_right_hand_side_ends_in_non_finite() {
    // ẋ = 1 until t = 0.3, NaN after: the run stops at t = 0.3 with x = t
    let sys = FnSystem::new(1, 0, |t, _x: &[f64], _u: &[f64], dx: &mut [f64]| {
        dx[0] = if t > 0.3 { f64::NAN } else { 1.0 };
    });
    for output in [Output::Steps, Output::Every(0.05)] {
        let opts = Options::new(0.0, 1.0, dop853(1e-8)).with_output(output);
        let traj = simulate(&sys, &mut Input::Constant(vec![]), &[0.0], &opts).unwrap();
        assert_eq!(traj.status, Status::NonFinite);
        let (t, x) = traj.last().unwrap();
        assert!(t <= 0.3 && t > 0.3 - 1e-9, "{t}");
        assert!((x[0] - t).abs() < 1e-12);
        assert!(traj.x.iter().flatten().all(|v| v.is_finite()));
    }
}

#[test]
fn bad_options_are_refused_by_name() {
    let sys = unicycle();
    for (o, flag) in [
        (
            Dop853Options {
                rtol: 0.0,
                ..Default::default()
            },
            "rtol",
        ),
        (
            Dop853Options {
                atol: f64::NAN,
                ..Default::default()
            },
            "atol",
        ),
        (
            Dop853Options {
                h0: Some(-1.0),
                ..Default::default()
            },
            "h0",
        ),
    ] {
        let opts = Options::new(0.0, 1.0, Method::Dop853(o));
        let e = simulate(&sys, &mut Input::constant(&[V, W]), &[0.0; 3], &opts).unwrap_err();
        assert!(matches!(e, SimError::Option(f, _) if f == flag), "{e:?}");
    }
}

/// E = ½ q̇ᵀM(q)q̇ + V(q) (J) of the lecture's 2-link arm for the parameters of
/// `planar_2link` (l1 = 1, lc1 = lc2 = 0.5, m1 = m2 = 1, I1 = I2 = 1/12, g = 9.81).
fn closed_form_energy(x: &[f64]) -> f64 {
    let (l1, lc1, lc2, m1, m2, i1, i2, g) = (1.0, 0.5, 0.5, 1.0, 1.0, 1.0 / 12.0, 1.0 / 12.0, 9.81);
    let c2 = x[1].cos();
    let m11 = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + i1 + i2;
    let m12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
    let m22 = m2 * lc2 * lc2 + i2;
    let (v1, v2) = (x[2], x[3]);
    let t = 0.5 * (m11 * v1 * v1 + 2.0 * m12 * v1 * v2 + m22 * v2 * v2);
    let v = -(m1 * lc1 + m2 * l1) * g * x[0].cos() - m2 * lc2 * g * (x[0] + x[1]).cos();
    t + v
}

#[test]
fn derived_arm_keeps_its_energy_to_1e_8_relative() {
    let arm = DynamicSystem::from_model(&Model::load("planar_2link").unwrap()).unwrap();
    let x0 = [FRAC_PI_4, 0.0, 0.0, 0.0];
    let traj = simulate(
        &arm,
        &mut Input::constant(&[0.0, 0.0]),
        &x0,
        &Options::new(0.0, 10.0, dop853(1e-10)),
    )
    .unwrap();
    assert_eq!(traj.status, Status::Finished);
    let e0 = closed_form_energy(&x0);
    assert!((e0 - (-2.0 * 9.81 * FRAC_PI_4.cos())).abs() < 1e-12);
    let drift = traj
        .x
        .iter()
        .map(|x| (closed_form_energy(x) - e0).abs() / e0.abs())
        .fold(0.0, f64::max);
    assert!(drift < 1e-8, "relative energy drift {drift:e}");
    // the arm really swings: the elbow leaves zero and q1 passes the vertical
    let (min_q1, max_q2) = traj.x.iter().fold((f64::MAX, 0.0f64), |(a, b), x| {
        (a.min(x[0]), b.max(x[1].abs()))
    });
    assert!(min_q1 < -0.5 && max_q2 > 0.1, "{min_q1} {max_q2}");
}
