//! The accessibility rank at a point is computed or said not to be, never a false
//! "singular". A three-link pendulum on a cart driven by the cart force alone is
//! controllable at its upright equilibrium: its linearisation's Kalman rank is 8 = n,
//! and at an equilibrium with u = 0 the Kalman columns are the values there of the
//! brackets ad_f^k g (ad_f^k g(x₀) = (−A)^k g(x₀)), so the point is regular. The
//! linearisation's A is checked against central differences of `eval`'s f (ẋ at u = 0).

mod common;

use common::{flat, json};

fn model() -> String {
    format!(
        "{}/../kinodyn/tests/data/models/triple_pendulum_cart.toml",
        env!("CARGO_MANIFEST_DIR")
    )
}

#[test]
fn the_upright_triple_pendulum_on_a_cart_is_regular_not_singular() {
    let m = model();
    let a = json(&["analyze", &m, "--at", "x=0"]);
    let lin = &a["linearization"];
    assert_eq!(lin["equilibrium"], true, "{a}");
    assert_eq!(lin["rank"], 8, "{a}");
    let p = &a["accessibility_at"];
    assert_eq!(p["status"], "regular", "{a}");
    assert_eq!(p["singular"], false, "{a}");
    assert_eq!(
        (p["rank"].as_u64(), p["generic_rank"].as_u64()),
        (Some(8), Some(8))
    );

    // A by central differences of ẋ = f(x) from `eval` (x = (q, q̇), u = 0).
    let a_rows: Vec<Vec<f64>> = lin["A"].as_array().unwrap().iter().map(flat).collect();
    let xdot = |x: &[f64]| -> Vec<f64> {
        let q: Vec<String> = x[..4].iter().map(|v| format!("{v:e}")).collect();
        let qd: Vec<String> = x[4..].iter().map(|v| format!("{v:e}")).collect();
        let e = json(&[
            "eval",
            &m,
            "--q",
            &q.join(","),
            "--qdot",
            &qd.join(","),
            "--u",
            "0",
        ]);
        flat(&e["f"])
    };
    let h = 1e-5;
    for j in 0..8 {
        let (mut plus, mut minus) = (vec![0.0; 8], vec![0.0; 8]);
        plus[j] = h;
        minus[j] = -h;
        let (fp, fm) = (xdot(&plus), xdot(&minus));
        for i in 0..8 {
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            assert!(
                (fd - a_rows[i][j]).abs() < 1e-6 * (1.0 + fd.abs()),
                "A[{i}][{j}] = {} but differences give {fd}",
                a_rows[i][j]
            );
        }
    }
}

#[test]
fn a_point_off_equilibrium_is_never_called_singular_without_a_full_search() {
    // Tilted and moving: not an equilibrium, so the Kalman rank decides nothing and the
    // bracket search answers alone: regular, or not computed, but never singular when
    // the search stopped at its limit.
    let a = json(&["analyze", &model(), "--at", "a1=0.3,a2=-0.2,x_dot=0.5"]);
    let p = &a["accessibility_at"];
    let status = p["status"].as_str().unwrap();
    assert!(status == "regular" || status == "not_computed", "{a}");
    assert_eq!(p["singular"], false, "{a}");
}
