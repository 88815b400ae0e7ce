//! `kinodyn eval` of the multipliers λ of constrained models: the vertical rolling
//! disk at θ = 0 and θ = π/2 (where a division by sin 2θ once made λ infinite or
//! wrong), against the saddle-point system solved by hand; and the four-bar linkage,
//! a closed chain whose λ once exhausted memory, in bounded time.

mod common;

use common::{close, flat, json, kinodyn};

fn model(name: &str) -> String {
    format!(
        "{}/../kinodyn/tests/data/constrained/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// The disk with m = 1, J_h = 0.1, J_r = 0.2, R = 0.5, at v = (1, 0.5), u = (1, 0).
/// With G's columns (0, 0, 1, 0) (v1 = θ̇) and (R cos θ, R sin θ, 0, 1) (v2 = φ̇):
/// q̇ = (R cos θ/2, R sin θ/2, 1, 1/2), and K q̈ − Aλ = S u, Aᵀq̈ = −Ȧᵀq̇ with
/// Ȧᵀq̇ = (R sin θ, −R cos θ) θ̇ φ̇ give, solved by hand,
/// θ = 0: λ = (0, 0.25); θ = π/2: λ = (−0.25, 0).
#[test]
fn rolling_disk_lambda_is_finite_and_right_at_theta_zero_and_half_pi() {
    for (theta, want) in [("0", [0.0, 0.25]), ("1.5707963267948966", [-0.25, 0.0])] {
        let q = format!("--q=0,0,{theta},0");
        let got = json(&["eval", &model("rolling_disk"), &q, "--v=1,0.5", "--u=1,0"]);
        let g = flat(&got["G"]);
        let want_g_first = [0.0, 0.0, 1.0, 0.0];
        for (i, w) in want_g_first.iter().enumerate() {
            assert!((g[2 * i] - w).abs() < 1e-12, "G = {g:?}");
        }
        assert!((g[7] - 1.0).abs() < 1e-12, "G = {g:?}");
        let lambda = flat(&got["lambda"]);
        for (l, w) in lambda.iter().zip(want) {
            assert!(
                (l - w).abs() < 1e-12,
                "theta = {theta}: lambda = {lambda:?}, want {want:?}"
            );
        }
    }
}

#[test]
fn four_bar_eval_ends_in_bounded_time_with_finite_multipliers() {
    let start = std::time::Instant::now();
    let out = kinodyn(&[
        "eval",
        &model("four_bar"),
        "--q=1.0,0.3228931474826042,1.1122632475813838",
        "--v=1",
        "--u=0.5",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        start.elapsed().as_secs_f64() < 10.0,
        "{:?}",
        start.elapsed()
    );
    let got: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(flat(&got["lambda"]).len(), 2);
}

#[test]
fn four_bar_jacobians_are_numbers_of_the_compiled_reduced_form_matching_differences() {
    // Differentiating the closed chain's reduced ẋ symbolically exceeds the normal
    // form's limits; eval computes dfdx, dfdu from the compiled tape instead.
    let q = [1.0, 0.3228931474826042, 1.1122632475813838];
    let (v, u) = (0.8, 0.5);
    let file = model("four_bar");
    let at = |q: &[f64], v: f64, u: f64, jacobians: bool| {
        let qs: Vec<String> = q.iter().map(|x| format!("{x:e}")).collect();
        let (qa, va, ua) = (
            format!("--q={}", qs.join(",")),
            format!("--v={v:e}"),
            format!("--u={u:e}"),
        );
        let mut args = vec!["eval", file.as_str()];
        args.extend([qa.as_str(), va.as_str(), ua.as_str()]);
        if jacobians {
            args.push("--jacobians");
        }
        let start = std::time::Instant::now();
        let got = json(&args);
        (got, start.elapsed().as_secs_f64())
    };
    let (got, seconds) = at(&q, v, u, true);
    // well under a second in an optimised build; bounded loosely for a loaded debug one
    assert!(seconds < 5.0, "{seconds} s");
    let (dfdx, dfdu) = (flat(&got["dfdx"]), flat(&got["dfdu"]));
    assert_eq!((dfdx.len(), dfdu.len()), (16, 4));
    // central differences of xdot, step 1e-6: error O(h²) + O(ε/h) ≈ 1e-9
    let h = 1e-6;
    let x = [q[0], q[1], q[2], v];
    for j in 0..5 {
        let shifted = |d: f64| {
            let mut y = x;
            let mut w = u;
            if j < 4 {
                y[j] += d;
            } else {
                w += d;
            }
            flat(&at(&y[..3], y[3], w, false).0["xdot"])
        };
        let (plus, minus) = (shifted(h), shifted(-h));
        for i in 0..4 {
            let fd = (plus[i] - minus[i]) / (2.0 * h);
            let got = if j < 4 { dfdx[i * 4 + j] } else { dfdu[i] };
            assert!(
                (got - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                "d xdot[{i}] / d x[{j}] = {got}, central {fd}"
            );
        }
    }
    // dfdu is g = (0, M⁻¹B), as eval prints it
    close(&dfdu, &flat(&got["g"]), 1e-12);
}
