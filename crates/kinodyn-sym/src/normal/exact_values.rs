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

use super::generator::{self, Gen};
use super::monomial::MonoId;
use super::poly::{Poly, Term};
use super::trig::{self, TrigId};
use crate::expr::Expr;
use crate::rational::Rational;

/// The exact value of `trig` when it is cos rπ or sin rπ with r in the table above.
fn value(trig: TrigId) -> Option<Poly> {
    let [(g, r)] = trig.freq() else {
        return None;
    };
    if *g != generator::pi_id() {
        return None;
    }
    let r = r.to_small()?;
    let root = |a: i64, c: Rational| {
        let g = generator::id_of(Gen::Atom(Expr::int(a).sqrt()));
        Poly::term(c, MonoId::generator(g), TrigId::ONE)
    };
    let half = Rational::new(1, 2);
    Some(match (r, trig.is_sin()) {
        ((1, 6), false) | ((1, 3), true) => root(3, half),
        ((1, 6), true) | ((1, 3), false) => Poly::constant(half),
        ((1, 4), _) => root(2, half),
        _ => return None,
    })
}

/// `p` with sin and cos of the known constant angles replaced by their values, or
/// `None` when it has none. Products of root atoms such as √3·√3 are left for the
/// caller to reduce ([`super::frac::Frac::reduce_roots`]).
pub fn evaluate(p: &Poly) -> Option<Poly> {
    if !trig::constant_angles_exist() {
        return None;
    }
    let mut kept: Vec<Term> = Vec::new();
    let mut values: Vec<Term> = Vec::new();
    let mut any = false;
    for t in &p.terms {
        match value(t.trig) {
            Some(v) => {
                any = true;
                values.extend(v.mul_monomial(&t.coef, t.mono).terms);
            }
            None => kept.push(t.clone()),
        }
    }
    kept.extend(values);
    any.then(|| Poly::from_terms(kept))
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
