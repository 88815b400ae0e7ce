//! Odd inputs give an error naming the flag with exit code 2, never a panic, a
//! hang or a silent non-number.

mod common;

use common::failure;

#[test]
fn simulate_refuses_runs_too_long_to_record() {
    // tf/dt = 10³⁰⁰ samples (dopri5 output spacing) or steps (rk4)
    for method in ["dopri5", "rk4"] {
        let (code, e) = failure(&[
            "simulate", "pendulum", "--x0", "0.1,0", "--tf", "1", "--dt", "1e-300", "--method",
            method,
        ]);
        assert_eq!(code, 2, "{e}");
        assert!(e.contains("--dt 1e-300") && e.contains("1.000e300"), "{e}");
    }
    // 10⁸ samples are over the bound of 10⁷
    let (code, e) = failure(&[
        "simulate", "pendulum", "--x0", "0.1,0", "--tf", "1", "--dt", "1e-8",
    ]);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("1.000e8"), "{e}");
}

#[test]
fn simulate_refuses_a_batch_too_large_to_hold() {
    let (code, e) = failure(&[
        "simulate",
        "pendulum",
        "--x0",
        "0.1,0",
        "--tf",
        "1",
        "--batch",
        "18446744073709551615",
        "--vary",
        "q=0..1",
    ]);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--batch 18446744073709551615"), "{e}");
}

#[test]
fn eval_refuses_values_that_overflow() {
    // τ = m l² q̈ + m g l sin q = 10 · 1 · 10³⁰⁸ overflows to inf
    let (code, e) = failure(&[
        "eval", "pendulum", "--q", "0", "--qdot", "0", "--qddot", "1e308", "--param", "m=10",
        "--json",
    ]);
    assert_eq!(code, 1, "{e}");
    assert!(e.contains("`tau` is not finite"), "{e}");
    // the reduced model of the nonholonomic unicycle: τ = M v̇ + b
    let (code, e) = failure(&[
        "eval",
        "unicycle_dynamic",
        "--q",
        "0,0,0",
        "--qddot",
        "1e308,0",
        "--param",
        "m=10",
    ]);
    assert_eq!(code, 1, "{e}");
    assert!(e.contains("`tau` is not finite"), "{e}");
    // a large finite value is printed in exponent form, not as 300 digits
    let out = common::stdout(&[
        "eval", "pendulum", "--q", "0", "--qdot", "0", "--qddot", "1e300",
    ]);
    assert!(out.contains("q_ddot = 1e300"), "{out}");
    assert!(out.contains("[ 1e300 ]"), "{out}");
}

#[test]
fn analyze_refuses_a_linearization_that_overflows() {
    // a pole mass of 10³⁰⁸ kg overflows M⁻¹'s entries at the upright point
    let (code, e) = failure(&[
        "analyze",
        "cart_pole",
        "--at",
        "theta=0",
        "--param",
        "mp=1e308",
        "--json",
    ]);
    assert_eq!(code, 1, "{e}");
    assert!(
        e.contains("linearization at --at theta=0 is not finite"),
        "{e}"
    );
    // large finite entries are printed in exponent form: at phi = π/2 the car's
    // tan(phi)/l is about 6.5e15
    let out = common::stdout(&[
        "analyze",
        "car_rwd",
        "--variant",
        "dynamic",
        "--at",
        "phi=1.5707963267948966,v=1",
    ]);
    assert!(out.contains("e15") || out.contains("e16"), "{out}");
    assert!(!out.contains("106683751524542851650951214792704"), "{out}");
}

#[test]
fn a_parameter_that_makes_a_denominator_zero_is_bad_input() {
    // G₃₁ = tan(φ)/l: with l = 0 the car has no kinematics to derive, evaluate or steer.
    for args in [
        &["derive", "car_rwd", "--param", "l=0"][..],
        &["eval", "car_rwd", "--q", "0,0,0.1,0", "--param", "l=0"][..],
    ] {
        let (code, e) = failure(args);
        assert_eq!(code, 2, "{args:?}: {e}");
        // The report wraps its lines: compare the words.
        let e = e
            .split_whitespace()
            .filter(|w| *w != "│" && *w != "×")
            .collect::<Vec<_>>()
            .join(" ");
        assert!(
            e.contains("kinematics.G[2][0]") && e.contains("l = 0"),
            "{args:?}: {e}"
        );
        assert!(!e.contains("tan(phi)/0"), "{e}");
    }
}

/// A model of one coordinate x with V = (1 + 2x)^n, written to a temporary file.
fn power_potential(n: u32) -> std::path::PathBuf {
    let path = common::temp(&format!("power_potential_{n}.toml"));
    let text = format!(
        "format = 1\nname = \"power{n}\"\n\n[coordinates]\nx = {{ kind = \"length\", unit = \"m\" }}\n\n\
         [inputs]\nnames = [\"f\"]\n\n[dynamics]\nmass_matrix = [[\"1\"]]\n\
         potential = \"(1 + 2*x)^{n}\"\ninput_matrix = [[1]]\n"
    );
    std::fs::write(&path, text).expect("a temporary model file");
    path
}

#[test]
fn eval_and_simulate_report_an_expanded_power_whose_coefficients_overflow() {
    // b = ∂V/∂x = 2n (1 + 2x)^(n−1), expanded: at n = 100 its coefficients C(99, k) 2^k
    // stay below 3^99 and the value is 200 · 1.2^99 at x = 0.1.
    let moderate = power_potential(100);
    let j = common::json(&["eval", moderate.to_str().unwrap(), "--q", "0.1"]);
    let b = common::numbers(&j["b"])[0];
    let exact = 200.0 * 1.2f64.powi(99);
    assert!((b - exact).abs() <= 1e-9 * exact, "{b} vs {exact}");
    // At n = 800 the coefficients C(799, k) 2^k pass 10^308: the expanded b is not a
    // number in floating point, though 1600 · 1.2^799 is. eval refuses it, naming the
    // object, with exit 1 ...
    let large = power_potential(800);
    let path = large.to_str().unwrap();
    for x in ["0", "0.1", "-0.1"] {
        let (code, e) = failure(&["eval", path, "--q", x]);
        assert_eq!(code, 1, "{e}");
        assert!(e.contains("`b` is not finite at this point"), "{e}");
    }
    // ... and simulate ends its run with the status non_finite, also exit 1.
    let out = common::kinodyn(&["simulate", path, "--x0", "0.1,0", "--tf", "1"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("non_finite"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let _ = std::fs::remove_file(&moderate);
    let _ = std::fs::remove_file(&large);
}
