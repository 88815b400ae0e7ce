//! Property tests of fractions in lowest terms: a·g / (b·g) has the same normal form
//! as a / b, for random polynomials a, b, g over ℚ and for Fourier polynomials
//! (a and g in sin and cos of θ, b a polynomial), and cancelling never changes the
//! value (checked by evaluation at a random point).

use kinodyn_sym::{Expr, Rational, equivalent, eval, normal, parse};
use proptest::prelude::*;

/// c · x^i · y^j · z^k.
fn monomial() -> impl Strategy<Value = Expr> {
    (-3i64..=3, 1i64..=2, 0i64..=2, 0i64..=2, 0i64..=1).prop_map(|(c, d, i, j, k)| {
        Expr::num(Rational::new(if c == 0 { 1 } else { c }, d))
            * Expr::sym("x").powi(i)
            * Expr::sym("y").powi(j)
            * Expr::sym("z").powi(k)
    })
}

fn polynomial() -> impl Strategy<Value = Expr> {
    prop::collection::vec(monomial(), 1..4).prop_map(Expr::add_all)
}

/// c · x^i · {cos, sin}(k θ).
fn fourier_term() -> impl Strategy<Value = Expr> {
    (monomial(), any::<bool>(), 0i64..=2).prop_map(|(m, sin, k)| {
        let a = Expr::int(k) * Expr::sym("theta");
        m * if sin { a.sin() } else { a.cos() }
    })
}

fn fourier() -> impl Strategy<Value = Expr> {
    prop::collection::vec(fourier_term(), 1..4).prop_map(Expr::add_all)
}

fn nonzero(e: &Expr) -> bool {
    !normal(e).is_zero()
}

fn check(a: Expr, b: Expr, g: Expr) -> Result<(), TestCaseError> {
    prop_assume!(nonzero(&b) && nonzero(&g) && nonzero(&a));
    let reduced = normal(&(a.clone() / b.clone()));
    let with_factor = normal(&((a.clone() * g.clone()) / (b.clone() * g.clone())));
    prop_assert_eq!(&with_factor, &reduced, "a = {}, b = {}, g = {}", a, b, g);
    let point = [("x", 0.37), ("y", -1.21), ("z", 0.83), ("theta", 0.61)];
    let direct = eval(&(a / b), &point[..]).unwrap();
    let cancelled = eval(&with_factor, &point[..]).unwrap();
    prop_assert!((direct - cancelled).abs() <= 1e-9 * (1.0 + direct.abs()));
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn a_common_polynomial_factor_cancels(a in polynomial(), b in polynomial(), g in polynomial()) {
        check(a, b, g)?;
    }

    #[test]
    fn a_common_fourier_factor_cancels(a in fourier(), b in polynomial(), g in fourier()) {
        check(a, b, g)?;
    }
}

#[test]
fn quotients_print_in_lowest_terms() {
    let n = |s: &str| normal(&parse(s).unwrap());
    assert_eq!(n("(x^2+y^2)/(x^4+2*x^2*y^2+y^4)"), n("1/(x^2+y^2)"));
    assert_eq!(n("(x^2 - y^2)/(x^2 + 2*x*y + y^2)"), n("(x - y)/(x + y)"));
    // sin²θ/(1 + cos θ) = 1 − cos θ, through sin²θ = (1 − cos θ)(1 + cos θ).
    assert_eq!(n("sin(t)^2/(a + a*cos(t))"), n("(1 - cos(t))/a"));
    // Both forms of one quotient reach the same normal form.
    assert_eq!(n("(x*y + y + x + 1)/(x^2 - 1)"), n("(y + 1)/(x - 1)"),);
    assert!(equivalent(
        &parse("(1 + cos(t))/sin(t)").unwrap(),
        &parse("sin(t)/(1 - cos(t))").unwrap()
    ));
}

#[test]
fn a_large_quotient_stays_bounded() {
    // Past the gcd's size bounds the quotient is kept as it is, quickly.
    let e = parse("(a+b+c+d+e+f+1)^4/((a+b+c+d+e+f+2)^3*(a-b))").unwrap();
    let start = std::time::Instant::now();
    let f = normal(&e);
    assert!(nonzero(&f));
    assert!(start.elapsed().as_secs() < 30);
}
