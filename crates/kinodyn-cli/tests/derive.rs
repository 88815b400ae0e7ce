//! `kinodyn derive` of the kinematic models: the text layout (snapshots), and the JSON,
//! LaTeX and code forms, each checked by an independent route (expressions parsed back
//! and evaluated against the closed form; LaTeX environments balanced).

mod common;

use common::{json, stdout};
use kinodyn_sym::{eval, parse};
use serde_json::Value;

fn value(v: &Value, at: &[(&str, f64)]) -> f64 {
    let text = v.as_str().expect("an expression string");
    eval(&parse(text).expect("printed expressions parse back"), at).expect("bound")
}

#[test]
fn text_of_the_unicycle() {
    insta::assert_snapshot!(stdout(&["derive", "unicycle"]));
}

#[test]
fn text_of_the_rear_wheel_car() {
    insta::assert_snapshot!(stdout(&["derive", "car_rwd"]));
}

#[test]
fn json_has_kind_state_inputs_and_expressions() {
    let j = json(&["derive", "car_rwd"]);
    assert_eq!(j["kind"], "kinematic");
    assert_eq!(j["state"], serde_json::json!(["x", "y", "theta", "phi"]));
    assert_eq!(j["inputs"], serde_json::json!(["v", "omega"]));
    let keys: Vec<&String> = j.as_object().expect("an object").keys().collect();
    assert_eq!(
        keys,
        ["kind", "state", "inputs", "f", "g", "G", "A", "xdot"]
    );
    let (theta, phi, l, v, omega): (f64, f64, f64, f64, f64) = (0.4, -0.7, 1.3, 2.0, 0.25);
    let at = [
        ("theta", theta),
        ("phi", phi),
        ("l", l),
        ("v", v),
        ("omega", omega),
    ];
    let want = [v * theta.cos(), v * theta.sin(), v * phi.tan() / l, omega];
    for (i, w) in want.iter().enumerate() {
        assert!(
            (value(&j["xdot"][i], &at) - w).abs() < 1e-14,
            "{}",
            j["xdot"][i]
        );
    }
    assert!((value(&j["G"][2][0], &at) - phi.tan() / l).abs() < 1e-15);
}

#[test]
fn param_values_are_substituted() {
    let j = json(&["derive", "car_rwd", "--param", "l=2"]);
    let at = [("phi", 0.3), ("v", 1.5)];
    assert!((value(&j["xdot"][2], &at) - 1.5 * 0.3f64.tan() / 2.0).abs() < 1e-15);
    let text = stdout(&["derive", "car_rwd", "--param", "l=2"]);
    assert!(text.contains("tan(phi)/2"), "{text}");
}

#[test]
fn jacobians_of_the_differential_drive() {
    let j = json(&["derive", "differential_drive", "--jacobians"]);
    let (theta, r, b): (f64, f64, f64) = (0.9, 0.05, 0.3);
    let (wr, wl) = (2.0, -1.0);
    let at = [
        ("theta", theta),
        ("r", r),
        ("b", b),
        ("omega_r", wr),
        ("omega_l", wl),
    ];
    // ∂ẋ/∂θ = −r(ω_r + ω_l)/2 sin θ, ∂ẏ/∂θ = r(ω_r + ω_l)/2 cos θ.
    let v = r * (wr + wl) / 2.0;
    assert!((value(&j["dfdx"][0][2], &at) + v * theta.sin()).abs() < 1e-15);
    assert!((value(&j["dfdx"][1][2], &at) - v * theta.cos()).abs() < 1e-15);
    assert!((value(&j["dfdu"][2][1], &at) + r / b).abs() < 1e-15);
}

