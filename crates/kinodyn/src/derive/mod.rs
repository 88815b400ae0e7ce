//! Derivation: the one place that turns a loaded [`Model`] into its objects,
//! whatever its kind. Every front (the command line, a Python binding, a test) calls
//! [`derive`](fn@derive) and renders the [`Report`] it returns; none derives anything of its
//! own.
//!
//! | kind | state x | inputs | objects |
//! |---|---|---|---|
//! | kinematic | q (n) | v (m) | G, A, f = 0, g = G, ẋ = Gv |
//! | dynamic | (q, q̇) (2n) | u (m) | M, b, B, C, ∇V, τ = Mq̈ + b; f, g factored or written out |
//! | nonholonomic dynamic | (q, v) (n + m) | u | reduced M, b, B; f, g, ẋ; G, A; K, n, S, λ; τ = Mv̇ + b |
//! | dynamic extension | (q, v) (n + m) | a = v̇ (m) | G, A, f = (Gv, 0), g = (0, I), ẋ |
//!
//! With [`DeriveOptions::jacobians`] the report adds ∂ẋ/∂x and ∂ẋ/∂u where they are
//! symbolic (a dynamic model's come from its compiled dynamics unless M⁻¹ is written
//! out: [`DeriveOptions::explicit_inverse`], n ≤ 3).
//!
//! **Parameters** are bound once, here: [`DeriveOptions::overrides`] gives values
//! (expressions of numbers, kept exact) for some parameters, substituted into every
//! entry of the report; the others stay symbols ([`Derivation::parameters`]). The
//! model's own parameter values (its defaults, or [`Model::with_params`]) are what
//! numeric evaluation uses ([`crate::evaluation`]); give both the same values,
//! as the command line's `--param` does.
//!
//! - [`kinematics`](mod@kinematics): q̇ = G(q)v, G given or derived from the
//!   constraints A(q)ᵀq̇ = 0 in a documented, stable basis.
//! - [`report`]: the typed report (keys, values, sizes) every renderer reads.
//! - [`derivatives`]: ∂M/∂q, ∂b/∂x, ∂B/∂q, for Jacobians without M⁻¹.
//! - [`control_system`](mod@control_system): a dynamic model's ẋ = f + gu with its
//!   fields written out, for the analysis.
//!
//! ```
//! use kinodyn::derive::{DeriveOptions, Key, Value, derive};
//! use kinodyn::model::Model;
//! use kinodyn_sym::{Symbol, eval, parse};
//! let arm = Model::load("planar_2link").unwrap();
//! let options = DeriveOptions {
//!     overrides: vec![(Symbol::new("l1"), parse("1/2").unwrap())],
//!     ..DeriveOptions::default()
//! };
//! let d = derive(&arm, &options).unwrap();
//! let Value::Matrix(m) = &d.report.get(Key::MassMatrix).unwrap().value else { panic!() };
//! // l1 is bound: M₁₂ = m2 (lc2² + l1 lc2 cos q2) + I2 with l1 = 1/2.
//! let at = [("m2", 1.0), ("lc2", 0.5), ("q2", 0.0), ("I2", 0.1)];
//! assert!((eval(&m[0][1], &at).unwrap() - (0.25 + 0.25 + 0.1)).abs() < 1e-12);
//! assert!(!d.parameters.contains(&Symbol::new("l1")));
//! ```

mod bindings;
mod constraints;
pub mod control_system;
pub mod derivatives;
mod dynamic;
mod error;
mod extension;
mod kinematic;
pub mod kinematics;
mod parts;
mod reduced;
pub mod report;
mod state_form;

pub use bindings::Bindings;
pub use constraints::constraint_matrix;
pub use control_system::{FieldsMethod, control_system};
pub use derivatives::{DynamicsDerivatives, dynamics_derivatives};
pub use dynamic::acceleration_symbols;
pub use error::DeriveError;
pub use kinematics::{Kinematics, kinematics};
pub use parts::{Factored, Velocities};
pub use report::{Depends, Entry, Key, Report, Value};
pub use state_form::state_derivative;

