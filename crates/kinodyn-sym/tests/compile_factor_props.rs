//! Property tests of the Horner factoring of sums (compile/factor.rs) and of the
//! fusion of shared products: tapes of random expanded sums of products, the shape
//! of the velocity terms of b(q, q̇), against the tree evaluator.

use kinodyn_sym::{Expr, Rational, Symbol, compile, eval, parse};
use proptest::prelude::*;

const NAMES: [&str; 4] = ["x", "y", "u", "v"];

fn syms() -> Vec<Symbol> {
    NAMES.iter().map(|n| Symbol::new(n)).collect()
}

/// The atoms of the terms: velocities, their powers, sines and cosines of angles
/// and of an angle sum.
fn atom(i: usize) -> Expr {
    let p = |s: &str| parse(s).unwrap();
    [
        p("u"),
        p("v"),
        p("u^2"),
        p("sin(x)"),
        p("cos(y)"),
        p("sin(x + y)"),
        p("cos(x + y)"),
        p("x"),
    ][i]
        .clone()
}

/// A term c · a₁ ⋯ aₖ, k ≤ 4, with its magnitude bound |c| · 4 (every atom is at
/// most 4 in absolute value on the test box).
fn term() -> impl Strategy<Value = Expr> {
    ((-9i64..10, 1i64..5), prop::collection::vec(0..8usize, 0..5)).prop_map(|((n, d), atoms)| {
        let mut fs = vec![Expr::num(Rational::new(n, d))];
        fs.extend(atoms.into_iter().map(atom));
        Expr::mul_all(fs)
    })
}

fn sum() -> impl Strategy<Value = Vec<Expr>> {
    prop::collection::vec(term(), 1..14)
}

fn point() -> impl Strategy<Value = [f64; 4]> {
    [-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64]
}

fn tree(e: &Expr, x: &[f64; 4]) -> f64 {
    eval(e, &[("x", x[0]), ("y", x[1]), ("u", x[2]), ("v", x[3])]).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Several sums compiled together (sharing products across outputs): each
    /// output equals the tree's value up to rounding relative to Σ|terms|.
    #[test]
    fn factored_sums_equal_the_tree(sums in prop::collection::vec(sum(), 1..4), x in point()) {
        let es: Vec<Expr> = sums.iter().map(|ts| Expr::add_all(ts.iter().cloned())).collect();
        let tape = compile(&es, &syms()).unwrap();
        let out = tape.eval_vec(&x);
        for ((e, ts), o) in es.iter().zip(&sums).zip(&out) {
            let want = tree(e, &x);
            let scale: f64 = ts.iter().map(|t| tree(t, &x).abs()).sum::<f64>().max(1.0);
            prop_assert!((o - want).abs() <= 1e-13 * scale, "tape {o} vs tree {want} for {e}\n{tape}");
        }
    }
}

#[test]
fn a_shared_factor_is_taken_out() {
    // x·y·a + x·y·b + x·z = x·(y·(a + b) + z): an add, a multiply-add, a multiply.
    let e = parse("x*y*u + x*y*v + x*2").unwrap();
    let tape = compile(std::slice::from_ref(&e), &syms()).unwrap();
    assert!(tape.instructions().len() <= 3, "{tape}");
    let x = [0.3, -1.1, 0.7, 1.9];
    assert!((tape.eval_vec(&x)[0] - tree(&e, &x)).abs() < 1e-15);
}
