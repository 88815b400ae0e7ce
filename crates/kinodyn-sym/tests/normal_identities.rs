//! The identities the normal form must decide, each pair brought to the same form.

use kinodyn_sym::{Expr, equivalent, normal, parse};

fn p(s: &str) -> Expr {
    parse(s).unwrap_or_else(|e| panic!("{s}: {e}"))
}

fn same(a: &str, b: &str) {
    let (na, nb) = (normal(&p(a)), normal(&p(b)));
    assert_eq!(na, nb, "{a}  ->  {na}\n{b}  ->  {nb}");
    assert!(equivalent(&p(a), &p(b)));
}

#[test]
fn pythagoras() {
    same("sin(x)^2 + cos(x)^2", "1");
    same("cos(1)^2 + sin(1)^2", "1");
    same("sin(q1+q2)^2 + cos(q1+q2)^2", "1");
}

#[test]
fn angle_sums_and_multiples() {
    same("sin(a + b)", "sin(a)*cos(b) + cos(a)*sin(b)");
    same("cos(a + b)", "cos(a)*cos(b) - sin(a)*sin(b)");
    same("2*sin(x)*cos(x)", "sin(2*x)");
    same("cos(x)^2 - sin(x)^2", "cos(2*x)");
    same("sin(x/2)*cos(x/2)", "sin(x)/2");
}

#[test]
fn polynomials() {
    same("(x + y)^2", "x^2 + 2*x*y + y^2");
    same("(x - y)*(x + y)", "x^2 - y^2");
    same("x/x", "1");
    same("(x*y)/(y*z)", "x/z");
}

#[test]
fn quotients_and_tan() {
    same("tan(phi)*cos(phi)", "sin(phi)");
    same("tan(phi)*cos(phi)/l", "sin(phi)/l");
    same("(x^2 - 1)/(x - 1)", "x + 1");
    same("1/x + 1/y", "(x + y)/(x*y)");
    assert!(equivalent(&p("tan(x)"), &p("sin(2*x)/(1 + cos(2*x))")));
    assert!(equivalent(&p("1/cos(x)^2"), &p("1 + tan(x)^2")));
}

#[test]
fn pi_multiples_fold_exactly() {
    same("sin(x + pi/2)", "cos(x)");
    same("cos(x + pi)", "-cos(x)");
    same("sin(pi)", "0");
    same("cos(-x)", "cos(x)");
    same("sin(-x)", "-sin(x)");
}

#[test]
fn roots_and_exponentials() {
    same("sqrt(x)^2", "x");
    same("sqrt(x)^3", "x*sqrt(x)");
    same("x^(3/2)", "x*sqrt(x)");
    same("exp(a)*exp(b)", "exp(a + b)");
    same("exp(2*a)", "exp(a)^2");
    same("exp(a)/exp(a)", "1");
}

#[test]
fn atoms_have_normalised_arguments() {
    same("atan2(2*y, x + x)", "atan2(y + y, 2*x)");
    same("ln(x*(y+1))", "ln(x*y + x)");
    same("abs(sin(x)^2 + cos(x)^2 + x)", "abs(1 + x)");
}

#[test]
fn different_functions_have_different_forms() {
    for (a, b) in [
        ("sin(x)", "cos(x)"),
        ("sin(2*x)", "2*sin(x)"),
        ("x^2", "x"),
        ("sqrt(x^2)", "x"),
        ("tan(x)", "sin(x)"),
        ("exp(a+b)", "exp(a)+exp(b)"),
    ] {
        assert_ne!(normal(&p(a)), normal(&p(b)), "{a} vs {b}");
        assert!(!equivalent(&p(a), &p(b)), "{a} vs {b}");
    }
}

/// The lecture's 2-link M(q), Example 2, as printed and as Σ m JᵀJ + I JωᵀJω from
/// the centres of mass p₁ = lc1 (sin q1, −cos q1), p₂ = l1 (sin q1, −cos q1)
/// + lc2 (sin(q1+q2), −cos(q1+q2)), and link angles q1, q1 + q2.
#[test]
fn two_link_mass_matrix_from_link_positions() {
    use kinodyn_sym::{Symbol, diff};
    let q = [Symbol::new("q1"), Symbol::new("q2")];
    let p1 = [p("lc1*sin(q1)"), p("-lc1*cos(q1)")];
    let p2 = [
        p("l1*sin(q1) + lc2*sin(q1+q2)"),
        p("-l1*cos(q1) - lc2*cos(q1+q2)"),
    ];
    let angles = [p("q1"), p("q1 + q2")];
    let (m, inertia) = ([p("m1"), p("m2")], [p("I1"), p("I2")]);
    let positions = [p1, p2];
    let printed = [
        [
            "m1*lc1^2 + m2*(l1^2 + lc2^2 + 2*l1*lc2*cos(q2)) + I1 + I2",
            "m2*(lc2^2 + l1*lc2*cos(q2)) + I2",
        ],
        ["m2*(lc2^2 + l1*lc2*cos(q2)) + I2", "m2*lc2^2 + I2"],
    ];
    for i in 0..2 {
        for j in 0..2 {
            let mut terms = Vec::new();
            for k in 0..2 {
                for c in 0..2 {
                    let ji = diff(&positions[k][c], q[i]);
                    let jj = diff(&positions[k][c], q[j]);
                    terms.push(m[k].clone() * ji * jj);
                }
                let wi = diff(&angles[k], q[i]);
                let wj = diff(&angles[k], q[j]);
                terms.push(inertia[k].clone() * wi * wj);
            }
            let built = Expr::add_all(terms);
            assert_eq!(normal(&built), normal(&p(printed[i][j])), "M[{i}][{j}]");
        }
    }
}

#[test]
fn quotients_with_roots_are_decided_through_the_root_rule() {
    assert!(equivalent(&p("1/sqrt(x)"), &p("sqrt(x)/x")));
    assert!(equivalent(
        &p("1/(1 + sqrt(x))"),
        &p("(1 - sqrt(x))/(1 - x)")
    ));
    assert!(!equivalent(&p("1/sqrt(x)"), &p("sqrt(x)")));
}

#[test]
fn vanishing_root_denominators_do_not_panic() {
    let e = p("1/0^(100/3)");
    let _ = normal(&e);
    let _ = equivalent(&e, &e);
}

#[test]
fn pi_phases_fold_after_products() {
    same("sin(x + pi/4)^2", "1/2 + sin(2*x)/2");
    same("cos(x + pi/4)^2", "1/2 - sin(2*x)/2");
    same("cos(x + pi/4)*cos(y + pi/4)", "(cos(x - y) - sin(x + y))/2");
}
