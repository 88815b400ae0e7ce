//! `kinodyn simulate` failures: the statuses that end a run with its trajectory so
//! far, and the errors naming the flag of bad input.

mod common;

use common::{failure, kinodyn, matrix, numbers, temp};
use serde_json::Value;

#[test]
fn non_finite_input_ends_the_run_with_its_trajectory_written() {
    // u = sqrt(0.5 − t) is NaN past t = 0.5: RK4's step from 0.5 has a stage at 0.55
    let path = temp("nonfinite.csv");
    let out = kinodyn(&[
        "simulate",
        "pendulum",
        "--x0",
        "1,0",
        "--u",
        "sqrt(0.5 - t)",
        "--tf",
        "1",
        "--method",
        "rk4",
        "--dt",
        "0.1",
        "--out",
        path.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("non_finite") && !stderr.contains("panicked"),
        "{stderr}"
    );
    let j: Value = serde_json::from_slice(&out.stdout).expect("the trajectory so far");
    assert_eq!(j["status"], "non_finite");
    let t = numbers(&j["t"]);
    assert_eq!(t.len(), 6);
    assert!((t[5] - 0.5).abs() < 1e-12);
    let csv = std::fs::read_to_string(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 6);
    for row in &rows {
        assert!((row[3] - (0.5 - row[0]).sqrt()).abs() < 1e-12, "tau column");
    }
}

#[test]
fn vanishing_mass_is_a_singular_mass_matrix() {
    // M(q) = 1 − q, pushed by f = 1 towards q = 1, where M is singular. Along the way
    // the work-energy theorem holds: E − E(0) = f (q − q(0)).
    let model = temp("thinning.toml");
    std::fs::write(
        &model,
        "format = 1\nname = \"thinning\"\ntitle = \"A mass that vanishes at q = 1\"\n\n\
         [coordinates]\nq = { unit = \"m\" }\n\n[inputs]\nnames = [\"f\"]\n\n\
         [dynamics]\nmass_matrix = [[\"1 - q\"]]\ninput_matrix = [[1]]\n",
    )
    .unwrap();
    let out = kinodyn(&[
        "simulate",
        model.to_str().unwrap(),
        "--x0",
        "0,1",
        "--u",
        "1",
        "--tf",
        "2",
        "--method",
        "rk4",
        "--dt",
        "0.001",
        "--json",
    ]);
    let _ = std::fs::remove_file(&model);
    assert_eq!(out.status.code(), Some(1));
    let j: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["status"], "singular_mass_matrix");
    let x = matrix(&j["x"]);
    let e = numbers(&j["energy"]);
    let last = x.last().unwrap();
    assert!(
        last[0] < 1.0 && last[0] > 0.9,
        "stopped before q = 1: {last:?}"
    );
    for (x, ek) in x.iter().zip(&e) {
        if x[0] < 0.8 {
            assert!(
                (ek - e[0] - x[0]).abs() < 1e-6,
                "work-energy at q = {}",
                x[0]
            );
        }
    }
}

