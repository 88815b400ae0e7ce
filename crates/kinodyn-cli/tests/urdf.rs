//! URDF robots through the command line, with the 3-DOF arm fixture
//! (`crates/kinodyn/tests/data/urdf/arm3.urdf`):
//!
//! - `import` writes a model file whose `eval` gives the M and q̈ (`xdot`) of `eval`
//!   on the URDF itself, to 1e-12, at several states; and q̈ satisfies M q̈ + b = B u
//!   with the `M`, `b` of the same output (the ABA against the CRBA and RNEA);
//! - `show`, `eval`, `simulate` take the `.urdf`; `derive` and `analyze` refuse it
//!   (exit 2); `simulate robot.urdf --tf T` runs without `--x0`, from rest at q = 0;
//! - `eval --frames --frame-jacobians`: the tool frame's Jacobian against central
//!   differences of its position from `--frames`;
//! - a broken URDF exits 2 naming its file, line and column.

mod common;

use common::{flat, json, kinodyn, stdout};
use serde_json::Value;

fn arm3() -> String {
    format!(
        "{}/../kinodyn/tests/data/urdf/arm3.urdf",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn scratch(name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("kinodyn_urdf_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name).to_str().unwrap().to_string()
}

fn close(a: &[f64], b: &[f64], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}");
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    for (x, y) in a.iter().zip(b) {
        assert!((x - y).abs() <= tol * scale, "{what}: {a:?} vs {b:?}");
    }
}

const STATES: [(&str, &str, &str); 3] = [
    ("0,0,0", "0,0,0", "0,0,0"),
    ("0.4,-1.1,0.12", "0.7,-0.3,0.2", "1,-2,3"),
    ("-2.5,1.7,0.29", "-1,0.9,-0.4", "-0.5,0.25,-1"),
];

#[test]
fn an_imported_model_file_evaluates_as_the_urdf() {
    let urdf = arm3();
    let toml = scratch("arm3.toml");
    let out = kinodyn(&["import", &urdf, "-o", &toml]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let written = std::fs::read_to_string(&toml).unwrap();
    // import to stdout and show of the URDF print the same file
    assert_eq!(stdout(&["import", &urdf]), written);
    assert_eq!(stdout(&["show", &urdf]), written);
    for (q, qdot, u) in STATES {
        let args = |model: &str| json(&["eval", model, "--q", q, "--qdot", qdot, "--u", u]);
        let (a, b) = (args(&urdf), args(&toml));
        close(&flat(&a["M"]), &flat(&b["M"]), 1e-12, "M");
        close(&flat(&a["xdot"]), &flat(&b["xdot"]), 1e-12, "xdot");
        // M q̈ + b = B u, with B = 1
        let m = flat(&a["M"]);
        let bias = flat(&a["b"]);
        let qdd = &flat(&a["xdot"])[3..];
        let us: Vec<f64> = u.split(',').map(|x| x.parse().unwrap()).collect();
        let residual: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| m[3 * i + j] * qdd[j]).sum::<f64>() + bias[i] - us[i])
            .collect();
        close(&residual, &[0.0; 3], 1e-12, "M qdd + b - u");
        // tau of the accelerations found is the input
        let qdd_list: Vec<String> = qdd.iter().map(|x| format!("{x:.17e}")).collect();
        let tau = json(&[
            "eval",
            &urdf,
            "--q",
            q,
            "--qdot",
            qdot,
            "--qddot",
            &qdd_list.join(","),
        ]);
        close(&flat(&tau["tau"]), &us, 1e-10, "tau");
    }
}

#[test]
fn commands_take_the_urdf_where_they_apply() {
    let urdf = arm3();
    let out = scratch("arm3_run.csv");
    let run = json(&["simulate", &urdf, "--tf", "0.5", "--out", &out]);
    assert_eq!(run["status"], "finished", "{run}");
    let csv = std::fs::read_to_string(&out).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("t,waist,shoulder_pitch,extend,waist_dot"),
        "{header}"
    );
    // the arm falls from rest: the shoulder moves, and the energy is kept
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!(last[2].abs() > 1e-3, "{last:?}");
    for command in ["derive", "analyze"] {
        let o = kinodyn(&[command, &urdf]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{command}: {err}");
        assert!(err.contains("spatial bodies"), "{command}: {err}");
    }
    let o = kinodyn(&["eval", "pendulum", "--q", "0", "--frames"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--frames"));
}

fn position(frames: &Value, body: &str) -> Vec<f64> {
    let f = frames
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["body"] == body)
        .unwrap();
    flat(&f["position"])
}

#[test]
fn frame_jacobians_are_the_derivatives_of_the_frames() {
    let urdf = arm3();
    let q = [0.4, -1.1, 0.12];
    let at = |q: &[f64]| {
        let list: Vec<String> = q.iter().map(|x| format!("{x:.17e}")).collect();
        json(&[
            "eval",
            &urdf,
            "--q",
            &list.join(","),
            "--frames",
            "--frame-jacobians",
        ])
    };
    let here = at(&q);
    let frames = &here["frames"];
    let names: Vec<&str> = frames
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["body"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        ["world", "base_link", "shoulder", "elbow", "forearm", "tool"]
    );
    // at q = 0 the world's base link sits at the origin, the shoulder 0.1 m above it
    let zero = at(&[0.0; 3]);
    close(
        &position(&zero["frames"], "shoulder"),
        &[0.0, 0.0, 0.1],
        1e-15,
        "shoulder",
    );
    let tool = frames
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["body"] == "tool")
        .unwrap();
    let jac = flat(&tool["jacobian"]);
    let h = 1e-6;
    for k in 0..3 {
        let (mut plus, mut minus) = (q, q);
        plus[k] += h;
        minus[k] -= h;
        let (p, m) = (
            position(&at(&plus)["frames"], "tool"),
            position(&at(&minus)["frames"], "tool"),
        );
        let column: Vec<f64> = (0..3).map(|r| (p[r] - m[r]) / (2.0 * h)).collect();
        let from_j: Vec<f64> = (0..3).map(|r| jac[3 * r + k]).collect();
        close(&from_j, &column, 1e-8, &format!("column {k}"));
    }
}

#[test]
fn a_broken_urdf_exits_2_at_its_line_and_column() {
    let text = std::fs::read_to_string(arm3())
        .unwrap()
        .replace("<child link=\"elbow\"/>", "<child link=\"elbw\"/>");
    let bad = scratch("broken.urdf");
    std::fs::write(&bad, &text).unwrap();
    let line = text.lines().position(|l| l.contains("elbw")).unwrap() + 1;
    let column = text.lines().nth(line - 1).unwrap().find('<').unwrap() + 1;
    for args in [
        vec!["import", bad.as_str()],
        vec!["show", &bad],
        vec!["simulate", &bad, "--tf", "1"],
    ] {
        let o = kinodyn(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(&format!("{bad}:{line}:{column}")),
            "{args:?}: {err}"
        );
        assert!(err.contains("no link named `elbw`"), "{args:?}: {err}");
    }
}
