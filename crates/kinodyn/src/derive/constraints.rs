//! The constraint matrix A(q) of a model, its columns the constraints' rows.

use super::state_form::constraint_columns;
use crate::constraints::pfaffian::gradient;
use crate::model::Model;
use kinodyn_sym::Expr;

/// A(q), n × k, of a model: one column per Pfaffian row (as written), then ∇hᵢ for
/// each holonomic hᵢ(q) = 0; `None` without constraints.
pub fn constraint_matrix(model: &Model) -> Option<Vec<Vec<Expr>>> {
    let q = model.coordinate_symbols();
    let mut rows: Vec<Vec<Expr>> = model.pfaffian().to_vec();
    rows.extend(model.holonomic().iter().map(|h| gradient(h, &q)));
    (!rows.is_empty()).then(|| constraint_columns(&rows, q.len()))
}
