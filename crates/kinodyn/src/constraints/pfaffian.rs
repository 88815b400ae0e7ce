//! Pfaffian constraints A(q)ᵀq̇ = 0, and holonomic constraints at velocity level.
//!
//! A model gives k Pfaffian rows aᵢ(q)ᵀ (each of length n) and holonomic constraints
//! hᵢ(q) = 0. A holonomic constraint acts on velocities through its gradient:
//! d/dt h(q) = ∇h(q)ᵀq̇ = 0, so it contributes the row a = ∇h. The constraint matrix
//! A(q) (n × k) has the aᵢ as columns; here it is kept as its k rows aᵢᵀ.

use crate::model::Model;
use kinodyn_sym::{Expr, Symbol, diff, normal};

/// Where a constraint row comes from in the model file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConstraintSource {
    /// Row `i` (from 0) of `[constraints] pfaffian`.
    Pfaffian(usize),
    /// Entry `i` (from 0) of `[constraints] holonomic`, taken as ∇h.
    Holonomic(usize),
}

/// One constraint aᵀ(q)q̇ = 0.
#[derive(Debug, Clone)]
pub struct ConstraintRow {
    /// Where it comes from.
    pub source: ConstraintSource,
    /// a(q), n entries, in normal form.
    pub a: Vec<Expr>,
    /// h(q) for a holonomic constraint as given (then a = ∇h).
    pub h: Option<Expr>,
}

/// ∇h = (∂h/∂q₁, …, ∂h/∂qₙ), in normal form.
pub fn gradient(h: &Expr, q: &[Symbol]) -> Vec<Expr> {
    q.iter().map(|x| normal(&diff(h, *x))).collect()
}

/// The constraint rows of `model`: its Pfaffian rows in file order, then ∇hᵢ for each
/// holonomic constraint.
pub fn constraint_rows(model: &Model) -> Vec<ConstraintRow> {
    let q = model.coordinate_symbols();
    let pfaffian = model
        .pfaffian()
        .iter()
        .enumerate()
        .map(|(i, row)| ConstraintRow {
            source: ConstraintSource::Pfaffian(i),
            a: row.iter().map(normal).collect(),
            h: None,
        });
    let holonomic = model
        .holonomic()
        .iter()
        .enumerate()
        .map(|(i, h)| ConstraintRow {
            source: ConstraintSource::Holonomic(i),
            a: gradient(h, &q),
            h: Some(h.clone()),
        });
    pfaffian.chain(holonomic).collect()
}

/// The rows aᵢᵀ of the constraint rows, k × n: the matrix Aᵀ.
pub fn constraint_matrix(rows: &[ConstraintRow]) -> Vec<Vec<Expr>> {
    rows.iter().map(|r| r.a.clone()).collect()
}

/// The residuals A(q)ᵀ q̇ (k entries) for the velocity symbols `qdot`.
pub fn residual(rows: &[ConstraintRow], qdot: &[Symbol]) -> Vec<Expr> {
    rows.iter()
        .map(|r| {
            normal(&Expr::add_all(
                r.a.iter().zip(qdot).map(|(a, v)| a * Expr::symbol(*v)),
            ))
        })
        .collect()
}
