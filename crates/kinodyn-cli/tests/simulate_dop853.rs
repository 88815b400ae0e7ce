//! `kinodyn simulate --method dop853`: the unicycle's arc against its closed form
//! (at the accepted steps, on an output grid, in a batch of drawn headings), its
//! evaluation count against dopri5's, the method's name in the JSON, and the
//! tolerance flags' errors.

mod common;

use common::{close, failure, json, matrix, numbers};
use std::path::PathBuf;

/// The arc of the unicycle at constant (v, ω) from (0, 0, θ₀):
/// x = (v/ω)(sin(θ₀ + ωt) − sin θ₀), y = (v/ω)(cos θ₀ − cos(θ₀ + ωt)), θ = θ₀ + ωt.
fn arc(v: f64, w: f64, theta0: f64, t: f64) -> [f64; 3] {
    let th = theta0 + w * t;
    [
        v / w * (th.sin() - theta0.sin()),
        v / w * (theta0.cos() - th.cos()),
        th,
    ]
}

fn evaluations(j: &serde_json::Value) -> u64 {
    j["stats"]["rhs_evaluations"].as_u64().expect("a count")
}

#[test]
fn follows_the_arc_with_fewer_evaluations_than_dopri5() {
    let args = [
        "simulate", "unicycle", "--x0", "0,0,0", "--u", "1, 0.5", "--tf", "20",
    ];
    let j = json(&[&args[..], &["--method", "dop853"]].concat());
    assert_eq!(j["status"], "finished");
    assert_eq!(j["method"], "dop853");
    let t = numbers(&j["t"]);
    assert_eq!(*t.last().unwrap(), 20.0);
    for (t, x) in t.iter().zip(matrix(&j["x"])) {
        close(&x, &arc(1.0, 0.5, 0.0, *t), 1e-8);
    }
    // the default tolerances are dopri5's, 1e-9
    let rtol = json(
        &[
            &args[..],
            &["--method", "dop853", "--rtol", "1e-9", "--atol", "1e-9"],
        ]
        .concat(),
    );
    assert_eq!(j["stats"], rtol["stats"]);
    let dopri5 = json(&[&args[..], &["--method", "dopri5"]].concat());
    assert_eq!(dopri5["method"], "dopri5");
    assert!(
        evaluations(&j) < evaluations(&dopri5),
        "{} vs {}",
        j["stats"],
        dopri5["stats"]
    );
}

#[test]
fn dt_is_the_output_spacing() {
    let j = json(&[
        "simulate", "unicycle", "--x0", "0,0,0", "--u", "1, 0.5", "--tf", "10", "--dt", "0.25",
        "--method", "dop853",
    ]);
    let t = numbers(&j["t"]);
    assert_eq!(t.len(), 41);
    for (k, (t, x)) in t.iter().zip(matrix(&j["x"])).enumerate() {
        assert!((t - 0.25 * k as f64).abs() < 1e-12);
        close(&x, &arc(1.0, 0.5, 0.0, *t), 1e-8);
    }
}

#[test]
fn a_batch_runs_dop853_and_says_so() {
    let path: PathBuf =
        std::env::temp_dir().join(format!("kinodyn_dop853_{}_batch.json", std::process::id()));
    let out = path.to_str().unwrap();
    let j = json(&[
        "simulate",
        "unicycle",
        "--x0",
        "0,0,0",
        "--u",
        "1, 0.5",
        "--tf",
        "5",
        "--method",
        "dop853",
        "--batch",
        "4",
        "--vary",
        "theta=-1..1",
        "--out",
        out,
    ]);
    assert_eq!(j["method"], "dop853");
    assert_eq!(j["status"]["finished"], 4);
    let runs: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    std::fs::remove_file(&path).unwrap();
    let runs = runs.as_array().unwrap();
    assert_eq!(runs.len(), 4);
    for r in runs {
        assert_eq!(r["method"], "dop853");
        let theta0 = numbers(&r["x0"])[2];
        let t = numbers(&r["t"]);
        let x = matrix(&r["x"]);
        let last = x.len() - 1;
        assert_eq!(t[last], 5.0);
        close(&x[last], &arc(1.0, 0.5, theta0, 5.0), 1e-8);
    }
}

#[test]
fn tolerances_are_checked() {
    let (code, err) = failure(&[
        "simulate", "unicycle", "--x0", "0,0,0", "--u", "1, 0.5", "--tf", "1", "--method",
        "dop853", "--rtol", "0",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--rtol"), "{err}");
    let (code, err) = failure(&[
        "simulate", "unicycle", "--x0", "0,0,0", "--tf", "1", "--method", "rk4", "--dt", "0.1",
        "--atol", "1e-6",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("dop853"), "{err}");
}
