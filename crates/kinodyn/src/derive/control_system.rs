//! The control system ẋ = f(x) + g(x)u of a dynamic model as an analysis needs it,
//! x = (q, q̇), f = (q̇, −M⁻¹b), g = (0, M⁻¹B), with the fields written out:
//!
//! - n ≤ 3: M⁻¹ = adj(M)/det(M) in normal form ([`FieldsMethod::ExplicitInverse`]);
//! - n > 3: M⁻¹[−b | B] by Gaussian elimination on expressions, without the normal
//!   form, whose size explodes there ([`FieldsMethod::GaussianElimination`],
//!   [`crate::gaussian_control_form`]).
//!
//! The other kinds need no inverse: [`crate::analysis::analyze`] builds their
//! systems (the driftless q̇ = G(q)v, the pseudo-acceleration form) itself.

use super::DeriveError;
use crate::gaussian_control_form;
use crate::lie::ControlSystem;
use crate::mechanics::{MechanicsError, control_form, equations_of_motion};
use crate::model::{Model, ModelKind};

/// How the fields f and g were written out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldsMethod {
    /// M⁻¹ = adj(M)/det(M) in normal form (n ≤ 3).
    ExplicitInverse,
    /// M⁻¹ applied by Gaussian elimination on expressions (any n).
    GaussianElimination,
    /// Fields that need no inverse (the pseudo-acceleration form, the dynamic
    /// extension).
    Explicit,
}

impl FieldsMethod {
    /// The name `kinodyn analyze --json` reports: "explicit_inverse",
    /// "gaussian_elimination", "explicit".
    pub fn as_str(self) -> &'static str {
        match self {
            FieldsMethod::ExplicitInverse => "explicit_inverse",
            FieldsMethod::GaussianElimination => gaussian_control_form::METHOD,
            FieldsMethod::Explicit => "explicit",
        }
    }
}

/// The control system of a dynamic model with how its fields were built; `None` for
/// the other kinds.
///
/// ```
/// use kinodyn::derive::control_system::{FieldsMethod, control_system};
/// use kinodyn::model::Model;
/// let (s, method) = control_system(&Model::load("pendulum").unwrap()).unwrap().unwrap();
/// assert_eq!(method, FieldsMethod::ExplicitInverse);
/// assert_eq!(s.state.len(), 2);
/// assert!(control_system(&Model::load("unicycle").unwrap()).unwrap().is_none());
/// ```
pub fn control_system(model: &Model) -> Result<Option<(ControlSystem, FieldsMethod)>, DeriveError> {
    if model.kind() != ModelKind::Dynamic {
        return Ok(None);
    }
    let eom = equations_of_motion(model)?;
    match control_form(&eom).explicit() {
        Ok(e) => Ok(Some((
            ControlSystem::new(e.state, e.inputs, e.f, e.g),
            FieldsMethod::ExplicitInverse,
        ))),
        Err(MechanicsError::InverseTooLarge { .. }) => Ok(Some((
            gaussian_control_form::control_system(&eom),
            FieldsMethod::GaussianElimination,
        ))),
        Err(e) => Err(e.into()),
    }
}
