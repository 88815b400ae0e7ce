//! `kinodyn steer` chooses its planner by the structure of the model's G(q), never by
//! the model's name: renamed, reordered and rescaled unicycles and cars reach seeded
//! random goals (checked by integrating the printed plan through the fixture's G
//! independently of the binary), a model named `unicycle` is steered as what its G
//! is, models of no supported structure are refused before any work, and a goal
//! missed by more than the tolerance says so with exit code 1. The drawings of
//! `simulate --plot` and `steer --plot` follow the same match.

mod common;

use common::{failure, json, kinodyn, numbers, temp};
use serde_json::Value;
use std::f64::consts::PI;
use std::path::PathBuf;

/// A unicycle in coordinates (py, yaw, px), inputs (turn, speed) each scaled by 2.
const ROVER: &str = r#"
format = 1
name = "rover"
[coordinates]
py = { unit = "m" }
yaw = { kind = "angle", unit = "rad" }
px = { unit = "m" }
[kinematics]
inputs = ["turn", "speed"]
G = [[0, "2*sin(yaw)"], [2, 0], [0, "2*cos(yaw)"]]
"#;

/// The rover's q̇ = G(q)u, q = (py, yaw, px), u = (turn, speed).
fn rover(q: &[f64], u: &[f64]) -> Vec<f64> {
    vec![2.0 * q[1].sin() * u[1], 2.0 * u[0], 2.0 * q[1].cos() * u[1]]
}

/// A rear-wheel-drive car in coordinates (delta, east, north, heading), inputs
/// (steer_rate, drive) each scaled by 2, wheelbase `wb`, steering bound `delta_max`.
const BUGGY: &str = r#"
format = 1
name = "buggy"
[coordinates]
delta = { kind = "angle", unit = "rad" }
east = { unit = "m" }
north = { unit = "m" }
heading = { kind = "angle", unit = "rad" }
[parameters]
wb = { value = 1.8, unit = "m" }
delta_max = { value = 0.5, unit = "rad" }
[kinematics]
inputs = ["steer_rate", "drive"]
G = [[2, 0], [0, "2*cos(heading)"], [0, "2*sin(heading)"], [0, "2*tan(delta)/wb"]]
"#;

/// The buggy's q̇ = G(q)u, q = (delta, east, north, heading), u = (steer_rate, drive).
fn buggy(q: &[f64], u: &[f64]) -> Vec<f64> {
    vec![
        2.0 * u[0],
        2.0 * q[3].cos() * u[1],
        2.0 * q[3].sin() * u[1],
        2.0 * q[0].tan() / 1.8 * u[1],
    ]
}

