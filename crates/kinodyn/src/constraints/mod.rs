//! Constraints: Pfaffian A(q)ᵀq̇ = 0 and holonomic h(q) = 0, the feasible directions
//! G(q) with AᵀG = 0, and integrability.
//!
//! - [`pfaffian`]: the constraint rows aᵢ(q)ᵀ of a model (holonomic h as a = ∇h).
//! - [`feasible_directions`](mod@feasible_directions): G(q) derived by exact elimination, or a given G checked.
//! - [`integrability`]: each constraint alone: exact (with h), integrable with a
//!   factor, or nonholonomic.
//! - [`frobenius`]: for the set, how many constraints are holonomic, from the
//!   dimension of the involutive closure of span G.
//! - [`gaussian_elimination`]: the exact linear algebra underneath (null spaces).
//! - [`bareiss`]: fraction-free solves A X = B (multipliers, M⁻¹b, B⁻¹), whose only
//!   denominator is det A.
//! - [`holonomic_residual`]: whether a configuration satisfies hᵢ(q) = 0 (the
//!   check of a simulation's initial state).
//! - [`velocity_residual`]: whether a velocity satisfies A(q)ᵀq̇ = 0 (the check of
//!   an initial state in the full coordinates).
//! - [`initial_state`]: both, for one state or many (a batch's draws).

pub mod bareiss;
pub mod common_factors;
pub mod feasible_directions;
pub mod frobenius;
pub mod gaussian_elimination;
pub mod holonomic_residual;
pub mod initial_state;
pub mod integrability;
pub mod pfaffian;
pub mod velocity_residual;

pub use feasible_directions::{
    FeasibleDirectionsError, check_feasible_directions, feasible_directions,
};
pub use frobenius::{ConstraintCounts, constraint_counts};
pub use holonomic_residual::{
    HOLONOMIC_TOLERANCE, HolonomicError, check_holonomic, check_holonomic_at, holonomic_residuals,
    holonomic_scales,
};
pub use initial_state::{InitialStateCheck, InitialStateError, Tolerances};
pub use integrability::{ConstraintClass, Integrability, classify};
pub use pfaffian::{ConstraintRow, ConstraintSource, constraint_rows};
pub use velocity_residual::{VELOCITY_TOLERANCE, VelocityCheck, VelocityError, check_velocities};
