//! The readable form: an expression as a person writes it, beside the normal form.
//!
//! This is a printer, not a second canonical form: the normal form
//! ([`mod@crate::normal`]) decides equality, and the readable form of `e` is checked equal
//! to it (by that normal form) before it is returned; should the check ever fail, the
//! normal form itself is returned.
//!
//! From the normal form N/D, each of N and D:
//!
//! 1. is written back as a polynomial in sin and cos of base angles, each direction
//!    of angles in the shortest of four forms ([`trig_form`]): so
//!    1/2 − cos(2q)/2 reads sin(q)², and the boat's (d₁ + d₂)/2 + (d₁ − d₂)/2·cos 2θ
//!    reads d₁ cos²θ + d₂ sin²θ;
//! 2. has its common factors pulled out and its terms grouped by monomials in the
//!    velocities ([`collect`]): the symbols named `…_dot`, or those given to
//!    [`readable_with`].
//!
//! A quotient whose denominator is then one term is also tried term by term, with
//! sin^k β / cos^k β read as tan^k β: the dynamic car's
//! (J − J cos 2φ + m l² + m l² cos 2φ)/(l² + l² cos 2φ) reads m + J tan(φ)²/l². Every
//! choice is by printed length, the shortest kept (ties: the forms without multiple
//! angles, and factored sums).
//!
//! ```
//! use kinodyn_sym::{parse, print::readable};
//! assert_eq!(readable(&parse("1/2 - cos(2*q)/2").unwrap()), "sin(q)^2");
//! ```

pub mod collect;
pub mod term;
pub mod trig_form;

use crate::expr::{Expr, Func, Node};
use crate::normal::convert;
use crate::normal::poly::Poly;
use crate::symbol::Symbol;
use collect::{length, sum_expr};
use term::{RTerm, content};
use trig_form::{FORMS, Form};

/// The most terms of a numerator or denominator written in the readable form; larger
/// ones print in normal form.
pub const MAX_TERMS: usize = 400;

/// The readable form of `e` as text.
pub fn readable(e: &Expr) -> String {
    readable_expr(e).to_string()
}

/// The readable form of `e`, its terms grouped by the monomials in the symbols named
/// `…_dot` (the velocities of a model).
pub fn readable_expr(e: &Expr) -> Expr {
    let velocities: Vec<Symbol> = e
        .symbols()
        .into_iter()
        .filter(|s| s.name().ends_with("_dot"))
        .collect();
    readable_with(e, &velocities)
}

/// The readable form of `e`, its terms grouped by the monomials in `group`.
pub fn readable_with(e: &Expr, group: &[Symbol]) -> Expr {
    let f = convert::from_expr(e).lowest_terms();
    let normal = convert::to_expr(&f);
    if f.num.terms.len() > MAX_TERMS || f.den.terms.len() > MAX_TERMS {
        return normal;
    }
    let r = if f.is_poly() {
        poly(&f.num, group).0
    } else {
        quotient(&f.num, &f.den, group)
    };
    if crate::normal::equivalent(&r, &normal) {
        r
    } else {
        normal
    }
}

/// The readable terms of a polynomial and their expression: every direction in each
/// form in turn (one direction at a time), the shortest kept.
fn poly(p: &Poly, group: &[Symbol]) -> (Expr, Vec<RTerm>) {
    let split = trig_form::split(p);
    let mut forms = vec![Form::Fourier; split.directions()];
    let build = |forms: &[Form]| {
        let terms = split.write(forms);
        (sum_expr(&terms, group), terms)
    };
    for d in 0..forms.len() {
        let mut best: Option<(usize, Form)> = None;
        for form in FORMS {
            forms[d] = form;
            let l = length(&build(&forms).0);
            if best.is_none_or(|(b, _)| l < b) {
                best = Some((l, form));
            }
        }
        forms[d] = best.map_or(Form::Fourier, |(_, f)| f);
    }
    build(&forms)
}

/// sin^k β · cos^−j β with k, j > 0 as tan^min(k, j) β times the rest.
fn tangents(t: &mut RTerm) {
    let sines: Vec<(Expr, i32)> = t
        .factors
        .iter()
        .filter(|(f, e)| **e > 0 && matches!(f.node(), Node::Call(Func::Sin, _)))
        .map(|(f, e)| (f.clone(), *e))
        .collect();
    for (s, k) in sines {
        let arg = s.children()[0].clone();
        let c = arg.cos();
        let j = t.factors.get(&c).copied().unwrap_or(0);
        if j < 0 {
            let n = k.min(-j);
            t.push(s, -n);
            t.push(c, n);
            t.push(arg.tan(), n);
        }
    }
}

/// N/D readable: both readable with their common content cancelled, and, when D is
/// then one term, term by term with tangents; the shorter.
fn quotient(num: &Poly, den: &Poly, group: &[Symbol]) -> Expr {
    let (_, nt) = poly(num, group);
    let (_, dt) = poly(den, group);
    let (cn, cd) = (content(&nt), content(&dt));
    let mut common = RTerm::constant(cd.coef.clone());
    for (f, &e) in &cn.factors {
        if let Some(&d) = cd.factors.get(f) {
            common.push(f.clone(), e.min(d));
        }
    }
    let nt: Vec<RTerm> = nt.iter().filter_map(|t| t.div(&common)).collect();
    let dt: Vec<RTerm> = dt.iter().filter_map(|t| t.div(&common)).collect();
    let whole = Expr::mul_all([sum_expr(&nt, group), sum_expr(&dt, group).recip()]);
    let mut candidates = vec![whole];
    if let [d] = dt.as_slice() {
        let terms: Vec<RTerm> = nt
            .iter()
            .filter_map(|t| {
                let mut q = t.div(d)?;
                tangents(&mut q);
                Some(q)
            })
            .collect();
        candidates.push(sum_expr(&terms, group));
    }
    candidates
        .into_iter()
        .min_by_key(length)
        .unwrap_or_else(Expr::zero)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse;

    fn r(s: &str) -> String {
        readable(&parse(s).unwrap())
    }

    #[test]
    fn multiple_angles_read_as_powers_and_tangents() {
        assert_eq!(r("sin(q)^2"), "sin(q)^2");
        assert_eq!(r("cos(q)^2"), "cos(q)^2");
        assert_eq!(r("sin(q)*cos(q)"), "sin(q)*cos(q)");
        assert_eq!(r("sin(2*q)"), "sin(2*q)");
        assert_eq!(r("(x^2+y^2)/(x^4+2*x^2*y^2+y^4)"), "1/(x^2 + y^2)");
        assert_eq!(
            r("(J - J*cos(2*phi) + m*l^2 + m*l^2*cos(2*phi))/(l^2 + l^2*cos(2*phi))"),
            "m + J*tan(phi)^2/l^2"
        );
    }
}
