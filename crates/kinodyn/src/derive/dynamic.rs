//! The objects of a dynamic model M(q)q̈ + b(q, q̇) = B(q)u (Euler-Lagrange,
//! [`crate::mechanics`]): M, b, B, C, the gravity forces ∇V and the inverse dynamics
//! τ = M q̈ + b; and its control form ẋ = f(x) + g(x)u, x = (q, q̇),
//!
//! ```text
//! f(x) = (q̇, −M(q)⁻¹ b(q, q̇)),   g(x) = (0, M(q)⁻¹ B(q)),
//! ```
//!
//! either *factored* (named, not written out: [`Factored`]; numbers come from the
//! compiled dynamics, which factor M by Cholesky) or, on request and for n ≤ 3, with
//! M⁻¹ = adj(M)/det(M) written out in normal form: `f`, `g`, `xdot` and, with the
//! Jacobians, `dfdx`, `dfdu`.

use super::DeriveError;
use super::parts::{Factored, Parts, Velocities};
use super::state_form::{jacobians, state_derivative};
use crate::derive::report::{Entry, Key, Report, Value};
use crate::mechanics::{EquationsOfMotion, MechanicsError, control_form, equations_of_motion};
use crate::model::Model;
use kinodyn_sym::{Expr, Symbol, normal};

/// The names of q̈: `<coordinate>_ddot`.
pub fn acceleration_symbols(model: &Model) -> Vec<Symbol> {
    model
        .coordinate_names()
        .iter()
        .map(|n| Symbol::new(&format!("{n}_ddot")))
        .collect()
}

/// The unbound objects of the dynamic model `model`; with `explicit_inverse`, f, g
/// and ẋ with M⁻¹ written out (n ≤ 3), and with `with_jacobians` also ∂ẋ/∂x, ∂ẋ/∂u.
pub(super) fn derive(
    model: &Model,
    with_jacobians: bool,
    explicit_inverse: bool,
) -> Result<Parts, DeriveError> {
    let eom = equations_of_motion(model)?;
    let accelerations = acceleration_symbols(model);
    let mut state: Vec<String> = model
        .coordinate_names()
        .into_iter()
        .map(str::to_string)
        .collect();
    state.extend(eom.qdot.iter().map(Symbol::to_string));
    let mut r = Report::new(
        model.name(),
        model.kind().as_str(),
        state,
        model.inputs().to_vec(),
    );
    for e in equation_entries(&eom, &accelerations) {
        r.insert(e);
    }
    let factored = if explicit_inverse {
        for e in explicit_entries(&eom, model.name(), with_jacobians)? {
            r.insert(e);
        }
        None
    } else {
        Some(Factored {
            velocities: eom.qdot.clone(),
            inputs: eom.inputs.clone(),
        })
    };
    Ok(Parts {
        report: r,
        velocities: Velocities::Coordinates(eom.qdot.clone()),
        accelerations,
        kinematics: None,
        equations: Some(eom),
        factored,
        constrained: None,
    })
}

/// The entries M, b, B, C, gravity and τ = M q̈ + b (q̈ the symbols `accelerations`).
pub fn equation_entries(eom: &EquationsOfMotion, accelerations: &[Symbol]) -> Vec<Entry<Expr>> {
    let tau = state_derivative(&eom.b, &eom.mass_matrix, accelerations, false);
    [
        (Key::MassMatrix, Value::Matrix(eom.mass_matrix.clone())),
        (Key::Bias, Value::Vector(eom.b.clone())),
        (Key::InputMatrix, Value::Matrix(eom.input_matrix.clone())),
        (Key::Coriolis, Value::Matrix(eom.coriolis.to_vec())),
        (Key::Gravity, Value::Vector(eom.gravity.clone())),
        (Key::InverseDynamics, Value::Vector(tau)),
    ]
    .into_iter()
    .map(|(key, value)| Entry { key, value })
    .collect()
}

/// f (2n), g (2n × m), ẋ = f + g u and, `with_jacobians`, ∂ẋ/∂x, ∂ẋ/∂u, with M⁻¹
/// written out (adjugate over determinant, in normal form). Fails for n > 3.
fn explicit_entries(
    eom: &EquationsOfMotion,
    model: &str,
    with_jacobians: bool,
) -> Result<Vec<Entry<Expr>>, DeriveError> {
    let e = control_form(eom).explicit().map_err(|e| match e {
        MechanicsError::InverseTooLarge { n } => DeriveError::InverseTooLarge {
            model: model.to_string(),
            n,
        },
        e => DeriveError::Mechanics(e),
    })?;
    let xdot = state_derivative(&e.f, &e.g, &eom.inputs, true);
    let mut out = Vec::new();
    if with_jacobians {
        let (dfdx, dfdu) = jacobians(&xdot, &e.state, &eom.inputs, normal);
        out.push((Key::StateJacobian, Value::Matrix(dfdx)));
        out.push((Key::InputJacobian, Value::Matrix(dfdu)));
    }
    out.push((Key::Drift, Value::Vector(e.f)));
    out.push((Key::InputFields, Value::Matrix(e.g)));
    out.push((Key::StateDerivative, Value::Vector(xdot)));
    Ok(out
        .into_iter()
        .map(|(key, value)| Entry { key, value })
        .collect())
}
