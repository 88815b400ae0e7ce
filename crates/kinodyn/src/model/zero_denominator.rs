//! Parameter values that make a denominator of the model zero: bad input.
//!
//! A denominator of an expression is the base d of a negative power d^(−k) (a
//! quotient a/d is a·d^(−1)). When every symbol of d is a parameter, d is a number
//! once the parameters are bound; if that number is 0, as `l` is in the car's
//! `tan(phi)/l` with l = 0, the expression, and every object derived from it, is
//! undefined at every state. Such a binding is refused ([`ErrorKind::Value`]), naming
//! the parameters of d, the expression and its key, instead of printing `tan(phi)/0`
//! or evaluating to ±∞.

use super::{ErrorKind, Model, ModelError};
use kinodyn_sym::{Expr, Node, Symbol, eval};
use rustc_hash::{FxHashMap, FxHashSet};

/// Refuses the parameter values of `model` when they make a denominator of one of its
/// expressions zero (see the module docs).
pub(crate) fn check(model: &Model) -> Result<(), ModelError> {
    let values: FxHashMap<Symbol, f64> = model.parameter_bindings().into_iter().collect();
    for (key, e) in expressions(model) {
        let mut seen = FxHashSet::default();
        if let Some(d) = zero_denominator(&e, &values, &mut seen) {
            let mut names: Vec<String> = d
                .symbols()
                .iter()
                .map(|s| format!("{} = {}", s.name(), values[s]))
                .collect();
            names.sort();
            return Err(model.flag_error(
                ErrorKind::Value,
                format!(
                    "{key}: `{e}` divides by `{d}`, which is 0 with the parameter values {}",
                    names.join(", ")
                ),
            ));
        }
    }
    Ok(())
}

/// The first denominator of `e` whose symbols are all parameters and whose value
/// with `values` is 0; `seen` holds the nodes visited (the expression is a DAG).
fn zero_denominator(
    e: &Expr,
    values: &FxHashMap<Symbol, f64>,
    seen: &mut FxHashSet<usize>,
) -> Option<Expr> {
    if !seen.insert(e.addr()) {
        return None;
    }
    let children: &[Expr] = match e.node() {
        Node::Num(_) | Node::Pi | Node::Sym(_) => return None,
        Node::Add(xs) | Node::Mul(xs) | Node::Call(_, xs) => xs,
        Node::Pow(b, x) => {
            let negative = x.as_num().is_some_and(|r| r.is_negative());
            let symbols = b.symbols();
            if negative
                && !symbols.is_empty()
                && symbols.iter().all(|s| values.contains_key(s))
                && eval(b, values).is_ok_and(|v| v == 0.0)
            {
                return Some(b.clone());
            }
            return zero_denominator(b, values, seen).or_else(|| zero_denominator(x, values, seen));
        }
    };
    children
        .iter()
        .find_map(|c| zero_denominator(c, values, seen))
}

/// Every expression of the model with its key.
fn expressions(model: &Model) -> Vec<(String, Expr)> {
    let mut out: Vec<(String, Expr)> = Vec::new();
    let matrix = |key: &str, m: &[Vec<Expr>], out: &mut Vec<(String, Expr)>| {
        for (i, row) in m.iter().enumerate() {
            for (j, e) in row.iter().enumerate() {
                out.push((format!("{key}[{i}][{j}]"), e.clone()));
            }
        }
    };
    if let Some(d) = &model.dynamics {
        if let Some(m) = &d.mass_matrix {
            matrix("dynamics.mass_matrix", m, &mut out);
        }
        matrix("dynamics.input_matrix", &d.input_matrix, &mut out);
        for b in &d.bodies {
            let key = format!("bodies `{}`", b.name);
            out.push((format!("{key}.mass"), b.mass.clone()));
            out.extend(
                b.inertia
                    .iter()
                    .map(|e| (format!("{key}.inertia"), e.clone())),
            );
            out.extend(b.angle.iter().map(|e| (format!("{key}.angle"), e.clone())));
            for (i, e) in b.position.iter().enumerate() {
                out.push((format!("{key}.position[{i}]"), e.clone()));
            }
        }
        for (key, v) in [
            ("dynamics.gravity", &d.gravity),
            ("dynamics.forces", &d.forces),
        ] {
            for (i, e) in v.iter().flatten().enumerate() {
                out.push((format!("{key}[{i}]"), e.clone()));
            }
        }
        out.extend(
            d.potential
                .iter()
                .map(|e| ("dynamics.potential".to_string(), e.clone())),
        );
        out.extend(
            d.dissipation
                .iter()
                .map(|e| ("dynamics.dissipation".to_string(), e.clone())),
        );
    }
    matrix("constraints.pfaffian", &model.pfaffian, &mut out);
    for (i, e) in model.holonomic.iter().enumerate() {
        out.push((format!("constraints.holonomic[{i}]"), e.clone()));
    }
    if let Some(g) = &model.kinematics_g {
        matrix("kinematics.G", g, &mut out);
    }
    out
}
