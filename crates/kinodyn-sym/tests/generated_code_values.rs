//! The committed generated Rust code (tests/fixtures/generated.rs, kept in sync with
//! the printer by printers_two_link.rs) compiled into this test, and its values
//! compared with the reference evaluator `eval` at random points.

mod common;

use common::{
    EVERY_FUNCTION_INPUTS, MASS_MATRIX_INPUTS, Uniform, every_function_entries, mass_matrix_entries,
};
use kinodyn_sym::{Expr, eval};

include!("fixtures/generated.rs");

/// a = b (infinities too), or |a − b| ≤ 1e-12 (1 + |b|), or both NaN.
fn close(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-12 * (1.0 + b.abs())
}

fn check(names: &[&str], exprs: &[Expr], x: &[f64], out: &[f64]) {
    let bindings: Vec<(&str, f64)> = names.iter().copied().zip(x.iter().copied()).collect();
    for (i, e) in exprs.iter().enumerate() {
        let want = eval(e, bindings.as_slice()).expect("all symbols bound");
        assert!(
            close(out[i], want),
            "out[{i}] = {} but eval gives {want} at {x:?} for {e}",
            out[i]
        );
    }
}

#[test]
fn mass_matrix_values() {
    let exprs = mass_matrix_entries();
    let mut rng = Uniform::new(7);
    for _ in 0..200 {
        let mut x = [0.0; 9];
        x[0] = rng.next(-4.0, 4.0);
        x[1] = rng.next(-4.0, 4.0);
        for xi in &mut x[2..] {
            *xi = rng.next(0.05, 3.0);
        }
        let mut out = [f64::NAN; 4];
        two_link_mass_matrix(&x, &mut out);
        check(&MASS_MATRIX_INPUTS, &exprs, &x, &out);
        // Symmetric, positive definite, as a mass matrix is.
        assert_eq!(out[1], out[2]);
        assert!(out[0] > 0.0 && out[0] * out[3] - out[1] * out[2] > 0.0);
    }
}

#[test]
fn every_function_values() {
    let exprs = every_function_entries();
    let mut rng = Uniform::new(11);
    let signed = |rng: &mut Uniform| {
        let m = rng.next(0.2, 1.0);
        if rng.next(0.0, 1.0) < 0.5 { -m } else { m }
    };
    let mut points: Vec<[f64; 2]> = (0..200)
        .map(|_| [signed(&mut rng), signed(&mut rng)])
        .collect();
    // sign at 0 and on the diagonal u = v.
    points.extend([[0.5, 0.5], [-0.3, -0.3], [0.0, 0.4], [0.7, -0.0]]);
    for x in points {
        let mut out = [f64::NAN; 14];
        every_function(&x, &mut out);
        check(&EVERY_FUNCTION_INPUTS, &exprs, &x, &out);
    }
}
