//! `kinodyn eval` of the kinematic models, against the closed forms of the lecture and
//! finite differences; the parsing of its vector flags; its errors.

mod common;

use common::{close, failure, json, matrix, numbers};
use std::f64::consts::PI;

#[test]
fn unicycle_heading_north_moves_north() {
    // q = (0, 0, π/2), u = (v, ω) = (1, 0.5): ẋ = (v cos θ, v sin θ, ω) = (0, 1, 0.5).
    let j = json(&["eval", "unicycle", "--q", "0,0,pi/2", "--u", "1,0.5"]);
    close(&numbers(&j["xdot"]), &[0.0, 1.0, 0.5], 1e-15);
    let g = matrix(&j["G"]);
    close(&g.concat(), &[0.0, 0.0, 1.0, 0.0, 0.0, 1.0], 1e-15);
    assert_eq!(j["g"], j["G"]);
    close(&numbers(&j["f"]), &[0.0; 3], 0.0);
    // The constraint sin θ ẋ − cos θ ẏ = 0 holds along ẋ.
    let a: Vec<f64> = matrix(&j["A"]).iter().map(|r| r[0]).collect();
    let xdot = numbers(&j["xdot"]);
    assert!(a.iter().zip(&xdot).map(|(a, x)| a * x).sum::<f64>().abs() < 1e-15);
    let keys: Vec<&String> = j.as_object().expect("an object").keys().collect();
    assert_eq!(keys, ["f", "g", "G", "A", "xdot"]);
}

#[test]
fn without_u_there_is_no_xdot() {
    let j = json(&["eval", "unicycle", "--q", "1,2,0.3"]);
    assert!(j.get("xdot").is_none());
    close(&matrix(&j["G"])[1], &[0.3f64.sin(), 0.0], 1e-15);
}

fn car_xdot(l: f64, q: [f64; 4], u: [f64; 2]) -> Vec<f64> {
    let [_, _, theta, phi] = q;
    let [v, omega] = u;
    vec![v * theta.cos(), v * theta.sin(), v * phi.tan() / l, omega]
}

#[test]
fn rear_wheel_car_with_a_given_wheelbase() {
    let q = [1.0, -2.0, 0.7, -0.3];
    let u = [2.5, -0.4];
    for (param, l) in [
        (None, 2.5),
        (Some("l=2"), 2.0),
        (Some("l=sqrt(2)"), 2f64.sqrt()),
    ] {
        let mut args = vec!["eval", "car_rwd", "--q", "1,-2,0.7,-0.3", "--u", "2.5,-0.4"];
        if let Some(p) = param {
            args.extend(["--param", p]);
        }
        let j = json(&args);
        close(&numbers(&j["xdot"]), &car_xdot(l, q, u), 1e-14);
        // The front wheel's constraint, sin(θ+φ)ẋ − cos(θ+φ)ẏ − l cos φ θ̇ = 0.
        let a = matrix(&j["A"]);
        let xdot = numbers(&j["xdot"]);
        let front: f64 = a.iter().zip(&xdot).map(|(r, x)| r[1] * x).sum();
        assert!(front.abs() < 1e-14, "{front}");
        assert!((a[2][1] + l * (-0.3f64).cos()).abs() < 1e-15);
    }
}

#[test]
fn front_wheel_car_and_differential_drive() {
    let j = json(&["eval", "car_fwd", "--q", "0,0,0.2,0.5", "--u", "1,2"]);
    let want = [
        0.2f64.cos() * 0.5f64.cos(),
        0.2f64.sin() * 0.5f64.cos(),
        0.5f64.sin() / 2.5,
        2.0,
    ];
    close(&numbers(&j["xdot"]), &want, 1e-15);
    // Wheel speeds (ω_r, ω_l) = (3, 1): v = r(ω_r + ω_l)/2, ω = r(ω_r − ω_l)/b.
    let j = json(&[
        "eval",
        "differential_drive",
        "--q",
        "0,0,0",
        "--u",
        "3,1",
        "--param",
        "r=0.1,b=0.4",
    ]);
    close(&numbers(&j["xdot"]), &[0.2, 0.0, 0.5], 1e-15);
}

#[test]
fn jacobians_match_finite_differences() {
    let (q, u) = ([0.3, -0.2, 0.9, 0.4], [1.7, -0.6]);
    let at = |q: [f64; 4], u: [f64; 2]| {
        let qs = q.map(|x| format!("{x:e}")).join(",");
        let us = u.map(|x| format!("{x:e}")).join(",");
        json(&["eval", "car_rwd", "--q", &qs, "--u", &us, "--jacobians"])
    };
    let j = at(q, u);
    let dfdx = matrix(&j["dfdx"]);
    let dfdu = matrix(&j["dfdu"]);
    let h = 1e-6;
    for k in 0..4 {
        let (mut qp, mut qm) = (q, q);
        qp[k] += h;
        qm[k] -= h;
        let (fp, fm) = (car_xdot(2.5, qp, u), car_xdot(2.5, qm, u));
        for i in 0..4 {
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            assert!(
                (dfdx[i][k] - fd).abs() < 1e-7,
                "dfdx[{i}][{k}] {} vs {fd}",
                dfdx[i][k]
            );
        }
    }
    for k in 0..2 {
        let (mut up, mut um) = (u, u);
        up[k] += h;
        um[k] -= h;
        let (fp, fm) = (car_xdot(2.5, q, up), car_xdot(2.5, q, um));
        for i in 0..4 {
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            assert!((dfdu[i][k] - fd).abs() < 1e-7, "dfdu[{i}][{k}]");
        }
    }
    assert_eq!(j["dfdu"], j["G"].clone());
}

