//! Derivation: the one place that turns a loaded [`Model`](crate::model::Model) into
//! its objects, whatever its kind. Every front (the command line, a Python binding,
//! a test) calls this module and renders what it returns; none derives anything of
//! its own.
//!
//! - [`kinematics`](mod@kinematics): q̇ = G(q)v, G given or derived from the
//!   constraints A(q)ᵀq̇ = 0 in a documented, stable basis.

mod error;
pub mod kinematics;

pub use error::DeriveError;
pub use kinematics::{Kinematics, kinematics};
