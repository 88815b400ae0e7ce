//! The one constructor from a model and a form to a runnable system.
//!
//! [`system`] derives the form's equations from the model file (the equations of
//! motion, G(q) given or spanning the null space of Aᵀ, the reduced model or the
//! multiplier form) and compiles them to tapes with the model's parameter values
//! folded in as exact constants, evaluated by the backend the spec names
//! ([`super::Backend`]). [`super::family`] builds the systems of one model
//! that differ only in parameter values.

use super::backend::with_backend;
use super::names::{coordinate_names, symbol_names};
use super::{
    CompiledKinematics, CompiledSystem, CompiledSystemError, DynamicSystem, ExtendedSystem, Form,
    KinematicSystem, MultiplierSystem, PseudoAccelerationSystem, ReducedSystem, SystemSpec,
    TreeSystem,
};
use crate::derive::kinematics;
use crate::model::Model;

/// The model compiled in the form `spec` asks for (its own, [`Form::of`], by
/// default), with its current parameter values.
///
/// - [`Form::Kinematic`]: q̇ = G(q)v, x = q (n), inputs v (m); G is the file's, or
///   spans the null space of Aᵀ ([`crate::derive::kinematics()`]).
/// - [`Form::Unconstrained`]: ẋ = (q̇, M⁻¹(Bu − b)), x = (q, q̇) (2n), energy T + V;
///   for a model with spatial bodies, a [`TreeSystem`] (the recursive algorithms).
/// - [`Form::DynamicExtension`]: ẋ = (G(q)v, a), x = (q, v) (n + m), inputs a (m).
/// - [`Form::Reduced`]: q̇ = Gv, v̇ = M⁻¹(Bu − b), x = (q, v), residual max |Aᵀq̇|.
/// - [`Form::Multipliers`]: K q̈ + n = Aλ + S u, x = (q, q̇), Baumgarte gains.
/// - [`Form::PseudoAccelerations`]: q̇ = Gv, v̇ = a, x = (q, v), inputs a (m).
///
/// Fails with [`CompiledSystemError::WrongKind`] when the form needs another
/// kind of model (checked before any derivation), and when the model's pieces
/// cannot be derived or compiled.
///
/// ```
/// use kinodyn::compiled::{self, Baumgarte, Form, SystemSpec};
/// use kinodyn::model::Model;
/// use kinodyn::sim::System;
/// let uni = Model::load("unicycle_dynamic").unwrap();
/// let reduced = compiled::system(&uni, &SystemSpec::default()).unwrap();
/// assert_eq!(reduced.state_names(), ["x", "y", "theta", "v", "omega"]);
/// let spec = SystemSpec::in_form(Form::Multipliers { baumgarte: Baumgarte::default() });
/// let full = compiled::system(&uni, &spec).unwrap();
/// assert_eq!(full.dim(), 6); // (q, q̇)
/// let pendulum = Model::load("pendulum").unwrap();
/// assert!(compiled::system(&pendulum, &SystemSpec::in_form(Form::Reduced)).is_err());
/// ```
pub fn system(model: &Model, spec: &SystemSpec) -> Result<CompiledSystem, CompiledSystemError> {
    with_backend(spec.backend, || build(model, spec))
}

/// [`system`] with the backend chosen.
fn build(model: &Model, spec: &SystemSpec) -> Result<CompiledSystem, CompiledSystemError> {
    Ok(match applicable_form(model, spec)? {
        Form::Kinematic => CompiledSystem::Kinematic(kinematic_system(model)?),
        Form::Unconstrained if model.is_spatial() => {
            CompiledSystem::Tree(TreeSystem::from_model(model)?)
        }
        Form::Unconstrained => CompiledSystem::Unconstrained(DynamicSystem::from_model(model)?),
        Form::DynamicExtension => {
            CompiledSystem::DynamicExtension(ExtendedSystem::from_model(model)?)
        }
        Form::Reduced => CompiledSystem::Reduced(ReducedSystem::from_model(model)?),
        Form::Multipliers { baumgarte } => {
            CompiledSystem::Multipliers(MultiplierSystem::from_model(model, baumgarte)?)
        }
        Form::PseudoAccelerations => {
            CompiledSystem::PseudoAccelerations(PseudoAccelerationSystem::from_model(model)?)
        }
    })
}

/// The form `spec` asks of `model`, if it applies to the model's kind.
pub(super) fn applicable_form(
    model: &Model,
    spec: &SystemSpec,
) -> Result<Form, CompiledSystemError> {
    Ok(spec.form_for(model).check(model)?)
}

/// q̇ = G(q)v of a kinematic model, G given or derived, parameters folded in.
fn kinematic_system(model: &Model) -> Result<KinematicSystem, CompiledSystemError> {
    let k = kinematics(model)?;
    let compiled = CompiledKinematics::new(
        &model.coordinate_symbols(),
        &k.g,
        &model.parameter_bindings(),
    )?;
    Ok(KinematicSystem::new(
        compiled,
        coordinate_names(model),
        symbol_names(&k.inputs),
    ))
}