#[test]
fn bad_input_names_the_flag() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["simulate", "pendulum", "--x0", "1", "--tf", "1"],
            "--x0 1: expected 2 values (q, q_dot), got 1",
        ),
        (
            &["simulate", "pendulum", "--x0", "1,0", "--tf", "-1"],
            "--tf -1",
        ),
        (
            &[
                "simulate", "unicycle", "--x0", "0,0,0", "--u", "1, 2*(t", "--tf", "1",
            ],
            "--u: entry 2 `2*(t`: column 8",
        ),
        (
            &[
                "simulate", "unicycle", "--x0", "0,0,0", "--u", "1, k*t", "--tf", "1",
            ],
            "unknown name `k`",
        ),
        (
            &[
                "simulate", "unicycle", "--x0", "0,0,0", "--u", "1", "--tf", "1",
            ],
            "--u 1: expected 2 expression(s) (v, omega), got 1",
        ),
        (
            &[
                "simulate",
                "pendulum",
                "--x0",
                "1,0",
                "--tf",
                "1",
                "--batch",
                "2",
                "--vary",
                "zeta=0..1",
            ],
            "--vary: `zeta` is neither a state (q, q_dot) nor a parameter (m, l, g)",
        ),
        (
            &[
                "simulate", "pendulum", "--x0", "1,0", "--tf", "1", "--vary", "q=0..1",
            ],
            "only with --batch",
        ),
        (
            &[
                "simulate", "pendulum", "--x0", "1,0", "--tf", "1", "--method", "rk4",
            ],
            "--dt",
        ),
        (
            &[
                "simulate", "pendulum", "--x0", "1,0", "--tf", "1", "--form", "reduced",
            ],
            "--form reduced: MODEL `pendulum` is an unconstrained dynamic model",
        ),
        (
            &[
                "simulate", "pendulum", "--x0", "1,0", "--tf", "1", "--out", "p.txt",
            ],
            "--out p.txt",
        ),
        (
            &[
                "simulate", "pendulum", "--x0", "1,0", "--tf", "1", "--batch", "x",
            ],
            "--batch",
        ),
    ];
    for (args, message) in cases {
        let (code, stderr) = failure(args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
    }
}

#[test]
fn bad_input_sources_name_the_flag() {
    let cases: &[(&[&str], &str)] = &[
        (
            &[
                "simulate",
                "unicycle",
                "--x0",
                "0,0,0",
                "--tf",
                "1",
                "--segment",
                "1, 0",
            ],
            "--segment 1, 0: expected DURATION:EXPR",
        ),
        (
            &[
                "simulate",
                "unicycle",
                "--x0",
                "0,0,0",
                "--tf",
                "1",
                "--segment",
                "-1: 1, 0",
            ],
            "the duration `-1` is not a number of seconds > 0",
        ),
        (
            &[
                "simulate",
                "unicycle",
                "--x0",
                "0,0,0",
                "--tf",
                "1",
                "--segment",
                "1: 1",
            ],
            "expected 2 expression(s) (v, omega), got 1",
        ),
        (
            &[
                "simulate", "unicycle", "--x0", "0,0,0", "--tf", "1", "--hold",
            ],
            "--hold: holds the samples of --u-table",
        ),
        (
            &[
                "simulate",
                "unicycle",
                "--x0",
                "0,0,0",
                "--tf",
                "1",
                "--u",
                "1,0",
                "--segment",
                "1: 1, 0",
            ],
            "cannot be used with",
        ),
        (
            &[
                "simulate",
                "unicycle",
                "--x0",
                "0,0,0",
                "--tf",
                "1",
                "--segments",
                "no_such_plan.json",
            ],
            "--segments no_such_plan.json: cannot read",
        ),
    ];
    for (args, message) in cases {
        let (code, stderr) = failure(args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
    }
}

#[test]
fn baumgarte_gains_are_checked() {
    let cases: &[(&[&str], &str)] = &[
        (
            &[
                "simulate",
                "pendulum",
                "--x0",
                "1,0",
                "--tf",
                "1",
                "--baumgarte",
                "5",
            ],
            "--baumgarte: MODEL `pendulum` is an unconstrained dynamic model",
        ),
        (
            &[
                "simulate",
                "unicycle_dynamic",
                "--x0",
                "0,0,0,0,0",
                "--tf",
                "1",
                "--baumgarte",
                "5",
            ],
            "--baumgarte: the reduced form keeps the constraints",
        ),
        (
            &[
                "simulate",
                "unicycle_dynamic",
                "--form",
                "multipliers",
                "--x0",
                "0,0,0,0,0,0",
                "--tf",
                "1",
                "--baumgarte",
                "-1",
            ],
            "--baumgarte -1: `-1` is not a gain",
        ),
        (
            &[
                "simulate",
                "unicycle_dynamic",
                "--form",
                "multipliers",
                "--x0",
                "0,0,0,0,0,0",
                "--tf",
                "1",
                "--baumgarte",
                "1,2,3",
            ],
            "--baumgarte 1,2,3: give ALPHA or ALPHA,BETA",
        ),
    ];
    for (args, message) in cases {
        let (code, stderr) = failure(args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
    }
}
