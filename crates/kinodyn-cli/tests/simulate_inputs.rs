//! `kinodyn simulate` inputs: piecewise segments, a steering plan and CSV tables.

mod common;

use common::{close, failure, json, matrix, temp};
use serde_json::Value;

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
fn a_malformed_table_is_refused_at_its_line() {
    // line 1 a comment, 3 empty, 5 a quoted field; line 6 has two fields of three:
    // the line counts every line of the file, the column is the first one missing
    let table = temp("ragged.csv");
    let path = table.to_str().unwrap();
    std::fs::write(
        &table,
        "# a ramp in v\nt,v,omega\n\n0,0,0\n1,\"1\",0\n2,2\n",
    )
    .unwrap();
    let args = [
        "simulate",
        "unicycle",
        "--x0",
        "0,0,0",
        "--u-table",
        path,
        "--tf",
        "1",
    ];
    let (code, stderr) = failure(&args);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains(&format!("--u-table {path}:6:3: expected 3 fields, found 2")),
        "{stderr}"
    );
    // a number that is not one names its line and column the same way
    std::fs::write(&table, "t,v,omega\r\n0,0,0\r\n\r\n1,0,1e\r\n").unwrap();
    let (code, stderr) = failure(&args);
    std::fs::remove_file(&table).ok();
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains(&format!(
            "--u-table {path}:4:3: `1e` is not a finite number"
        )),
        "{stderr}"
    );
}
