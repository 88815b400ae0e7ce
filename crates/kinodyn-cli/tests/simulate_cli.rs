//! `kinodyn simulate`: trajectories against closed forms and conservation laws, the
//! CSV and JSON layouts, reproducible batches, the failure statuses, and the flags'
//! errors.

mod common;

use common::{close, failure, json, kinodyn, matrix, numbers};
use serde_json::Value;
use std::path::PathBuf;

/// A file in the temporary directory, unique to this test process.
fn temp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("kinodyn_sim_{}_{name}", std::process::id()))
}

/// The pendulum's energy E = ½ m l² q̇² − m g l cos q (J), m = 1, g = 9.81.
fn pendulum_energy(l: f64, x: &[f64]) -> f64 {
    0.5 * l * l * x[1] * x[1] - 9.81 * l * x[0].cos()
}

#[test]
fn unicycle_follows_the_circular_arc() {
    let (v, w) = (1.5, 0.8);
    let j = json(&[
        "simulate", "unicycle", "--x0", "0,0,0", "--u", "1.5, 0.8", "--tf", "2", "--dt", "0.25",
    ]);
    assert_eq!(j["status"], "finished");
    let t = numbers(&j["t"]);
    let x = matrix(&j["x"]);
    assert_eq!(t.len(), 9);
    for (t, x) in t.iter().zip(&x) {
        // x = (v/ω) sin ωt, y = (v/ω)(1 − cos ωt), θ = ωt
        let arc = [v / w * (w * t).sin(), v / w * (1.0 - (w * t).cos()), w * t];
        close(x, &arc, 1e-8);
    }
    close(&numbers(&j["t"])[8..], &[2.0], 1e-15);
    for u in matrix(&j["u"]) {
        assert_eq!(u, [v, w]);
    }
    assert!(j.get("energy").is_none(), "a kinematic model has no energy");
    assert_eq!(j["states"], serde_json::json!(["x", "y", "theta"]));
    assert_eq!(j["inputs"], serde_json::json!(["v", "omega"]));
}

#[test]
fn inputs_are_expressions_of_time_and_state() {
    // θ̇ = ω = −θ from θ(0) = 1: θ = e^{−t}; v = cos(t) drives x along the heading.
    let j = json(&[
        "simulate",
        "unicycle",
        "--x0",
        "0,0,1",
        "--u",
        "cos(t), -theta",
        "--tf",
        "1",
    ]);
    let x = matrix(&j["x"]);
    let t = numbers(&j["t"]);
    let u = matrix(&j["u"]);
    for k in 0..t.len() {
        assert!((x[k][2] - (-t[k]).exp()).abs() < 1e-8, "θ at t = {}", t[k]);
        close(&u[k], &[t[k].cos(), -x[k][2]], 1e-15);
    }
}

#[test]
fn free_pendulum_conserves_energy() {
    let j = json(&["simulate", "pendulum", "--x0", "1,0", "--tf", "2"]);
    assert_eq!(j["status"], "finished");
    let e = numbers(&j["energy"]);
    let x = matrix(&j["x"]);
    for (e, x) in e.iter().zip(&x) {
        assert!((e - pendulum_energy(1.0, x)).abs() < 1e-12, "E = T + V");
    }
    let drift = j["energy_drift"].as_f64().expect("energy_drift");
    let measured = e.iter().map(|v| (v - e[0]).abs()).fold(0.0, f64::max);
    assert!(
        (drift - measured).abs() <= 1e-15 * measured,
        "{drift} vs {measured}"
    );
    assert!(drift < 1e-7, "drift {drift}");
}

#[test]
fn planar_two_link_conserves_energy_with_zero_torque() {
    let j = json(&[
        "simulate",
        "planar_2link",
        "--x0",
        "1,-0.5,0,0.3",
        "--u",
        "0,0",
        "--tf",
        "1",
    ]);
    let drift = j["energy_drift"].as_f64().expect("energy_drift");
    assert!(drift < 1e-7, "drift {drift}");
    assert_eq!(
        j["states"],
        serde_json::json!(["q1", "q2", "q1_dot", "q2_dot"])
    );
    for key in ["t", "x", "u", "status", "energy", "stats"] {
        assert!(j.get(key).is_some(), "key {key}");
    }
    let n = j["t"].as_array().unwrap().len();
    for key in ["x", "u", "energy"] {
        assert_eq!(j[key].as_array().unwrap().len(), n, "one {key} per time");
    }
}

#[test]
fn csv_has_the_contract_columns_and_one_row_per_output_time() {
    for method in ["dopri5", "rk4"] {
        let path = temp(&format!("pendulum_{method}.csv"));
        let p = path.to_str().unwrap();
        let out = kinodyn(&[
            "simulate", "pendulum", "--x0", "0.5,0", "--tf", "1", "--dt", "0.1", "--method",
            method, "--out", p,
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = std::fs::read_to_string(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("t,q,q_dot,tau,energy"));
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), 11, "{method}: t = 0, 0.1, …, 1");
        for (k, row) in rows.iter().enumerate() {
            assert_eq!(row.len(), 5);
            assert!((row[0] - 0.1 * k as f64).abs() < 1e-12, "{method} t");
            assert!((row[4] - pendulum_energy(1.0, &row[1..3])).abs() < 1e-12);
        }
        // the small oscillation: energy within RK4's O(h⁴) of E(0) even at h = 0.1
        assert!((rows[10][4] - rows[0][4]).abs() < 1e-3, "{method}");
    }
}

