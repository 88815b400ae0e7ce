//! `kinodyn simulate` of constrained models: the reduced model against its closed
//! form, the multiplier form with and without Baumgarte stabilisation, the dynamic
//! extension and pseudo-acceleration inputs.

mod common;

use common::{close, failure, json, last, numbers};

#[test]
fn reduced_unicycle_accelerates_as_its_closed_form() {
    // M = diag(m, J), b = 0, B = I: v = v0 + u1 t/m, ω = ω0 + u2 t/J,
    // θ = ω0 t + u2 t²/(2J).
    let (m, jz, u1, u2, v0, w0, tf) = (2.0, 0.5, 0.4, 0.1, 1.0, 0.2, 3.0);
    let j = json(&[
        "simulate",
        "unicycle_dynamic",
        "--param",
        "m=2",
        "--param",
        "J=0.5",
        "--x0",
        "0,0,0,1,0.2",
        "--u",
        "0.4, 0.1",
        "--tf",
        "3",
    ]);
    assert_eq!(j["status"], "finished");
    assert_eq!(
        j["states"],
        serde_json::json!(["x", "y", "theta", "v", "omega"])
    );
    close(&[last(&j, "v")], &[v0 + u1 * tf / m], 1e-9);
    close(&[last(&j, "omega")], &[w0 + u2 * tf / jz], 1e-9);
    close(
        &[last(&j, "theta")],
        &[w0 * tf + u2 * tf * tf / (2.0 * jz)],
        1e-9,
    );
    let r = numbers(&j["constraint_residual"]);
    assert!(r.iter().all(|r| r.abs() < 1e-12), "{r:?}");
}

#[test]
fn multiplier_form_follows_the_reduced_form() {
    let common = [
        "simulate",
        "unicycle_dynamic",
        "--u",
        "0.3, -0.2",
        "--tf",
        "4",
    ];
    let reduced = json(&[&common[..], &["--x0", "0.5,-1,0.3,1.2,0.4"]].concat());
    // The same start in the full coordinates: q̇ = G(q)v.
    let (th, v, w) = (0.3f64, 1.2, 0.4);
    let x0 = format!("0.5,-1,0.3,{},{},{w}", v * th.cos(), v * th.sin());
    let mult = json(&[&common[..], &["--form", "multipliers", "--x0", &x0]].concat());
    assert_eq!(mult["status"], "finished");
    for name in ["x", "y", "theta"] {
        close(&[last(&mult, name)], &[last(&reduced, name)], 1e-6);
    }
    let th = last(&reduced, "theta");
    close(
        &[last(&mult, "x_dot"), last(&mult, "y_dot")],
        &[
            last(&reduced, "v") * th.cos(),
            last(&reduced, "v") * th.sin(),
        ],
        1e-6,
    );
    let r = numbers(&mult["constraint_residual"]);
    assert!(r.iter().all(|r| r.abs() < 1e-7), "{r:?}");
}

#[test]
fn baumgarte_removes_a_side_slip_that_persists_without_it() {
    // At θ = 0 the constraint is ẏ = 0; start with a slip ẏ = 1e-3 m/s.
    let run = |gains: &str| {
        json(&[
            "simulate",
            "unicycle_dynamic",
            "--form",
            "multipliers",
            "--baumgarte",
            gains,
            "--x0",
            "0,0,0,1,0.001,0",
            // a slip of 1e-3 m/s is off A(q)ᵀq̇ = 0 on purpose: let it start
            "--velocity-tolerance",
            "1e-2",
            "--tf",
            "2",
        ])
    };
    let off = numbers(&run("0")["constraint_residual"]);
    let on = numbers(&run("10")["constraint_residual"]);
    close(&off[..1], &[1e-3], 1e-12);
    assert!(*off.last().unwrap() > 0.9e-3, "{off:?}");
    // ė = −2αe: e(2) = 1e-3·e^{−40}, far below the integrator's tolerance.
    assert!(*on.last().unwrap() < 1e-8, "{on:?}");
}

#[test]
fn dynamic_extension_of_the_car_integrates_its_accelerations() {
    // v̇ = 1, ω̇ = 0.1 from rest: v = t, ω = 0.1 t, φ = 0.05 t².
    let j = json(&[
        "simulate",
        "car_rwd",
        "--variant",
        "dynamic",
        "--x0",
        "0,0,0,0,0,0",
        "--u",
        "1, 0.1",
        "--tf",
        "2",
    ]);
    assert_eq!(j["status"], "finished");
    assert_eq!(j["inputs"], serde_json::json!(["v_dot", "omega_dot"]));
    close(
        &[last(&j, "v"), last(&j, "omega"), last(&j, "phi")],
        &[2.0, 0.2, 0.2],
        1e-9,
    );
}

#[test]
fn pseudo_accelerations_drive_the_reduced_unicycle() {
    // a = (v̇, ω̇) = (0.5, 0.1) from rest: v = 0.5 t, ω = 0.1 t, θ = 0.05 t².
    let j = json(&[
        "simulate",
        "unicycle_dynamic",
        "--pseudo-accelerations",
        "--x0",
        "0,0,0,0,0",
        "--u",
        "0.5, 0.1",
        "--tf",
        "2",
        "--param",
        "m=7",
    ]);
    assert_eq!(j["inputs"], serde_json::json!(["v_dot", "omega_dot"]));
    close(
        &[last(&j, "v"), last(&j, "omega"), last(&j, "theta")],
        &[1.0, 0.2, 0.2],
        1e-9,
    );
    let (code, stderr) = failure(&[
        "simulate",
        "pendulum",
        "--pseudo-accelerations",
        "--x0",
        "0,0",
        "--tf",
        "1",
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("--pseudo-accelerations: drives the reduced form"),
        "{stderr}"
    );
}
