//! Why a model could not be compiled into a system.
//!
//! These are errors of the input (a form the model's kind does not have, a model
//! whose pieces do not fit); how a run of a compiled system ends (a singular mass
//! matrix, a non-finite state) is a [`crate::sim::Status`], not one of these.

use crate::constrained_dynamics::ConstrainedDynamicsError;
use crate::derive::DeriveError;
use crate::mechanics::MechanicsError;
use crate::model::{ModelError, WrongKind};

/// Why [`super::system`] or [`super::family`] could not build a system.
#[derive(Debug, Clone, thiserror::Error)]
pub enum CompiledSystemError {
    /// The form asked for takes another kind of model
    /// ([`super::Form::model_kinds`]).
    #[error(transparent)]
    WrongKind(#[from] WrongKind),
    /// G(q) could not be taken from the model (its pseudo-velocities cannot be
    /// named).
    #[error(transparent)]
    Derive(#[from] DeriveError),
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
