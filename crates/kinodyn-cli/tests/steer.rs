//! `kinodyn steer`: the plans reach their goals, checked by integrating the printed
//! segments independently of the binary; the flags' errors.

mod common;

use common::{close, failure, json, numbers, stdout};
use serde_json::Value;
use std::f64::consts::PI;

/// The angle wrapped to (−π, π].
fn wrap(a: f64) -> f64 {
    let r = a.rem_euclid(2.0 * PI);
    if r > PI { r - 2.0 * PI } else { r }
}

/// Integrates the constant-input segments of a JSON plan by RK4 with `steps` steps per
/// segment, through q̇ = `f`(q, u): an independent check of `reached`.
fn rk4(j: &Value, q0: &[f64], steps: usize, f: impl Fn(&[f64], &[f64]) -> Vec<f64>) -> Vec<f64> {
    let mut q = q0.to_vec();
    for seg in j["segments"].as_array().expect("segments") {
        let u = numbers(&seg["inputs"]);
        let h = seg["duration"].as_f64().expect("a duration") / steps as f64;
        for _ in 0..steps {
            let add = |q: &[f64], k: &[f64], c: f64| -> Vec<f64> {
                q.iter().zip(k).map(|(a, b)| a + c * b).collect()
            };
            let k1 = f(&q, &u);
            let k2 = f(&add(&q, &k1, h / 2.0), &u);
            let k3 = f(&add(&q, &k2, h / 2.0), &u);
            let k4 = f(&add(&q, &k3, h), &u);
            for i in 0..q.len() {
                q[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
    }
    q
}

/// The rear-wheel-drive car, ℓ = 2.5: (v cos θ, v sin θ, v tan φ / ℓ, ω).
fn car_rwd(q: &[f64], u: &[f64]) -> Vec<f64> {
    vec![
        u[0] * q[2].cos(),
        u[0] * q[2].sin(),
        u[0] * q[3].tan() / 2.5,
        u[1],
    ]
}

/// The error of a pose against a goal, max(|Δx|, |Δy|, |wrap Δθ|).
fn pose_error(q: &[f64], goal: &[f64]) -> f64 {
    (q[0] - goal[0])
        .abs()
        .max((q[1] - goal[1]).abs())
        .max(wrap(q[2] - goal[2]).abs())
}

#[test]
fn unicycle_reaches_its_goal() {
    let j = json(&["steer", "unicycle", "--from", "0,0,0", "--to", "1,2,1.5"]);
    assert_eq!(j["method"], "rotate-drive-rotate");
    assert!(j["error"].as_f64().unwrap() < 1e-6);
    close(&numbers(&j["reached"]), &[1.0, 2.0, 1.5], 1e-6);
    close(&numbers(&j["goal"]), &[1.0, 2.0, 1.5], 0.0);
    // Turn to atan2(2, 1), drive √5, turn to 1.5 (v_max = ω_max = 1).
    let s = j["segments"].as_array().unwrap();
    assert_eq!(s.len(), 3);
    let psi = 2f64.atan2(1.0);
    close(
        &s.iter()
            .map(|x| x["duration"].as_f64().unwrap())
            .collect::<Vec<_>>(),
        &[psi, 5f64.sqrt(), 1.5 - psi],
        1e-12,
    );
    let unicycle = |q: &[f64], u: &[f64]| vec![u[0] * q[2].cos(), u[0] * q[2].sin(), u[1]];
    let q = rk4(&j, &[0.0, 0.0, 0.0], 50, unicycle);
    assert!(pose_error(&q, &[1.0, 2.0, 1.5]) < 1e-9, "{q:?}");
}

#[test]
fn car_paths_reach_their_goals_with_the_wheel_straight() {
    for (method, word_len) in [("reeds-shepp", None), ("dubins", Some(3))] {
        let j = json(&[
            "steer", "car_rwd", "--from", "0,0,0", "--to", "3,4,1", "--method", method,
        ]);
        assert_eq!(j["method"], method);
        assert!(j["error"].as_f64().unwrap() < 1e-6, "{method}: {j}");
        assert!(j["phi"].as_f64().unwrap().abs() < 1e-12);
        let word = j["word"].as_str().unwrap();
        if let Some(n) = word_len {
            assert_eq!(word.len(), 2 * n, "{word}");
            assert!(!word.contains('-'), "Dubins drives forward: {word}");
        }
        // The path's length is Σ |v| T over the driving segments (v_max = 1).
        let driven: f64 = j["segments"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| numbers(&s["inputs"])[0].abs() * s["duration"].as_f64().unwrap())
            .sum();
        assert!((driven - j["length"].as_f64().unwrap()).abs() < 1e-9);
        // An independent RK4 of the printed segments ends at the goal with φ = 0.
        let q = rk4(&j, &[0.0, 0.0, 0.0, 0.0], 400, car_rwd);
        assert!(pose_error(&q, &[3.0, 4.0, 1.0]) < 1e-6, "{method}: {q:?}");
        assert!(q[3].abs() < 1e-12);
    }
    // Reeds–Shepp is never longer than Dubins.
    let rs = json(&["steer", "car_rwd", "--from", "0,0,0", "--to", "3,4,1"]);
    let du = json(&[
        "steer", "car_rwd", "--from", "0,0,0", "--to", "3,4,1", "--method", "dubins",
    ]);
    assert!(rs["length"].as_f64().unwrap() <= du["length"].as_f64().unwrap() + 1e-12);
    assert_eq!(rs["method"], "reeds-shepp");
}

#[test]
fn negative_values_and_front_drive() {
    let j = json(&[
        "steer",
        "car_fwd",
        "--from",
        "-0.5,0,-pi/4",
        "--to",
        "-1,-2,3",
    ]);
    assert!(j["error"].as_f64().unwrap() < 1e-6, "{j}");
    close(&numbers(&j["reached"]), &[-1.0, -2.0, 3.0], 1e-6);
    let j = json(&["steer", "unicycle", "--from", "0,0,0", "--to", "-1,-2,3"]);
    assert!(j["error"].as_f64().unwrap() < 1e-6, "{j}");
}

#[test]
fn sinusoids_steer_the_unicycle_and_the_rear_drive_car() {
    let j = json(&[
        "steer",
        "unicycle",
        "--from",
        "0,0,0",
        "--to",
        "1,2,1.5",
        "--method",
        "sinusoids",
    ]);
    assert!(j["error"].as_f64().unwrap() < 1e-6, "{j}");
    assert!(
        j["segments"][0]["inputs"][0].is_string(),
        "inputs are expressions in t"
    );
    let j = json(&[
        "steer",
        "car_rwd",
        "--from",
        "0,0,0",
        "--to",
        "5,1,0.3",
        "--method",
        "sinusoids",
    ]);
    assert!(j["error"].as_f64().unwrap() < 1e-6, "{j}");
    assert!(j["phi"].as_f64().unwrap().abs() < 1e-6);
}

#[test]
fn sinusoids_of_the_car_are_singular_at_a_quarter_turn() {
    let (code, err) = failure(&[
        "steer",
        "car_rwd",
        "--from",
        "0,0,0",
        "--to",
        "1,2,1.5708",
        "--method",
        "sinusoids",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("singular") && err.contains("--method sinusoids"),
        "{err}"
    );
    let (code, err) = failure(&[
        "steer",
        "car_fwd",
        "--from",
        "0,0,0",
        "--to",
        "1,2,0",
        "--method",
        "sinusoids",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--method sinusoids"), "{err}");
}

#[test]
fn bad_requests_name_the_flag_or_the_model() {
    let (code, err) = failure(&["steer", "unicycle", "--from", "0,0", "--to", "1,2,3"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--from") && err.contains("expected 3"),
        "{err}"
    );
    let (code, err) = failure(&["steer", "unicycle", "--from", "0,0,0", "--to", "1,2,3,4"]);
    assert_eq!(code, 2);
    assert!(err.contains("--to"), "{err}");
    let (code, err) = failure(&["steer", "planar_2link", "--from", "0,0,0", "--to", "1,2,3"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("MODEL `planar_2link`") && err.contains("dynamic"),
        "{err}"
    );
    let (code, err) = failure(&[
        "steer", "unicycle", "--from", "0,0,0", "--to", "1,2,3", "--method", "dubins",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--method dubins"), "{err}");
    let (code, err) = failure(&[
        "steer", "unicycle", "--from", "0,0,0", "--to", "1,2,3", "--v-max", "-1",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--v-max"), "{err}");
}

#[test]
fn bounds_scale_the_durations() {
    let slow = json(&["steer", "unicycle", "--from", "0,0,0", "--to", "1,2,1.5"]);
    let fast = json(&[
        "steer",
        "unicycle",
        "--from",
        "0,0,0",
        "--to",
        "1,2,1.5",
        "--v-max",
        "2",
        "--omega-max",
        "4",
    ]);
    let d = |j: &Value, k: usize| j["segments"][k]["duration"].as_f64().unwrap();
    assert!((d(&slow, 0) / d(&fast, 0) - 4.0).abs() < 1e-12);
    assert!((d(&slow, 1) / d(&fast, 1) - 2.0).abs() < 1e-12);
    assert!(fast["error"].as_f64().unwrap() < 1e-6);
}

#[test]
fn json_has_the_contract_keys_and_text_one_line_per_segment() {
    let j = json(&["steer", "car_rwd", "--from", "0,0,0", "--to", "3,4,1"]);
    let keys: Vec<&String> = j.as_object().unwrap().keys().collect();
    assert_eq!(
        keys,
        [
            "method",
            "word",
            "length",
            "segments",
            "goal",
            "reached",
            "phi",
            "error",
            "simulation",
            "status",
            "tolerance",
            "peaks",
            "limits",
            "vehicle"
        ]
    );
    assert_eq!(j["status"], "reached");
    assert_eq!(j["tolerance"], 1e-6);
    assert_eq!(j["vehicle"]["structure"], "car_rear_drive");
    assert_eq!(j["simulation"]["method"], "dopri5");
    assert_eq!(j["simulation"]["status"], "finished");
    let n = j["segments"].as_array().unwrap().len();
    let text = stdout(&["steer", "car_rwd", "--from", "0,0,0", "--to", "3,4,1"]);
    assert_eq!(text.lines().count(), n + 4, "{text}");
    // The first segment turns the wheel to ±φ_max = ±0.6 at ω_max = 1: 0.6 s.
    let first = text.lines().nth(1).unwrap();
    assert!(
        first.contains("1. v = 0, omega = ") && first.ends_with("for 0.6 s"),
        "{text}"
    );
    assert!(
        text.contains("reached: x = 3, y = 4, theta = 1, phi = 0"),
        "{text}"
    );
}

#[test]
fn car_limits_come_from_the_parameters() {
    // A larger φ_max turns tighter: ρ = ℓ / tan φ_max, so the path is no longer.
    let base = json(&["steer", "car_rwd", "--from", "0,0,0", "--to", "3,4,1"]);
    let tight = json(&[
        "steer",
        "car_rwd",
        "--from",
        "0,0,0",
        "--to",
        "3,4,1",
        "--param",
        "phi_max=1",
    ]);
    assert!(tight["length"].as_f64().unwrap() <= base["length"].as_f64().unwrap() + 1e-12);
    assert!(tight["error"].as_f64().unwrap() < 1e-6);
    // Turning the wheel to φ_max = 1 at ω_max = 1 takes 1 s.
    assert!((tight["segments"][0]["duration"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    let (code, err) = failure(&[
        "steer",
        "car_rwd",
        "--from",
        "0,0,0",
        "--to",
        "3,4,1",
        "--param",
        "phi_max=2",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("phi_max") && err.contains("--param"), "{err}");
}
