//! Numeric evaluators of the symbolic models, compiled to tapes
//! ([`kinodyn_sym::compile`](mod@kinodyn_sym::compile)), and the systems a
//! simulation runs.
//!
//! - [`system`]: the one constructor from a model and a [`Form`] to a runnable
//!   [`CompiledSystem`]; [`family`]: the systems of one model that differ only in
//!   parameter values ([`SystemFamily`]), for batches.
//! - [`CompiledDynamics`]: M(q), b(q, q̇), B(q) of M q̈ + b = B u; the control form
//!   ẋ = f(x) + g(x)u with q̈ = M⁻¹(Bu − b) by a Cholesky solve; the inverse dynamics
//!   τ = M q̈ + b; the Jacobians ∂ẋ/∂x and ∂ẋ/∂u; the energy T + V.
//! - [`CompiledKinematics`]: q̇ = G(q)v and its Jacobians; G given by the model or
//!   spanning the null space of Aᵀ ([`crate::derive::kinematics()`]).
//! - [`DynamicSystem`], [`KinematicSystem`], [`ParametricKinematicSystem`],
//!   [`ExtendedSystem`]: these as [`crate::sim::System`]s.
//! - [`TreeSystem`]: a kinematic tree of spatial bodies, M(q), b(q, q̇) and q̈ by
//!   the recursive algorithms of [`crate::spatial`] (CRBA, RNEA, ABA), numerically.
//! - [`ReducedSystem`], [`PseudoAccelerationSystem`], [`MultiplierSystem`]: a
//!   nonholonomic dynamic model reduced (q̇ = Gv, M v̇ + b = B u), in
//!   pseudo-accelerations, or in multiplier form (K q̈ + n = Aλ + S u, Baumgarte).
//!
//! Each tape is compiled to machine code as it is built ([`Backend::Jit`], the
//! default, with the interpreter's results bit for bit) or left to the tape
//! interpreter ([`Backend::Interpreter`]; see [`with_backend`]).
//!
//! Parameters are folded in as exact constants, or kept as tape inputs. No call
//! allocates; a mass matrix that is not positive definite is reported as
//! [`NotPositiveDefinite`], never a panic.
//!
//! ```
//! use kinodyn::compiled::{self, Form, SystemSpec};
//! use kinodyn::model::Model;
//! use kinodyn::sim::{Input, Method, Options, simulate};
//! let pendulum = Model::load("pendulum").unwrap();
//! let system = compiled::system(&pendulum, &SystemSpec::in_form(Form::Unconstrained)).unwrap();
//! let opts = Options::new(0.0, 1.0, Method::Rk4 { dt: 1e-3 });
//! let run = simulate(&system, &mut Input::constant(&[0.0]), &[0.1, 0.0], &opts).unwrap();
//! assert!(run.status.is_success());
//! ```

mod acceleration;
mod backend;
mod build;
pub mod cholesky;
mod cholesky_fixed;
mod compiled_system;
mod constants;
pub(crate) use constants::fold;
mod dual;
mod dynamics;
mod error;
mod extended;
mod family;
mod form;
mod kinematics;
pub mod lu;
mod multipliers;
mod names;
mod parametric_kinematics;
mod reduced;
mod system;
mod tree_system;

pub use backend::{Backend, current_backend, with_backend};
pub use build::system;
pub use cholesky::NotPositiveDefinite;
pub use compiled_system::{CompiledSystem, InvalidDraw};
pub use dynamics::CompiledDynamics;
pub use error::CompiledSystemError;
pub use extended::ExtendedSystem;
pub use family::{SystemFamily, family};
pub use form::{Form, SystemSpec};
pub use kinematics::CompiledKinematics;
pub use multipliers::{Baumgarte, MultiplierSystem};
pub use parametric_kinematics::ParametricKinematicSystem;
pub use reduced::{PseudoAccelerationSystem, ReducedSystem};
pub use system::{DynamicSystem, KinematicSystem, dynamic_state_names};
pub use tree_system::TreeSystem;
