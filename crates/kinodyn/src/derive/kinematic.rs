//! The objects of a kinematic model q̇ = G(q)v, whose state is q and whose inputs
//! are the pseudo-velocities v: G(q), the constraints A(q) (A(q)ᵀq̇ = 0), the
//! driftless control form f(x) = 0, g(x) = G(q), ẋ = G(q)v and, on request, the
//! Jacobians ∂ẋ/∂q and ∂ẋ/∂v.

use super::constraints::constraint_matrix;
use super::parts::{Parts, Velocities};
use super::state_form::{jacobians, shorter_normal, state_derivative};
use super::{DeriveError, Kinematics, kinematics};
use crate::derive::report::{Entry, Key, Report, Value};
use crate::model::Model;
use kinodyn_sym::{Expr, Symbol};

/// The unbound objects of the kinematic model `model`.
pub(super) fn derive(model: &Model, with_jacobians: bool) -> Result<Parts, DeriveError> {
    let k: Kinematics = kinematics(model)?;
    let q = model.coordinate_symbols();
    let names = |v: &[Symbol]| v.iter().map(Symbol::to_string).collect();
    let mut r = Report::new(
        model.name(),
        model.kind().as_str(),
        names(&q),
        names(&k.inputs),
    );
    let mut put = |key, value| r.insert(Entry { key, value });
    put(Key::Kinematics, Value::Matrix(k.g.clone()));
    if let Some(a) = constraint_matrix(model) {
        put(Key::Pfaffian, Value::Matrix(a));
    }
    let f = vec![Expr::zero(); q.len()];
    let xdot = state_derivative(&f, &k.g, &k.inputs, false);
    put(Key::Drift, Value::Vector(f));
    put(Key::InputFields, Value::Matrix(k.g.clone()));
    if with_jacobians {
        let (dfdx, dfdu) = jacobians(&xdot, &q, &k.inputs, shorter_normal);
        put(Key::StateJacobian, Value::Matrix(dfdx));
        put(Key::InputJacobian, Value::Matrix(dfdu));
    }
    put(Key::StateDerivative, Value::Vector(xdot));
    Ok(Parts {
        report: r,
        velocities: Velocities::None,
        accelerations: Vec::new(),
        kinematics: Some(k),
        equations: None,
        factored: None,
        constrained: None,
    })
}
