//! The normal form's size limits: inputs whose expansion is too large are refused
//! quickly with a typed error naming the expression, never an abort; inputs whose
//! expansion is small are computed, quickly.

use kinodyn_sym::limits::{LimitKind, Limits, checked, with_limits};
use kinodyn_sym::try_normal;
use kinodyn_sym::{Expr, Symbol, diff, eval, normal, parse};
use std::time::{Duration, Instant};

fn alphabet_sum() -> String {
    ('a'..='z').map(String::from).collect::<Vec<_>>().join("+")
}

#[test]
fn alphabet_sum_to_the_eighth_is_a_size_error_within_a_second() {
    let e = parse(&format!("({})^8", alphabet_sum())).unwrap();
    let t = Instant::now();
    let err = try_normal(&e, &Limits::default()).unwrap_err();
    assert!(t.elapsed() < Duration::from_secs(1), "{:?}", t.elapsed());
    // (a + … + z)⁴ has C(29, 4) = 23,751 terms; its square takes 23,751² products.
    assert_eq!(err.kind, LimitKind::Products);
    assert_eq!(err.needed, 23_751 * 23_751);
    let text = err.to_string();
    assert!(text.contains("(a + b + c"), "{text}");
    assert!(text.contains(")^8"), "{text}");
    assert!(
        text.contains("the limit max_products is 50,000,000"),
        "{text}"
    );
    assert!(!text.contains("--"), "no command-line flag: {text}");
}

#[test]
fn a_product_refused_outside_a_scope_keeps_its_value() {
    // Without `checked`, normal() does not fail: the product stays unexpanded, equal
    // in value to the input.
    let e = parse(&format!("({})^8 + x", alphabet_sum())).unwrap();
    let n = normal(&e);
    let at: Vec<(String, f64)> = ('a'..='z')
        .map(|c| (c.to_string(), 0.01 * f64::from(c as u8 - b'a')))
        .chain([("x".to_string(), 0.5)])
        .collect();
    let at: Vec<(&str, f64)> = at.iter().map(|(s, v)| (s.as_str(), *v)).collect();
    let (a, b) = (eval(&e, &at[..]).unwrap(), eval(&n, &at[..]).unwrap());
    assert!((a - b).abs() <= 1e-12 * a.abs(), "{a} vs {b}");
}

#[test]
fn one_plus_x_to_the_800_is_expanded_quickly() {
    let e = parse("(1+x)^800").unwrap();
    let t = Instant::now();
    let n = try_normal(&e, &Limits::default()).unwrap();
    assert!(t.elapsed() < Duration::from_secs(5), "{:?}", t.elapsed());
    let kinodyn_sym::Node::Add(terms) = n.node() else {
        panic!("a sum")
    };
    assert_eq!(terms.len(), 801);
    // The value at x = 1/1000 against (1.001)^800 in floating point.
    let v = eval(&n, &[("x", 1e-3)]).unwrap();
    assert!((v - 1.001f64.powi(800)).abs() < 1e-10 * v, "{v}");
}

#[test]
fn a_power_over_the_degree_limit_is_refused_before_expanding() {
    let t = Instant::now();
    let err = try_normal(&parse("(1+x)^100000").unwrap(), &Limits::default()).unwrap_err();
    assert!(t.elapsed() < Duration::from_secs(1), "{:?}", t.elapsed());
    assert_eq!(err.kind, LimitKind::Degree);
    assert_eq!(err.needed, 100_000);
    // Raised, the same power of a monomial is fine.
    let l = Limits {
        max_degree: 200_000,
        ..Limits::default()
    };
    assert!(try_normal(&parse("x^100000*x^100000").unwrap(), &l).is_ok());
    // Exponents whose sum overflows 32 bits are refused, not wrapped.
    let wide = Limits {
        max_degree: u32::MAX,
        ..Limits::default()
    };
    let e = parse("(x^3000000000 + 1)*(x^3000000000 + 2)").unwrap();
    let err = try_normal(&e, &wide).unwrap_err();
    assert_eq!((err.kind, err.needed), (LimitKind::Degree, 6_000_000_000));
}

/// d/dx of sin nested `depth` times: Π cos(sinᵏ x), k < depth.
fn nested_sine_derivative(depth: usize) -> Expr {
    let mut e = Expr::symbol(Symbol::new("x"));
    for _ in 0..depth {
        e = e.sin();
    }
    diff(&e, Symbol::new("x"))
}

#[test]
fn forty_nested_sines_differentiated_are_refused_quickly() {
    // cos(sinᵏ x) for even k ≥ 2 is a Fourier monomial of the atom sinᵏ⁻¹ x (odd k
    // gives an atom): the product of the 20 monomials expands, by the product-to-sum
    // rules, into 2¹⁹ terms, over the 100,000-term limit.
    let d = nested_sine_derivative(40);
    let t = Instant::now();
    let err = try_normal(&d, &Limits::default()).unwrap_err();
    assert!(t.elapsed() < Duration::from_secs(5), "{:?}", t.elapsed());
    assert_eq!(err.kind, LimitKind::Terms);
    assert_eq!(err.needed, 1 << 17, "the first product over the limit");
    assert!(err.to_string().contains("cos(sin("), "{err}");
}

