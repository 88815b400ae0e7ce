//! `derive` and `eval` of a model that gives only its Pfaffian constraints: G(q) is
//! derived from them (the null space of Aᵀ, `kinodyn::derive::kinematics`).

mod common;

use common::{close, json, matrix, numbers, temp};

/// The car (bicycle model, reference at the rear axle) by its two no-slip rows,
/// with its pseudo-velocities named.
const CAR: &str = r#"
name = "car_constraints"
[coordinates]
x = {}
y = {}
theta = { kind = "angle" }
phi = { kind = "angle" }
[parameters]
l = 2.5
[constraints]
pfaffian = [
  ["sin(theta)", "-cos(theta)", 0, 0],
  ["sin(theta + phi)", "-cos(theta + phi)", "-l*cos(phi)", 0],
]
[kinematics]
inputs = ["v", "omega"]
"#;

/// The unicycle by its rolling constraint; the pseudo-velocities are v1, v2.
const UNICYCLE: &str = r#"
[coordinates]
x = {}
y = {}
theta = { kind = "angle" }
[constraints]
pfaffian = [["sin(theta)", "-cos(theta)", 0]]
"#;

fn file(name: &str, text: &str) -> String {
    let path = temp(name);
    std::fs::write(&path, text).expect("a temporary model file");
    path.to_string_lossy().into_owned()
}

#[test]
fn derive_gives_g_from_the_constraints() {
    let path = file("unicycle_constraints.toml", UNICYCLE);
    let d = json(&["derive", &path]);
    assert_eq!(d["kind"], "kinematic");
    assert_eq!(d["inputs"], serde_json::json!(["v1", "v2"]));
    assert_eq!(
        d["G"],
        serde_json::json!([["cos(theta)", "0"], ["sin(theta)", "0"], ["0", "1"]])
    );
    assert_eq!(
        d["xdot"],
        serde_json::json!(["v1*cos(theta)", "v1*sin(theta)", "v2"])
    );
    let text = common::stdout(&["derive", &path]);
    assert!(text.contains("G(q) ="), "{text}");
}

/// eval's G at a point satisfies AᵀG = 0 there, and ẋ = G u; the Jacobian ∂ẋ/∂u is G.
#[test]
fn eval_of_the_car_s_constraints() {
    let path = file("car_constraints.toml", CAR);
    let (theta, phi): (f64, f64) = (0.7, -0.4);
    let q = format!("1,2,{theta},{phi}");
    let j = json(&[
        "eval",
        &path,
        "--q",
        &q,
        "--u",
        "1.5,-0.5",
        "--jacobians",
        "--param",
        "l=2",
    ]);
    let g = matrix(&j["G"]);
    let a = matrix(&j["A"]);
    assert_eq!((g.len(), g[0].len()), (4, 2));
    for c in 0..2 {
        for r in 0..2 {
            let dot: f64 = (0..4).map(|i| a[i][r] * g[i][c]).sum();
            assert!(dot.abs() < 1e-14, "a_{r}^T g_{c} = {dot}");
        }
    }
    let xdot = numbers(&j["xdot"]);
    let want: Vec<f64> = (0..4).map(|i| g[i][0] * 1.5 - g[i][1] * 0.5).collect();
    close(&xdot, &want, 1e-14);
    let dfdu: Vec<f64> = matrix(&j["dfdu"]).concat();
    close(&dfdu, &g.concat(), 1e-14);
    // The front wheel's row with l = 2 at this point: the derived G is feasible for the
    // substituted l, not for the file's 2.5.
    let front = [
        (theta + phi).sin(),
        -(theta + phi).cos(),
        -2.0 * phi.cos(),
        0.0,
    ];
    let dot: f64 = (0..4).map(|i| front[i] * xdot[i]).sum();
    assert!(dot.abs() < 1e-14, "{dot}");
}
