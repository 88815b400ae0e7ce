//! Input expressions of plans as a person writes them: the expression parsed, its
//! light rewrites applied (constants folded, 0·x = 0, 1·x = x, x + 0 = x), constant
//! subexpressions evaluated (`sqrt(2)` as `1.4142135623730951`), and printed
//! with numbers in the shortest decimal that reads back to the same f64 (`0.5`, not
//! `1/2`), a minus sign instead of `+ -`, and the fewest parentheses. What it prints
//! parses back to the same function of t (up to the rounding of the folded constants
//! to the nearest f64).
//!
//! [`time_scaled`] also rewrites an input u(t) over [0, T] as s·u(st) over [0, T/s]:
//! a driftless system follows the same path under it at s times the speed.

use crate::shortest::shortest;
use kinodyn_sym::{Expr, Node, ParseError, Rational, Symbol, parse, subs};
use rustc_hash::FxHashMap;
use std::fmt::Write;

/// `x` as the shortest decimal that reads back to it (`2`, `0.5`, `-1e-7`).
pub fn number(x: f64) -> String {
    shortest(&mut ryu::Buffer::new(), x).to_string()
}

/// Σ cᵢ·fᵢ as text, each term a coefficient with its factor (an empty factor is the
/// constant cᵢ): zero terms left out, `1*` and `-1*` as the bare factor and its
/// negative, negative terms after the first joined by ` - `; `0` for no term.
pub fn linear_combination(terms: &[(f64, String)]) -> String {
    let mut out = String::new();
    for (c, f) in terms.iter().filter(|(c, _)| *c != 0.0) {
        let negative = c.is_sign_negative();
        let a = c.abs();
        out += match (out.is_empty(), negative) {
            (true, true) => "-",
            (true, false) => "",
            (false, true) => " - ",
            (false, false) => " + ",
        };
        match (f.is_empty(), a == 1.0) {
            (true, _) => out += &number(a),
            (false, true) => out += f,
            (false, false) => {
                let _ = write!(out, "{}*{f}", number(a));
            }
        }
    }
    if out.is_empty() {
        out.push('0');
    }
    out
}

/// The expression `source` (in t) simplified and printed as the module says.
///
/// ```
/// use kinodyn::plan::input_text::tidy;
/// assert_eq!(tidy("((1)*sin((1)*t)) + -(0)*t").unwrap(), "sin(t)");
/// assert_eq!(tidy("(0.5)*cos((2)*t) + (-0.25)").unwrap(), "0.5*cos(2*t) - 0.25");
/// ```
pub fn tidy(source: &str) -> Result<String, ParseError> {
    Ok(text(&parse(source)?))
}

/// s·u(st) for the expression u(t) in `source` (s > 0), printed as [`tidy`] does.
///
/// ```
/// use kinodyn::plan::input_text::time_scaled;
/// assert_eq!(time_scaled("2*sin(t)", 0.5).unwrap(), "sin(0.5*t)");
/// ```
pub fn time_scaled(source: &str, s: f64) -> Result<String, ParseError> {
    let e = parse(source)?;
    let s = Expr::num(rational(s));
    let t = Symbol::new("t");
    let mut map = FxHashMap::default();
    map.insert(t, &s * Expr::symbol(t));
    Ok(text(&(&s * subs(&e, &map))))
}

/// The f64 `x` as the rational of its shortest decimal.
fn rational(x: f64) -> Rational {
    Rational::parse_decimal(&number(x)).unwrap_or_else(|| Rational::int(0))
}

/// The expression as text.
pub fn text(e: &Expr) -> String {
    let mut out = String::new();
    write(&mut out, e);
    out
}

/// Binding strength of the printed form: higher binds tighter.
fn precedence(e: &Expr) -> u8 {
    match e.node() {
        Node::Add(_) => 1,
        Node::Mul(_) => 2,
        Node::Num(r) if r.is_negative() => 2,
        Node::Pow(_, x) if x.as_num().is_some_and(|r| r.is_negative()) => 2,
        Node::Pow(_, x) if is_half(x) => 5,
        Node::Pow(..) => 4,
        _ => 5,
    }
}

fn is_half(x: &Expr) -> bool {
    x.as_num().is_some_and(|r| r == &Rational::new(1, 2))
}

fn write_paren(out: &mut String, e: &Expr, min: u8) {
    if precedence(e) < min {
        out.push('(');
        write(out, e);
        out.push(')');
    } else {
        write(out, e);
    }
}

/// A rational as text: an integer as its digits (below 10¹⁵), else the shortest
/// decimal of its nearest f64.
fn write_number(out: &mut String, r: &Rational) {
    match r.to_i64() {
        Some(i) if r.is_integer() && i.unsigned_abs() < 1_000_000_000_000_000 => {
            let _ = write!(out, "{i}");
        }
        _ => out.push_str(&number(r.to_f64())),
    }
}

/// The term's sign and its absolute value (a negative number or product with a
/// negative coefficient).
fn split_sign(e: &Expr) -> (bool, Expr) {
    match e.node() {
        Node::Num(r) if r.is_negative() => (true, Expr::num(-r)),
        Node::Mul(xs) => match xs[0].node() {
            Node::Num(r) if r.is_negative() => {
                let rest = xs[1..].iter().cloned();
                (
                    true,
                    Expr::mul_all(std::iter::once(Expr::num(-r)).chain(rest)),
                )
            }
            _ => (false, e.clone()),
        },
        _ => (false, e.clone()),
    }
}