#[test]
fn values_may_start_with_a_minus_sign() {
    let j = json(&[
        "eval",
        "unicycle",
        "--q",
        "-1.2,0.3,-pi/2",
        "--u",
        "-2,-0.5",
    ]);
    close(&numbers(&j["xdot"]), &[0.0, 2.0, -0.5], 1e-15);
    let j = json(&[
        "eval",
        "car_rwd",
        "--param",
        "l=-1",
        "--q",
        "0,0,0,-pi/4",
        "--u",
        "1,0",
    ]);
    close(&numbers(&j["xdot"]), &[1.0, 0.0, 1.0, 0.0], 1e-15);
}

#[test]
fn commas_inside_parentheses_do_not_split() {
    let j = json(&[
        "eval",
        "unicycle",
        "--q",
        "0, 0, atan2(1, 1)",
        "--u",
        "atan2(0, -1), 0",
    ]);
    let s = std::f64::consts::FRAC_1_SQRT_2 * PI;
    close(&numbers(&j["xdot"]), &[s, s, 0.0], 1e-15);
}

#[test]
fn text_output_names_the_point() {
    let out = common::stdout(&[
        "eval", "car_rwd", "--q", "0,0,0,0", "--u", "1,2", "--param", "l=2",
    ]);
    assert!(
        out.contains("q:      x = 0, y = 0, theta = 0, phi = 0"),
        "{out}"
    );
    assert!(out.contains("params: l = 2, phi_max = 0.6"), "{out}");
    assert!(
        out.contains("xdot(x, u) =\n  [ 1 ]\n  [ 0 ]\n  [ 0 ]\n  [ 2 ]\n"),
        "{out}"
    );
}

#[test]
fn bad_vectors_name_the_flag() {
    for (args, want) in [
        (
            &["eval", "unicycle", "--q", "1,2"][..],
            vec!["--q", "expected 3", "x, y, theta"],
        ),
        (
            &["eval", "unicycle", "--q", "1,2,3", "--u", "1,2,3"],
            vec!["--u", "expected 2"],
        ),
        (
            &["eval", "unicycle", "--q", "1,2,y"],
            vec!["--q", "`theta`", "`y`"],
        ),
        (
            &["eval", "unicycle", "--q", "1,2,3*"],
            vec!["--q", "column"],
        ),
        (
            &["eval", "unicycle", "--q", "1,,3"],
            vec!["--q", "entry 2 is empty"],
        ),
        (
            &["eval", "unicycle", "--q", "1,2,3", "--u", "1/0,1"],
            vec!["--u"],
        ),
        (
            &["eval", "unicycle", "--q", "1,2,3", "--qdot", "0,0,0"],
            vec!["--qdot", "kinematic"],
        ),
        (
            &["eval", "unicycle", "--q", "1,2,3", "--qddot", "0,0,0"],
            vec!["--qddot"],
        ),
        (
            &["eval", "unicycle", "--q", "1,2,3", "--v", "0,0"],
            vec!["--v"],
        ),
        (&["eval", "unicycle"], vec!["--q"]),
        (&["eval", "nope", "--q", "1"], vec!["nope"]),
        (
            &["eval", "unicycle", "--variant", "x", "--q", "1,2,3"],
            vec!["--variant", "unknown variant `x`"],
        ),
        (
            &["eval", "car_rwd", "--param", "L=2", "--q", "1,2,3,4"],
            vec!["--param", "`L`"],
        ),
        (
            &[
                "eval", "car_rwd", "--param", "l=2", "--param", "l=3", "--q", "1,2,3,4",
            ],
            vec!["--param", "more than once"],
        ),
    ] {
        let (code, err) = failure(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        for w in want {
            assert!(err.contains(w), "{args:?}: `{w}` not in {err}");
        }
    }
}

#[test]
fn hostile_vectors_never_panic() {
    let deep = "(".repeat(5000);
    for q in [
        "((((,1,2",
        "),1,2",
        "1e400,0,0",
        "2^100000000,0,0",
        "é,0,0",
        &deep,
        ",,",
        " ",
    ] {
        let (code, err) = failure(&["eval", "unicycle", "--q", q]);
        assert_eq!(code, 2, "{q:?}: {err}");
        assert!(err.contains("--q"), "{err}");
    }
    let (code, err) = failure(&["eval", "unicycle", "--q", "1e400,0,0"]);
    assert_eq!(code, 2);
    assert!(err.contains("`1e400`, is inf") && err.len() < 200, "{err}");
}
