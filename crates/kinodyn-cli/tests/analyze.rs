//! `kinodyn analyze`: the nonholonomy of the lecture's kinematic models (closed-form
//! growth vectors), the pseudo-acceleration form of the dynamic unicycle, the
//! linearisation of the two-link arm checked against `eval` (M⁻¹B and finite
//! differences of the gravity forces), and the errors of `--at`.

mod common;

use common::{close, failure, json, matrix, numbers, stdout};
use serde_json::Value;
use std::f64::consts::PI;

fn counts(j: &Value) -> Vec<usize> {
    j["growth_vector"]
        .as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_u64().expect("a count") as usize)
        .collect()
}

#[test]
fn unicycle_is_nonholonomic_of_degree_two() {
    // [g1, g2] = (sin θ, −cos θ, 0) completes the span: growth (2, 3).
    let j = json(&["analyze", "unicycle"]);
    assert_eq!(counts(&j), [2, 3]);
    assert_eq!(j["degree_of_nonholonomy"], 2);
    assert_eq!(j["controllable"], true);
    assert_eq!(
        (
            j["holonomic_count"].as_u64(),
            j["nonholonomic_count"].as_u64()
        ),
        (Some(0), Some(1))
    );
    let c = j["constraints"].as_array().expect("constraints");
    assert_eq!(c.len(), 1);
    assert_eq!(c[0]["class"], "nonholonomic");
    assert!(c[0].get("h").is_none());
    // The row a = (sin θ, −cos θ, 0), evaluated through `expr eval`.
    let a: Vec<f64> = c[0]["a"]
        .as_array()
        .expect("a row")
        .iter()
        .map(|e| {
            let e = e.as_str().expect("an expression string");
            let out = stdout(&["expr", "eval", e, "theta=0.7"]);
            out.lines()
                .last()
                .expect("a value")
                .trim()
                .parse()
                .expect("a number")
        })
        .collect();
    close(&a, &[0.7f64.sin(), -0.7f64.cos(), 0.0], 1e-15);
    assert!(j.get("accessible").is_none() && j.get("linearization").is_none());
}

#[test]
fn car_rwd_needs_two_levels_of_brackets() {
    let j = json(&["analyze", "car_rwd"]);
    assert_eq!(counts(&j), [2, 3, 4]);
    assert_eq!(j["degree_of_nonholonomy"], 3);
    assert_eq!(j["controllable"], true);
    assert_eq!(j["nonholonomic_count"], 2);
}

#[test]
fn driftless_rank_at_a_point() {
    let j = json(&["analyze", "unicycle", "--at", "theta=pi/3"]);
    assert_eq!(j["at"]["rank"], 3);
    assert_eq!(j["at"]["singular"], false);
}

#[test]
fn dynamic_unicycle_is_accessible_but_its_linearization_is_not_controllable() {
    // x = (x, y, θ, v, ω), ẋ = (v cos θ, v sin θ, ω, 0, 0) + (0, I) a. At rest,
    // δẏ = 0 for every δu: the Kalman rank is 4 of 5.
    let j = json(&["analyze", "unicycle_dynamic", "--at", "x=1,theta=0"]);
    assert_eq!(counts(&j), [2, 3]);
    assert_eq!(j["nonholonomic_count"], 1);
    assert_eq!(j["accessible"], true);
    let lin = &j["linearization"];
    assert_eq!(lin["rank"], 4);
    assert_eq!(lin["controllable"], false);
    let a = matrix(&lin["A"]);
    close(&a[0], &[0.0, 0.0, 0.0, 1.0, 0.0], 1e-15);
    close(&a[2], &[0.0, 0.0, 0.0, 0.0, 1.0], 1e-15);
    close(&a[1], &[0.0; 5], 1e-15);
    let b = matrix(&lin["B"]);
    close(
        &b.concat(),
        &[0., 0., 0., 0., 0., 0., 1., 0., 0., 1.],
        1e-15,
    );
}

#[test]
fn two_link_arm_upright_linearization_matches_eval() {
    let at = format!("q1={}", PI);
    let j = json(&[
        "analyze",
        "planar_2link",
        "--variant",
        "joint1_only",
        "--at",
        &at,
    ]);
    assert_eq!(j["accessible"], true);
    let lin = &j["linearization"];
    assert_eq!(lin["rank"], 4);
    assert_eq!(lin["controllable"], true);
    assert_eq!(lin["equilibrium"], true);
    let eval = |q1: f64, q2: f64| {
        let q = format!("{q1},{q2}");
        json(&[
            "eval",
            "planar_2link",
            "--variant",
            "joint1_only",
            "--q",
            &q,
        ])
    };
    let e = eval(PI, 0.0);
    let m = matrix(&e["M"]);
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let inv = [
        [m[1][1] / det, -m[0][1] / det],
        [-m[1][0] / det, m[0][0] / det],
    ];
    let mul = |v: [f64; 2]| {
        [
            inv[0][0] * v[0] + inv[0][1] * v[1],
            inv[1][0] * v[0] + inv[1][1] * v[1],
        ]
    };
    // B = (0, M⁻¹B).
    let bm = matrix(&e["B"]);
    let b = matrix(&lin["B"]);
    for c in 0..2 {
        let col = mul([bm[0][c], bm[1][c]]);
        close(&[b[2][c], b[3][c]], &col, 1e-12);
        close(&[b[0][c], b[1][c]], &[0.0, 0.0], 0.0);
    }
    // At rest the lower-left block of A is −M⁻¹ ∂(∇V)/∂q: central differences.
    let h = 1e-5;
    let a = matrix(&lin["A"]);
    for (k, (dq1, dq2)) in [(h, 0.0), (0.0, h)].into_iter().enumerate() {
        let gp = numbers(&eval(PI + dq1, dq2)["gravity"]);
        let gm = numbers(&eval(PI - dq1, -dq2)["gravity"]);
        let d = [(gp[0] - gm[0]) / (2.0 * h), (gp[1] - gm[1]) / (2.0 * h)];
        let col = mul(d);
        close(&[a[2][k], a[3][k]], &[-col[0], -col[1]], 1e-6);
    }
    close(&a[0], &[0.0, 0.0, 1.0, 0.0], 0.0);
    close(&a[1], &[0.0, 0.0, 0.0, 1.0], 0.0);
}