#[test]
fn json_out_file_equals_stdout() {
    let path = temp("pendulum.json");
    let p = path.to_str().unwrap();
    let args = [
        "simulate", "pendulum", "--x0", "0.5,0", "--tf", "0.5", "--out", p, "--json",
    ];
    let out = kinodyn(&args);
    assert!(out.status.success());
    let file: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let _ = std::fs::remove_file(&path);
    let stdout: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(file, stdout);
}

/// The stdout and `--out` bytes of a batch run.
fn batch_bytes(seed: &str, name: &str) -> (Vec<u8>, Vec<u8>) {
    let path = temp(name);
    let out = kinodyn(&[
        "simulate",
        "pendulum",
        "--x0",
        "0.5,0",
        "--tf",
        "0.5",
        "--dt",
        "0.25",
        "--batch",
        "6",
        "--seed",
        seed,
        "--vary",
        "q=-0.5..0.5",
        "--vary",
        "l=0.5..2",
        "--json",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let file = std::fs::read(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    (out.stdout, file)
}

#[test]
fn batches_are_reproducible_from_the_seed() {
    let a = batch_bytes("7", "a.csv");
    let b = batch_bytes("7", "b.csv");
    let c = batch_bytes("8", "c.csv");
    assert_eq!(a, b, "same seed, same bytes");
    assert_ne!(a.0, c.0, "another seed, other draws");
    assert_ne!(a.1, c.1);
    let summary: Value = serde_json::from_slice(&a.0).unwrap();
    assert_eq!(summary["runs"], 6);
    assert_eq!(summary["status"]["finished"], 6);
    // the CSV: a run column, 6 runs × (t = 0, 0.25, 0.5)
    let csv = String::from_utf8(a.1).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("run,t,q,q_dot,tau,energy"));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 18);
    for (i, row) in rows.iter().enumerate() {
        assert!(row.starts_with(&format!("{},", i / 3)), "{row}");
    }
}

#[test]
fn batch_draws_set_states_and_parameters() {
    let path = temp("pendulum_runs.json");
    let out = kinodyn(&[
        "simulate",
        "pendulum",
        "--x0",
        "0.5,0",
        "--tf",
        "0.5",
        "--batch",
        "5",
        "--seed",
        "1",
        "--vary",
        "q=-0.5..0.5",
        "--vary",
        "l=0.5..2",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let runs: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let _ = std::fs::remove_file(&path);
    let runs = runs.as_array().expect("an array of runs");
    assert_eq!(runs.len(), 5);
    let mut lengths = Vec::new();
    for (i, r) in runs.iter().enumerate() {
        assert_eq!(r["run"], i);
        let x0 = numbers(&r["x0"]);
        let l = r["params"]["l"].as_f64().expect("l drawn");
        assert!((-0.5..0.5).contains(&x0[0]) && x0[1] == 0.0, "{x0:?}");
        assert!((0.5..2.0).contains(&l));
        lengths.push(l);
        let x = matrix(&r["x"]);
        assert_eq!(x[0], x0);
        // the energy of each run is that of its own rod length, and is conserved
        let e = numbers(&r["energy"]);
        for (e, x) in e.iter().zip(&x) {
            assert!((e - pendulum_energy(l, x)).abs() < 1e-9, "run {i}");
        }
        assert!(r["energy_drift"].as_f64().unwrap() < 1e-7);
    }
    lengths.dedup();
    assert_eq!(lengths.len(), 5, "a draw per run");
}

#[test]
fn kinematic_batch_sets_the_wheelbase_of_each_run() {
    // constant v, φ: θ = v tan φ t / l for each run's l
    let path = temp("car_runs.json");
    let out = kinodyn(&[
        "simulate",
        "car_rwd",
        "--x0",
        "0,0,0,0.3",
        "--u",
        "2,0",
        "--tf",
        "1",
        "--batch",
        "4",
        "--vary",
        "l=1..3",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let runs: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let _ = std::fs::remove_file(&path);
    for r in runs.as_array().unwrap() {
        let l = r["params"]["l"].as_f64().unwrap();
        let x = matrix(&r["x"]);
        let theta = x.last().unwrap()[2];
        assert!((theta - 2.0 * 0.3f64.tan() / l).abs() < 1e-8, "l = {l}");
    }
}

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
fn constrained_dynamic_models_say_which_form_is_missing() {
    for (form, name) in [(None, "reduced"), (Some("multipliers"), "multipliers")] {
        let mut args = vec![
            "simulate",
            "unicycle_dynamic",
            "--x0",
            "0,0,0,0,0,0",
            "--tf",
            "1",
        ];
        if let Some(f) = form {
            args.extend(["--form", f]);
        }
        let (code, stderr) = failure(&args);
        assert_eq!(code, 1);
        assert!(
            stderr.contains("constrained dynamic model")
                && stderr.contains(&format!("`{name}` form")),
            "{stderr}"
        );
    }
}

#[test]
fn text_summary_names_the_final_state() {
    let text = common::stdout(&[
        "simulate", "unicycle", "--x0", "0,0,0", "--u", "1,0", "--tf", "2",
    ]);
    assert!(
        text.contains("unicycle, dopri5: finished at t = 2 s"),
        "{text}"
    );
    assert!(text.contains("final:   x = 2, y = 0, theta = 0"), "{text}");
    let text = common::stdout(&["simulate", "pendulum", "--x0", "1,0", "--tf", "1"]);
    assert!(text.contains("max |E - E(0)|"), "{text}");
}
