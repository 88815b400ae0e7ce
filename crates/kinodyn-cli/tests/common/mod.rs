//! Running the `kinodyn` binary as a user runs it.

#![allow(dead_code)]

pub mod compile;

use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};

/// The folder of the SymPy reference values (`tools/golden_models.py`), one JSON
/// file per built-in model and variant.
pub fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../kinodyn/tests/data/golden")
}

/// A vector of numbers written as a command-line list, every digit kept.
pub fn list(v: &Value) -> String {
    let xs: Vec<String> = v
        .as_array()
        .expect("a vector")
        .iter()
        .map(|x| format!("{:.17e}", x.as_f64().expect("a number")))
        .collect();
    xs.join(",")
}

/// Every number of a nested array, row by row.
pub fn flat(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(xs) => xs.iter().flat_map(flat).collect(),
        Value::Number(x) => vec![x.as_f64().expect("finite")],
        other => panic!("not a number: {other}"),
    }
}

/// Runs `kinodyn` with `args`.
pub fn kinodyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kinodyn"))
        .args(args)
        .output()
        .expect("the kinodyn binary runs")
}

/// The stdout of a successful run.
pub fn stdout(args: &[&str]) -> String {
    let out = kinodyn(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8 output")
}

/// The one JSON object printed by a successful run (`--json` is added).
pub fn json(args: &[&str]) -> Value {
    let mut all = args.to_vec();
    all.push("--json");
    let text = stdout(&all);
    assert_eq!(text.lines().count(), 1, "one line of JSON: {text}");
    serde_json::from_str(&text).expect("one JSON object")
}

/// A failed run: (exit code, stderr), checking that nothing went to stdout and that
/// nothing panicked.
pub fn failure(args: &[&str]) -> (i32, String) {
    let out = kinodyn(args);
    assert!(!out.status.success(), "{args:?} should fail");
    assert!(out.stdout.is_empty(), "nothing on stdout on failure");
    let stderr = String::from_utf8(out.stderr).expect("utf-8 errors");
    assert!(!stderr.contains("panicked"), "{stderr}");
    (out.status.code().expect("an exit code"), stderr)
}

/// The numbers of a JSON array.
pub fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

/// The rows of a JSON matrix of numbers.
pub fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .expect("an array of rows")
        .iter()
        .map(numbers)
        .collect()
}

/// Asserts |a − b| ≤ tol elementwise.
pub fn close(a: &[f64], b: &[f64], tol: f64) {
    assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
    for (x, y) in a.iter().zip(b) {
        assert!((x - y).abs() <= tol, "{a:?} vs {b:?}");
    }
}

/// A file in the temporary directory, unique to this test process and name.
pub fn temp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("kinodyn_sim_{}_{name}", std::process::id()))
}

/// The pendulum's energy E = ½ m l² q̇² − m g l cos q (J), m = 1, g = 9.81.
pub fn pendulum_energy(l: f64, x: &[f64]) -> f64 {
    0.5 * l * l * x[1] * x[1] - 9.81 * l * x[0].cos()
}

/// The last sample of a trajectory's column `name`.
pub fn last(j: &Value, name: &str) -> f64 {
    let states: Vec<&str> = j["states"]
        .as_array()
        .expect("states")
        .iter()
        .map(|s| s.as_str().expect("name"))
        .collect();
    let i = states.iter().position(|s| *s == name).expect("a state");
    *matrix(&j["x"])
        .last()
        .expect("samples")
        .get(i)
        .expect("entry")
}
