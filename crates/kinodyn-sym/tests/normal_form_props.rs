//! Property tests of the Fourier normal form: it keeps the value of random expressions
//! (checked by evaluation at random points), decides random trigonometric identities,
//! and its derivative agrees with differentiating the expression first.

use kinodyn_sym::normal::convert::from_expr;
use kinodyn_sym::normal::poly::Poly;
use kinodyn_sym::normal::{Frac, equivalent, normal};
use kinodyn_sym::{Expr, Rational, Symbol, diff, eval};
use proptest::prelude::*;

const VARS: [&str; 3] = ["x", "y", "q1"];

/// Linear angle combinations with small rational coefficients, with a phase of a
/// multiple of π/4 when `phases` (the product-to-sum rules do not fold the π multiples
/// they create, so identities with phases are checked by value only).
fn angle_with(phases: bool) -> impl Strategy<Value = Expr> {
    let p = if phases { -2i64..3 } else { 0i64..1 };
    (prop::collection::vec((-2i64..3, 1i64..3), 3), p).prop_map(|(ks, p)| {
        let mut terms: Vec<Expr> = ks
            .iter()
            .zip(VARS)
            .map(|(&(n, d), v)| Expr::num(Rational::new(n, d)) * Expr::sym(v))
            .collect();
        terms.push(Expr::num(Rational::new(p, 4)) * Expr::pi());
        Expr::add_all(terms)
    })
}

fn angle() -> impl Strategy<Value = Expr> {
    angle_with(false)
}

/// Random expressions of the class: polynomials, sin/cos/tan of angles, quotients by
/// positive denominators, square roots and exponentials.
fn expression_with(phases: bool) -> impl Strategy<Value = Expr> {
    let leaf = prop_oneof![
        prop::sample::select(VARS.to_vec()).prop_map(Expr::sym),
        (-3i64..4, 1i64..3).prop_map(|(n, d)| Expr::num(Rational::new(n, d))),
        angle_with(phases).prop_map(|a| a.sin()),
        angle_with(phases).prop_map(|a| a.cos()),
    ];
    leaf.prop_recursive(2, 10, 3, move |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 2..4).prop_map(Expr::add_all),
            prop::collection::vec(inner.clone(), 2..3).prop_map(Expr::mul_all),
            (inner.clone(), 0i64..3).prop_map(|(a, n)| a.powi(n)),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| a / (Expr::int(2) + b.powi(2))),
            inner
                .clone()
                .prop_map(|a| (Expr::int(1) + a.powi(2)).sqrt()),
            inner.clone().prop_map(|a| a.exp()),
            angle_with(phases).prop_map(|a| (a / Expr::int(3)).tan()),
        ]
    })
}

fn expression() -> impl Strategy<Value = Expr> {
    expression_with(false)
}

fn at(p: [f64; 3]) -> [(&'static str, f64); 3] {
    [(VARS[0], p[0]), (VARS[1], p[1]), (VARS[2], p[2])]
}

fn agree(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-8 * (1.0 + a.abs().max(b.abs()))
}

/// N₁D₂ − N₂D₁ = 0, with the products in `Frac` so that (a^(1/q))^q = a applies.
fn same_fraction(a: &Frac, b: &Frac) -> bool {
    let p = |x: &Poly| Frac::poly(x.clone());
    p(&a.num)
        .mul(&p(&b.den))
        .add(&p(&b.num).mul(&p(&a.den)).neg())
        .is_zero()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn normal_form_keeps_the_value(e in expression_with(true), p in prop::array::uniform3(-1.5f64..1.5)) {
        let n = normal(&e);
        let (v, w) = (eval(&e, &at(p)).expect("bound"), eval(&n, &at(p)).expect("bound"));
        prop_assume!(v.is_finite() && v.abs() < 1e6);
        prop_assert!(agree(v, w), "{e} = {v}, normal form {n} = {w}");
    }

    #[test]
    fn angle_sums_are_decided(
        e in expression(), f in expression(), a in angle(), b in angle(),
    ) {
        let folded = e.clone() * (a.clone() + b.clone()).sin() + f.clone() * (a.clone() - b.clone()).cos();
        let expanded = e.clone() * (a.sin() * b.cos() + a.cos() * b.sin())
            + f.clone() * (a.cos() * b.cos() + a.sin() * b.sin());
        prop_assert!(equivalent(&folded, &expanded), "{folded} vs {expanded}");
        prop_assert_eq!(normal(&folded), normal(&expanded));
        // Adding sin²x, which is not identically zero, breaks the identity.
        let off = expanded + Expr::sym("x").sin().powi(2);
        prop_assert!(!equivalent(&folded, &off), "{folded} vs {off}");
    }

    #[test]
    fn derivative_in_normal_form_agrees_with_diff(e in expression(), i in 0usize..3) {
        let s = Symbol::new(VARS[i]);
        let inside = from_expr(&e).diff(s);
        let outside = from_expr(&diff(&e, s));
        prop_assert!(same_fraction(&inside, &outside), "d/d{} of {e}", VARS[i]);
    }
}

#[test]
fn derivative_of_a_quotient_with_atoms() {
    let p = |s: &str| kinodyn_sym::parse(s).unwrap();
    let e = p("sqrt(1 + x^2)*sin(x*y)/(2 + cos(q1 - x)) + exp(2*x)");
    for v in VARS {
        let s = Symbol::new(v);
        assert!(
            same_fraction(&from_expr(&e).diff(s), &from_expr(&diff(&e, s))),
            "d/d{v}"
        );
    }
    // d/dx x² sin x = 2x sin x + x² cos x, evaluated against central differences.
    let f = p("x^2*sin(x)");
    let d = kinodyn_sym::normal::convert::to_expr(&from_expr(&f).diff(Symbol::new("x")));
    let h = 1e-6;
    let fd =
        (eval(&f, &[("x", 0.7 + h)]).unwrap() - eval(&f, &[("x", 0.7 - h)]).unwrap()) / (2.0 * h);
    assert!((eval(&d, &[("x", 0.7)]).unwrap() - fd).abs() < 1e-8);
}
