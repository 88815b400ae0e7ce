//! `kinodyn derive` and `kinodyn eval` of the nonholonomic dynamic built-in
//! `unicycle_dynamic` (state (q, v)): eval --json against the SymPy values of
//! `crates/kinodyn/tests/data/golden/unicycle_dynamic.json` (`tools/golden_models.py`),
//! derive's formats, and the flags that do not apply.

mod common;

use common::{flat, golden_dir, kinodyn, list};
use serde_json::Value;

fn golden() -> Value {
    let path = golden_dir().join("unicycle_dynamic.json");
    serde_json::from_str(&std::fs::read_to_string(path).expect("golden data")).expect("JSON")
}

#[test]
fn eval_matches_sympy_at_every_case() {
    let g = golden();
    for case in g["cases"].as_array().expect("cases") {
        let args = [
            "eval".to_string(),
            "unicycle_dynamic".to_string(),
            format!("--q={}", list(&case["q"])),
            format!("--v={}", list(&case["v"])),
            format!("--u={}", list(&case["u"])),
            format!("--qddot={}", list(&case["vdot"])),
            "--jacobians".to_string(),
            "--json".to_string(),
        ];
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = kinodyn(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let got: Value = serde_json::from_slice(&out.stdout).expect("JSON");
        for key in [
            "M", "b", "B", "f", "g", "G", "A", "xdot", "K", "n", "S", "lambda", "tau", "dfdx",
            "dfdu",
        ] {
            let (a, b) = (flat(&got[key]), flat(&case[key]));
            assert_eq!(a.len(), b.len(), "{key}: sizes");
            for (x, y) in a.iter().zip(&b) {
                assert!(
                    (x - y).abs() <= 1e-12 * (1.0 + y.abs()),
                    "{key}: {x} vs {y}"
                );
            }
        }
    }
}

#[test]
fn derive_gives_the_reduced_model_and_the_unreduced_pieces() {
    let out = kinodyn(&["derive", "unicycle_dynamic", "--format", "json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let d: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(d["kind"], "nonholonomic_dynamic");
    assert_eq!(
        d["state"],
        serde_json::json!(["x", "y", "theta", "v", "omega"])
    );
    assert_eq!(d["inputs"], serde_json::json!(["u1", "u2"]));
    // Example 4: M = diag(m, J), b = 0, B = I; λ = −m v ω (the side force of the arc).
    assert_eq!(d["M"], serde_json::json!([["m", "0"], ["0", "J"]]));
    assert_eq!(d["b"], serde_json::json!(["0", "0"]));
    assert_eq!(d["B"], serde_json::json!([["1", "0"], ["0", "1"]]));
    let lambda = kinodyn_sym::parse(d["lambda"][0].as_str().unwrap()).unwrap();
    assert!(kinodyn_sym::equivalent(
        &lambda,
        &kinodyn_sym::parse("-m*v*omega").unwrap()
    ));
    let keys: Vec<&str> = d.as_object().unwrap().keys().map(String::as_str).collect();
    for k in ["K", "n", "S", "A", "G", "f", "g", "xdot", "tau"] {
        assert!(keys.contains(&k), "{k} in {keys:?}");
    }
    for (format, needle) in [
        (
            "rust",
            "pub fn unicycle_dynamic_multipliers(x: &[f64; 9], out: &mut [f64; 1])",
        ),
        (
            "c",
            "void unicycle_dynamic_constrained_mass_matrix(const double *x, double *out)",
        ),
        ("latex", r"\lambda"),
        ("text", "K(q) ="),
    ] {
        let out = kinodyn(&["derive", "unicycle_dynamic", "--format", format]);
        assert!(out.status.success(), "{format}");
        let s = String::from_utf8(out.stdout).unwrap();
        assert!(s.contains(needle), "{format}: {s}");
    }
}

#[test]
fn the_state_is_q_with_v_and_qdot_is_refused() {
    let out = kinodyn(&[
        "eval",
        "unicycle_dynamic",
        "--q",
        "0,0,0",
        "--qdot",
        "1,0,0",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("--qdot") && e.contains("--v"), "{e}");
    let out = kinodyn(&["eval", "unicycle_dynamic", "--q", "0,0,0", "--v", "1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--v"));
    // --param reaches the reduced model: M = diag(2, J).
    let out = kinodyn(&[
        "eval",
        "unicycle_dynamic",
        "--q",
        "0,0,0",
        "--param",
        "m=2",
        "--json",
    ]);
    let got: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(flat(&got["M"]), [2.0, 0.0, 0.0, 0.1]);
    assert!(got.get("lambda").is_none(), "lambda needs --u");
}

#[test]
fn text_titles_name_the_state_q_v() {
    // the reduced model is M(q)v̇ + b(q, v) = B(q)u: its b and τ are functions of
    // (q, v) and the pseudo-accelerations v̇, not of q̇, q̈
    let text = String::from_utf8(kinodyn(&["derive", "unicycle_dynamic"]).stdout).unwrap();
    for title in ["b(q, v) =", "tau(q, v, v_dot) ="] {
        assert!(text.contains(title), "{title}: {text}");
    }
    assert!(!text.contains("q_ddot"), "{text}");
    let latex =
        String::from_utf8(kinodyn(&["derive", "unicycle_dynamic", "--format", "latex"]).stdout)
            .unwrap();
    assert!(latex.contains("b(q, v) &="), "{latex}");
    // a holonomic dynamic model keeps (q, q̇)
    let arm = String::from_utf8(kinodyn(&["derive", "planar_2link"]).stdout).unwrap();
    for title in ["b(q, q_dot) =", "tau(q, q_dot, q_ddot) ="] {
        assert!(arm.contains(title), "{title}: {arm}");
    }
}
