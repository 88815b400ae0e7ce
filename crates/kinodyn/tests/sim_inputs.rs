//! Inputs against the integral of the signal: ẋ = u(t, x) integrated by both
//! methods equals ∫u dt in closed form (piecewise segments, tables linear or
//! held, expressions of t and the state).

use kinodyn::sim::{
    Dopri5Options, ExpressionInput, FnSystem, Input, Interpolation, Method, Options, Output,
    Piecewise, Segment, Status, Table, simulate,
};

/// ẋ = u, one state, one input.
fn integrator() -> FnSystem<impl kinodyn::sim::RhsFn> {
    FnSystem::new(1, 1, |_t, _x: &[f64], u: &[f64], dx: &mut [f64]| {
        dx[0] = u[0]
    })
}

fn methods() -> [Method; 2] {
    [
        Method::Dopri5(Dopri5Options::default()),
        Method::Rk4 { dt: 0.3 },
    ]
}

/// x at the sample nearest t.
fn x_at(traj: &kinodyn::sim::Trajectory, t: f64) -> f64 {
    let k = traj
        .t
        .iter()
        .position(|&s| (s - t).abs() < 1e-12)
        .unwrap_or_else(|| panic!("no sample at {t}: {:?}", traj.t));
    traj.x[k][0]
}

#[test]
fn piecewise_constant_segments_integrate_exactly() {
    // u = 1 on [0, 1), −2 on [1, 2.5), then 0.5·τ (τ the segment's own time)
    let p = Piecewise::new(
        0.0,
        vec![
            Segment {
                duration: 1.0,
                input: Input::constant(&[1.0]),
            },
            Segment {
                duration: 1.5,
                input: Input::constant(&[-2.0]),
            },
            Segment {
                duration: 1.0,
                input: Input::closure(1, |tau, _x: &[f64], u: &mut [f64]| u[0] = 0.5 * tau),
            },
        ],
    );
    assert_eq!(p.end(), 3.5);
    for m in methods() {
        let opts = Options::new(0.0, 3.5, m).with_output(Output::Every(0.5));
        let traj = simulate(
            &integrator(),
            &mut Input::Piecewise(p.clone()),
            &[0.0],
            &opts,
        )
        .unwrap();
        assert_eq!(traj.status, Status::Finished);
        // the steps stop at the jumps, so the integral is exact to rounding
        assert!((x_at(&traj, 1.0) - 1.0).abs() < 1e-12, "{m:?}");
        assert!((x_at(&traj, 2.5) - (1.0 - 3.0)).abs() < 1e-12, "{m:?}");
        assert!((x_at(&traj, 3.5) - (-2.0 + 0.25)).abs() < 1e-12, "{m:?}");
        // the input recorded at a jump is the value that starts there
        let k = traj.t.iter().position(|&s| s == 1.0).unwrap();
        assert_eq!(traj.u[k], [-2.0]);
    }
    // the one-sided values at a boundary
    let mut u = Input::Piecewise(p);
    let mut out = [0.0];
    u.eval_left(1.0, &[], &mut out);
    assert_eq!(out, [1.0]);
    u.eval(1.0, &[], &mut out);
    assert_eq!(out, [-2.0]);
}

#[test]
fn tables_interpolate_linearly_or_hold() {
    let csv = "# time, thrust\nt, u\n0, 1\n1, 3\n\n2, 0\n";
    // ∫₀² u: trapezoids 2 + 1.5 = 3.5 (linear); rectangles 1 + 3 = 4 (hold); then
    // the last value 0 is held
    for (interp, area) in [
        (Interpolation::Linear, 3.5),
        (Interpolation::ZeroOrderHold, 4.0),
    ] {
        let tab = Table::from_csv(csv, interp).unwrap();
        assert_eq!(tab.times(), [0.0, 1.0, 2.0]);
        for m in methods() {
            let opts = Options::new(0.0, 3.0, m);
            let traj =
                simulate(&integrator(), &mut Input::Table(tab.clone()), &[0.0], &opts).unwrap();
            let (_, x) = traj.last().unwrap();
            assert!((x[0] - area).abs() < 1e-12, "{interp:?} {m:?}: {}", x[0]);
        }
    }
}

#[test]
fn table_errors_name_line_and_column() {
    let e = Table::from_csv("t,u\n0,1\n1,x\n", Interpolation::Linear).unwrap_err();
    assert_eq!((e.line, e.column), (3, 2));
    let e = Table::from_csv("t,u\n0,1\n0,2\n", Interpolation::Linear).unwrap_err();
    assert_eq!((e.line, e.column), (3, 1));
    let e = Table::from_csv("time,u\n0,1\n", Interpolation::Linear).unwrap_err();
    assert_eq!((e.line, e.column), (1, 1));
    let e = Table::from_csv("t,u,v\n0,1\n", Interpolation::Linear).unwrap_err();
    assert_eq!(e.line, 2);
    assert!(e.to_string().starts_with("2:"));
}

#[test]
fn table_with_a_byte_order_mark_and_crlf_reads_as_without() {
    let plain = Table::from_csv("t,u\n0,1\n1,3\n", Interpolation::Linear).unwrap();
    let saved = Table::from_csv("\u{feff}t,u\r\n0,1\r\n1,3\r\n", Interpolation::Linear).unwrap();
    assert_eq!(saved, plain);
    let mut u = Input::Table(saved);
    let mut out = [0.0];
    u.eval(0.5, &[], &mut out);
    assert_eq!(out, [2.0]); // (1 + 3)/2
}

#[test]
fn expression_inputs_of_time_and_state() {
    // u = k cos t with k = 2: x = 2 sin t
    let e = ExpressionInput::parse(&["k*cos(t)"], &["x"], &[("k", 2.0)]).unwrap();
    let tight = Method::Dopri5(Dopri5Options {
        rtol: 1e-11,
        atol: 1e-11,
        ..Default::default()
    });
    let traj = simulate(
        &integrator(),
        &mut Input::Expression(e),
        &[0.0],
        &Options::new(0.0, 3.0, tight),
    )
    .unwrap();
    for (&t, x) in traj.t.iter().zip(&traj.x) {
        assert!((x[0] - 2.0 * t.sin()).abs() < 1e-9);
    }
    // state feedback u = −a x with a = 0.7: x = x₀ e^(−a t)
    let e = ExpressionInput::parse(&["-a*x"], &["x"], &[("a", 0.7)]).unwrap();
    let traj = simulate(
        &integrator(),
        &mut Input::Expression(e),
        &[3.0],
        &Options::new(0.0, 3.0, tight),
    )
    .unwrap();
    for (k, (&t, x)) in traj.t.iter().zip(&traj.x).enumerate() {
        assert!((x[0] - 3.0 * (-0.7 * t).exp()).abs() < 1e-9);
        assert!((traj.u[k][0] + 0.7 * x[0]).abs() < 1e-15);
    }
    // unknown symbols and bad syntax are errors
    assert!(ExpressionInput::parse(&["b*x"], &["x"], &[]).is_err());
    assert!(matches!(
        ExpressionInput::parse(&["1", "x+"], &["x"], &[]),
        Err(kinodyn::sim::InputError::Parse { index: 1, .. })
    ));
}
