//! Whether an initial state satisfies a model's constraints: the configuration
//! q₀ its holonomic constraints hᵢ(q₀) = 0 ([`super::holonomic_residual`]) and,
//! where the state holds the velocities q̇₀ (the multiplier form's (q, q̇)), every
//! constraint row at velocity level A(q₀)ᵀq̇₀ = 0 ([`super::velocity_residual`]),
//! each within its relative tolerance.
//!
//! [`InitialStateCheck`] derives the constraint rows once and checks many states
//! with their own parameter values: a batch checks every draw before any run.

use super::holonomic_residual::{HOLONOMIC_TOLERANCE, HolonomicError, check_holonomic_at};
use super::velocity_residual::{VELOCITY_TOLERANCE, VelocityCheck, VelocityError};
use crate::model::Model;
use kinodyn_sym::Symbol;
use std::collections::HashMap;

/// The relative tolerances τ of the two checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Of |hᵢ(q)| ≤ τ·sᵢ(q) ([`HOLONOMIC_TOLERANCE`] by default).
    pub holonomic: f64,
    /// Of |aᵢ(q)ᵀq̇| ≤ τ·sᵢ(q, q̇) ([`VELOCITY_TOLERANCE`] by default).
    pub velocity: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            holonomic: HOLONOMIC_TOLERANCE,
            velocity: VELOCITY_TOLERANCE,
        }
    }
}

/// An initial state off the constraints.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InitialStateError {
    /// The configuration violates a holonomic constraint.
    #[error(transparent)]
    Holonomic(#[from] HolonomicError),
    /// The velocities violate a constraint row A(q)ᵀq̇ = 0.
    #[error(transparent)]
    Velocity(#[from] VelocityError),
}

/// The constraints of one model, ready to check initial states against.
///
/// ```
/// use kinodyn::constraints::{InitialStateCheck, InitialStateError, Tolerances};
/// use kinodyn::model::Model;
/// // a point on a circle of radius l: h = x² + y² − l², ∇hᵀq̇ = 2x ẋ + 2y ẏ
/// let text = "[coordinates]\nx = {}\ny = {}\n[parameters]\nl = 1.0\n\
///             [constraints]\nholonomic = [\"x^2 + y^2 - l^2\"]\n";
/// let ring = Model::from_str(text, "ring.toml").unwrap();
/// let check = InitialStateCheck::new(&ring, Tolerances::default());
/// let none: &[(&str, f64)] = &[];
/// assert!(check.check(&[0.0, -1.0], Some(&[1.0, 0.0]), none).is_ok());
/// // moving off the circle
/// assert!(matches!(
///     check.check(&[0.0, -1.0], Some(&[0.0, 1.0]), none),
///     Err(InitialStateError::Velocity(_))
/// ));
/// // on the circle of l = 1, not on that of l = 2
/// assert!(matches!(
///     check.check(&[0.0, -1.0], None, &[("l", 2.0)]),
///     Err(InitialStateError::Holonomic(_))
/// ));
/// ```
#[derive(Debug, Clone)]
pub struct InitialStateCheck {
    model: Model,
    velocities: VelocityCheck,
    parameters: HashMap<Symbol, f64>,
    tolerances: Tolerances,
}

impl InitialStateCheck {
    /// The constraints of `model`, with its current parameter values as the
    /// nominal ones, checked within `tolerances`.
    pub fn new(model: &Model, tolerances: Tolerances) -> InitialStateCheck {
        InitialStateCheck {
            model: model.clone(),
            velocities: VelocityCheck::new(model),
            parameters: model.parameter_values(),
            tolerances,
        }
    }

    /// Whether the model has no constraints (every state passes).
    pub fn is_empty(&self) -> bool {
        self.velocities.is_empty()
    }

    /// Checks the configuration `q` (n) against the holonomic constraints and,
    /// when given, the velocities `qdot` (n) against every constraint row, with the
    /// parameters of `parameters` (by name) set and the others nominal. Fails with
    /// the first constraint violated, the holonomic ones first.
    ///
    /// # Panics
    /// In debug builds, when `parameters` names no parameter of the model
    /// (programmer misuse).
    pub fn check<S: AsRef<str>>(
        &self,
        q: &[f64],
        qdot: Option<&[f64]>,
        parameters: &[(S, f64)],
    ) -> Result<(), InitialStateError> {
        if self.is_empty() {
            return Ok(());
        }
        let mut values = self.parameters.clone();
        for (name, value) in parameters {
            let p = self
                .model
                .parameters()
                .iter()
                .find(|p| p.name == name.as_ref());
            debug_assert!(p.is_some(), "{} is a parameter", name.as_ref());
            if let Some(p) = p {
                values.insert(p.symbol, *value);
            }
        }
        check_holonomic_at(&self.model, q, &values, self.tolerances.holonomic)?;
        if let Some(qdot) = qdot {
            self.velocities
                .check(q, qdot, &values, self.tolerances.velocity)?;
        }
        Ok(())
    }
}
