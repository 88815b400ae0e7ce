//! `kinodyn simulate` of kinematic models that give their Pfaffian constraints and
//! no G: G(q) spans the null space of Aᵀ. The run keeps Aᵀq̇ = 0 (q̇ from central
//! differences of the samples), equals the G-given unicycle's where the bases
//! agree, and equals the library's own run of the file to rounding (the command
//! adds nothing but its output times).

mod common;

use common::{json, matrix, numbers, temp};
use kinodyn::compiled::{self, SystemSpec};
use kinodyn::model::Model;
use kinodyn::sim::{Dopri5Options, Input, Method, Options, Output, simulate};

/// The built-in model's file without `[kinematics]` (and its variants, which need
/// G), written to a temporary file; its path.
fn constraints_only(name: &str) -> String {
    let text = kinodyn::model::builtin::get(name).unwrap().text;
    let start = text.find("[kinematics]").unwrap();
    let path = temp(&format!("{name}_constraints_only.toml"));
    std::fs::write(&path, &text[..start]).unwrap();
    path.display().to_string()
}

/// max |aᵢ(q)ᵀq̇| over the inner samples, q̇ by central differences of x (rows),
/// for the constraint rows `a(q)`.
fn residual(x: &[Vec<f64>], dt: f64, a: impl Fn(&[f64]) -> Vec<Vec<f64>>) -> f64 {
    let mut worst = 0.0f64;
    for k in 1..x.len() - 1 {
        let qdot: Vec<f64> = (0..x[k].len())
            .map(|i| (x[k + 1][i] - x[k - 1][i]) / (2.0 * dt))
            .collect();
        for row in a(&x[k]) {
            let r: f64 = row.iter().zip(&qdot).map(|(a, b)| a * b).sum();
            worst = worst.max(r.abs());
        }
    }
    worst
}

const RUN: [&str; 8] = [
    "--tf", "3", "--dt", "0.001", "--rtol", "1e-11", "--atol", "1e-11",
];

#[test]
fn the_unicycle_from_its_constraint_alone_simulates_as_the_given_one() {
    let file = constraints_only("unicycle");
    let args = ["--x0", "0.2,-0.1,0.4", "--u", "1, 0.7"];
    let derived = json(&[&["simulate", file.as_str()][..], &args, &RUN].concat());
    let given = json(&[&["simulate", "unicycle"][..], &args, &RUN].concat());
    assert_eq!(derived["status"], "finished");
    assert_eq!(derived["inputs"], serde_json::json!(["v1", "v2"]));
    let (x, y) = (matrix(&derived["x"]), matrix(&given["x"]));
    assert_eq!(x.len(), y.len());
    for (a, b) in x.iter().zip(&y) {
        for (p, q) in a.iter().zip(b) {
            assert!((p - q).abs() < 1e-12, "{a:?} vs {b:?}");
        }
    }
    // x_dot sin θ − y_dot cos θ = 0 along the path
    let r = residual(&x, 0.001, |q| vec![vec![q[2].sin(), -q[2].cos(), 0.0]]);
    assert!(r < 1e-5, "|A^T q_dot| = {r:e}");
    let _ = std::fs::remove_file(&file);
}

#[test]
fn the_car_from_its_constraints_alone_keeps_them_and_runs_as_the_library_does() {
    let file = constraints_only("car_rwd");
    let (x0, v) = ([0.0, 0.0, 0.3, 0.1], [0.4, 0.2]);
    let j = json(
        &[
            &[
                "simulate",
                file.as_str(),
                "--x0",
                "0,0,0.3,0.1",
                "--u",
                "0.4, 0.2",
            ][..],
            &RUN,
        ]
        .concat(),
    );
    assert_eq!(j["status"], "finished");
    let x = matrix(&j["x"]);
    let l = 2.5;
    // rear wheel, front wheel: no sideways slip
    let rows = |q: &[f64]| {
        let (th, ph) = (q[2], q[3]);
        vec![
            vec![th.sin(), -th.cos(), 0.0, 0.0],
            vec![(th + ph).sin(), -(th + ph).cos(), -l * ph.cos(), 0.0],
        ]
    };
    let r = residual(&x, 0.001, rows);
    assert!(r < 1e-5, "|A^T q_dot| = {r:e}");
    let end = x.last().unwrap();
    assert!(end[0].hypot(end[1]) > 0.1, "it drove: {end:?}");
    // the library's run of the same file, at the same options
    let model = Model::load(&file).unwrap();
    let system = compiled::system(&model, &SystemSpec::default()).unwrap();
    let method = Method::Dopri5(Dopri5Options {
        rtol: 1e-11,
        atol: 1e-11,
        ..Default::default()
    });
    let opts = Options::new(0.0, 3.0, method).with_output(Output::Every(0.001));
    let traj = simulate(&system, &mut Input::constant(&v), &x0, &opts).unwrap();
    let t = numbers(&j["t"]);
    assert_eq!(t.len(), traj.t.len());
    for (k, row) in x.iter().enumerate() {
        let (a, b) = (row.as_slice(), traj.x.get(k).unwrap());
        let d = a
            .iter()
            .zip(b)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!((t[k] - traj.t[k]).abs() < 1e-12, "t at sample {k}");
        assert!(d < 1e-10, "sample {k}: {a:?} vs {b:?}");
    }
    let _ = std::fs::remove_file(&file);
}

#[test]
fn the_car_with_a_trailer_from_its_constraints_drives_off_from_heading_zero() {
    // The derived G has no factor sin θ left: from θ = 0 with the steering held at
    // φ = 0.2 and v = (1, 0), G's first column (2dℓ cos φ cos θ, 2dℓ cos φ sin θ,
    // 2d sin φ, 0, 2ℓ cos φ sin(θ − θ₁)) drives the car on a circle of radius
    // ℓ cot φ: θ(t) = 2d sin φ t, x = ℓ cot φ sin θ, y = ℓ cot φ (1 − cos θ).
    let file = format!(
        "{}/../kinodyn/tests/data/models/car_trailer.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let j = json(&[
        "simulate",
        &file,
        "--x0",
        "0,0,0,0.2,0",
        "--u",
        "1, 0",
        "--tf",
        "1",
        "--rtol",
        "1e-11",
        "--atol",
        "1e-11",
    ]);
    assert_eq!(j["status"], "finished", "{j}");
    let x = matrix(&j["x"]);
    let end = x.last().unwrap();
    let (l, d, phi) = (2.5f64, 1.5f64, 0.2f64);
    let theta = 2.0 * d * phi.sin();
    let r = l / phi.tan();
    let want = [r * theta.sin(), r * (1.0 - theta.cos()), theta, phi];
    for (i, w) in want.iter().enumerate() {
        assert!(
            (end[i] - w).abs() < 1e-7,
            "q[{i}] = {} but the circle gives {w}",
            end[i]
        );
    }
}
