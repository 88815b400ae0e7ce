//! Bounded runs and safe files: budgets that end adaptive runs with a status,
//! non-finite values that end a run instead of being written, outputs that may
//! not replace an input or each other, inputs read up to a limit, and a batch
//! summary that survives any name length.

mod common;

use common::{failure, kinodyn, numbers, temp};
use serde_json::Value;

/// The stdout JSON and stderr of a run that ends with exit code 1 (a failure
/// status, the trajectory so far printed).
fn failed_run(args: &[&str]) -> (Value, String) {
    let mut all = args.to_vec();
    all.push("--json");
    let out = kinodyn(&all);
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let j = serde_json::from_slice(&out.stdout).expect("the trajectory so far");
    (j, stderr)
}

#[test]
fn adaptive_run_of_a_stiff_force_ends_at_the_step_budget() {
    // damping of 10⁶ N m s/rad makes dopri5 take ~3·10⁵ steps a second; 500 end it
    let (j, e) = failed_run(&[
        "simulate",
        "pendulum",
        "--x0",
        "1,0",
        "--u",
        "-1e6*q_dot",
        "--tf",
        "10",
        "--max-steps",
        "500",
    ]);
    assert_eq!(j["status"], "step_budget");
    let st = &j["stats"];
    let steps = st["accepted_steps"].as_u64().unwrap() + st["rejected_steps"].as_u64().unwrap();
    assert_eq!(steps, 500);
    let t = numbers(&j["t"]);
    assert!(*t.last().unwrap() < 1.0, "{t:?}");
    assert!(
        e.contains("step_budget") && e.contains("--max-steps"),
        "{e}"
    );
}

#[test]
fn adaptive_run_without_dt_ends_at_the_sample_budget() {
    let (j, e) = failed_run(&[
        "simulate",
        "pendulum",
        "--x0",
        "1,0",
        "--tf",
        "100",
        "--max-samples",
        "20",
    ]);
    assert_eq!(j["status"], "sample_budget");
    assert_eq!(numbers(&j["t"]).len(), 20);
    assert!(e.contains("--max-samples"), "{e}");
}

#[test]
fn a_grid_over_the_sample_budget_is_refused_before_the_run() {
    // tf/dt = 100 steps make 101 samples
    let args = [
        "simulate", "pendulum", "--x0", "1,0", "--tf", "1", "--dt", "0.01",
    ];
    for method in ["dopri5", "rk4"] {
        let mut a = args.to_vec();
        a.extend(["--method", method, "--max-samples", "100"]);
        let (code, e) = failure(&a);
        assert_eq!(code, 2, "{e}");
        assert!(
            e.contains("--dt 0.01") && e.contains("--max-samples"),
            "{e}"
        );
        let mut a = args.to_vec();
        a.extend(["--method", method, "--max-samples", "101", "--json"]);
        let j: Value = serde_json::from_str(&common::stdout(&a)).unwrap();
        assert_eq!(numbers(&j["t"]).len(), 101);
        assert_eq!(j["status"], "finished");
    }
    let mut a = args.to_vec();
    a.extend(["--method", "rk4", "--max-steps", "99"]);
    let (code, e) = failure(&a);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--max-steps"), "{e}");
    for flag in ["--max-steps", "--max-samples"] {
        let mut a = args.to_vec();
        a.extend([flag, "0"]);
        assert_eq!(failure(&a).0, 2);
    }
}

