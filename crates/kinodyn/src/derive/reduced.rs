//! The objects of a nonholonomic dynamic model K(q)q̈ + n(q, q̇) = A(q)λ + S(q)u,
//! A(q)ᵀq̇ = 0, whose state is x = (q, v) with q̇ = G(q)v
//! ([`crate::constrained_dynamics`]):
//!
//! - `M`, `b`, `B`: the reduced model M(q)v̇ + b(q, v) = B(q)u, M = GᵀKG,
//!   b = GᵀKĠv + Gᵀn, B = GᵀS;
//! - `f`, `g`: its state form ẋ = f(x) + g(x)u, f = (Gv, −M⁻¹b), g = (0, M⁻¹B)
//!   (M⁻¹ exact and symbolic: m is small); `xdot` = f + g u;
//! - `G`, `A` (n × k, one column per constraint row, holonomic rows as ∇h);
//! - `K`, `n` (n(q, q̇) − f_ext at q̇ = G(q)v, so a function of the state), `S`;
//! - `lambda`: λ(q, v, u) = (AᵀK⁻¹A)⁻¹[−Ȧᵀq̇ − AᵀK⁻¹(Su − n)] at q̇ = Gv;
//! - `tau` = M v̇ + b (= B u for the u that gives v̇), the accelerations being the
//!   pseudo-accelerations `<v>_dot`;
//! - with the Jacobians, `dfdx` = ∂ẋ/∂x and `dfdu` = g.

use super::parts::{Parts, Velocities};
use super::state_form::{constraint_columns, state_derivative};
use super::{DeriveError, Kinematics};
use crate::constrained_dynamics::ConstrainedDynamics;
use crate::derive::report::{Entry, Key, Report, Value};
use crate::model::Model;
use crate::nonholonomic_reduction::{control_form, pseudo_acceleration_symbols};
use kinodyn_sym::{Expr, jacobian, normal};

/// The unbound objects of the nonholonomic dynamic model `model`.
pub(super) fn derive(model: &Model, with_jacobians: bool) -> Result<Parts, DeriveError> {
    let c = ConstrainedDynamics::from_model(model)?;
    let r = &c.reduced;
    let cf = control_form(r)?;
    let mut state: Vec<String> = model
        .coordinate_names()
        .into_iter()
        .map(str::to_string)
        .collect();
    state.extend(c.v_names());
    let mut out = Report::new(
        model.name(),
        model.kind().as_str(),
        state,
        model.inputs().to_vec(),
    );
    let accelerations = pseudo_acceleration_symbols(&r.v);
    let mut put = |key: Key, value: Value<Expr>| out.insert(Entry { key, value });
    put(Key::MassMatrix, Value::Matrix(r.mass_matrix.clone()));
    put(Key::Bias, Value::Vector(r.b.clone()));
    put(Key::InputMatrix, Value::Matrix(r.input_matrix.clone()));
    put(Key::Drift, Value::Vector(cf.f.clone()));
    put(Key::InputFields, Value::Matrix(cf.g.clone()));
    put(Key::Kinematics, Value::Matrix(r.g.clone()));
    if !c.a.is_empty() {
        put(
            Key::Pfaffian,
            Value::Matrix(constraint_columns(&c.a, c.n_coordinates())),
        );
    }
    let xdot = state_derivative(&cf.f, &cf.g, &r.inputs, true);
    if with_jacobians {
        let dfdx = jacobian(&xdot, &cf.state)
            .into_iter()
            .map(|row| row.iter().map(normal).collect())
            .collect();
        put(Key::StateJacobian, Value::Matrix(dfdx));
        put(Key::InputJacobian, Value::Matrix(cf.g.clone()));
    }
    put(Key::StateDerivative, Value::Vector(xdot));
    put(
        Key::ConstrainedMass,
        Value::Matrix(c.eom.mass_matrix.clone()),
    );
    put(Key::ConstrainedBias, Value::Vector(c.n_on_constraints()));
    put(
        Key::ConstrainedInputMatrix,
        Value::Matrix(c.eom.input_matrix.clone()),
    );
    put(Key::Multipliers, Value::Vector(c.multipliers()?));
    let tau = state_derivative(&r.b, &r.mass_matrix, &accelerations, true);
    put(Key::InverseDynamics, Value::Vector(tau));
    Ok(Parts {
        report: out,
        velocities: Velocities::Pseudo(r.v.clone()),
        accelerations,
        kinematics: Some(Kinematics {
            g: r.g.clone(),
            inputs: r.v.clone(),
            derived: !c.g_given,
        }),
        equations: Some(c.eom.clone()),
        factored: None,
        constrained: Some(Box::new(c)),
    })
}