/// Writes a product of positive coefficient: numerator factors, then `/` and each
/// denominator factor.
fn write_product(out: &mut String, xs: &[Expr]) {
    let mut coefficient: Option<&Rational> = None;
    let mut numer: Vec<Expr> = Vec::new();
    let mut denom: Vec<Expr> = Vec::new();
    for x in xs {
        match x.node() {
            Node::Num(r) => coefficient = Some(r),
            Node::Pow(b, e) if e.as_num().is_some_and(|r| r.is_negative()) => {
                denom.push(Expr::pow(b.clone(), -e));
            }
            _ => numer.push(x.clone()),
        }
    }
    let mut first = true;
    if let Some(r) = coefficient.filter(|r| !r.is_one()) {
        write_number(out, r);
        first = false;
    }
    for x in &numer {
        if !first {
            out.push('*');
        }
        write_paren(out, x, 3);
        first = false;
    }
    if first {
        out.push('1');
    }
    for x in &denom {
        out.push('/');
        // a/b^c is a/(b^c).
        write_paren(out, x, 4);
    }
}

fn write(out: &mut String, e: &Expr) {
    // A constant that is not a number (sqrt(2), sin(1)): its value.
    if !matches!(e.node(), Node::Num(_) | Node::Pi) && e.symbols().is_empty() {
        if let Ok(v) = kinodyn_sym::eval(e, &[][..]) {
            if v.is_finite() {
                return out.push_str(&number(v));
            }
        }
    }
    match e.node() {
        Node::Num(r) => write_number(out, r),
        Node::Pi => out.push_str("pi"),
        Node::Sym(s) => out.push_str(&s.name()),
        Node::Add(xs) => {
            // The terms without a sign first, a constant last.
            let mut terms: Vec<&Expr> = xs.iter().collect();
            terms.sort_by_key(|t| (split_sign(t).0, t.as_num().is_some()));
            for (i, t) in terms.into_iter().enumerate() {
                let (negative, abs) = split_sign(t);
                out.push_str(match (i == 0, negative) {
                    (true, true) => "-",
                    (true, false) => "",
                    (false, true) => " - ",
                    (false, false) => " + ",
                });
                write_paren(out, &abs, 2);
            }
        }
        Node::Mul(xs) => {
            let (negative, abs) = split_sign(e);
            if negative {
                out.push('-');
                write_paren(out, &abs, 3);
            } else {
                write_product(out, xs);
            }
        }
        Node::Pow(b, x) => {
            if x.as_num().is_some_and(|r| r.is_negative()) {
                out.push_str("1/");
                write_paren(out, &Expr::pow(b.clone(), -x), 5);
            } else if is_half(x) {
                out.push_str("sqrt(");
                write(out, b);
                out.push(')');
            } else {
                write_paren(out, b, 5);
                out.push('^');
                write_paren(out, x, 5);
            }
        }
        Node::Call(f, xs) => {
            out.push_str(f.name());
            out.push('(');
            for (i, x) in xs.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                write(out, x);
            }
            out.push(')');
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use kinodyn_sym::eval;

    /// The tidy text is the same function of t as the source.
    #[test]
    fn tidy_text_evaluates_as_the_source() {
        for src in [
            "((0.477464829275686))*sqrt(1 + ((0) + (0)*t + (0)*t^2)^2)",
            "(2.5*((0.4957382755766584)*cos((1)*t))*(1 + ((0) + (0.49)*(t/2 - sin((2)*t)/(4)))^2)^(-3/2) - 3*t)/(1 + (2.5*((0) + (0.49)*sin((1)*t)))^2)",
            "-(t - 1)^2 + -0.5*sin(-2*t) - 1/(2 + t)",
            "(-1.5)*(t)^(1/3) + 2^(-t) - (-3)",
        ] {
            let tidy = tidy(src).unwrap();
            // A factor 1 is `1*` not preceded by a digit or a point (0.1* is a number).
            let unit_factor = tidy
                .match_indices("1*")
                .any(|(i, _)| i == 0 || !matches!(tidy.as_bytes()[i - 1], b'0'..=b'9' | b'.'));
            assert!(
                !tidy.contains("+ -") && !tidy.contains("(0)") && !unit_factor,
                "{tidy}"
            );
            for t in [0.0, 0.3, 1.7, 4.2] {
                let b = [("t", t)];
                let (a, c) = (
                    eval(&parse(src).unwrap(), &b[..]).unwrap(),
                    eval(&parse(&tidy).unwrap(), &b[..]).unwrap(),
                );
                assert!(
                    (a - c).abs() <= 1e-14 * a.abs().max(1.0),
                    "{src} → {tidy} at {t}"
                );
            }
        }
    }

    #[test]
    fn time_scaling_is_s_u_of_st() {
        let src = "0.3 + 2*sin(1.5*t) - cos(t)^2";
        let s = 0.37;
        let scaled = time_scaled(src, s).unwrap();
        for t in [0.0, 0.9, 3.1] {
            let at = |e: &str, t: f64| eval(&parse(e).unwrap(), &[("t", t)][..]);
            let (a, b) = (s * at(src, s * t).unwrap(), at(&scaled, t).unwrap());
            assert!((a - b).abs() < 1e-14, "{scaled} at {t}: {a} vs {b}");
        }
    }

    #[test]
    fn linear_combinations_without_unit_or_zero_factors() {
        let t = |c: f64, f: &str| (c, f.to_string());
        assert_eq!(
            linear_combination(&[t(0.0, ""), t(1.0, "sin(t)"), t(-2.5, "cos(t)")]),
            "sin(t) - 2.5*cos(t)"
        );
        assert_eq!(linear_combination(&[t(-1.0, "x"), t(0.5, "")]), "-x + 0.5");
        assert_eq!(linear_combination(&[t(0.0, "x")]), "0");
    }
}
