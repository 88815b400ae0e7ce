//! Ahead-of-time code for ẋ = f(x) + g(x)u: self-contained Rust and C functions
//! computing ẋ = (q̇, q̈) with M(q) q̈ = B(q)u − b(q, q̇) solved by an unrolled
//! Cholesky factorisation M = L Lᵀ (no symbolic inverse).
//!
//! The generated function evaluates the upper triangle of M, b and B as straight-line
//! code with shared subexpressions bound once ([`kinodyn_sym::print::statements`]),
//! then factors M and substitutes forwards and backwards at the model's size fixed in
//! the text; terms known to be zero (a zero entry of M or B) are left out. It fails,
//! returning the pivot's index, when M is not positive definite (a pivot NaN or at
//! most max|M_ii| · n · ε), the same test as [`crate::compiled::CompiledDynamics`].
//!
//! Parameters are folded in as constants ([`Parameters::Folded`], exact values
//! normalised, so constant factors merge) or read from an argument `p`
//! ([`Parameters::Inputs`]).
//!
//! - [`xdot_function`]: the text of the function, for [`Target::Rust`] or [`Target::C`].
//! - [`kinematic_xdot_function`]: ẋ = G(q)v of a kinematic model, the same way
//!   (no solve).
//! - [`derivation`]: the ẋ function a derivation has (of its kind, with its bindings
//!   or its parameters folded) and a dynamic model's derivatives of M, b and B.
//! - [`names`]: how inputs are named in the text (`q1_`), and the prefix of a
//!   model's functions.
//! - [`cholesky`]: the unrolled factorisation and substitutions.
//! - [`trig`]: one `sin_cos` per angle, sums of angles by the addition formulas.
//! - [`unrolled_function`]: the recursive algorithms (ABA, RNEA, CRBA) of a fixed
//!   kinematic tree as straight-line code ([`crate::unrolled`]).
//!
//! Rust evaluates the angles' sines and cosines two at a time with the two-lane
//! [`kinodyn_sym::trig_kernel::sin_cos2`] (the last one alone by its scalar
//! `sin_cos` when their number is odd): about the time of one scalar call for both,
//! each lane bit for bit the tapes' own `sin_cos`. The function carries the
//! kernel's source ([`kinodyn_sym::TRIG_KERNEL_SOURCE`], the very file compiled
//! into `kinodyn_sym`, so there is no second copy to drift) as a private module
//! `kinodyn_trig` at the end of its body: the text stays self-contained, needs no
//! dependency, and several generated functions can share a file. C calls libm's
//! `sin` and `cos`.
//!
//! ```
//! use kinodyn::codegen::{Parameters, Target, xdot_function};
//! use kinodyn::mechanics::equations_of_motion;
//! use kinodyn::model::Model;
//! let model = Model::load("planar_2link").unwrap();
//! let eom = equations_of_motion(&model).unwrap();
//! let values = model.parameter_bindings();
//! let code = xdot_function(&eom, Target::Rust, &Parameters::Folded(&values), "xdot").unwrap();
//! assert!(code.contains(
//!     "pub fn xdot(x: &[f64; 4], u: &[f64; 2], out: &mut [f64; 4]) -> Result<(), usize> {"
//! ));
//! ```

pub mod cholesky;
pub mod derivation;
mod kinematic;
pub mod names;
mod prelude;
pub mod trig;
mod unrolled;
mod xdot;

pub use kinematic::{Kinematics, kinematic_xdot_function};
pub use unrolled::unrolled_function;
pub use xdot::xdot_function;

use crate::mechanics::MechanicsError;
use crate::model::WrongKind;
use kinodyn_sym::Symbol;
use kinodyn_sym::print::CodeError;

/// The language of the generated code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// A Rust function returning `Result<(), usize>` (the failing pivot).
    Rust,
    /// A C function returning `int`: 0, or 1 + the failing pivot.
    C,
}

impl Target {
    /// Is this Rust?
    pub fn is_rust(self) -> bool {
        self == Target::Rust
    }
}

/// How the model's parameters enter the generated code.
#[derive(Debug, Clone, Copy)]
pub enum Parameters<'a> {
    /// Replaced by these values (every parameter of the expressions needs one).
    Folded(&'a [(Symbol, f64)]),
    /// Read from an argument `p`, in this order.
    Inputs(&'a [Symbol]),
}

/// Why code could not be generated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CodegenError {
    /// ẋ = (q̇, M⁻¹(Bu − b)) is the dynamics of an unconstrained dynamic model only
    /// (a nonholonomic model's M⁻¹(Bu − b) misses the constraint forces).
    #[error(transparent)]
    WrongKind(#[from] WrongKind),
    /// The matrices given do not have the model's sizes.
    #[error("{0}")]
    Shape(String),
    /// A parameter value is not finite.
    #[error(transparent)]
    Mechanics(#[from] MechanicsError),
    /// The printer refused (a symbol with neither value nor input, a bad name).
    #[error(transparent)]
    Code(#[from] CodeError),
}
