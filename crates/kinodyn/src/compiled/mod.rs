//! Numeric evaluators of the symbolic models, compiled to tapes
//! ([`kinodyn_sym::compile`](mod@kinodyn_sym::compile)).
//!
//! - [`CompiledDynamics`]: M(q), b(q, q̇), B(q) of M q̈ + b = B u; the control form
//!   ẋ = f(x) + g(x)u with q̈ = M⁻¹(Bu − b) by a Cholesky solve; the inverse dynamics
//!   τ = M q̈ + b; the Jacobians ∂ẋ/∂x and ∂ẋ/∂u; the energy T + V.
//! - [`CompiledKinematics`]: q̇ = G(q)v and its Jacobians.
//! - [`DynamicSystem`], [`KinematicSystem`]: both as [`crate::sim::System`]s.
//! - [`ReducedSystem`], [`PseudoAccelerationSystem`], [`MultiplierSystem`]: a
//!   nonholonomic dynamic model reduced (q̇ = Gv, M v̇ + b = B u), in
//!   pseudo-accelerations, or in multiplier form (K q̈ + n = Aλ + S u, Baumgarte).
//!
//! Parameters are folded in as exact constants, or kept as tape inputs. No call
//! allocates; a mass matrix that is not positive definite is reported as
//! [`NotPositiveDefinite`], never a panic.

mod acceleration;
pub mod cholesky;
mod cholesky_fixed;
mod constants;
pub(crate) use constants::fold;
mod dynamics;
mod kinematics;
pub mod lu;
mod multipliers;
mod reduced;
mod system;

pub use cholesky::NotPositiveDefinite;
pub use dynamics::CompiledDynamics;
pub use kinematics::CompiledKinematics;
pub use multipliers::{Baumgarte, MultiplierSystem};
pub use reduced::{PseudoAccelerationSystem, ReducedSystem};
pub use system::{DynamicSystem, KinematicSystem, dynamic_state_names};
