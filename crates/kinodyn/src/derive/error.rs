//! Why a model's objects could not be derived.

use crate::constrained_dynamics::ConstrainedDynamicsError;
use crate::mechanics::MechanicsError;
use crate::model::WrongKind;
use crate::nonholonomic_reduction::ReductionError;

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
    /// An override names a symbol that is not a parameter of the model.
    #[error("`{name}` is not a parameter of the model; the parameters are: {known}")]
    NotAParameter {
        /// The name given.
        name: String,
        /// The model's parameters.
        known: String,
    },
    /// An override's value is not an expression of numbers.
    #[error(
        "the value of `{name}` must be a number or an expression of numbers, but it has the symbol `{symbol}`"
    )]
    NotANumber {
        /// The parameter.
        name: String,
        /// The symbol found in its value.
        symbol: String,
    },
    /// M(q)⁻¹ written out was asked of a model with n > 3 coordinates.
    #[error(
        "`{model}` has n = {n} coordinates; M(q)^-1 is written out for n <= 3 only (the factored control form f = (q_dot, -M^-1 b), g = (0, M^-1 B) holds for any n)"
    )]
    InverseTooLarge {
        /// The model's name.
        model: String,
        /// Its number of coordinates.
        n: usize,
    },
    /// The Euler-Lagrange derivation failed.
    #[error(transparent)]
    Mechanics(#[from] MechanicsError),
    /// The constrained model could not be built.
    #[error(transparent)]
    Constrained(#[from] ConstrainedDynamicsError),
    /// The reduction failed (a singular reduced mass matrix).
    #[error(transparent)]
    Reduction(#[from] ReductionError),
}
