//! `kinodyn simulate`: trajectories against closed forms and conservation laws, the
//! CSV and JSON layouts, the plots and the text summary.

mod common;

use common::{close, failure, json, kinodyn, matrix, numbers, pendulum_energy, temp};
use serde_json::Value;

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