#[test]
fn text_output_names_the_results() {
    let out = stdout(&["analyze", "car_rwd"]);
    assert!(out.contains("growth vector: [2, 3, 4]"), "{out}");
    assert!(out.contains("degree of nonholonomy: 3"), "{out}");
    assert!(
        out.contains("controllable (rank condition of q_dot = G(q) v): yes"),
        "{out}"
    );
}

#[test]
fn at_with_an_unknown_name_is_a_usage_error() {
    let (code, err) = failure(&["analyze", "unicycle", "--at", "psi=1"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--at") && err.contains("`psi`") && err.contains("theta"),
        "{err}"
    );
    let (code, err) = failure(&["analyze", "unicycle", "--at", "theta"]);
    assert_eq!(code, 2);
    assert!(err.contains("--at"), "{err}");
    let (code, err) = failure(&["analyze", "unicycle", "--at", "theta=y"]);
    assert_eq!(code, 2);
    assert!(err.contains("--at") && err.contains("`y`"), "{err}");
}

#[test]
fn pendulum_upright_linearization_is_the_closed_form() {
    // M = m l², V = −m g l cos q: at q = π, A = [[0, 1], [g/l, 0]], B = (0, 1/(m l²)).
    let j = json(&[
        "analyze",
        "pendulum",
        "--param",
        "m=2,l=0.5",
        "--at",
        "q=pi",
    ]);
    let lin = &j["linearization"];
    close(
        &matrix(&lin["A"]).concat(),
        &[0.0, 1.0, 9.81 / 0.5, 0.0],
        1e-12,
    );
    close(
        &matrix(&lin["B"]).concat(),
        &[0.0, 1.0 / (2.0 * 0.25)],
        1e-12,
    );
    assert_eq!(lin["rank"], 2);
    assert_eq!(j["accessible"], true);
    // Hanging down, the sign of g/l flips.
    let j = json(&["analyze", "pendulum", "--param", "m=2,l=0.5", "--at", "q=0"]);
    close(
        &matrix(&j["linearization"]["A"])[1],
        &[-9.81 / 0.5, 0.0],
        1e-12,
    );
}

/// Four unit masses on a line, the first one pushed.
const FOUR_MASSES: &str = r#"format = 1
name = "four_masses"
title = "Four free unit masses"

[coordinates]
x1 = {}
x2 = {}
x3 = {}
x4 = {}

[inputs]
names = ["F"]

[dynamics]
mass_matrix = [["1", "0", "0", "0"], ["0", "1", "0", "0"], ["0", "0", "1", "0"], ["0", "0", "0", "1"]]
potential = "0"
input_matrix = [["1"], ["0"], ["0"], ["0"]]
"#;

/// ẋ = (q̇, 0) + (0, e₁)F: g = (0, e₁), [f, g] = −(∂f/∂x)g = (−e₁, 0), and every other
/// bracket vanishes, so the algebra is span{f, g, [f, g]}: growth (2, 3) of 8, not
/// accessible. The linearisation is the double integrator: A = [[0, I], [0, 0]],
/// B = (0, e₁), Kalman rank 2.
#[test]
fn accessibility_beyond_three_coordinates_is_computed_by_elimination() {
    let path =
        std::env::temp_dir().join(format!("kinodyn_four_masses_{}.toml", std::process::id()));
    std::fs::write(&path, FOUR_MASSES).expect("a temporary model file");
    let file = path.to_str().expect("a UTF-8 path");
    let j = json(&["analyze", file]);
    let l = json(&["analyze", file, "--at", "x1=1,x2_dot=0.5"]);
    let _ = std::fs::remove_file(&path);
    assert_eq!(j["accessible"], false);
    assert_eq!(j["accessibility_growth_vector"], serde_json::json!([2, 3]));
    assert_eq!(j["accessibility_method"]["fields"], "gaussian_elimination");
    assert_eq!(j["accessibility_method"]["rank"], "numeric");
    assert_eq!(j["constraints"].as_array().map(Vec::len), Some(0));
    let a = matrix(&l["linearization"]["A"]);
    for (i, row) in a.iter().enumerate() {
        let want: Vec<f64> = (0..8).map(|k| f64::from(u8::from(k == i + 4))).collect();
        close(row, &want, 1e-15);
    }
    let b: Vec<f64> = matrix(&l["linearization"]["B"]).concat();
    close(&b, &[0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], 1e-15);
    assert_eq!(l["linearization"]["rank"], 2);
}
