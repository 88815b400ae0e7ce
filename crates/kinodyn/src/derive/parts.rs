//! The pieces of a derivation besides its report: the velocity part of the state, the
//! factored control form, and what each kind's module hands back.

use super::Report;
use super::kinematics::Kinematics;
use crate::constrained_dynamics::ConstrainedDynamics;
use crate::mechanics::EquationsOfMotion;
use kinodyn_sym::{Expr, Symbol};

/// The velocity part of the state, after q.
#[derive(Debug, Clone, PartialEq)]
pub enum Velocities {
    /// None: the state is q (a kinematic model).
    None,
    /// The velocities q̇ of the coordinates (a dynamic model, x = (q, q̇)).
    Coordinates(Vec<Symbol>),
    /// The pseudo-velocities v (x = (q, v): a nonholonomic dynamic model, a dynamic
    /// extension).
    Pseudo(Vec<Symbol>),
}

/// The control form of a dynamic model left factored, as the lecture writes it:
/// x = (q, q̇), f(x) = (q̇, −M(q)⁻¹b(q, q̇)), g(x) = (0, M(q)⁻¹B(q)), naming M, b and B
/// (entries of the report) instead of writing M⁻¹ out.
#[derive(Debug, Clone, PartialEq)]
pub struct Factored {
    /// q̇ (n), the upper half of f.
    pub velocities: Vec<Symbol>,
    /// u (m), the columns of g.
    pub inputs: Vec<Symbol>,
}

/// What a kind's module derives, before binding.
pub(super) struct Parts {
    pub(super) report: Report<Expr>,
    pub(super) velocities: Velocities,
    pub(super) accelerations: Vec<Symbol>,
    pub(super) kinematics: Option<Kinematics>,
    pub(super) equations: Option<EquationsOfMotion>,
    pub(super) factored: Option<Factored>,
    pub(super) constrained: Option<Box<ConstrainedDynamics>>,
}
