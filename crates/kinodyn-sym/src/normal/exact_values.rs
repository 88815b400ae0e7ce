//! Exact values of sin and cos at the rational multiples of π with a closed form in
//! square roots: π/6, π/4 and π/3 (and, through the quarter-turn folding of
//! [`super::trig`], every multiple of them).
//!
//! After folding, a constant angle is rπ with 0 < r < ½, and
//!
//! | r   | cos rπ | sin rπ |
//! |-----|--------|--------|
//! | 1/6 | √3/2   | 1/2    |
//! | 1/4 | √2/2   | √2/2   |
//! | 1/3 | 1/2    | √3/2   |
//!
//! √2 and √3 are root atoms of the normal form, with (√a)² = a, so
//! cos²(π/4) = ½ and sin(π/3)·cos(π/6) = ¾ hold by construction. Other constant angles
//! (π/5, π/12, …) stay trigonometric monomials of π.

use super::frac::Frac;
use super::generator::{self, Gen};
use super::monomial::MonoId;
use super::poly::{Poly, Term};
use super::trig::TrigId;
use crate::expr::Expr;
use crate::rational::Rational;
use std::sync::atomic::{AtomicBool, Ordering};

/// Whether a trigonometric monomial of π alone has been made in this process.
static CONSTANT_ANGLES_EXIST: AtomicBool = AtomicBool::new(false);

/// Records that a frequency vector over π alone was interned (a fast pre-check for
/// [`evaluate`]).
pub(super) fn note_constant_angle() {
    CONSTANT_ANGLES_EXIST.store(true, Ordering::Relaxed);
}

/// The exact value of `trig` when it is cos rπ or sin rπ with r in the table above.
fn value(trig: TrigId) -> Option<Frac> {
    let [(g, r)] = trig.freq() else {
        return None;
    };
    if *g != generator::pi_id() {
        return None;
    }
    let r = r.to_small()?;
    let root = |a: i64, c: Rational| {
        let g = generator::id_of(Gen::Atom(Expr::int(a).sqrt()));
        Frac::poly(Poly::term(c, MonoId::generator(g), TrigId::ONE))
    };
    let half = Rational::new(1, 2);
    Some(match (r, trig.is_sin()) {
        ((1, 6), false) | ((1, 3), true) => root(3, half),
        ((1, 6), true) | ((1, 3), false) => Frac::constant(half),
        ((1, 4), _) => root(2, half),
        _ => return None,
    })
}

/// `p` with the known constant angles evaluated, or `None` when it has none.
fn evaluate_poly(p: &Poly) -> Option<Frac> {
    let mut kept: Vec<Term> = Vec::new();
    let mut values = Frac::constant(Rational::ZERO);
    let mut any = false;
    for t in &p.terms {
        match value(t.trig) {
            Some(v) => {
                any = true;
                let rest = Frac::poly(Poly::term(t.coef.clone(), t.mono, TrigId::ONE));
                values = values.add(&rest.mul(&v));
            }
            None => kept.push(t.clone()),
        }
    }
    any.then(|| Frac::poly(Poly::from_terms(kept)).add(&values))
}

/// `f` with sin and cos of the known constant angles replaced by their values.
pub fn evaluate(f: Frac) -> Frac {
    if !CONSTANT_ANGLES_EXIST.load(Ordering::Relaxed) {
        return f;
    }
    let num = evaluate_poly(&f.num);
    let den = evaluate_poly(&f.den);
    if num.is_none() && den.is_none() {
        return f;
    }
    let num = num.unwrap_or_else(|| Frac::poly(f.num.clone()));
    let den = den.unwrap_or_else(|| Frac::poly(f.den.clone()));
    match den.recip() {
        Some(inv) => num.mul(&inv),
        // A denominator that vanishes once evaluated: left as it was.
        None => f,
    }
}

#[cfg(test)]
mod tests {
    use crate::{normal, parse};

    #[test]
    fn constant_angles_take_their_closed_forms() {
        let n = |s: &str| normal(&parse(s).unwrap());
        assert_eq!(n("sin(pi/6)"), n("1/2"));
        assert_eq!(n("cos(pi/3)"), n("1/2"));
        assert_eq!(n("cos(pi/6)"), n("sqrt(3)/2"));
        assert_eq!(n("sin(pi/4)"), n("sqrt(2)/2"));
        assert_eq!(n("cos(2*pi/3)"), n("-1/2"));
        assert_eq!(n("sin(5*pi/4)"), n("-sqrt(2)/2"));
        assert_eq!(n("cos(7*pi/6)"), n("-sqrt(3)/2"));
        assert_eq!(n("sin(-pi/3)"), n("-sqrt(3)/2"));
        assert_eq!(n("cos(pi/4)^2"), n("1/2"));
        // A constant angle made by a product: cos(x + π/6)·cos(x − π/6) =
        // ½ cos 2x + ½ cos(π/3) = ½ cos 2x + ¼.
        assert_eq!(n("cos(x + pi/6)*cos(x - pi/6)"), n("cos(2*x)/2 + 1/4"));
        // Angles without a closed form here stay.
        assert!(n("cos(pi/5)").to_string().starts_with("cos("));
    }

    #[test]
    fn every_multiple_of_a_twelfth_turn_agrees_with_floating_point() {
        for k in -24i64..=24 {
            for (f, d) in [("sin", 6), ("cos", 6), ("sin", 4), ("cos", 4)] {
                let e = normal(&parse(&format!("{f}({k}*pi/{d})")).unwrap());
                let x = k as f64 * std::f64::consts::PI / d as f64;
                let want = if f == "sin" { x.sin() } else { x.cos() };
                let none: [(&str, f64); 0] = [];
                let got = crate::eval(&e, &none[..]).unwrap();
                assert!((got - want).abs() < 1e-14, "{f}({k}π/{d}) = {e}");
                assert!(!e.to_string().contains("pi"), "{f}({k}π/{d}) = {e}");
            }
        }
    }
}
