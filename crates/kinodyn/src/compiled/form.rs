//! The forms a model is simulated in, and what a [`super::system`] is asked for.
//!
//! Each form is one set of equations with its own state and inputs:
//!
//! | form | equations | state | inputs | model kind |
//! |---|---|---|---|---|
//! | [`Form::Kinematic`] | q̇ = G(q)v | q (n) | v (m) | kinematic |
//! | [`Form::Unconstrained`] | M(q)q̈ + b(q, q̇) = B(q)u | (q, q̇) (2n) | u (p) | dynamic |
//! | [`Form::DynamicExtension`] | q̇ = G(q)v, v̇ = a | (q, v) (n + m) | a (m) | dynamic extension |
//! | [`Form::Reduced`] | q̇ = G(q)v, M v̇ + b = B u | (q, v) (n + m) | u (p) | nonholonomic dynamic |
//! | [`Form::Multipliers`] | K q̈ + n = Aλ + S u, Baumgarte | (q, q̇) (2n) | u (p) | nonholonomic dynamic |
//! | [`Form::PseudoAccelerations`] | q̇ = G(q)v, v̇ = a, u = B⁻¹(M a + b) | (q, v) (n + m) | a (m) | nonholonomic dynamic |
//!
//! Sizes: n coordinates, k constraint rows, m = n − k pseudo-velocities, p inputs.
//! A model's own form ([`Form::of`]) is the first that applies to its kind; the
//! nonholonomic dynamic model's is the reduced one.

use super::{Backend, Baumgarte};
use crate::model::{Model, ModelKind, WrongKind};
use std::fmt;

/// The equations a model is simulated as (see the module docs for each form's
/// state and inputs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Form {
    /// q̇ = G(q)v, G given by the model or spanning the null space of Aᵀ.
    Kinematic,
    /// M(q)q̈ + b(q, q̇) = B(q)u in the state x = (q, q̇).
    Unconstrained,
    /// q̇ = G(q)v, v̇ = a: the pseudo-velocities made states, their rates the inputs.
    DynamicExtension,
    /// The reduced model q̇ = G(q)v, M v̇ + b = B u with M = GᵀKG, B = GᵀS.
    Reduced,
    /// The full coordinates with the multipliers λ of K q̈ + n = Aλ + S u, the
    /// constraints held at acceleration level with the Baumgarte gains.
    Multipliers {
        /// The gains α, β (s⁻¹) of the constraint stabilisation.
        baumgarte: Baumgarte,
    },
    /// The reduced model driven by its pseudo-accelerations a = v̇, realised by
    /// u = B⁻¹(M a + b) (B = GᵀS square and invertible).
    PseudoAccelerations,
}

impl Form {
    /// The form a model of this kind is simulated in unless asked otherwise:
    /// q̇ = G(q)v, M q̈ + b = B u, the dynamic extension, or the reduced model.
    ///
    /// ```
    /// use kinodyn::compiled::Form;
    /// use kinodyn::model::Model;
    /// assert_eq!(Form::of(&Model::load("unicycle_dynamic").unwrap()), Form::Reduced);
    /// assert_eq!(Form::of(&Model::load("pendulum").unwrap()), Form::Unconstrained);
    /// ```
    pub fn of(model: &Model) -> Form {
        match model.kind() {
            ModelKind::Kinematic => Form::Kinematic,
            ModelKind::Dynamic => Form::Unconstrained,
            ModelKind::DynamicExtension => Form::DynamicExtension,
            ModelKind::NonholonomicDynamic => Form::Reduced,
        }
    }

    /// The kinds of model the form takes (one each).
    pub fn model_kinds(self) -> &'static [ModelKind] {
        match self {
            Form::Kinematic => &[ModelKind::Kinematic],
            Form::Unconstrained => &[ModelKind::Dynamic],
            Form::DynamicExtension => &[ModelKind::DynamicExtension],
            Form::Reduced | Form::Multipliers { .. } | Form::PseudoAccelerations => {
                &[ModelKind::NonholonomicDynamic]
            }
        }
    }

    /// Whether the form keeps constraints (its model is nonholonomic dynamic).
    pub fn is_constrained(self) -> bool {
        self.model_kinds() == [ModelKind::NonholonomicDynamic]
    }

    /// The form's equations, as the noun phrase of a [`WrongKind`] error.
    pub(super) fn equations(self) -> &'static str {
        match self {
            Form::Kinematic => "the equations of the kinematic form",
            Form::Unconstrained => "the equations of the unconstrained form",
            Form::DynamicExtension => "the equations of the dynamic_extension form",
            Form::Reduced => "the equations of the reduced form",
            Form::Multipliers { .. } => "the equations of the multipliers form",
            Form::PseudoAccelerations => "the equations of the pseudo_accelerations form",
        }
    }

    /// `Ok(self)` if the form applies to `model`'s kind, else the [`WrongKind`] error.
    pub fn check(self, model: &Model) -> Result<Form, WrongKind> {
        if self.model_kinds().contains(&model.kind()) {
            Ok(self)
        } else {
            Err(WrongKind::new(model, self.equations(), self.model_kinds()))
        }
    }

    /// The form's name: `kinematic`, `unconstrained`, `dynamic_extension`,
    /// `reduced`, `multipliers`, `pseudo_accelerations`.
    pub fn name(self) -> &'static str {
        match self {
            Form::Kinematic => "kinematic",
            Form::Unconstrained => "unconstrained",
            Form::DynamicExtension => "dynamic_extension",
            Form::Reduced => "reduced",
            Form::Multipliers { .. } => "multipliers",
            Form::PseudoAccelerations => "pseudo_accelerations",
        }
    }
}

impl fmt::Display for Form {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What [`super::system`] and [`super::family`] build.
///
/// ```
/// use kinodyn::compiled::{Baumgarte, Form, SystemSpec};
/// let own = SystemSpec::default(); // the model's own form, Form::of(model)
/// let mult = SystemSpec::in_form(Form::Multipliers { baumgarte: Baumgarte::default() });
/// assert!(own.form.is_none() && mult.form.is_some());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SystemSpec {
    /// The form; `None` for the model's own ([`Form::of`]).
    pub form: Option<Form>,
    /// How the tapes are evaluated: machine code compiled at run time (the
    /// default, where available) or the interpreter.
    pub backend: Backend,
}

impl SystemSpec {
    /// The spec of a system in `form`.
    pub fn in_form(form: Form) -> SystemSpec {
        SystemSpec {
            form: Some(form),
            backend: Backend::default(),
        }
    }

    /// The form this spec asks of `model`.
    pub fn form_for(&self, model: &Model) -> Form {
        self.form.unwrap_or_else(|| Form::of(model))
    }
}
