//! Plain-text printer: the expression language itself, with minimal parentheses.
//!
//! What it prints parses back to the same expression (`parse(print(e)) == e` up to the
//! light rewrites of the constructors).

use super::signed::{strip_sign, write_signed_terms};
use crate::expr::{Expr, Node};
use std::fmt::{self, Write};

/// Binding strength of the printed form of a node: higher binds tighter.
fn precedence(e: &Expr) -> u8 {
    match e.node() {
        Node::Add(_) => 1,
        Node::Mul(_) => 2,
        Node::Num(r) if r.is_negative() || !r.is_integer() => 2,
        Node::Pow(..) => 4,
        _ => 5,
    }
}

fn write_paren(out: &mut dyn Write, e: &Expr, min: u8) -> fmt::Result {
    if precedence(e) < min {
        out.write_char('(')?;
        write_text(out, e)?;
        out.write_char(')')
    } else {
        write_text(out, e)
    }
}

/// Writes a product without its sign; returns whether it was negative.
fn write_product(out: &mut dyn Write, xs: &[Expr]) -> fmt::Result {
    let mut numer: Vec<Expr> = Vec::new();
    let mut denom: Vec<Expr> = Vec::new();
    for x in xs {
        match x.node() {
            Node::Pow(b, e) if e.as_num().is_some_and(|r| r.is_negative()) => {
                denom.push(Expr::pow(b.clone(), -e));
            }
            Node::Num(r) if !r.is_integer() => {
                if !r.numer_big().eq(&1.into()) {
                    numer.push(Expr::num(r.numer_big().into()));
                }
                denom.push(Expr::num(r.denom_big().into()));
            }
            _ => numer.push(x.clone()),
        }
    }
    if numer.is_empty() {
        out.write_char('1')?;
    }
    for (i, x) in numer.iter().enumerate() {
        if i > 0 {
            out.write_char('*')?;
        }
        write_paren(out, x, 3)?;
    }
    for x in &denom {
        out.write_char('/')?;
        write_paren(out, x, 4)?;
    }
    Ok(())
}

/// Writes `e` in the expression language.
pub fn write_text(out: &mut dyn Write, e: &Expr) -> fmt::Result {
    match e.node() {
        Node::Num(r) => write!(out, "{r}"),
        Node::Pi => out.write_str("pi"),
        Node::Sym(s) => out.write_str(&s.name()),
        Node::Add(xs) => write_signed_terms(out, xs, |out, t| write_paren(out, t, 2)),
        Node::Mul(xs) => {
            let (neg, abs) = strip_sign(e);
            if neg {
                out.write_char('-')?;
                if abs.is_one() {
                    return out.write_char('1');
                }
                return write_paren(out, &abs, 2);
            }
            write_product(out, xs)
        }
        Node::Pow(b, x) => {
            if x.as_num().is_some_and(|r| r.is_negative()) {
                out.write_str("1/")?;
                return write_paren(out, &Expr::pow(b.clone(), -x), 4);
            }
            write_paren(out, b, 5)?;
            out.write_char('^')?;
            write_paren(out, x, 5)
        }
        Node::Call(f, xs) => {
            out.write_str(f.name())?;
            out.write_char('(')?;
            for (i, x) in xs.iter().enumerate() {
                if i > 0 {
                    out.write_str(", ")?;
                }
                write_text(out, x)?;
            }
            out.write_char(')')
        }
    }
}

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_text(f, self)
    }
}