#[test]
fn sixteen_nested_sines_differentiated_are_computed() {
    let d = nested_sine_derivative(16);
    let n = try_normal(&d, &Limits::default()).unwrap();
    let (v, w) = (
        eval(&n, &[("x", 0.3)]).unwrap(),
        eval(&d, &[("x", 0.3)]).unwrap(),
    );
    assert!((v - w).abs() < 1e-12, "{v} vs {w}");
}

#[test]
fn the_thread_limits_apply_inside_with_limits_only() {
    let tiny = Limits {
        max_terms: 3,
        ..Limits::default()
    };
    let e = parse("(a+b)^3").unwrap();
    let err = with_limits(tiny, || checked(|| normal(&e))).unwrap_err();
    assert_eq!((err.kind, err.needed, err.limit), (LimitKind::Terms, 4, 3));
    assert!(checked(|| normal(&e)).is_ok());
}

/// Found by the fuzz harness: x over a degree-56 polynomial in π with coefficients of
/// denominators up to 5⁵⁶, plus θ terms, all to the 8th. Its numerator's 4th power has
/// some 4,000 terms, so the last squaring takes only some 16 million term products,
/// but on coefficients of about a thousand bits each: minutes of exact arithmetic.
const BIG_COEFFICIENTS: &str = "((x) / ((0.5 + 19 + 8 + (pi + 42e-1 + 0.5 + 0.5)^7)^8) \
     + (8) + (683e-2) + (226e-2 + 15 + theta)^2)^8";

#[test]
fn products_of_large_coefficients_are_weighed_by_their_size() {
    let e = parse(BIG_COEFFICIENTS).unwrap();
    let t = Instant::now();
    let err = try_normal(&e, &Limits::default()).unwrap_err();
    assert!(t.elapsed() < Duration::from_secs(10), "{:?}", t.elapsed());
    assert_eq!(err.kind, LimitKind::Coefficients, "{err}");
    assert!(err.needed > err.limit, "{err}");
    assert!(
        err.to_string()
            .contains("weighted by the size of their coefficients"),
        "{err}"
    );
    // The same shape with small coefficients is computed: (x/(1 + p)^56 + 1 + θ²)²
    // against its expansion by hand, at a point.
    let small = parse("(x/(1 + p)^56 + 1 + theta^2)^2").unwrap();
    let n = try_normal(&small, &Limits::default()).unwrap();
    let at = [("x", 0.7), ("p", 0.01), ("theta", 0.3)];
    let d = 1.01f64.powi(56);
    let by_hand = (0.7 / d).powi(2) + 2.0 * (0.7 / d) * 1.09 + 1.09f64.powi(2);
    let v = eval(&n, &at).unwrap();
    assert!((v - by_hand).abs() < 1e-12 * by_hand, "{v} vs {by_hand}");
}

#[test]
fn powers_of_large_constants_are_taken_without_a_gcd() {
    use kinodyn_sym::rational::Rational;
    // (9/7)^4000 has 12,680 bits over 11,230: a gcd of numbers that large, taken at
    // every squaring, would be slow. A power is refused once the bits of its base
    // times its exponent pass 2¹⁴: (9/7)^4097 is.
    let t = Instant::now();
    let a = Rational::new(9, 7).powi(4_000).unwrap();
    assert!(t.elapsed() < Duration::from_secs(2), "{:?}", t.elapsed());
    assert_eq!(a.numer_big().bits(), 12680);
    assert_eq!(a.denom_big().bits(), 11230);
    assert_eq!(Rational::new(9, 7).powi(4_097), None);
    assert!(parse("9^4097").is_err());
    // In lowest terms and exact: (9/7)^2000 is (9/7)^1000 squared, and its inverse
    // is (7/9)^2000.
    let b = Rational::new(9, 7).powi(1000).unwrap();
    let c = Rational::new(9, 7).powi(2000).unwrap();
    assert_eq!(&b * &b, c);
    assert_eq!(Rational::new(7, 9).powi(2000).unwrap(), c.recip().unwrap());
    assert_eq!(
        Rational::int(-2).powi(65).unwrap().to_string(),
        "-36893488147419103232"
    );
}

#[test]
fn large_fractions_are_ordered_without_recursion() {
    use kinodyn_sym::rational::Rational;
    // 1/3^8000 > 1/7^5000, whose continued fractions are thousands of terms long.
    let a = Rational::new(1, 3).powi(8000).unwrap();
    let b = Rational::new(1, 7).powi(5000).unwrap();
    assert_eq!(a.cmp(&b), std::cmp::Ordering::Greater);
    assert_eq!(b.cmp(&a), std::cmp::Ordering::Less);
    assert!(-&a < -&b);
    assert!(Rational::new(2, 3) < a.recip().unwrap());
}

#[test]
fn large_fractions_hash_without_recursion() {
    use kinodyn_sym::rational::Rational;
    use std::collections::HashSet;
    let a = Rational::new(1, 3).powi(8000).unwrap();
    let b = Rational::new(1, 7).powi(5000).unwrap();
    let set: HashSet<Rational> = [a.clone(), b.clone(), a.clone()].into_iter().collect();
    assert_eq!(set.len(), 2);
    assert!(set.contains(&(&a * &Rational::int(1))));
}
