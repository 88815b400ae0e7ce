//! `kinodyn plot FILE.csv … -o FILE.svg` and `kinodyn steer … --plot FILE.svg`: the
//! pictures drawn for a saved trajectory and a simulated plan, and the errors for bad
//! files and flags.

mod common;

use common::{failure, json, stdout};
use std::path::PathBuf;

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("kinodyn-plot-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A unicycle arc as the trajectory writer writes it: x = sin t, y = 1 − cos t, θ = t.
fn arc_csv() -> String {
    let mut s = String::from("t,x,y,theta,v,omega\n");
    for k in 0..=40 {
        let t = k as f64 * 0.05;
        s += &format!("{t},{},{},{t},1,1\n", t.sin(), 1.0 - t.cos());
    }
    s
}

fn path_str(p: &std::path::Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn plot_draws_the_pictures_that_fit_and_reports_them() {
    let dir = scratch("fit");
    let csv = dir.join("arc.csv");
    std::fs::write(&csv, arc_csv()).unwrap();
    let svg = dir.join("arc.svg");
    let j = json(&["plot", path_str(&csv), "-o", path_str(&svg)]);
    assert_eq!(j["samples"], 41);
    let kinds: Vec<&str> = j["pictures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["kind"].as_str().unwrap())
        .collect();
    assert_eq!(kinds, ["path", "configuration", "time_series"]);
    assert_eq!(
        j["pictures"][2]["columns"],
        serde_json::json!(["t", "x", "y", "theta", "v", "omega"])
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    for title in ["x (m)", "y (m)", "θ (rad)", "t (s)", "ω (rad/s)", "v (m/s)"] {
        assert!(text.contains(&format!(">{title}</text>")), "{title}");
    }
    // the same file drawn twice is the same bytes
    let again = dir.join("again.svg");
    stdout(&["plot", path_str(&csv), "-o", path_str(&again)]);
    assert_eq!(std::fs::read(&svg).unwrap(), std::fs::read(&again).unwrap());
}

#[test]
fn plot_flags_choose_the_columns() {
    let dir = scratch("flags");
    let csv = dir.join("arc.csv");
    std::fs::write(&csv, arc_csv()).unwrap();
    let svg = dir.join("o.svg");
    let j = json(&[
        "plot",
        path_str(&csv),
        "--xy",
        "y,x",
        "--series",
        "theta",
        "--wheelbase",
        "0.3",
        "-o",
        path_str(&svg),
    ]);
    assert_eq!(
        j["pictures"][0]["columns"],
        serde_json::json!(["y", "x", "theta"])
    );
    assert_eq!(
        j["pictures"][2]["columns"],
        serde_json::json!(["t", "theta"])
    );
    let text = stdout(&[
        "plot",
        path_str(&csv),
        "--series",
        "v",
        "-o",
        path_str(&svg),
    ]);
    assert!(text.starts_with("wrote "), "{text}");
}

#[test]
fn plot_errors_name_the_file_line_or_flag() {
    let dir = scratch("errors");
    let svg = dir.join("o.svg");
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "t,x\n0,1\n0.1,oops\n").unwrap();
    let (code, err) = failure(&["plot", path_str(&bad), "-o", path_str(&svg)]);
    assert_eq!(code, 2);
    assert!(
        err.contains("bad.csv:3: field 2") && err.contains("oops"),
        "{err}"
    );

    std::fs::write(&bad, "t,x\n0,1,2\n").unwrap();
    let (_, err) = failure(&["plot", path_str(&bad), "-o", path_str(&svg)]);
    assert!(err.contains("bad.csv:2"), "{err}");

    std::fs::write(&bad, "t,x\n").unwrap();
    let (code, err) = failure(&["plot", path_str(&bad), "-o", path_str(&svg)]);
    assert_eq!(code, 2);
    assert!(err.contains("no samples"), "{err}");

    let (code, err) = failure(&["plot", path_str(&dir.join("missing.csv")), "-o", "x.svg"]);
    assert_eq!(code, 2);
    assert!(err.contains("missing.csv: cannot read"), "{err}");

    let csv = dir.join("arc.csv");
    std::fs::write(&csv, arc_csv()).unwrap();
    let (code, err) = failure(&["plot", path_str(&csv), "--xy", "x,q", "-o", path_str(&svg)]);
    assert_eq!(code, 2);
    assert!(err.contains("--xy: no column `q`"), "{err}");
    let (_, err) = failure(&[
        "plot",
        path_str(&csv),
        "--config",
        "x,y",
        "-o",
        path_str(&svg),
    ]);
    assert!(
        err.contains("--config x,y: expected 3 column names"),
        "{err}"
    );
    let (_, err) = failure(&[
        "plot",
        path_str(&csv),
        "--series",
        "psi",
        "-o",
        path_str(&svg),
    ]);
    assert!(err.contains("--series: no column `psi`"), "{err}");
    let (_, err) = failure(&[
        "plot",
        path_str(&csv),
        "--wheelbase",
        "-1",
        "-o",
        path_str(&svg),
    ]);
    assert!(err.contains("--wheelbase"), "{err}");
    // no SVG is left by a failed run
    assert!(!svg.exists());
}

#[test]
fn steer_plot_draws_the_simulated_plan() {
    let dir = scratch("steer");
    let svg = dir.join("car.svg");
    let j = json(&[
        "steer",
        "car_fwd",
        "--from",
        "0,0,0",
        "--to",
        "-2,3,2",
        "--plot",
        path_str(&svg),
    ]);
    assert!(j["error"].as_f64().unwrap() < 1e-6);
    assert_eq!(j["plot"]["file"], path_str(&svg));
    let p = &j["plot"]["pictures"];
    assert_eq!(
        p[0]["columns"],
        serde_json::json!(["x", "y", "theta", "phi"])
    );
    assert_eq!(
        p[2]["columns"],
        serde_json::json!(["t", "x", "y", "theta", "phi", "v", "omega"])
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.contains(">car_fwd, reeds-shepp: "),
        "the title names the plan"
    );
    assert!(text.contains(">φ (rad)</text>"));
    // the vehicle: a car outline (body and four wheels) at each drawn pose
    let vehicles = &text[text.find("<g class=\"vehicles\">").unwrap()..];
    let vehicles = &vehicles[..vehicles.find("</g>").unwrap()];
    let polygons = vehicles.matches("<polygon").count();
    assert!(polygons >= 15 && polygons % 5 == 0, "{polygons}");

    let uni = dir.join("uni.svg");
    let out = stdout(&[
        "steer",
        "unicycle",
        "--from",
        "0,0,0",
        "--to",
        "1,1,0",
        "--plot",
        path_str(&uni),
    ]);
    assert!(out.lines().last().unwrap().starts_with("wrote "), "{out}");
    let (code, err) = failure(&[
        "steer",
        "unicycle",
        "--from",
        "0,0,0",
        "--to",
        "1,1,0",
        "--plot",
        path_str(&dir.join("no/such/dir/u.svg")),
    ]);
    assert_eq!(code, 1);
    assert!(
        err.contains("--plot") && err.contains("cannot write"),
        "{err}"
    );
}
