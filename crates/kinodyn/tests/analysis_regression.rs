//! Regressions found by the analysis tests.

use kinodyn::constraints::feasible_directions::feasible_directions;
use kinodyn_sym::normal::convert::{from_expr, to_expr};
use kinodyn_sym::{Expr, eval, normal, parse};

/// The normal form of a quotient whose denominator's first term (in the normal form's
/// order) has a coefficient other than 1, when the denominator divides the numerator:
/// ((s − q0)q3/s)·(s/((s − q0)q3)) with s = sin q0 came out as −2 (the quotient was
/// divided by the leading coefficient once more). Found by `derived_g_annihilates_a`.
#[test]
fn exact_division_by_a_non_monic_denominator() {
    let a = from_expr(&parse("(-q0*q3 + q3*sin(q0))/sin(q0)").unwrap());
    let b = from_expr(&parse("-sin(q0)/(-q3*sin(q0) + q0*q3)").unwrap());
    assert_eq!(to_expr(&a.mul(&b)), Expr::one());
    let e = parse("(q0*sin(q0) - sin(q0)^2)*q3 / (sin(q0)*(q0*q3 - q3*sin(q0)))").unwrap();
    let at = [("q0", 0.3), ("q3", 0.7)];
    assert!((eval(&normal(&e), &at).unwrap() - eval(&e, &at).unwrap()).abs() < 1e-12);
}

/// The null space of [[sin q0, q0, q0, 0], [q3, q3, q0, 0]], which went through that
/// quotient: AᵀG = 0 must hold, checked by evaluation.
#[test]
fn null_space_through_a_non_monic_pivot() {
    let a: Vec<Vec<Expr>> = [["sin(q0)", "q0", "q0", "0"], ["q3", "q3", "q0", "0"]]
        .iter()
        .map(|r| r.iter().map(|s| parse(s).unwrap()).collect())
        .collect();
    let g = feasible_directions(&a, 4);
    let at = [("q0", 0.3), ("q3", 0.7)];
    for ai in &a {
        for j in 0..g[0].len() {
            let dot: f64 = ai
                .iter()
                .zip(&g)
                .map(|(x, r)| eval(x, &at).unwrap() * eval(&r[j], &at).unwrap())
                .sum();
            assert!(dot.abs() < 1e-12, "a^T g_{j} = {dot}");
        }
    }
}
