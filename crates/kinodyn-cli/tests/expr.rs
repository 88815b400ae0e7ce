//! The `kinodyn expr` subcommands, run as a user runs them.
//!
//! Printed expressions are checked by parsing them back and evaluating, never by
//! comparing strings, so that the tests hold whatever form the normal form prints.

use kinodyn_sym::{eval, parse};
use serde_json::Value;
use std::process::{Command, Output};

fn kinodyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kinodyn"))
        .args(args)
        .output()
        .expect("the kinodyn binary runs")
}

/// The last line of stdout of a successful run.
fn last_line(args: &[&str]) -> String {
    let out = kinodyn(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).expect("utf-8 output");
    stdout.lines().last().expect("a result line").to_string()
}

/// The JSON object printed by a successful run with `--json`.
fn json(args: &[&str]) -> Value {
    let mut all = args.to_vec();
    all.push("--json");
    serde_json::from_str(&last_line(&all)).expect("one JSON object")
}

fn value_of(text: &str, at: &[(&str, f64)]) -> f64 {
    eval(&parse(text).expect("printed expressions parse back"), at).expect("bound")
}

/// A failed run: (exit code, stderr).
fn failure(args: &[&str]) -> (i32, String) {
    let out = kinodyn(args);
    assert!(!out.status.success(), "{args:?} should fail");
    assert!(out.stdout.is_empty(), "nothing on stdout on failure");
    let stderr = String::from_utf8(out.stderr).expect("utf-8 errors");
    assert!(!stderr.contains("panicked"), "{stderr}");
    (out.status.code().expect("an exit code"), stderr)
}

#[test]
fn version_names_the_package_version() {
    let line = last_line(&["--version"]);
    assert_eq!(line, format!("kinodyn {}", env!("CARGO_PKG_VERSION")));
}

#[test]
fn eval_pythagorean_identity_is_one() {
    let v = last_line(&["expr", "eval", "sin(x)^2+cos(x)^2", "x=0.3"]);
    let v: f64 = v.parse().expect("a number");
    assert!((v - 1.0).abs() < 1e-12, "{v}");
    let j = json(&["expr", "eval", "sin(x)^2+cos(x)^2", "x=0.3"]);
    assert!((j["result"].as_f64().expect("a number") - 1.0).abs() < 1e-12);
    assert_eq!(j["input"], "sin(x)^2+cos(x)^2");
    assert_eq!(j["bindings"]["x"].as_f64(), Some(0.3));
}

#[test]
fn eval_takes_negative_and_constant_expression_values() {
    // -x^2 + y at x = -pi/2, y = -3: −π²/4 − 3.
    let v: f64 = last_line(&["expr", "eval", "-x^2 + y", "x=-pi/2", "y=-3"])
        .parse()
        .expect("a number");
    let want = -std::f64::consts::PI.powi(2) / 4.0 - 3.0;
    assert!((v - want).abs() < 1e-12, "{v} vs {want}");
}

#[test]
fn diff_of_cube_is_three_x_squared() {
    let d = last_line(&["expr", "diff", "x^3", "x"]);
    for x in [-1.7, 0.0, 0.4, 2.5] {
        assert!(
            (value_of(&d, &[("x", x)]) - 3.0 * x * x).abs() < 1e-12,
            "{d} at {x}"
        );
    }
    let j = json(&["expr", "diff", "x^3", "x"]);
    assert_eq!(j["var"], "x");
    assert_eq!(j["input"], "x^3");
    let d = j["result"].as_str().expect("an expression string");
    assert!((value_of(d, &[("x", 1.3)]) - 3.0 * 1.3 * 1.3).abs() < 1e-12);
}

#[test]
fn diff_substitutes_bindings_after_differentiating() {
    // ∂(m g l cos q)/∂q = −m g l sin q, at m = 2, l = 1/2, symbolic g.
    let d = last_line(&["expr", "diff", "m*g*l*cos(q)", "q", "m=2", "l=1/2"]);
    let (g, q) = (9.81, 0.7);
    assert!(
        (value_of(&d, &[("g", g), ("q", q)]) + g * q.sin()).abs() < 1e-12,
        "{d}"
    );
}

#[test]
fn simplify_keeps_the_value() {
    let e = "sin(q1)^2 + cos(q1)^2 + l*q1";
    let s = last_line(&["expr", "simplify", e]);
    for q1 in [-2.0, 0.1, 1.9] {
        assert!(
            (value_of(&s, &[("q1", q1), ("l", 0.7)]) - (1.0 + 0.7 * q1)).abs() < 1e-12,
            "{s}"
        );
    }
    let j = json(&["expr", "simplify", e, "l=2"]);
    let s = j["result"].as_str().expect("an expression string");
    assert!((value_of(s, &[("q1", 0.5)]) - 2.0).abs() < 1e-12, "{s}");
    assert_eq!(j["bindings"]["l"], "2");
}