use crate::constrained_dynamics::ConstrainedDynamics;
use crate::mechanics::EquationsOfMotion;
use crate::model::{Model, ModelKind, WrongKind};
use kinodyn_sym::{Expr, Symbol};

/// What to derive besides the objects every model has.
#[derive(Debug, Clone, Default)]
pub struct DeriveOptions {
    /// Parameter values as expressions of numbers, substituted into every entry.
    pub overrides: Vec<(Symbol, Expr)>,
    /// Also ∂ẋ/∂x and ∂ẋ/∂u, where they are symbolic.
    pub jacobians: bool,
    /// A dynamic model (n ≤ 3): f, g, ẋ with M⁻¹ = adj(M)/det(M) written out, instead
    /// of the factored form.
    pub explicit_inverse: bool,
}

/// Everything derived from a model (see the module docs).
#[derive(Debug, Clone)]
pub struct Derivation {
    /// The objects, with the overrides bound.
    pub report: Report<Expr>,
    /// The coordinates q (n).
    pub coordinates: Vec<Symbol>,
    /// The velocity part of the state.
    pub velocities: Velocities,
    /// The accelerations τ is written in: q̈ (`<q>_ddot`) of a dynamic model, v̇
    /// (`<v>_dot`) of a nonholonomic one; empty for the others.
    pub accelerations: Vec<Symbol>,
    /// The parameters left symbolic (not bound by an override), in file order.
    pub parameters: Vec<Symbol>,
    /// q̇ = G(q)v, where the model has it (unbound).
    pub kinematics: Option<Kinematics>,
    /// The Euler-Lagrange equations of a dynamic model (K, n, S of a nonholonomic
    /// one), unbound: for compiling with the model's parameter values.
    pub equations: Option<EquationsOfMotion>,
    /// The factored control form of a dynamic model derived without the explicit
    /// inverse.
    pub factored: Option<Factored>,
    /// A nonholonomic dynamic model's constrained dynamics (reduced model and
    /// multiplier form), unbound: for compiling its reduced form with the model's
    /// parameter values.
    pub constrained: Option<Box<ConstrainedDynamics>>,
    /// The overrides, as bound.
    pub bindings: Bindings,
    /// Whether the Jacobians were asked for.
    pub jacobians: bool,
}

/// The objects of `model` (see the module docs), with `options.overrides` bound.
///
/// Fails on an override that is not a parameter or not a number, on the explicit
/// inverse of anything but a dynamic model or of one with n > 3, and when the
/// mechanics fail (a G that does not fit, a singular reduced mass matrix).
pub fn derive(model: &Model, options: &DeriveOptions) -> Result<Derivation, DeriveError> {
    let bindings = Bindings::new(model, &options.overrides)?;
    let jacobians = options.jacobians;
    if options.explicit_inverse && model.kind() != ModelKind::Dynamic {
        return Err(WrongKind::new(
            model,
            "the control form with M(q)^-1 written out",
            &[ModelKind::Dynamic],
        )
        .into());
    }
    let parts = match model.kind() {
        ModelKind::Kinematic => kinematic::derive(model, jacobians)?,
        ModelKind::DynamicExtension => extension::derive(model, jacobians)?,
        ModelKind::Dynamic => dynamic::derive(model, jacobians, options.explicit_inverse)?,
        ModelKind::NonholonomicDynamic => reduced::derive(model, jacobians)?,
    };
    let report = if bindings.is_empty() {
        parts.report
    } else {
        let bound = parts.report.try_map(|e| {
            Ok::<_, std::convert::Infallible>(Some(
                e.value
                    .try_map(|x| Ok::<_, std::convert::Infallible>(bindings.apply(x)))?,
            ))
        });
        let Ok(bound) = bound;
        bound
    };
    Ok(Derivation {
        report,
        coordinates: model.coordinate_symbols(),
        velocities: parts.velocities,
        accelerations: parts.accelerations,
        parameters: bindings.left_symbolic(model),
        kinematics: parts.kinematics,
        equations: parts.equations,
        factored: parts.factored,
        constrained: parts.constrained,
        bindings,
        jacobians,
    })
}
