//! `kinodyn steer` with limits and by shooting: every planner's simulated plan within
//! --v-max, --omega-max and φ_max at every sample of its CSV (read back here, not
//! from the report), printed inputs without `(0)`, `1*` or `+ -`, `--phi-max` refused
//! for the unicycle, shooting for a vehicle and for models that are no vehicle, and a
//! non-controllable model reported `not_controllable` with exit code 1.

mod common;
use common::{failure, json, kinodyn, stdout, temp};
use serde_json::Value;

fn model(file: &str) -> String {
    format!(
        "{}/../kinodyn/tests/data/models/{file}",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// The columns of a CSV file by header.
fn columns(path: &std::path::Path) -> Vec<(String, Vec<f64>)> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut cols: Vec<(String, Vec<f64>)> = header.into_iter().map(|h| (h, vec![])).collect();
    for line in lines {
        for (c, v) in cols.iter_mut().zip(line.split(',')) {
            c.1.push(v.parse().unwrap());
        }
    }
    cols
}

/// max |column| of the CSV.
fn peak(cols: &[(String, Vec<f64>)], name: &str) -> f64 {
    let c = cols
        .iter()
        .find(|(h, _)| h == name)
        .unwrap_or_else(|| panic!("{name}"));
    c.1.iter().fold(0.0_f64, |a, x| a.max(x.abs()))
}

#[test]
fn every_planner_of_the_car_keeps_its_limits_at_every_sample() {
    for method in ["sinusoids", "reeds-shepp", "dubins", "shooting"] {
        let out = temp(&format!("car_limits_{method}.csv"));
        let j = json(&[
            "steer",
            "car_rwd",
            "--from",
            "0,0,0",
            "--to",
            "3,4,1",
            "--method",
            method,
            "--v-max",
            "0.7",
            "--omega-max",
            "0.4",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(j["status"], "reached", "{method}: {j}");
        let cols = columns(&out);
        let (v, w, phi) = (peak(&cols, "v"), peak(&cols, "omega"), peak(&cols, "phi"));
        assert!(
            v <= 0.7 && w <= 0.4 && phi <= 0.6,
            "{method}: {v} {w} {phi}"
        );
        assert_eq!(j["limits"]["phi_max"], 0.6);
        assert!(
            (j["peaks"]["phi"].as_f64().unwrap() - phi).abs() < 1e-12,
            "{method}"
        );
    }
}

#[test]
fn unicycle_sinusoids_keep_the_speed_and_turning_rate_bounds() {
    let out = temp("unicycle_sinusoid_limits.csv");
    let j = json(&[
        "steer",
        "unicycle",
        "--from",
        "0,0,0",
        "--to",
        "2,-1,2",
        "--method",
        "sinusoids",
        "--v-max",
        "0.5",
        "--omega-max",
        "0.3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(j["status"], "reached");
    let cols = columns(&out);
    assert!(peak(&cols, "v") <= 0.5 && peak(&cols, "omega") <= 0.3);
    // Time-scaled to the bounds: one of them is reached (within the grid's margin).
    let (v, w) = (peak(&cols, "v") / 0.5, peak(&cols, "omega") / 0.3);
    assert!(v.max(w) > 0.999, "{v} {w}");
}

#[test]
fn printed_inputs_are_simplified() {
    for args in [["car_rwd", "3,4,1"], ["unicycle", "1,2,0.5"]] {
        let call = [
            "steer",
            args[0],
            "--from",
            "0,0,0",
            "--to",
            args[1],
            "--method",
            "sinusoids",
        ];
        let text = stdout(&call);
        let j = json(&call);
        let exprs: Vec<String> = j["segments"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|s| s["inputs"].as_array().unwrap().clone())
            .filter_map(|v| v.as_str().map(String::from))
            .collect();
        assert!(!exprs.is_empty());
        for e in exprs.iter().map(String::as_str).chain([text.as_str()]) {
            for bad in ["(0)", "(1)*", " 1*", "+ -", "- -", "*1)", "^1)"] {
                assert!(!e.contains(bad), "`{bad}` in {e}");
            }
        }
    }
}

#[test]
fn phi_max_is_refused_for_the_unicycle() {
    let (code, err) = failure(&[
        "steer",
        "unicycle",
        "--from",
        "0,0,0",
        "--to",
        "1,1,0",
        "--phi-max",
        "0.5",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--phi-max") && err.contains("no steering angle"),
        "{err}"
    );
}

#[test]
fn shooting_steers_a_trailer_within_input_and_coordinate_bounds() {
    let out = temp("trailer_shooting.csv");
    let trailer = model("car_two_trailers.toml");
    let j = json(&[
        "steer",
        &trailer,
        "--from",
        "0,0,0,0,0,0",
        "--to",
        "1.5,0.3,0.1,0,0.05,0",
        "--input-max",
        "0.5,0.2",
        "--coordinate-max",
        "phi=0.8",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(j["method"], "shooting");
    assert_eq!(j["status"], "reached", "{j}");
    assert_eq!(j["controllable"], true);
    assert!(j["error"].as_f64().unwrap() <= 1e-6);
    assert!(j["shooting"]["iterations"].as_u64().unwrap() > 0);
    let cols = columns(&out);
    assert!(peak(&cols, "v") <= 0.5 && peak(&cols, "omega") <= 0.2);
    assert!(peak(&cols, "phi") <= 0.8);
    // The CSV ends at the goal.
    let last = |name: &str| {
        cols.iter()
            .find(|(h, _)| h == name)
            .unwrap()
            .1
            .last()
            .copied()
    };
    assert!((last("x").unwrap() - 1.5).abs() < 1e-6 && (last("y").unwrap() - 0.3).abs() < 1e-6);
    let keys: Vec<&String> = j.as_object().unwrap().keys().collect();
    assert_eq!(
        keys,
        [
            "method",
            "segments",
            "coordinates",
            "start",
            "goal",
            "reached",
            "error",
            "simulation",
            "status",
            "tolerance",
            "controllable",
            "shooting",
            "peaks",
            "input_max"
        ]
    );
}

#[test]
fn shooting_steers_the_car_to_the_wheel_straight() {
    let j = json(&[
        "steer",
        "car_rwd",
        "--from",
        "0,0,0",
        "--to",
        "1,0.5,0.3",
        "--method",
        "shooting",
    ]);
    assert_eq!(j["status"], "reached", "{j}");
    assert!(j["phi"].as_f64().unwrap().abs() <= 1e-6);
    assert!(j["peaks"]["phi"].as_f64().unwrap() <= 0.6);
    assert_eq!(j["shooting"]["converged"], true);
}

#[test]
fn a_model_failing_the_rank_condition_exits_1_not_controllable() {
    let m = model("holonomic_pair.toml");
    let out = kinodyn(&["steer", &m, "--from", "0,0,0", "--to", "1,1,1", "--json"]);
    assert_eq!(out.status.code(), Some(1));
    let j: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["status"], "not_controllable");
    assert_eq!(j["controllable"], false);
    assert!((j["error"].as_f64().unwrap() - 1.0).abs() < 1e-9);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("not_controllable"), "{err}");
}

#[test]
fn models_that_are_no_vehicle_offer_only_shooting() {
    let m = model("chained5.toml");
    let (code, err) = failure(&[
        "steer",
        &m,
        "--from",
        "0,0,0,0,0",
        "--to",
        "1,0,0,0,0",
        "--method",
        "dubins",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--method dubins") && err.contains("shooting"),
        "{err}"
    );
    let (code, err) = failure(&["steer", &m, "--from", "0,0,0", "--to", "1,0,0,0,0"]);
    assert_eq!(code, 2);
    assert!(err.contains("--from") && err.contains("z5"), "{err}");
    let (code, err) = failure(&[
        "steer",
        &m,
        "--from",
        "0,0,0,0,0",
        "--to",
        "1,0,0,0,0",
        "--v-max",
        "1",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--input-max"), "{err}");
}
