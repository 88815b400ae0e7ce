//! `kinodyn analyze` of a constraint set that is partly integrable: a unicycle that
//! also climbs a ramp, q = (x, y, θ, z), with the rolling constraint
//! (sin θ, −cos θ, 0, 0) (nonholonomic) and a second row that is ∇h for
//! h = z + θ²/2 (exact), or that row times 1 + z² (integrable, not exact).
//!
//! By hand: G = [(cos θ, sin θ, 0, 0), (0, 0, 1, −θ)] spans the null space of both
//! rows, and [g₁, g₂] = (sin θ, −cos θ, 0, 0) is the one new direction, so
//! dim Δ̄ = 3 of 4: growth (2, 3), one holonomic and one nonholonomic constraint, not
//! controllable (the motion stays on the level set of h).

mod common;

use common::{json, stdout};

fn model(second_row: &str) -> String {
    format!(
        r#"format = 1
name = "unicycle_on_a_ramp"

[coordinates]
x = {{}}
y = {{}}
theta = {{ kind = "angle" }}
z = {{}}

[constraints]
pfaffian = [["sin(theta)", "-cos(theta)", 0, 0], {second_row}]
"#
    )
}

fn analyze(name: &str, text: &str) -> serde_json::Value {
    let path = std::env::temp_dir().join(format!("kinodyn_{name}_{}.toml", std::process::id()));
    std::fs::write(&path, text).expect("a temporary model file");
    let j = json(&["analyze", path.to_str().expect("a UTF-8 path")]);
    let _ = std::fs::remove_file(&path);
    j
}

fn value(expr: &str, at: &[&str]) -> f64 {
    let mut args = vec!["expr", "eval", expr];
    args.extend_from_slice(at);
    stdout(&args)
        .lines()
        .last()
        .expect("a value")
        .trim()
        .parse()
        .expect("a number")
}

fn assert_counts_of_the_set(j: &serde_json::Value) {
    assert_eq!(j["holonomic_count"], 1);
    assert_eq!(j["nonholonomic_count"], 1);
    assert_eq!(j["growth_vector"], serde_json::json!([2, 3]));
    assert_eq!(j["degree_of_nonholonomy"], 2);
    assert_eq!(j["controllable"], false);
}

#[test]
fn one_exact_and_one_nonholonomic_row() {
    let j = analyze("ramp_exact", &model(r#"[0, 0, "theta", 1]"#));
    assert_counts_of_the_set(&j);
    let rows = j["constraints"].as_array().expect("constraints");
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0]["class"], "nonholonomic");
    assert!(rows[0].get("h").is_none());
    assert_eq!(rows[1]["class"], "exact");
    assert_eq!(rows[1]["row"], 2);
    // h is z + θ²/2 up to a constant: compare differences.
    let h = rows[1]["h"].as_str().expect("h of the exact row");
    let at = |theta: f64, z: f64| {
        let (t, zz) = (format!("theta={theta}"), format!("z={z}"));
        value(h, &["x=0.3", "y=-1.1", &t, &zz])
    };
    for (theta, z) in [(0.7, -0.4), (-2.1, 1.5), (3.0, 0.25)] {
        let want = z + theta * theta / 2.0;
        let got = at(theta, z) - at(0.0, 0.0);
        assert!(
            (got - want).abs() < 1e-12,
            "h({theta}, {z}): {got} vs {want}"
        );
    }
}

#[test]
fn one_integrable_and_one_nonholonomic_row() {
    // (0, 0, θ(1 + z²), 1 + z²) = (1 + z²)∇h: integrable, and not exact since
    // ∂a₃/∂z = 2θz ≠ ∂a₄/∂θ = 0.
    let j = analyze(
        "ramp_integrable",
        &model(r#"[0, 0, "theta*(1 + z^2)", "1 + z^2"]"#),
    );
    assert_counts_of_the_set(&j);
    let rows = j["constraints"].as_array().expect("constraints");
    assert_eq!(rows[0]["class"], "nonholonomic");
    assert_eq!(rows[1]["class"], "integrable");
    assert!(rows[1].get("h").is_none());
}
