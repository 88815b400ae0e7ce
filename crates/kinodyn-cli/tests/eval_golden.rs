//! `kinodyn eval --json` of every dynamic built-in model, and of every dynamic
//! extension (`--variant dynamic`), against the values of an independent route: SymPy's LagrangesMethod, by `tools/golden_models.py`, stored in
//! `crates/kinodyn/tests/data/golden/`.

mod common;

use common::{flat, golden_dir, list};
use serde_json::Value;
use std::process::Command;

fn assert_close(what: &str, got: &Value, want: &Value) {
    let (g, w) = (flat(got), flat(want));
    assert_eq!(g.len(), w.len(), "{what}: sizes");
    for (i, (a, b)) in g.iter().zip(&w).enumerate() {
        assert!(
            (a - b).abs() <= 1e-9 * (1.0 + b.abs()),
            "{what}[{i}]: {a} vs {b}"
        );
    }
}

#[test]
fn eval_of_every_dynamic_model_matches_sympy() {
    let mut checked = 0;
    for entry in std::fs::read_dir(golden_dir()).expect("golden data") {
        let path = entry.expect("a file").path();
        let golden: Value =
            serde_json::from_str(&std::fs::read_to_string(&path).expect("readable")).expect("JSON");
        if golden["kind"] != "dynamic" {
            continue;
        }
        let model = golden["model"].as_str().expect("a model name");
        for case in golden["cases"].as_array().expect("cases") {
            let mut args = vec![
                "eval".to_string(),
                model.to_string(),
                format!("--q={}", list(&case["q"])),
                format!("--qdot={}", list(&case["qdot"])),
                format!("--u={}", list(&case["u"])),
                format!("--qddot={}", list(&case["qddot"])),
                "--jacobians".to_string(),
                "--json".to_string(),
            ];
            if let Some(v) = golden["variant"].as_str() {
                args.push(format!("--variant={v}"));
            }
            let out = Command::new(env!("CARGO_BIN_EXE_kinodyn"))
                .args(&args)
                .output()
                .expect("runs");
            assert!(
                out.status.success(),
                "{args:?}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            let got: Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
            for key in [
                "M", "b", "B", "C", "gravity", "f", "g", "xdot", "tau", "dfdx", "dfdu",
            ] {
                assert_close(&format!("{} {key}", path.display()), &got[key], &case[key]);
            }
            checked += 1;
        }
    }
    assert!(checked >= 18, "only {checked} cases checked");
}

#[test]
fn eval_of_every_dynamic_extension_matches_sympy() {
    let mut checked = 0;
    for entry in std::fs::read_dir(golden_dir()).expect("golden data") {
        let path = entry.expect("a file").path();
        let golden: Value =
            serde_json::from_str(&std::fs::read_to_string(&path).expect("readable")).expect("JSON");
        if golden["kind"] != "dynamic_extension" {
            continue;
        }
        let model = golden["model"].as_str().expect("a model name");
        let variant = golden["variant"].as_str().expect("a variant");
        for case in golden["cases"].as_array().expect("cases") {
            let args = vec![
                "eval".to_string(),
                model.to_string(),
                format!("--variant={variant}"),
                format!("--q={}", list(&case["q"])),
                format!("--v={}", list(&case["v"])),
                format!("--u={}", list(&case["u"])),
                "--jacobians".to_string(),
                "--json".to_string(),
            ];
            let out = Command::new(env!("CARGO_BIN_EXE_kinodyn"))
                .args(&args)
                .output()
                .expect("runs");
            assert!(
                out.status.success(),
                "{args:?}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            let got: Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
            for key in ["G", "f", "g", "xdot", "dfdx", "dfdu"] {
                assert_close(&format!("{} {key}", path.display()), &got[key], &case[key]);
            }
            checked += 1;
        }
    }
    // unicycle, differential_drive, car_rwd, car_fwd: 4 files × 3 cases
    assert_eq!(checked, 12);
}
