//! Why a model could not be compiled into a system.
//!
//! These are errors of the input (a form the model's kind does not have, a model
//! whose pieces do not fit); how a run of a compiled system ends (a singular mass
//! matrix, a non-finite state) is a [`crate::sim::Status`], not one of these.

use super::Form;
use crate::constrained_dynamics::ConstrainedDynamicsError;
use crate::mechanics::MechanicsError;
use crate::model::{ModelError, ModelKind};

/// Why [`super::system`] or [`super::family`] could not build a system.
#[derive(Debug, Clone, thiserror::Error)]
pub enum CompiledSystemError {
    /// The form asked for needs another kind of model.
    #[error(
        "the {form} form takes a {needs} model, and model `{model}` is {kind}",
        needs = form.model_kind().as_str(),
        kind = kind.as_str()
    )]
    FormDoesNotApply {
        /// The form asked for.
        form: Form,
        /// The model's name.
        model: String,
        /// The model's kind.
        kind: ModelKind,
    },
    /// The pseudo-velocity names given do not match the columns of G.
    #[error(
        "model `{model}` names {names} pseudo-velocities ([kinematics] inputs), and G(q) from its constraints has {columns} columns"
    )]
    PseudoVelocityCount {
        /// The model's name.
        model: String,
        /// How many names the model gives.
        names: usize,
        /// m, the columns of G.
        columns: usize,
    },
    /// The equations of motion or G(q) could not be derived or compiled.
    #[error(transparent)]
    Mechanics(#[from] MechanicsError),
    /// Parameter values the model does not take (a family's member).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The constrained model could not be built (a G that does not fit the
    /// constraints, inputs that cannot realise the pseudo-accelerations, …).
    #[error(transparent)]
    Constrained(#[from] ConstrainedDynamicsError),
}
