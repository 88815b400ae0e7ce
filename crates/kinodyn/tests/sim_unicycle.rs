//! The kinematic unicycle at constant (v, ω) against its closed-form arc
//! x = (v/ω) sin ωt, y = (v/ω)(1 − cos ωt), θ = ωt; orders of convergence of RK4
//! and DOPRI5; dense output between steps; the CSV and JSON writers.

use kinodyn::sim::{
    Dopri5, Dopri5Options, FnSystem, Input, Method, Options, Output, Rk4, Status, System, simulate,
};

const V: f64 = 1.0;
const W: f64 = 0.5;

fn unicycle() -> impl System {
    FnSystem::new(3, 2, |_t, x: &[f64], u: &[f64], dx: &mut [f64]| {
        dx[0] = u[0] * x[2].cos();
        dx[1] = u[0] * x[2].sin();
        dx[2] = u[1];
    })
    .with_state_names(&["x", "y", "theta"])
    .with_input_names(&["v", "omega"])
}

fn arc(t: f64) -> [f64; 3] {
    [V / W * (W * t).sin(), V / W * (1.0 - (W * t).cos()), W * t]
}

fn max_error(traj: &kinodyn::sim::Trajectory) -> f64 {
    traj.t
        .iter()
        .zip(&traj.x)
        .flat_map(|(&t, x)| {
            let e = arc(t);
            (0..3).map(move |i| (x[i] - e[i]).abs())
        })
        .fold(0.0, f64::max)
}

fn run(method: Method, tf: f64) -> kinodyn::sim::Trajectory {
    let opts = Options::new(0.0, tf, method);
    simulate(&unicycle(), &mut Input::constant(&[V, W]), &[0.0; 3], &opts).unwrap()
}

fn tight() -> Method {
    Method::Dopri5(Dopri5Options {
        rtol: 1e-10,
        atol: 1e-10,
        ..Default::default()
    })
}

#[test]
fn rk4_follows_the_arc() {
    let traj = run(Method::Rk4 { dt: 0.01 }, 10.0);
    assert_eq!(traj.status, Status::Finished);
    assert_eq!(traj.len(), 1001);
    assert_eq!(traj.last().unwrap().0, 10.0);
    assert_eq!(traj.stats.rhs_evaluations, 4000);
    assert!(max_error(&traj) < 1e-9, "{}", max_error(&traj));
    // the inputs are recorded with each sample
    assert!(traj.u.iter().all(|u| u == [V, W]));
}

#[test]
fn dopri5_follows_the_arc() {
    let traj = run(tight(), 10.0);
    assert_eq!(traj.status, Status::Finished);
    assert_eq!(traj.last().unwrap().0, 10.0);
    let err = max_error(&traj);
    assert!(err < 1e-8, "{err}");
    let s = traj.stats;
    assert_eq!(traj.len(), s.accepted_steps + 1);
    // FSAL: six new evaluations per step attempted, plus the first stage and HINIT's
    assert_eq!(
        s.rhs_evaluations,
        6 * (s.accepted_steps + s.rejected_steps) + 2
    );
}

/// Final error of RK4 over 10 s at step dt.
fn rk4_error(dt: f64) -> f64 {
    let traj = run(Method::Rk4 { dt }, 10.0);
    let (t, x) = traj.last().unwrap();
    let e = arc(t);
    (0..3).map(|i| (x[i] - e[i]).abs()).fold(0.0, f64::max)
}

#[test]
fn rk4_is_of_order_four() {
    let errs: Vec<f64> = [0.2, 0.1, 0.05].iter().map(|&h| rk4_error(h)).collect();
    for w in errs.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (14.0..18.0).contains(&ratio),
            "ratio {ratio}, errors {errs:?}"
        );
    }
}

/// Final error of DOPRI5's fifth-order solution at the fixed step h over
/// [0, 10] of the harmonic oscillator ẍ = −x from (1, 0), whose solution is
/// (cos t, −sin t). (On a linear system one step multiplies by the stability
/// polynomial R(z) = Σ_{k≤5} z^k/k! + z⁶/600, so the local error is
/// (1/720 − 1/600)(h)⁶: global order 5 with no higher-order contamination.)
fn dopri5_fixed_step_error(h: f64) -> f64 {
    let f = |_t: f64, x: &[f64], dx: &mut [f64]| {
        dx[0] = x[1];
        dx[1] = -x[0];
        Ok::<(), ()>(())
    };
    let mut dp = Dopri5::new(2);
    let mut x = [1.0, 0.0];
    let steps = (10.0 / h).round() as usize;
    for k in 0..steps {
        let t = k as f64 * h;
        dp.first_stage(f, t, &x).unwrap();
        dp.step(f, t, &x, h).unwrap();
        x.copy_from_slice(dp.solution());
    }
    (x[0] - 10.0f64.cos())
        .abs()
        .max((x[1] + 10.0f64.sin()).abs())
}