#[test]
fn an_input_that_overflows_ends_in_non_finite_with_finite_output() {
    // u = tan(t)·10³⁰⁰ drives q̇ to ~10³⁰⁰: the energy ½ m l² q̇² overflows at once
    let path = temp("overflow.csv");
    let (j, e) = failed_run(&[
        "simulate",
        "pendulum",
        "--x0",
        "0,0",
        "--u",
        "tan(t)*1e300",
        "--tf",
        "2",
        "--method",
        "rk4",
        "--dt",
        "0.1",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert_eq!(j["status"], "non_finite");
    assert!(e.contains("non_finite"), "{e}");
    let energy = numbers(&j["energy"]);
    assert!(energy.iter().all(|v| v.is_finite()), "{energy:?}");
    assert!(j["energy_drift"].as_f64().unwrap().is_finite());
    let csv = std::fs::read_to_string(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    for line in csv.lines().skip(1) {
        for v in line.split(',') {
            assert!(v.parse::<f64>().unwrap().is_finite(), "{line}");
        }
    }
}

#[test]
fn an_input_that_overflows_ends_in_non_finite_under_the_adaptive_methods() {
    // under dopri5 and dop853 the stages stay finite while their error estimate
    // overflows; the step shrinks to nothing, and the run ends non_finite (not
    // step_underflow, not finished), the CSV holding the finite samples only
    for method in ["dopri5", "dop853"] {
        let path = temp(&format!("overflow_{method}.csv"));
        let (j, e) = failed_run(&[
            "simulate",
            "pendulum",
            "--x0",
            "0.1,0",
            "--u",
            "tan(t)*1e300",
            "--tf",
            "3",
            "--method",
            method,
            "--out",
            path.to_str().unwrap(),
        ]);
        assert_eq!(j["status"], "non_finite", "{method}: {e}");
        assert!(e.contains("non_finite"), "{e}");
        let csv = std::fs::read_to_string(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        let rows: Vec<&str> = csv.lines().skip(1).collect();
        assert!(!rows.is_empty(), "{method}: the initial sample is written");
        for line in rows {
            for v in line.split(',') {
                assert!(v.parse::<f64>().unwrap().is_finite(), "{line}");
            }
        }
    }
}

#[test]
fn plot_refuses_to_write_over_its_input() {
    let path = temp("plot_in.csv");
    let text = "t,x\n0,1\n1,2\n";
    std::fs::write(&path, text).unwrap();
    // the same file by another spelling
    let dotted = path
        .parent()
        .unwrap()
        .join(".")
        .join(path.file_name().unwrap());
    let (code, e) = failure(&[
        "plot",
        path.to_str().unwrap(),
        "-o",
        dotted.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("is also the input"), "{e}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), text);
    let _ = std::fs::remove_file(&path);
}

#[test]
fn simulate_refuses_an_output_that_is_an_input_or_the_other_output() {
    let table = temp("u_table_in.csv");
    let text = "t,tau\n0,0\n1,1\n";
    std::fs::write(&table, text).unwrap();
    let base = ["simulate", "pendulum", "--x0", "0,0", "--tf", "1"];
    let mut a = base.to_vec();
    a.extend([
        "--u-table",
        table.to_str().unwrap(),
        "--out",
        table.to_str().unwrap(),
    ]);
    let (code, e) = failure(&a);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--out") && e.contains("--u-table"), "{e}");
    assert_eq!(std::fs::read_to_string(&table).unwrap(), text);
    let _ = std::fs::remove_file(&table);
    // `--plot` cares not for the extension: one file for both is refused
    let svg = temp("both.csv");
    let mut a = base.to_vec();
    a.extend([
        "--out",
        svg.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    let (code, e) = failure(&a);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--plot") && e.contains("--out"), "{e}");
    assert!(!svg.exists());
}

#[test]
fn an_unwritable_out_is_bad_input_before_the_run() {
    let missing = temp("no_such_dir").join("run.csv");
    // a run of 10⁷ stiff steps would take seconds; the refusal comes first
    let started = std::time::Instant::now();
    let (code, e) = failure(&[
        "simulate",
        "pendulum",
        "--x0",
        "1,0",
        "--u",
        "-1e8*q_dot",
        "--tf",
        "10",
        "--out",
        missing.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--out") && e.contains("no_such_dir"), "{e}");
    assert!(started.elapsed().as_secs() < 5);
    let dir = temp("out_is_a_dir.csv");
    std::fs::create_dir_all(&dir).unwrap();
    let (code, e) = failure(&[
        "simulate",
        "pendulum",
        "--x0",
        "1,0",
        "--tf",
        "1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let _ = std::fs::remove_dir(&dir);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("is a directory"), "{e}");
}

#[test]
fn an_existing_out_is_replaced_whole() {
    let path = temp("replaced.csv");
    std::fs::write(
        &path,
        "old contents that are longer than the new ones\n".repeat(100),
    )
    .unwrap();
    let out = kinodyn(&[
        "simulate",
        "pendulum",
        "--x0",
        "1,0",
        "--tf",
        "0.2",
        "--dt",
        "0.1",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let csv = std::fs::read_to_string(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    assert!(csv.starts_with("t,q,q_dot,tau,energy\n"), "{csv}");
    assert_eq!(csv.lines().count(), 4);
}

#[test]
fn plot_refuses_non_finite_data_naming_the_line_and_column() {
    let path = temp("nan.csv");
    std::fs::write(&path, "t,x,y\n0,1,2\n0.5,inf,3\n").unwrap();
    let svg = temp("nan.svg");
    let (code, e) = failure(&["plot", path.to_str().unwrap(), "-o", svg.to_str().unwrap()]);
    let _ = std::fs::remove_file(&path);
    assert_eq!(code, 2, "{e}");
    assert!(
        e.contains("nan.csv:3: field 2") && e.contains("column `x`") && e.contains("finite"),
        "{e}"
    );
    assert!(!svg.exists());
}

#[test]
fn input_files_over_the_size_limit_are_refused() {
    let table = temp("big_table.csv");
    std::fs::write(&table, "t,tau\n0,0\n1,1\n2,0\n").unwrap();
    let (code, e) = failure(&[
        "simulate",
        "pendulum",
        "--x0",
        "0,0",
        "--tf",
        "1",
        "--u-table",
        table.to_str().unwrap(),
        "--max-data-bytes",
        "10",
    ]);
    assert_eq!(code, 2, "{e}");
    assert!(
        e.contains("--u-table") && e.contains("--max-data-bytes"),
        "{e}"
    );
    let svg = temp("big.svg");
    let (code, e) = failure(&[
        "plot",
        table.to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
        "--max-data-bytes",
        "10",
    ]);
    let _ = std::fs::remove_file(&table);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("10 bytes"), "{e}");
    #[cfg(unix)]
    {
        let (code, e) = failure(&["plot", "/dev/zero", "-o", svg.to_str().unwrap()]);
        assert_eq!(code, 2, "{e}");
        let (code, e) = failure(&[
            "simulate",
            "unicycle",
            "--x0",
            "0,0,0",
            "--tf",
            "1",
            "--segments",
            "/dev/zero",
        ]);
        assert_eq!(code, 2, "{e}");
        assert!(e.contains("--segments"), "{e}");
    }
}

#[test]
fn batch_summary_of_a_very_long_coordinate_name_does_not_panic() {
    // a name longer than 65,535 characters, the most a format width may be
    let name = format!("q{}", "a".repeat(70_000));
    let model = temp("long_name.toml");
    std::fs::write(
        &model,
        format!(
            "format = 1\nname = \"long\"\n[coordinates]\n{name} = {{ kind = \"length\" }}\n\
             [inputs]\nnames = [\"f\"]\n[dynamics]\nmass_matrix = [[\"1\"]]\n\
             input_matrix = [[1]]\n"
        ),
    )
    .unwrap();
    let out = kinodyn(&[
        "simulate",
        model.to_str().unwrap(),
        "--x0",
        "0,1",
        "--tf",
        "1",
        "--batch",
        "3",
        "--vary",
        &format!("{name}=0..1"),
    ]);
    let _ = std::fs::remove_file(&model);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let text = String::from_utf8(out.stdout).unwrap();
    // the final q = q(0) + 1 · t for q̈ = 0, q̇ = 1: its row lists min, mean and max
    let row = text
        .lines()
        .find(|l| l.trim_start().starts_with(&name))
        .expect("the state's row");
    let values: Vec<f64> = row
        .split_whitespace()
        .skip(1)
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(values.len(), 3, "{row:.200}");
    assert!(values.iter().all(|v| (1.0..2.0).contains(v)), "{values:?}");
}

/// The point pendulum: a point mass (x, y) with h = x² + y² − l² = 0, l = 1.
const POINT_PENDULUM: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../kinodyn/tests/data/constrained/point_pendulum.toml"
);

#[test]
fn an_initial_state_off_a_holonomic_constraint_is_refused_with_its_residual() {
    // (0.5, 0) is off the unit circle: h = 0.25 − 1 = −0.75
    for (form, x0) in [("reduced", "0.5,0,0"), ("multipliers", "0.5,0,0,0")] {
        let (code, e) = failure(&[
            "simulate",
            POINT_PENDULUM,
            "--form",
            form,
            "--x0",
            x0,
            "--tf",
            "1",
        ]);
        assert_eq!(code, 2, "{e}");
        assert!(e.contains("--x0") && e.contains("-7.5e-1"), "{e}");
    }
    // on the circle the run goes, and stays on it
    let j: Value = serde_json::from_str(&common::stdout(&[
        "simulate",
        POINT_PENDULUM,
        "--x0",
        "0.6,-0.8,0.5",
        "--tf",
        "1",
        "--json",
    ]))
    .unwrap();
    assert_eq!(j["status"], "finished");
    for x in common::matrix(&j["x"]) {
        assert!((x[0] * x[0] + x[1] * x[1] - 1.0).abs() < 1e-6, "{x:?}");
    }
}

#[test]
fn a_raised_holonomic_tolerance_lets_an_initial_state_off_the_constraint_run() {
    // h(0.5, 0) = −0.75 against the scale s = max(1, 0.25 + 0 + 1) = 1.25: refused
    // at τ = 0.5 (0.625 < 0.75), run at τ = 1 (1.25 > 0.75)
    let base = [
        "simulate",
        POINT_PENDULUM,
        "--x0",
        "0.5,0,0",
        "--tf",
        "0.1",
        "--holonomic-tolerance",
    ];
    let (code, e) = failure(&[&base[..], &["0.5"]].concat());
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("5e-1 · 1.25e0"), "{e}");
    common::stdout(&[&base[..], &["1"]].concat());
    let (code, e) = failure(&[&base[..], &["nan"]].concat());
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--holonomic-tolerance"), "{e}");
}

#[test]
fn a_batch_whose_draw_leaves_a_holonomic_constraint_is_refused_before_any_run() {
    // the reduced state (x, y, phi_dot) on the unit circle; x drawn on its own, or
    // the radius l, leaves it: refused naming the run, the draw and the residual,
    // and no output is written
    let out = temp("refused_batch.csv");
    let _ = std::fs::remove_file(&out);
    for (vary, drawn) in [("x=0.5..0.55", "x = 0.5"), ("l=1.1..1.2", "l = 1.1")] {
        let (code, e) = failure(&[
            "simulate",
            POINT_PENDULUM,
            "--x0",
            "0.6,-0.8,0.5",
            "--tf",
            "1",
            "--batch",
            "3",
            "--vary",
            vary,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{e}");
        assert!(e.contains("--vary: run 0 (") && e.contains(drawn), "{e}");
        assert!(
            e.contains("point_pendulum.toml:27:14: holonomic constraint 1")
                && e.contains("h(q) = "),
            "{e}"
        );
        assert!(e.contains("--holonomic-tolerance"), "{e}");
        assert!(!out.exists(), "{e}");
    }
    // the run index is the first drawn off: x in [0.6, 0.6 + 1e-12) stays within
    // τ = 1e-9 of the circle at y = -0.8 (|h| ≤ 2·0.6·1e-12)
    let text = common::stdout(&[
        "simulate",
        POINT_PENDULUM,
        "--x0",
        "0.6,-0.8,0.5",
        "--tf",
        "0.1",
        "--batch",
        "2",
        "--vary",
        "x=0.6..0.600000000001",
    ]);
    assert!(text.contains("finished 2"), "{text}");
    // the pseudo-velocity is free: every draw is on the constraints
    let text = common::stdout(&[
        "simulate",
        POINT_PENDULUM,
        "--x0",
        "0.6,-0.8,0.5",
        "--tf",
        "0.1",
        "--batch",
        "3",
        "--vary",
        "phi_dot=-1..1",
    ]);
    assert!(text.contains("finished 3"), "{text}");
}

#[test]
fn multiplier_form_velocities_off_the_constraints_are_refused_with_their_residual() {
    // ∇h = (2x, 2y) = (1.2, −1.6) at (0.6, −0.8): q̇ = (1, 0) gives ∇hᵀq̇ = 1.2
    let base = [
        "simulate",
        POINT_PENDULUM,
        "--form",
        "multipliers",
        "--x0",
        "0.6,-0.8,1,0",
        "--tf",
        "0.1",
    ];
    let (code, e) = failure(&base);
    assert_eq!(code, 2, "{e}");
    assert!(
        e.contains("--x0 0.6,-0.8,1,0: ")
            && e.contains("holonomic constraint 1 (`x^2 + y^2 - l^2` = 0) at velocity level")
            && e.contains("= 1.2e0")
            && e.contains("--velocity-tolerance"),
        "{e}"
    );
    // the scale is max(1, |1.2·1| + |−1.6·0|) = 1.2: τ = 2 lets it run
    common::stdout(&[&base[..], &["--velocity-tolerance", "2"]].concat());
    let (code, e) = failure(&[&base[..], &["--velocity-tolerance", "-1"]].concat());
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--velocity-tolerance -1: must be"), "{e}");
    // tangent to the circle, q̇ = (0.8, 0.6): it runs
    common::stdout(&[
        "simulate",
        POINT_PENDULUM,
        "--form",
        "multipliers",
        "--x0",
        "0.6,-0.8,0.8,0.6",
        "--tf",
        "0.1",
    ]);
    // the unicycle's Pfaffian row sin θ ẋ − cos θ ẏ = 0 at θ = 0: a slip ẏ = 0.5
    let (code, e) = failure(&[
        "simulate",
        "unicycle_dynamic",
        "--form",
        "multipliers",
        "--x0",
        "0,0,0,1,0.5,0",
        "--tf",
        "1",
    ]);
    assert_eq!(code, 2, "{e}");
    assert!(
        e.contains("Pfaffian constraint 1") && e.contains("a(q)ᵀq̇ = -5e-1"),
        "{e}"
    );
}

#[test]
fn a_batch_drawing_multiplier_form_velocities_off_the_constraints_is_refused() {
    let run = |vary: &str| {
        kinodyn(&[
            "simulate",
            "unicycle_dynamic",
            "--form",
            "multipliers",
            "--x0",
            "0,0,0,1,0,0",
            "--tf",
            "0.1",
            "--batch",
            "2",
            "--vary",
            vary,
        ])
    };
    // a side velocity, or a heading that turns the row away from q̇ = (1, 0, 0)
    for vary in ["y_dot=0.1..0.2", "theta=0.1..0.2"] {
        let out = run(vary);
        let e = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{e}");
        assert!(
            e.contains("--vary: run 0 (") && e.contains("Pfaffian constraint 1"),
            "{e}"
        );
        assert!(e.contains("--velocity-tolerance"), "{e}");
    }
    // the position is free
    let out = run("x=-1..1");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn an_unsatisfiable_holonomic_constraint_is_refused_at_its_entry() {
    let text = std::fs::read_to_string(POINT_PENDULUM).unwrap();
    let line = 1 + text
        .lines()
        .position(|l| l.starts_with("holonomic = "))
        .unwrap();
    for (h, why) in [("1", "never zero"), ("0", "constrains nothing")] {
        let model = temp(&format!("never_{h}.toml"));
        std::fs::write(
            &model,
            text.replace(
                "holonomic = [\"x^2 + y^2 - l^2\"]",
                &format!("holonomic = [\"{h}\"]"),
            ),
        )
        .unwrap();
        let (code, e) = failure(&[
            "simulate",
            model.to_str().unwrap(),
            "--x0",
            "0,-1,0",
            "--tf",
            "1",
        ]);
        let _ = std::fs::remove_file(&model);
        assert_eq!(code, 2, "{e}");
        // the entry's opening quote: `holonomic = [` is 13 characters
        let at = format!("never_{h}.toml:{line}:14");
        assert!(e.contains(&at) && e.contains(why), "{at}: {e}");
    }
    // no solution, though not a constant: x² + y² + l² > 0 everywhere; the model is
    // refused when read, at the constraint's place, whatever x0
    let model = temp("never_positive.toml");
    std::fs::write(
        &model,
        text.replace("x^2 + y^2 - l^2\"]", "x^2 + y^2 + l^2\"]"),
    )
    .unwrap();
    let (code, e) = failure(&[
        "simulate",
        model.to_str().unwrap(),
        "--x0",
        "0,-1,0",
        "--tf",
        "1",
    ]);
    let _ = std::fs::remove_file(&model);
    assert_eq!(code, 2, "{e}");
    let at = format!("never_positive.toml:{line}:14");
    assert!(e.contains(&at) && e.contains("has no solution"), "{e}");
}
