//! The report of a kinematic model q̇ = G(q)v, whose state is q and whose inputs are
//! the pseudo-velocities v: G(q), the Pfaffian constraints A(q) (A(q)ᵀq̇ = 0), the
//! driftless control form f(x) = 0, g(x) = G(q), ẋ = G(q)v and, on request, the
//! Jacobians ∂ẋ/∂x and ∂ẋ/∂v.

use crate::report::{Entry, Key, Report, Value};
use kinodyn::derive::{DeriveError, kinematics};
use kinodyn::model::Model;
use kinodyn_sym::{Expr, Symbol, jacobian, normal};

/// The symbolic report of the kinematic model `model`.
pub fn report(model: &Model, jacobians: bool) -> Result<Report<Expr>, DeriveError> {
    let k = kinematics(model)?;
    let g = &k.g;
    let q = model.coordinate_symbols();
    let v: Vec<Symbol> = k.inputs.clone();
    let v_names: Vec<String> = v.iter().map(Symbol::to_string).collect();
    let state = model
        .coordinate_names()
        .into_iter()
        .map(str::to_string)
        .collect();
    let mut r = Report::new(model.name(), model.kind().as_str(), state, v_names);
    let matrix = |rows: &[Vec<Expr>]| Value::Matrix(rows.to_vec());
    r.insert(Entry {
        key: Key::Kinematics,
        value: matrix(g),
    });
    if !model.pfaffian().is_empty() {
        r.insert(Entry {
            key: Key::Pfaffian,
            value: Value::Matrix(transpose(model.pfaffian(), q.len())),
        });
    }
    r.insert(Entry {
        key: Key::Drift,
        value: Value::Vector(vec![Expr::zero(); q.len()]),
    });
    r.insert(Entry {
        key: Key::InputFields,
        value: matrix(g),
    });
    let xdot: Vec<Expr> = g
        .iter()
        .map(|row| {
            Expr::add_all(
                row.iter()
                    .zip(&v)
                    .map(|(gij, vj)| Expr::mul_all([gij.clone(), Expr::symbol(*vj)])),
            )
        })
        .collect();
    if jacobians {
        let normalised = |m: Vec<Vec<Expr>>| {
            Value::Matrix(
                m.into_iter()
                    .map(|row| row.iter().map(shorter_normal).collect())
                    .collect(),
            )
        };
        r.insert(Entry {
            key: Key::StateJacobian,
            value: normalised(jacobian(&xdot, &q)),
        });
        r.insert(Entry {
            key: Key::InputJacobian,
            value: normalised(jacobian(&xdot, &v)),
        });
    }
    r.insert(Entry {
        key: Key::StateDerivative,
        value: Value::Vector(xdot),
    });
    Ok(r)
}

/// The transpose of the k rows a_iᵀ of length n: A(q), n × k.
fn transpose(rows: &[Vec<Expr>], n: usize) -> Vec<Vec<Expr>> {
    (0..n)
        .map(|i| rows.iter().map(|r| r[i].clone()).collect())
        .collect()
}

/// The normal form of `e` when it prints no longer than `e` does, else `e`: the same
/// value, in the form a reader takes in faster.
fn shorter_normal(e: &Expr) -> Expr {
    let n = normal(e);
    if n.to_string().len() <= e.to_string().len() {
        n
    } else {
        e.clone()
    }
}