#[test]
fn dopri5_is_of_order_five() {
    let errs: Vec<f64> = [0.2, 0.1, 0.05]
        .iter()
        .map(|&h| dopri5_fixed_step_error(h))
        .collect();
    for w in errs.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (29.0..35.0).contains(&ratio),
            "ratio {ratio}, errors {errs:?}"
        );
    }
}

#[test]
fn dopri5_error_follows_the_tolerance() {
    // the final error falls with the tolerance, roughly in proportion
    let err = |tol: f64| {
        let traj = run(
            Method::Dopri5(Dopri5Options {
                rtol: tol,
                atol: tol,
                ..Default::default()
            }),
            10.0,
        );
        max_error(&traj)
    };
    let (e6, e9) = (err(1e-6), err(1e-9));
    assert!(e6 < 1e-4 && e9 < 1e-7, "{e6} {e9}");
    assert!(e6 / e9 > 100.0, "{e6} {e9}");
}

#[test]
fn dense_output_between_steps_matches_the_arc() {
    for (tol, bound) in [(1e-6, 1e-4), (1e-10, 1e-8)] {
        let opts = Options::new(
            0.0,
            10.0,
            Method::Dopri5(Dopri5Options {
                rtol: tol,
                atol: tol,
                ..Default::default()
            }),
        )
        .with_output(Output::Every(0.01));
        let traj = simulate(&unicycle(), &mut Input::constant(&[V, W]), &[0.0; 3], &opts).unwrap();
        // 1001 grid samples; far more than the accepted steps
        assert_eq!(traj.len(), 1001);
        assert!(traj.stats.accepted_steps < 200, "{:?}", traj.stats);
        for (k, &t) in traj.t.iter().enumerate() {
            assert!((t - 0.01 * k as f64).abs() < 1e-12);
        }
        let err = max_error(&traj);
        assert!(err < bound, "tol {tol}: {err}");
    }
    // RK4's Hermite interpolant between its steps
    let opts = Options::new(0.0, 10.0, Method::Rk4 { dt: 0.05 }).with_output(Output::Every(0.01));
    let traj = simulate(&unicycle(), &mut Input::constant(&[V, W]), &[0.0; 3], &opts).unwrap();
    assert_eq!(traj.len(), 1001);
    assert!(max_error(&traj) < 1e-7, "{}", max_error(&traj));
}

#[test]
fn one_rk4_step_matches_the_taylor_series() {
    // ẋ = x: one step is the Taylor polynomial of e^h to degree 4
    let mut rk = Rk4::new(1);
    let mut out = [0.0];
    let h = 0.3;
    rk.step(
        |_t, x: &[f64], dx: &mut [f64]| {
            dx[0] = x[0];
            Ok::<(), ()>(())
        },
        0.0,
        &[1.0],
        h,
        &mut out,
    )
    .unwrap();
    let taylor: f64 = 1.0 + h + h * h / 2.0 + h.powi(3) / 6.0 + h.powi(4) / 24.0;
    assert!((out[0] - taylor).abs() < 1e-15);
}

#[test]
fn csv_and_json_writers() {
    let sys = unicycle();
    let opts = Options::new(0.0, 1.0, Method::Rk4 { dt: 0.5 });
    let traj = simulate(&sys, &mut Input::constant(&[V, W]), &[0.0; 3], &opts).unwrap();
    let csv = traj.to_csv(&sys.state_names(), &sys.input_names());
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "t,x,y,theta,v,omega");
    assert_eq!(lines.len(), 4);
    assert_eq!(lines[1], "0,0,0,0,1,0.5");
    let row: Vec<f64> = lines[3].split(',').map(|f| f.parse().unwrap()).collect();
    assert_eq!(row[0], 1.0);
    assert_eq!(&row[1..4], &traj.x[2]);
    let json: serde_json::Value = serde_json::from_str(&traj.to_json()).unwrap();
    assert_eq!(json["status"], "finished");
    assert_eq!(json["t"].as_array().unwrap().len(), 3);
    assert_eq!(json["x"][2][0].as_f64().unwrap(), traj.x[2][0]);
    assert_eq!(json["u"][0][1].as_f64().unwrap(), 0.5);
    assert!(json.get("energy").is_none());
}
