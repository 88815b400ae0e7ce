//! The objects of the dynamic extension of a kinematic model (`extension =
//! "dynamic"`): state x = (q, v), inputs the pseudo-accelerations a = v̇ (`<v>_dot`),
//! ẋ = f(x) + g(x)a with f = (G(q)v, 0), g = (0, I): `G`, `A` (where the model has
//! constraints), `f`, `g`, `xdot` and, on request, ∂ẋ/∂x and ∂ẋ/∂a.

use super::constraints::constraint_matrix;
use super::parts::{Parts, Velocities};
use super::state_form::jacobians;
use super::{DeriveError, kinematics};
use crate::derive::report::{Entry, Key, Report, Value};
use crate::model::Model;
use crate::nonholonomic_reduction::dynamic_extension;
use kinodyn_sym::{Symbol, normal};

/// The unbound objects of the dynamic extension `model`.
pub(super) fn derive(model: &Model, with_jacobians: bool) -> Result<Parts, DeriveError> {
    let k = kinematics(model)?;
    let s = dynamic_extension(&k.g, &model.coordinate_symbols(), &k.inputs);
    let names = |v: &[Symbol]| v.iter().map(Symbol::to_string).collect();
    let mut r = Report::new(
        model.name(),
        model.kind().as_str(),
        names(&s.state),
        names(&s.inputs),
    );
    let mut put = |key, value| r.insert(Entry { key, value });
    put(Key::Kinematics, Value::Matrix(k.g.clone()));
    if let Some(a) = constraint_matrix(model) {
        put(Key::Pfaffian, Value::Matrix(a));
    }
    let xdot = s.rhs();
    if with_jacobians {
        let (dfdx, dfdu) = jacobians(&xdot, &s.state, &s.inputs, normal);
        put(Key::StateJacobian, Value::Matrix(dfdx));
        put(Key::InputJacobian, Value::Matrix(dfdu));
    }
    put(Key::Drift, Value::Vector(s.f.clone()));
    put(Key::InputFields, Value::Matrix(s.g.clone()));
    put(Key::StateDerivative, Value::Vector(xdot));
    Ok(Parts {
        report: r,
        velocities: Velocities::Pseudo(k.inputs.clone()),
        accelerations: Vec::new(),
        kinematics: Some(k),
        equations: None,
        factored: None,
        constrained: None,
    })
}
