//! Products of polynomials on packed exponents and integer coefficients: each way of
//! summing the products (machine integers, 256-bit sums, exact integers) against the
//! binomial theorem, products with trigonometric parts against numeric evaluation; the
//! power of a sum with fractional coefficients that once took ten seconds, and the
//! reduction of the roots of a large sum, that once took four.

use kinodyn_sym::{Expr, eval, normal, parse};
use num_bigint::BigInt;
use std::time::Duration;

/// Σₖ C(n, k) (1/3)^(n−k) x^k, the binomial theorem's (1/3 + x)^n, written out.
fn third_plus_x_expanded(n: u32) -> Expr {
    let mut c = BigInt::from(1);
    let mut terms = Vec::new();
    for k in 0..=n {
        let three = BigInt::from(3).pow(n - k);
        terms.push(format!("({c}/{three})*x^{k}"));
        c = c * BigInt::from(n - k) / BigInt::from(k + 1);
    }
    parse(&terms.join(" + ")).unwrap()
}

/// (1/3 + x)^h · (1/3 + x)^h, one product of two expanded powers.
fn product_of_halves(h: u32) -> Expr {
    parse(&format!("(1/3 + x)^{h} * (1/3 + x)^{h}")).unwrap()
}

#[test]
fn products_summed_in_machine_integers_follow_the_binomial_theorem() {
    // 3^16 (1/3 + x)^16 has coefficients below 4^16: sums below 2^(32+32+1+8).
    assert_eq!(
        normal(&product_of_halves(16)),
        normal(&third_plus_x_expanded(32))
    );
}

#[test]
fn products_summed_in_256_bits_follow_the_binomial_theorem() {
    // 3^31 (1/3 + x)^31 has coefficients near 4^31 = 2^62: each product fits 128 bits,
    // a sum of 32 of them need not.
    assert_eq!(
        normal(&product_of_halves(31)),
        normal(&third_plus_x_expanded(62))
    );
}

#[test]
fn products_of_large_integers_follow_the_binomial_theorem() {
    // Coefficients near 4^40 = 2^80: the products themselves exceed 128 bits.
    assert_eq!(
        normal(&product_of_halves(40)),
        normal(&third_plus_x_expanded(80))
    );
}

#[test]
fn products_with_trigonometric_parts_agree_with_their_values() {
    let e =
        parse("(1/3 + sin(q) + x*cos(2*q) - 5/7*sin(q - y))^9 * (1/3 + cos(q) + y/2)^7").unwrap();
    let n = normal(&e);
    for (q, x, y) in [(0.37, 0.66, 0.95), (-1.2, 0.3, 2.5), (2.9, -0.8, -0.4)] {
        let at = [("q", q), ("x", x), ("y", y)];
        let (a, b) = (eval(&e, &at).unwrap(), eval(&n, &at).unwrap());
        assert!(
            (a - b).abs() <= 1e-9 * (1.0 + a.abs()),
            "{a} vs {b} at {at:?}"
        );
    }
}

/// The CPU time of this thread (Linux), else `None`.
fn thread_cpu_time() -> Option<Duration> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    Some(Duration::from_nanos(
        text.split_whitespace().next()?.parse().ok()?,
    ))
}

#[test]
fn a_sixth_power_of_a_sum_with_halves_is_expanded_in_seconds() {
    // 15 million term products on coefficients of some 120 bits. Products of
    // fractions, a gcd each, took 13 s of CPU in the test profile (10 s in release);
    // products of integers over the common denominator 2^48 take 2.4 s.
    let e = parse("(pi + (l + theta + x + 0.5)^8 + x + 0.5)^6").unwrap();
    let start = thread_cpu_time();
    let n = normal(&e);
    if let (Some(a), Some(b)) = (start, thread_cpu_time()) {
        assert!(b - a < Duration::from_secs(6), "{:?} of CPU", b - a);
    }
    let kinodyn_sym::Node::Add(terms) = n.node() else {
        panic!("a sum")
    };
    assert!(terms.len() > 10_000, "{} terms", terms.len());
    for (l, theta, x) in [(0.37, 0.66, 0.95), (-0.2, 0.1, -0.4)] {
        let at = [("l", l), ("theta", theta), ("x", x)];
        let direct = (std::f64::consts::PI + (l + theta + x + 0.5f64).powi(8) + x + 0.5).powi(6);
        let v = eval(&n, &at).unwrap();
        assert!((v - direct).abs() <= 1e-9 * direct.abs(), "{v} vs {direct}");
    }
}

#[test]
fn a_large_sum_with_a_square_root_reduces_its_roots_in_one_merge() {
    // ∂/∂l of (A^4 + √x + (l + 1/2)^4)^7 holds (√x)^k up to k = 6: (√x)² = x is applied
    // to every one of its tens of thousands of terms, which were summed one by one
    // (5.7 s of CPU in the test profile); each term's reduced product is now merged
    // once (0.8 s).
    let e = parse("((q2 + 0.5 + 11 + y + q1)^4 + sqrt(x) + (l + 0.5)^4)^7").unwrap();
    let d = kinodyn_sym::diff(&e, kinodyn_sym::Symbol::new("l"));
    let start = thread_cpu_time();
    let n = normal(&d);
    if let (Some(a), Some(b)) = (start, thread_cpu_time()) {
        assert!(b - a < Duration::from_millis(2500), "{:?} of CPU", b - a);
    }
    assert!(
        !n.to_string().contains("sqrt(x)^2"),
        "the roots are reduced"
    );
    let points: [(f64, f64, f64, f64, f64); 2] =
        [(0.37, 0.66, 0.95, 1.24, 1.53), (-0.3, 0.2, -0.1, 0.04, 0.7)];
    for (l, q1, q2, x, y) in points {
        let at = [("l", l), ("q1", q1), ("q2", q2), ("x", x), ("y", y)];
        // The closed form 7 (A^4 + √x + (l + 1/2)^4)^6 · 4 (l + 1/2)^3.
        let a = (q2 + 0.5 + 11.0 + y + q1).powi(4) + x.sqrt() + (l + 0.5).powi(4);
        let direct = 28.0 * a.powi(6) * (l + 0.5).powi(3);
        let v = eval(&n, &at).unwrap();
        assert!(
            (v - direct).abs() <= 1e-9 * direct.abs(),
            "{v} vs {direct} at {at:?}"
        );
    }
}