#[test]
fn latex_prints_one_line_naming_the_function_and_symbol() {
    let l = last_line(&["expr", "latex", "sin(theta)/2"]);
    assert!(l.contains("\\sin") && l.contains("\\theta"), "{l}");
    let j = json(&["expr", "latex", "sin(theta)/2"]);
    assert_eq!(j["result"].as_str(), Some(l.as_str()));
}

#[test]
fn syntax_error_shows_the_column_with_a_caret() {
    let (code, err) = failure(&["expr", "eval", "2*(x + ", "x=1"]);
    assert_eq!(code, 2);
    assert!(err.contains("column 8"), "{err}");
    let caret_line = err.lines().find(|l| l.trim() == "^").expect("a caret line");
    let expr_line = err
        .lines()
        .find(|l| l.trim() == "2*(x +")
        .expect("the expression echoed");
    // The caret sits one past the expression's last character, where input ended.
    assert_eq!(
        caret_line.find('^'),
        Some(expr_line.find("2*(").expect("start") + 7)
    );
}

#[test]
fn unknown_function_is_named() {
    let (code, err) = failure(&["expr", "simplify", "foo(x) + 1"]);
    assert_eq!(code, 2);
    assert!(err.contains("unknown function `foo`"), "{err}");
    assert!(err.contains("column 1"), "{err}");
}

#[test]
fn diff_without_var_is_a_usage_error() {
    let (code, err) = failure(&["expr", "diff", "x^3"]);
    assert_eq!(code, 2);
    assert!(err.contains("VAR"), "{err}");
}

#[test]
fn diff_var_must_be_a_name() {
    let (code, err) = failure(&["expr", "diff", "x^3", "2x"]);
    assert_eq!(code, 2);
    assert!(err.contains("`2x` is not a variable name"), "{err}");
}

#[test]
fn eval_names_the_unbound_symbol() {
    let (code, err) = failure(&["expr", "eval", "x + l2*y", "x=1", "y=2"]);
    assert_eq!(code, 2);
    assert!(err.contains("`l2`"), "{err}");
}

#[test]
fn bad_bindings_are_rejected() {
    let (code, err) = failure(&["expr", "eval", "x", "x=1+"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("value of `x`") && err.contains("column 5"),
        "{err}"
    );
    let (_, err) = failure(&["expr", "eval", "x", "x=y"]);
    assert!(err.contains("`y`"), "{err}");
    let (_, err) = failure(&["expr", "eval", "x", "x=1", "x=2"]);
    assert!(err.contains("more than once"), "{err}");
    let (_, err) = failure(&["expr", "eval", "x", "x"]);
    assert!(err.contains("NAME=VALUE"), "{err}");
}

#[test]
fn hostile_input_never_panics() {
    for e in [
        "",
        ")",
        "((((",
        "1/0",
        "2^100000000",
        "x $ y",
        "atan2(x)",
        "é+1",
        "\t\n",
    ] {
        let (code, _) = failure(&["expr", "simplify", e]);
        assert_eq!(code, 2, "{e:?}");
    }
    let deep = "(".repeat(5000);
    assert_eq!(failure(&["expr", "eval", &deep]).0, 2);
}

#[test]
fn eval_off_the_domain_or_overflowing_is_an_error() {
    // sqrt(-1) and log(0) have no real finite value; 10³⁰⁸·10 overflows
    for e in ["sqrt(-1)", "log(0)", "1e308*10", "1/x"] {
        let (code, err) = failure(&["expr", "eval", e, "x=0"]);
        assert_eq!(code, 1, "{e}: {err}");
        assert!(err.contains("no finite value"), "{e}: {err}");
    }
    // next to the edge of the domain the value is printed
    assert_eq!(last_line(&["expr", "eval", "log(x)", "x=1"]), "0");
}

#[test]
fn eval_reads_seventeen_digit_decimals_as_the_nearest_double() {
    // 0.45931089285988813 has a 56-bit numerator over 10^17: dividing the numerator
    // rounded to a double by 10^17 gives the double above, 0.4593108928598882
    let text = "0.45931089285988813";
    let want: f64 = text.parse().expect("a decimal");
    assert_eq!(want.to_bits(), 0x3FDD_6559_83E1_E7E8);
    let binding = format!("x={text}");
    assert_eq!(last_line(&["expr", "eval", "x", &binding]), text);
    // the JSON numbers are read as text: serde_json's default float parser is not
    // correctly rounded either (it can read this one as the double above)
    let line = last_line(&["expr", "eval", "x", &binding, "--json"]);
    let j: Value = serde_json::from_str(&line).expect("one JSON object");
    assert!(
        j["result"].is_number() && j["bindings"]["x"].is_number(),
        "{line}"
    );
    for key in ["\"x\":", "\"result\":"] {
        let at = line.find(key).expect("the key") + key.len();
        let number: String = line[at..]
            .chars()
            .take_while(|c| c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '-' | '+'))
            .collect();
        assert_eq!(
            number.parse::<f64>().map(f64::to_bits),
            Ok(want.to_bits()),
            "{line}"
        );
    }
    assert_eq!(last_line(&["expr", "eval", text]), text);
}
