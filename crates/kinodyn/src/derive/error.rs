//! Why a model's objects could not be derived.

use crate::model::WrongKind;

/// Why [`super::derive`] or one of its pieces failed. Every message names the
/// model's objects and keys, never how a front asked for them.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DeriveError {
    /// The model has no such object (a dynamic model's G, a kinematic model's M).
    #[error(transparent)]
    WrongKind(#[from] WrongKind),
    /// `kinematics.inputs` names a number of pseudo-velocities other than the
    /// number m = n − rank A of feasible directions the constraints leave.
    #[error(
        "kinematics.inputs names {given} pseudo-velocities, but the constraints of `{model}` leave m = n - rank A = {derived} feasible directions"
    )]
    PseudoVelocityCount {
        /// The model's name.
        model: String,
        /// The number of names given.
        given: usize,
        /// m, the columns of the derived G.
        derived: usize,
    },
    /// A derived pseudo-velocity name `v<j>` is already a name of the model.
    #[error(
        "the pseudo-velocities of `{model}` would be named v1, …, v{m}, but `{name}` is already a name of the model; name them with kinematics.inputs"
    )]
    PseudoVelocityName {
        /// The model's name.
        model: String,
        /// The clashing name.
        name: String,
        /// m.
        m: usize,
    },
}
