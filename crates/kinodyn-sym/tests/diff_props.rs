//! Property tests of differentiation against central finite differences.
//!
//! For every function of the language, ∂/∂x of f(a·x + b) (and of both arguments of
//! atan2 and of a power with a symbolic exponent) is compared with
//! (f(x + h) − f(x − h)) / 2h at random points inside the function's domain and away
//! from its kinks; the error of the difference is O(h²).

use kinodyn_sym::{Expr, Func, Symbol, diff, eval, parse};
use proptest::prelude::*;

/// Central difference of `e` in `var` at `at`, with step h = 1e-5·max(1, |var|).
fn central_difference(e: &Expr, var: &str, at: &[(&str, f64)]) -> f64 {
    let x = at.iter().find(|(n, _)| *n == var).expect("var is bound").1;
    let h = 1e-5 * x.abs().max(1.0);
    let shifted = |dx: f64| -> f64 {
        let moved: Vec<(&str, f64)> = at
            .iter()
            .map(|&(n, v)| if n == var { (n, v + dx) } else { (n, v) })
            .collect();
        eval(e, moved.as_slice()).expect("bound")
    };
    (shifted(h) - shifted(-h)) / (2.0 * h)
}

/// Checks ∂e/∂var at `at` against the central difference, to 1e-6 relative.
fn check(e: &Expr, var: &str, at: &[(&str, f64)]) -> Result<(), TestCaseError> {
    let d = diff(e, Symbol::new(var));
    let exact = eval(&d, at).expect("bound");
    let approx = central_difference(e, var, at);
    prop_assert!(
        (exact - approx).abs() <= 1e-6 * (1.0 + exact.abs()),
        "d/d{var} of {e} at {at:?}: {d} = {exact}, finite difference {approx}"
    );
    Ok(())
}

/// f(a·x + b).
fn inner(f: &str, a: f64, b: f64) -> Expr {
    parse(&format!("{f}(a*x + b)"))
        .expect("well-formed")
        .subs1(Symbol::new("a"), &num(a))
        .subs1(Symbol::new("b"), &num(b))
}

/// An exact rational close to `v`, so that the expression holds only constants.
fn num(v: f64) -> Expr {
    let scale = 1 << 20;
    Expr::num(kinodyn_sym::Rational::new(
        (v * scale as f64).round() as i64,
        scale,
    ))
}

/// The domain of each one-argument function, as an interval for its argument `u`.
fn domain(f: Func) -> (f64, f64) {
    match f {
        Func::Ln | Func::Sqrt => (0.2, 4.0),
        Func::Asin | Func::Acos => (-0.9, 0.9),
        Func::Tan => (-1.3, 1.3),
        Func::Exp | Func::Tanh => (-3.0, 3.0),
        _ => (-4.0, 4.0),
    }
}

fn one_argument() -> impl Strategy<Value = Func> {
    prop::sample::select(
        Func::ALL
            .iter()
            .copied()
            .filter(|f| f.arity() == 1)
            .collect::<Vec<_>>(),
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn chain_rule_for_every_function(
        f in one_argument(),
        a in prop_oneof![-2.0f64..-0.25, 0.25f64..2.0],
        u in 0.0f64..1.0,
        x in -1.5f64..1.5,
    ) {
        // Choose b so that the argument a·x + b is u of the way across the domain.
        let (lo, hi) = domain(f);
        let u = lo + u * (hi - lo);
        // abs and sign have a kink at 0: stay 0.05 away from it.
        prop_assume!(!matches!(f, Func::Abs | Func::Sign) || u.abs() > 0.05);
        let e = inner(f.name(), a, u - a * x);
        check(&e, "x", &[("x", x)])?;
    }

    #[test]
    fn atan2_in_both_arguments(
        r in 0.3f64..3.0,
        theta in -3.0f64..3.0,
        s in 0.5f64..2.0,
    ) {
        // atan2(s·y, x) away from the origin and from the branch cut θ = ±π.
        let e = parse(&format!("atan2({}*y, x)", num(s))).expect("well-formed");
        let at = [("x", r * theta.cos()), ("y", r * theta.sin() / s)];
        check(&e, "x", &at)?;
        check(&e, "y", &at)?;
    }

    #[test]
    fn power_with_symbolic_exponent(
        x in 0.2f64..3.0,
        y in -2.5f64..2.5,
        c in -2.0f64..2.0,
    ) {
        // (x² + c·x + 2)^(y·x), a positive base, an exponent in both variables.
        let e = parse(&format!("(x^2 + {}*x + 2)^(y*x)", num(c))).expect("well-formed");
        let at = [("x", x), ("y", y)];
        check(&e, "x", &at)?;
        check(&e, "y", &at)?;
    }

    #[test]
    fn products_quotients_and_rational_powers(
        x in 0.3f64..2.0,
        y in -2.0f64..2.0,
    ) {
        let e = parse("x^(3/2)*sin(y)/(1 + x*y^2) - y^3/x^2 + sqrt(x)*exp(-x*y)")
            .expect("well-formed");
        let at = [("x", x), ("y", y)];
        check(&e, "x", &at)?;
        check(&e, "y", &at)?;
    }
}