/// Writes `text` to a model file of the test process and returns its path.
fn fixture(name: &str, text: &str) -> PathBuf {
    let path = temp(&format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

/// SplitMix64: seeded uniform numbers for the random poses.
struct SplitMix(u64);

impl SplitMix {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    }

    fn pose(&mut self) -> [f64; 3] {
        [
            self.uniform(-5.0, 5.0),
            self.uniform(-5.0, 5.0),
            self.uniform(-PI, PI),
        ]
    }
}

fn list(p: &[f64]) -> String {
    p.iter()
        .map(|x| format!("{x:?}"))
        .collect::<Vec<_>>()
        .join(",")
}

/// The angle wrapped to (−π, π].
fn wrap(a: f64) -> f64 {
    let r = a.rem_euclid(2.0 * PI);
    if r > PI { r - 2.0 * PI } else { r }
}

/// Integrates the constant-input segments of a JSON plan by RK4 (`steps` per
/// segment) through q̇ = `f`(q, u): the model's own G, independent of the binary.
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

/// max(|Δx|, |Δy|, |wrap Δθ|) of a pose against a goal.
fn pose_error(p: &[f64], goal: &[f64]) -> f64 {
    (p[0] - goal[0])
        .abs()
        .max((p[1] - goal[1]).abs())
        .max(wrap(p[2] - goal[2]).abs())
}

#[test]
fn the_renamed_unicycle_reaches_random_goals() {
    let file = fixture("rover", ROVER);
    let file = file.to_str().unwrap();
    let mut rng = SplitMix(141);
    for k in 0..20 {
        let (from, to) = (rng.pose(), rng.pose());
        let method = if k % 4 == 3 {
            "sinusoids"
        } else {
            "rotate-drive-rotate"
        };
        let j = json(&[
            "steer",
            file,
            "--from",
            &list(&from),
            "--to",
            &list(&to),
            "--method",
            method,
        ]);
        assert_eq!(j["status"], "reached", "goal {k}: {j}");
        assert_eq!(j["vehicle"]["structure"], "unicycle");
        assert_eq!(j["vehicle"]["coordinates"]["theta"], "yaw");
        let e = j["error"].as_f64().unwrap();
        assert!(e < 1e-6, "goal {k}: error {e:e}");
        assert!(pose_error(&numbers(&j["reached"]), &to) < 1e-6);
        if method == "rotate-drive-rotate" {
            // (py, yaw, px) from the start, through the rover's own G.
            let q = rk4(&j, &[from[1], from[2], from[0]], 200, rover);
            let e = pose_error(&[q[2], q[0], q[1]], &to);
            assert!(e < 1e-6, "goal {k}: the plan through G ends {e:e} away");
        }
    }
}

#[test]
fn the_renamed_car_reaches_random_goals() {
    let file = fixture("buggy", BUGGY);
    let file = file.to_str().unwrap();
    let mut rng = SplitMix(151);
    for k in 0..20 {
        let (from, to) = (rng.pose(), rng.pose());
        let method = if k % 2 == 0 { "reeds-shepp" } else { "dubins" };
        let j = json(&[
            "steer",
            file,
            "--from",
            &list(&from),
            "--to",
            &list(&to),
            "--method",
            method,
        ]);
        assert_eq!(j["status"], "reached", "goal {k}: {j}");
        assert_eq!(j["vehicle"]["structure"], "car_rear_drive");
        assert_eq!(j["vehicle"]["wheelbase"], 1.8);
        let e = j["error"].as_f64().unwrap();
        assert!(e < 1e-3, "goal {k}: error {e:e}");
        // Steering the wheel at ω_max = 1 rad/s is steer_rate = 0.5 in the model.
        let rates: Vec<f64> = j["segments"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| numbers(&s["inputs"])[0].abs())
            .filter(|r| *r > 0.0)
            .collect();
        assert!(rates.iter().all(|r| *r == 0.5), "{rates:?}");
        // (delta, east, north, heading) from the start, through the buggy's own G.
        let q = rk4(&j, &[0.0, from[0], from[1], from[2]], 400, buggy);
        let e = pose_error(&[q[1], q[2], q[3]], &to);
        assert!(e < 1e-3, "goal {k}: the plan through G ends {e:e} away");
        assert!(q[0].abs() < 1e-12, "the wheel ends straight: {}", q[0]);
        assert!(q[0].abs() <= 0.5);
    }
}

#[test]
fn a_model_named_unicycle_is_steered_as_what_its_g_is() {
    // The front-wheel-drive car's G, with the heading named psi and the steering
    // angle theta.
    let file = fixture(
        "unicycle_named_car",
        r#"
format = 1
name = "unicycle"
[coordinates]
x = {}
y = {}
psi = { kind = "angle" }
theta = { kind = "angle" }
[parameters]
l = { value = 2.0 }
theta_max = { value = 0.5 }
[kinematics]
inputs = ["v", "omega"]
G = [["cos(psi)*cos(theta)", 0], ["sin(psi)*cos(theta)", 0], ["sin(theta)/l", 0], [0, 1]]
"#,
    );
    let j = json(&[
        "steer",
        file.to_str().unwrap(),
        "--from",
        "0,0,0",
        "--to",
        "3,4,1",
    ]);
    assert_eq!(j["vehicle"]["structure"], "car_front_drive");
    assert_eq!(j["method"], "reeds-shepp");
    assert_eq!(j["status"], "reached");
    let front = |q: &[f64], u: &[f64]| {
        vec![
            q[2].cos() * q[3].cos() * u[0],
            q[2].sin() * q[3].cos() * u[0],
            q[3].sin() / 2.0 * u[0],
            u[1],
        ]
    };
    let q = rk4(&j, &[0.0; 4], 400, front);
    assert!(pose_error(&q, &[3.0, 4.0, 1.0]) < 1e-6, "{q:?}");

    // Named `unicycle`, with a turning rate that depends on the position: no
    // vehicle, so steered by shooting between states, not as a unicycle.
    let file = fixture(
        "unicycle_odd",
        r#"
format = 1
name = "unicycle"
[coordinates]
x = {}
y = {}
theta = { kind = "angle" }
[kinematics]
inputs = ["v", "omega"]
G = [["cos(theta)", 0], ["sin(theta)", 0], [0, "1 + x^2"]]
"#,
    );
    let j = json(&[
        "steer",
        file.to_str().unwrap(),
        "--from",
        "0,0,0",
        "--to",
        "1,2,1.5",
    ]);
    assert_eq!(j["method"], "shooting");
    assert_eq!(j["status"], "reached", "{j}");
    assert!(j.get("vehicle").is_none());
    let (code, err) = failure(&[
        "steer",
        file.to_str().unwrap(),
        "--from",
        "0,0,0",
        "--to",
        "1,2,1.5",
        "--method",
        "sinusoids",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("no vehicle's") && err.contains("shooting"),
        "{err}"
    );
}

#[test]
fn a_unicycle_given_by_its_constraint_alone_is_steered() {
    // G is derived from A(q)ᵀ = (cos h, 0, −sin h) in (b, a, h): the rover's rolling
    // constraint with its coordinates renamed.
    let file = fixture(
        "rolling",
        r#"
format = 1
name = "rolling"
[coordinates]
b = {}
h = { kind = "angle" }
a = {}
[constraints]
pfaffian = [["cos(h)", 0, "-sin(h)"]]
"#,
    );
    let j = json(&[
        "steer",
        file.to_str().unwrap(),
        "--from",
        "0,0,0",
        "--to",
        "1,2,1.5",
    ]);
    assert_eq!(j["vehicle"]["structure"], "unicycle");
    assert_eq!(j["vehicle"]["coordinates"]["x"], "a");
    assert_eq!(j["status"], "reached");
    assert!(j["error"].as_f64().unwrap() < 1e-6);
}

#[test]
fn a_model_of_no_vehicle_structure_is_refused_naming_what_is_supported() {
    // A point in the plane that cannot turn: q̇ = (v, ω, 0), no vehicle and not
    // controllable. Shooting reaches a goal of the start's heading, and reports any
    // other as not controllable (exit 1, the report printed).
    let file = fixture(
        "point",
        r#"
format = 1
name = "point"
[coordinates]
x = {}
y = {}
theta = { kind = "angle" }
[kinematics]
inputs = ["v", "omega"]
G = [[1, 0], [0, 1], [0, 0]]
"#,
    );
    let path = file.to_str().unwrap();
    let j = json(&["steer", path, "--from", "0,0,0", "--to", "1,2,0"]);
    assert_eq!(j["status"], "reached");
    assert_eq!(j["controllable"], false);
    let out = kinodyn(&["steer", path, "--from", "0,0,0", "--to", "1,2,1", "--json"]);
    assert_eq!(out.status.code(), Some(1));
    let j: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["status"], "not_controllable");
    // A dynamic model is refused the same way.
    let (code, err) = failure(&["steer", "boat", "--from", "0,0,0", "--to", "1,2,0"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("dynamic") && err.contains("steer plans for"),
        "{err}"
    );
}

#[test]
fn a_missed_goal_is_reported_with_exit_code_1() {
    // A tolerance below what this plan's simulation meets (about 10⁻¹³): the plan is
    // printed, its status is `missed`.
    let out = kinodyn(&[
        "steer",
        "car_rwd",
        "--from",
        "0,0,0",
        "--to",
        "3,4,1",
        "--tolerance",
        "1e-14",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let j: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["status"], "missed");
    assert_eq!(j["tolerance"], 1e-14);
    assert!(j["error"].as_f64().unwrap() > 1e-14);
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("missed") && err.contains("tolerance"), "{err}");
    // A goal 1.4·10⁹ m away: a steering angle left at 10⁻¹⁶ rad turns the car off by
    // tens of metres along the straight; the report says so.
    let out = kinodyn(&["steer", "car_rwd", "--from", "0,0,0", "--to", "1e9,1e9,0"]);
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.lines()
            .any(|l| l.starts_with("error:") && l.contains("missed")),
        "{text}"
    );
    // Within the tolerance the same text says reached, exit 0.
    let out = kinodyn(&["steer", "car_rwd", "--from", "0,0,0", "--to", "3,4,1"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains(", reached (tolerance 1e-6)"), "{text}");
    // Goals where the doubles are coarser than the tolerance are refused before work.
    let (code, err) = failure(&["steer", "unicycle", "--from", "0,0,0", "--to", "1e12,0,0"]);
    assert_eq!(code, 2);
    assert!(err.contains("--to") && err.contains("tolerance"), "{err}");
}

/// The kinds and columns of the pictures of a `--plot` JSON.
fn pictures(j: &Value) -> Vec<(String, Vec<String>)> {
    j["plot"]["pictures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let cols = p["columns"]
                .as_array()
                .unwrap()
                .iter()
                .map(|c| c.as_str().unwrap().to_string())
                .collect();
            (p["kind"].as_str().unwrap().to_string(), cols)
        })
        .collect()
}

#[test]
fn the_drawings_follow_the_structure_not_the_names() {
    let svg = temp("structure.svg");
    let svg = svg.to_str().unwrap();
    let buggy_file = fixture("buggy_plot", BUGGY);
    let j = json(&[
        "simulate",
        buggy_file.to_str().unwrap(),
        "--x0",
        "0.2,0,0,0",
        "--u",
        "0,1",
        "--tf",
        "2",
        "--plot",
        svg,
    ]);
    let p = pictures(&j);
    assert_eq!(p[0].0, "path");
    assert_eq!(p[0].1, ["east", "north", "heading", "delta"]);
    assert_eq!(
        p[1],
        (
            "configuration".into(),
            vec!["east".into(), "north".into(), "heading".into()]
        )
    );
    let rover_file = fixture("rover_plot", ROVER);
    let j = json(&[
        "steer",
        rover_file.to_str().unwrap(),
        "--from",
        "0,0,0",
        "--to",
        "1,2,1",
        "--plot",
        svg,
    ]);
    assert_eq!(pictures(&j)[0].1, ["px", "py", "yaw"]);
    // Coordinates named x, y, theta and phi, but no vehicle's G: time series alone.
    let file = fixture(
        "names_only",
        r#"
format = 1
name = "car_rwd"
[coordinates]
x = {}
y = {}
theta = { kind = "angle" }
phi = { kind = "angle" }
[kinematics]
inputs = ["a", "b"]
G = [[1, 0], [0, 1], [0, 0], [0, 0]]
"#,
    );
    let j = json(&[
        "simulate",
        file.to_str().unwrap(),
        "--x0",
        "0,0,0,0",
        "--u",
        "1,1",
        "--tf",
        "1",
        "--plot",
        svg,
    ]);
    let kinds: Vec<String> = pictures(&j).into_iter().map(|p| p.0).collect();
    assert_eq!(kinds, ["time_series"]);
    std::fs::remove_file(svg).ok();
}
