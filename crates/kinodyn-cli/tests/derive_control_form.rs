//! `derive` of dynamic models: f and g factored (the key `control_form`), written out
//! with `--explicit-inverse` (checked against `eval`'s compiled f and g at random
//! states, each expression string evaluated by `expr eval`), the flag's error for
//! n > 3, and the generated C code compiled by `cc` where one exists.

mod common;

use common::{failure, json, matrix, numbers, stdout};
use serde_json::Value;

fn value(expr: &str, at: &[String]) -> f64 {
    let mut args = vec!["expr", "eval", expr];
    args.extend(at.iter().map(String::as_str));
    stdout(&args)
        .lines()
        .last()
        .expect("a value")
        .trim()
        .parse()
        .expect("a number")
}

fn flat(v: &Value) -> Vec<&str> {
    match v {
        Value::Array(xs) => xs.iter().flat_map(flat).collect(),
        Value::String(s) => vec![s.as_str()],
        other => panic!("not an expression string: {other}"),
    }
}

#[test]
fn explicit_f_and_g_agree_with_eval() {
    let states: [(&str, &str, &str); 4] = [
        ("planar_2link", "0.7,-1.3", "0.4,2.1"),
        ("planar_2link", "-2.9,0.35", "-1.5,0.2"),
        ("boat", "0.5,-2,1.2", "1.1,-0.7,0.3"),
        ("cart_pole", "0.3,2.5", "-0.8,1.9"),
    ];
    for (model, q, qdot) in states {
        let d = json(&["derive", model, "--explicit-inverse"]);
        assert!(d.get("control_form").is_none(), "{model}: written out");
        let e = json(&["eval", model, "--q", q, "--qdot", qdot]);
        let names: Vec<String> = d["state"]
            .as_array()
            .expect("state names")
            .iter()
            .map(|s| s.as_str().expect("a name").to_string())
            .collect();
        let mut at: Vec<String> = names
            .iter()
            .zip(q.split(',').chain(qdot.split(',')))
            .map(|(n, v)| format!("{n}={v}"))
            .collect();
        let params = json(&["show", model]);
        for p in params["parameters"].as_array().expect("parameters") {
            at.push(format!("{}={}", p["name"].as_str().unwrap(), p["value"]));
        }
        for key in ["f", "g"] {
            let got: Vec<f64> = flat(&d[key]).iter().map(|s| value(s, &at)).collect();
            let want = if key == "f" {
                numbers(&e[key])
            } else {
                matrix(&e[key]).concat()
            };
            assert_eq!(got.len(), want.len(), "{model} {key}");
            for (g, w) in got.iter().zip(&want) {
                assert!(
                    (g - w).abs() < 1e-9 * (1.0 + w.abs()),
                    "{model} {key}: {g} vs {w}"
                );
            }
        }
    }
}

#[test]
fn f_and_g_are_factored_without_the_flag() {
    let d = json(&["derive", "acrobot"]);
    assert!(d.get("f").is_none() && d.get("g").is_none());
    let c = &d["control_form"];
    assert_eq!(
        c["f"],
        serde_json::json!(["q1_dot", "q2_dot", "-(M^-1 b)_1", "-(M^-1 b)_2"])
    );
    assert_eq!(c["g"][3], serde_json::json!(["(M^-1 B)_2,1"]));
    let text = stdout(&["derive", "acrobot"]);
    assert!(
        text.contains("f(x) = (q_dot, -M(q)^-1 b(q, q_dot))"),
        "{text}"
    );
    let latex = stdout(&["derive", "acrobot", "--format", "latex"]);
    assert_eq!(latex.matches("\\begin{aligned}").count(), 2, "{latex}");
}

#[test]
fn explicit_inverse_beyond_three_coordinates_names_the_flag() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../kinodyn/tests/data/models/two_arms.toml"
    );
    let (code, err) = failure(&["derive", path, "--explicit-inverse"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--explicit-inverse") && err.contains("n = 4"),
        "{err}"
    );
    let (code, err) = failure(&["derive", "unicycle", "--explicit-inverse"]);
    assert_eq!(code, 2);
    assert!(err.contains("--explicit-inverse"), "{err}");
}

#[test]
fn generated_c_code_compiles() {
    let Some(cc) = ["cc", "gcc", "clang"].into_iter().find(|c| {
        std::process::Command::new(c)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    }) else {
        println!("skipped: no C compiler (cc, gcc, clang) on PATH");
        return;
    };
    for args in [
        vec!["derive", "planar_2link", "--format", "c"],
        vec![
            "derive",
            "boat",
            "--format",
            "c",
            "--explicit-inverse",
            "--jacobians",
        ],
        vec![
            "derive",
            "car_rwd",
            "--variant",
            "dynamic",
            "--format",
            "c",
            "--jacobians",
        ],
    ] {
        let code = stdout(&args);
        for f in ["mass_matrix", "b(", "input_matrix"] {
            assert!(code.contains(f) || args[1] == "car_rwd", "{args:?}: {f}");
        }
        if args[1] != "car_rwd" {
            for f in ["dmass_dq", "db_dx", "dinput_matrix_dq"] {
                assert!(code.contains(f), "{args:?}: {f}");
            }
        }
        let dir = std::env::temp_dir();
        let src = dir.join(format!("kinodyn_{}_{}.c", args[1], std::process::id()));
        let obj = src.with_extension("o");
        std::fs::write(&src, &code).expect("a temporary C file");
        let out = std::process::Command::new(cc)
            .args(["-std=c99", "-Wall", "-Werror", "-c"])
            .arg(&src)
            .arg("-o")
            .arg(&obj)
            .output()
            .expect("cc runs");
        let _ = std::fs::remove_file(&src);
        let _ = std::fs::remove_file(&obj);
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}