#[test]
fn latex_is_one_balanced_block() {
    for model in ["unicycle", "car_rwd", "car_fwd", "differential_drive"] {
        let t = stdout(&["derive", model, "--format", "latex", "--jacobians"]);
        assert_eq!(t.matches("\\begin{aligned}").count(), 1);
        assert_eq!(t.matches("\\end{aligned}").count(), 1);
        assert_eq!(
            t.matches("\\begin{bmatrix}").count(),
            t.matches("\\end{bmatrix}").count()
        );
        let body: String = t.lines().filter(|l| !l.starts_with('%')).collect();
        let depth = body.chars().try_fold(0i32, |d, c| {
            let d = d + i32::from(c == '{') - i32::from(c == '}');
            (d >= 0).then_some(d)
        });
        assert_eq!(depth, Some(0), "{t}");
        assert!(t.contains("G(q) &= \\begin{bmatrix}"), "{t}");
    }
    let t = stdout(&["derive", "unicycle", "--format", "latex"]);
    assert!(t.contains("v \\cos\\left(\\theta\\right)"), "{t}");
}

#[test]
fn code_has_one_function_per_object() {
    let rust = stdout(&["derive", "car_rwd", "--format", "rust"]);
    for f in ["f", "g", "kinematics_g", "pfaffian"] {
        assert!(
            rust.contains(&format!(
                "pub fn car_rwd_{f}(x: &[f64; 6], out: &mut [f64; "
            )),
            "{f}: {rust}"
        );
    }
    // xdot reads the state, the inputs v and ω, then the parameters l and φ_max.
    assert!(
        rust.contains("pub fn car_rwd_xdot(x: &[f64; 8], out: &mut [f64; 4])"),
        "{rust}"
    );
    assert!(rust.contains("/// - `x[4]`: v"), "{rust}");
    let c = stdout(&["derive", "car_rwd", "--format", "c", "--param", "l=2"]);
    assert!(
        c.contains("void car_rwd_xdot(const double *x, double *out)"),
        "{c}"
    );
    assert_eq!(c.matches("#include <math.h>").count(), 1);
    // With l given, the functions no longer read it.
    assert!(!c.contains(": l\n"), "{c}");
}

#[test]
fn constraints_without_g_derive_it() {
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("constraints_only.toml");
    std::fs::write(
        &path,
        "[coordinates]\nx = {}\ny = {}\ntheta = { kind = \"angle\" }\n[constraints]\npfaffian = [[\"sin(theta)\", \"-cos(theta)\", 0]]\n",
    )
    .expect("a temporary file");
    let d = common::json(&["derive", path.to_str().expect("a UTF-8 path")]);
    assert_eq!(
        d["G"],
        serde_json::json!([["cos(theta)", "0"], ["sin(theta)", "0"], ["0", "1"]])
    );
}

#[test]
fn prefix_names_every_generated_function_and_a_bad_one_is_refused() {
    let c = stdout(&["derive", "pendulum", "--format", "c", "--prefix", "arm_1"]);
    for f in ["mass_matrix", "b", "dmass_dq", "xdot_cholesky"] {
        assert!(
            c.contains(&format!(" arm_1_{f}(const double *x")),
            "{f}: {c}"
        );
    }
    assert!(!c.contains("pendulum_"), "{c}");
    let h = stdout(&[
        "derive", "pendulum", "--format", "c-header", "--prefix", "arm_1",
    ]);
    assert!(h.contains("#ifndef KINODYN_arm_1_H"), "{h}");
    assert!(
        h.contains("int arm_1_xdot_cholesky(const double *x, const double *u, const double *p, double *out);"),
        "{h}"
    );
    for bad in ["1arm", "arm_", "a__b", "a-b", "", "_a"] {
        let (code, err) =
            common::failure(&["derive", "pendulum", "--format", "rust", "--prefix", bad]);
        assert_eq!(code, 2, "{bad:?}");
        assert!(err.contains("--prefix"), "{bad:?}: {err}");
    }
    let (code, err) = common::failure(&["derive", "pendulum", "--prefix", "arm"]);
    assert_eq!(code, 2);
    assert!(err.contains("--prefix"), "{err}");
}
