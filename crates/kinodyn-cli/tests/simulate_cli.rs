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

/// The last sample of a trajectory's column `name`.
fn last(j: &Value, name: &str) -> f64 {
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

#[test]
fn reduced_unicycle_accelerates_as_its_closed_form() {
    // M = diag(m, J), b = 0, B = I: v = v0 + u1 t/m, ω = ω0 + u2 t/J,
    // θ = ω0 t + u2 t²/(2J).
    let (m, jz, u1, u2, v0, w0, tf) = (2.0, 0.5, 0.4, 0.1, 1.0, 0.2, 3.0);
    let j = json(&[
        "simulate",
        "unicycle_dynamic",
        "--param",
        "m=2",
        "--param",
        "J=0.5",
        "--x0",
        "0,0,0,1,0.2",
        "--u",
        "0.4, 0.1",
        "--tf",
        "3",
    ]);
    assert_eq!(j["status"], "finished");
    assert_eq!(
        j["states"],
        serde_json::json!(["x", "y", "theta", "v", "omega"])
    );
    close(&[last(&j, "v")], &[v0 + u1 * tf / m], 1e-9);
    close(&[last(&j, "omega")], &[w0 + u2 * tf / jz], 1e-9);
    close(
        &[last(&j, "theta")],
        &[w0 * tf + u2 * tf * tf / (2.0 * jz)],
        1e-9,
    );
    let r = numbers(&j["constraint_residual"]);
    assert!(r.iter().all(|r| r.abs() < 1e-12), "{r:?}");
}

#[test]
fn multiplier_form_follows_the_reduced_form() {
    let common = [
        "simulate",
        "unicycle_dynamic",
        "--u",
        "0.3, -0.2",
        "--tf",
        "4",
    ];
    let reduced = json(&[&common[..], &["--x0", "0.5,-1,0.3,1.2,0.4"]].concat());
    // The same start in the full coordinates: q̇ = G(q)v.
    let (th, v, w) = (0.3f64, 1.2, 0.4);
    let x0 = format!("0.5,-1,0.3,{},{},{w}", v * th.cos(), v * th.sin());
    let mult = json(&[&common[..], &["--form", "multipliers", "--x0", &x0]].concat());
    assert_eq!(mult["status"], "finished");
    for name in ["x", "y", "theta"] {
        close(&[last(&mult, name)], &[last(&reduced, name)], 1e-6);
    }
    let th = last(&reduced, "theta");
    close(
        &[last(&mult, "x_dot"), last(&mult, "y_dot")],
        &[
            last(&reduced, "v") * th.cos(),
            last(&reduced, "v") * th.sin(),
        ],
        1e-6,
    );
    let r = numbers(&mult["constraint_residual"]);
    assert!(r.iter().all(|r| r.abs() < 1e-7), "{r:?}");
}

#[test]
fn baumgarte_removes_a_side_slip_that_persists_without_it() {
    // At θ = 0 the constraint is ẏ = 0; start with a slip ẏ = 1e-3 m/s.
    let run = |gains: &str| {
        json(&[
            "simulate",
            "unicycle_dynamic",
            "--form",
            "multipliers",
            "--baumgarte",
            gains,
            "--x0",
            "0,0,0,1,0.001,0",
            "--tf",
            "2",
        ])
    };
    let off = numbers(&run("0")["constraint_residual"]);
    let on = numbers(&run("10")["constraint_residual"]);
    close(&off[..1], &[1e-3], 1e-12);
    assert!(*off.last().unwrap() > 0.9e-3, "{off:?}");
    // ė = −2αe: e(2) = 1e-3·e^{−40}, far below the integrator's tolerance.
    assert!(*on.last().unwrap() < 1e-8, "{on:?}");
}

#[test]
fn constrained_batch_recompiles_each_drawn_mass() {
    let out = temp("constrained_batch.json");
    let code = kinodyn(&[
        "simulate",
        "unicycle_dynamic",
        "--x0",
        "0,0,0,0,0",
        "--u",
        "1, 0",
        "--tf",
        "2",
        "--batch",
        "4",
        "--seed",
        "3",
        "--vary",
        "m=1..3",
        "--out",
        out.to_str().unwrap(),
    ])
    .status
    .code();
    assert_eq!(code, Some(0));
    let runs: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    std::fs::remove_file(&out).ok();
    let runs = runs.as_array().expect("an array of runs");
    assert_eq!(runs.len(), 4);
    for run in runs {
        let m = run["params"]["m"].as_f64().expect("the drawn m");
        assert!((1.0..=3.0).contains(&m));
        // v(2) = u1·2/m
        close(&[last(run, "v")], &[2.0 / m], 1e-9);
    }
}

#[test]
fn dynamic_extension_of_the_car_integrates_its_accelerations() {
    // v̇ = 1, ω̇ = 0.1 from rest: v = t, ω = 0.1 t, φ = 0.05 t².
    let j = json(&[
        "simulate",
        "car_rwd",
        "--variant",
        "dynamic",
        "--x0",
        "0,0,0,0,0,0",
        "--u",
        "1, 0.1",
        "--tf",
        "2",
    ]);
    assert_eq!(j["status"], "finished");
    assert_eq!(j["inputs"], serde_json::json!(["v_dot", "omega_dot"]));
    close(
        &[last(&j, "v"), last(&j, "omega"), last(&j, "phi")],
        &[2.0, 0.2, 0.2],
        1e-9,
    );
}

#[test]
fn dynamic_extension_batch_sets_the_wheelbase_of_each_run() {
    // φ = 0.3 held, v = t: θ̇ = v tan φ / l, θ(2) = 2 tan(0.3) / l.
    let out = temp("extension_batch.json");
    let code = kinodyn(&[
        "simulate",
        "car_rwd",
        "--variant",
        "dynamic",
        "--x0",
        "0,0,0,0.3,0,0",
        "--u",
        "1, 0",
        "--tf",
        "2",
        "--batch",
        "3",
        "--vary",
        "l=1..3",
        "--out",
        out.to_str().unwrap(),
    ])
    .status
    .code();
    assert_eq!(code, Some(0));
    let runs: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    std::fs::remove_file(&out).ok();
    for run in runs.as_array().expect("runs") {
        let l = run["params"]["l"].as_f64().expect("the drawn l");
        close(&[last(run, "theta")], &[2.0 * 0.3f64.tan() / l], 1e-9);
    }
}

#[test]
fn plot_draws_the_vehicle_path_and_the_time_series() {
    let svg = temp("car.svg");
    let j = json(&[
        "simulate",
        "car_rwd",
        "--variant",
        "dynamic",
        "--x0",
        "0,0,0,0,0,0",
        "--u",
        "1, 0.3*cos(t)",
        "--tf",
        "4",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&svg).expect("the SVG is written");
    std::fs::remove_file(&svg).ok();
    let kinds: Vec<&str> = j["plot"]["pictures"]
        .as_array()
        .expect("pictures")
        .iter()
        .map(|p| p["kind"].as_str().expect("kind"))
        .collect();
    assert_eq!(kinds, ["path", "configuration", "time_series"]);
    assert!(
        text.starts_with("<svg") || text.starts_with("<?xml"),
        "{}",
        &text[..40]
    );
    for label in [
        "kinodyn simulate car_rwd",
        "x (m)",
        "θ (rad)",
        "φ (rad)",
        "t (s)",
    ] {
        assert!(text.contains(label), "no `{label}` in the SVG");
    }
}

#[test]
fn plot_of_an_arm_gives_angles_in_radians() {
    let svg = temp("arm.svg");
    let j = json(&[
        "simulate",
        "planar_2link",
        "--x0",
        "1,0,0,0",
        "--tf",
        "1",
        "--dt",
        "0.05",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&svg).expect("the SVG is written");
    std::fs::remove_file(&svg).ok();
    assert_eq!(j["plot"]["pictures"][0]["kind"], "time_series");
    assert_eq!(j["plot"]["pictures"].as_array().map(Vec::len), Some(1));
    for label in ["q1 (rad)", "q2_dot (rad/s)", "energy (J)"] {
        assert!(text.contains(label), "no `{label}` in the SVG");
    }
    let (code, stderr) = failure(&[
        "simulate", "pendulum", "--x0", "1,0", "--tf", "1", "--batch", "2", "--plot", "p.svg",
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("--plot p.svg: draws a single run"),
        "{stderr}"
    );
}

#[test]
fn segments_run_one_after_another_in_their_own_time() {
    // 1 s at v = 1 along x, then 2 s turning at ω = 0.5 t (own time): θ = 0.25·2² = 1.
    let j = json(&[
        "simulate",
        "unicycle",
        "--x0",
        "0,0,0",
        "--segment",
        "1: 1, 0",
        "--segment",
        "2: 0, 0.5*t",
        "--tf",
        "3",
    ]);
    close(
        &matrix(&j["x"]).last().cloned().unwrap(),
        &[1.0, 0.0, 1.0],
        1e-9,
    );
}

#[test]
fn a_steering_plan_runs_from_its_json() {
    let plan = temp("plan.json");
    let text = common::stdout(&[
        "steer", "unicycle", "--from", "0,0,0", "--to", "1,2,1.5", "--json",
    ]);
    std::fs::write(&plan, &text).unwrap();
    let steer: Value = serde_json::from_str(&text).unwrap();
    let total: f64 = steer["segments"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["duration"].as_f64().unwrap())
        .sum();
    let j = json(&[
        "simulate",
        "unicycle",
        "--x0",
        "0,0,0",
        "--segments",
        plan.to_str().unwrap(),
        "--tf",
        &total.to_string(),
    ]);
    std::fs::remove_file(&plan).ok();
    close(
        &matrix(&j["x"]).last().cloned().unwrap(),
        &[1.0, 2.0, 1.5],
        1e-6,
    );
}

#[test]
fn table_inputs_are_interpolated_or_held() {
    let table = temp("ramp.csv");
    std::fs::write(&table, "t,v,omega\n0,0,0\n1,1,0\n2,2,0\n").unwrap();
    let path = table.to_str().unwrap();
    // v = t: x(2) = 2; held, v = 0 on [0, 1), 1 on [1, 2): x(2) = 1.
    let linear = json(&[
        "simulate",
        "unicycle",
        "--x0",
        "0,0,0",
        "--u-table",
        path,
        "--tf",
        "2",
    ]);
    let held = json(&[
        "simulate",
        "unicycle",
        "--x0",
        "0,0,0",
        "--u-table",
        path,
        "--hold",
        "--tf",
        "2",
    ]);
    close(&[matrix(&linear["x"]).last().unwrap()[0]], &[2.0], 1e-9);
    close(&[matrix(&held["x"]).last().unwrap()[0]], &[1.0], 1e-9);
    std::fs::write(&table, "t,omega,v\n0,0,0\n").unwrap();
    let (code, stderr) = failure(&[
        "simulate",
        "unicycle",
        "--x0",
        "0,0,0",
        "--u-table",
        path,
        "--tf",
        "1",
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("the model's inputs are t,v,omega"),
        "{stderr}"
    );
    std::fs::write(&table, "t,v,omega\n0,0,0\n1,x,0\n").unwrap();
    let (code, stderr) = failure(&[
        "simulate",
        "unicycle",
        "--x0",
        "0,0,0",
        "--u-table",
        path,
        "--tf",
        "1",
    ]);
    std::fs::remove_file(&table).ok();
    assert_eq!(code, 2);
    assert!(
        stderr.contains(&format!("--u-table {path}:3:2:")),
        "{stderr}"
    );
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
fn pseudo_accelerations_drive_the_reduced_unicycle() {
    // a = (v̇, ω̇) = (0.5, 0.1) from rest: v = 0.5 t, ω = 0.1 t, θ = 0.05 t².
    let j = json(&[
        "simulate",
        "unicycle_dynamic",
        "--pseudo-accelerations",
        "--x0",
        "0,0,0,0,0",
        "--u",
        "0.5, 0.1",
        "--tf",
        "2",
        "--param",
        "m=7",
    ]);
    assert_eq!(j["inputs"], serde_json::json!(["v_dot", "omega_dot"]));
    close(
        &[last(&j, "v"), last(&j, "omega"), last(&j, "theta")],
        &[1.0, 0.2, 0.2],
        1e-9,
    );
    let (code, stderr) = failure(&[
        "simulate",
        "pendulum",
        "--pseudo-accelerations",
        "--x0",
        "0,0",
        "--tf",
        "1",
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("--pseudo-accelerations: drives the reduced form"),
        "{stderr}"
    );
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
