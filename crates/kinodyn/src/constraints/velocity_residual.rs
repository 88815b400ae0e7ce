//! Whether a velocity q̇ satisfies a model's constraints at velocity level,
//! A(q)ᵀq̇ = 0: its Pfaffian rows aᵢ(q)ᵀq̇ = 0 and the time derivatives
//! ∇hᵢ(q)ᵀq̇ = 0 of its holonomic constraints ([`super::pfaffian`]).
//!
//! A state (q, q̇) in the full coordinates (the multiplier form) holds the
//! constraints only as well as it starts: the multipliers keep Aᵀq̈ + Ȧᵀq̇ = 0, so
//! an initial Aᵀq̇ ≠ 0 is carried along (or, with the Baumgarte gains, damped away
//! in a transient that is not the model's motion). So an initial velocity is
//! checked first, as a configuration is ([`super::holonomic_residual`]): the
//! residual eᵢ = aᵢ(q)ᵀq̇ (in the units of aᵢ times those of q̇) must satisfy
//!
//! |eᵢ| ≤ τ · sᵢ(q, q̇),  sᵢ = max(1, Σⱼ |aᵢⱼ(q) q̇ⱼ|),
//!
//! the scale sᵢ being what rounding makes of the sum, τ a relative tolerance
//! ([`VELOCITY_TOLERANCE`] = 10⁻⁹ by default). A state (q, v) of the reduced form
//! needs no check: q̇ = G(q)v satisfies AᵀG v = 0 for every v.

use super::pfaffian::{ConstraintRow, ConstraintSource, constraint_rows};
use crate::model::Model;
use kinodyn_sym::{Symbol, eval};
use std::collections::HashMap;

/// The default relative tolerance τ of [`check_velocities`]: |aᵢᵀq̇| ≤ τ·sᵢ.
pub const VELOCITY_TOLERANCE: f64 = 1e-9;

/// A velocity that does not satisfy a constraint row A(q)ᵀq̇ = 0.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VelocityError {
    /// q or q̇ has another number of entries than the model's n.
    #[error("expected {expected} coordinates and as many velocities, got {got}")]
    Length {
        /// n.
        expected: usize,
        /// The number given.
        got: usize,
    },
    /// |aᵢ(q)ᵀq̇| exceeds τ·sᵢ (or is not a number).
    #[error(
        "{at}{row} is violated by the velocities: {relation} = {residual:e}, more than the \
         tolerance {tolerance:e} · {scale:e}"
    )]
    Violated {
        /// `origin:line:column: ` of a holonomic constraint's entry in the model
        /// file, `origin: ` for a Pfaffian row (or a constraint without a place).
        at: String,
        /// The row, as the model file lists it: `Pfaffian constraint i (a = […])` or
        /// ``holonomic constraint i (`h` = 0) at velocity level``, i from 1.
        row: String,
        /// The residual's formula: `a(q)ᵀq̇` or `∇h(q)ᵀq̇`.
        relation: &'static str,
        /// Where the row comes from.
        constraint: ConstraintSource,
        /// aᵢ(q)ᵀq̇.
        residual: f64,
        /// τ, relative.
        tolerance: f64,
        /// sᵢ(q, q̇).
        scale: f64,
    },
}

/// The constraint rows of a model, derived once, to check many velocities against
/// (a batch's draws): [`VelocityCheck::check`] evaluates them at (q, q̇) and the
/// parameter values given.
#[derive(Debug, Clone)]
pub struct VelocityCheck {
    rows: Vec<ConstraintRow>,
    q: Vec<Symbol>,
    origin: String,
    /// The holonomic constraints as written, and their places in the file.
    holonomic: Vec<(String, Option<(usize, usize)>)>,
}

impl VelocityCheck {
    /// The rows A(q)ᵀ of `model` (Pfaffian rows, then ∇hᵢ).
    pub fn new(model: &Model) -> VelocityCheck {
        VelocityCheck {
            rows: constraint_rows(model),
            q: model.coordinate_symbols(),
            origin: model.origin().to_string(),
            holonomic: model
                .holonomic()
                .iter()
                .enumerate()
                .map(|(i, h)| (h.to_string(), model.holonomic_position(i)))
                .collect(),
        }
    }

    /// Whether the model has constraint rows at all (without, every q̇ passes).
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The residuals aᵢ(q)ᵀq̇ and scales sᵢ (see the module docs), one pair per row,
    /// with `parameters` holding every parameter's value by symbol (NaN where a row
    /// is undefined at q).
    ///
    /// # Panics
    /// If `q` or `qdot` does not have n values (programmer misuse).
    pub fn residuals(
        &self,
        q: &[f64],
        qdot: &[f64],
        parameters: &HashMap<Symbol, f64>,
    ) -> Vec<(f64, f64)> {
        assert!(
            q.len() == self.q.len() && qdot.len() == self.q.len(),
            "n coordinates and velocities"
        );
        let mut values = parameters.clone();
        values.extend(self.q.iter().copied().zip(q.iter().copied()));
        self.rows
            .iter()
            .map(|row| {
                let terms: Vec<f64> = row
                    .a
                    .iter()
                    .zip(qdot)
                    .map(|(a, v)| eval(a, &values).map_or(f64::NAN, |a| a * v))
                    .collect();
                let residual: f64 = terms.iter().sum();
                let scale = terms.iter().map(|t| t.abs()).sum::<f64>().max(1.0);
                (residual, scale)
            })
            .collect()
    }

    /// Checks |aᵢ(q)ᵀq̇| ≤ τ·sᵢ for every row, τ = `tolerance`, with the
    /// parameters at `parameters` (by symbol); fails with the first row that does
    /// not hold (a NaN residual fails too).
    pub fn check(
        &self,
        q: &[f64],
        qdot: &[f64],
        parameters: &HashMap<Symbol, f64>,
        tolerance: f64,
    ) -> Result<(), VelocityError> {
        let n = self.q.len();
        if q.len() != n || qdot.len() != n {
            return Err(VelocityError::Length {
                expected: n,
                got: if q.len() != n { q.len() } else { qdot.len() },
            });
        }
        for (row, (r, s)) in self.rows.iter().zip(self.residuals(q, qdot, parameters)) {
            // false for a NaN residual or scale, which fails
            let within = r.abs() <= tolerance * s;
            if within {
                continue;
            }
            let (at, name, relation) = match row.source {
                ConstraintSource::Pfaffian(i) => {
                    let a: Vec<String> = row.a.iter().map(ToString::to_string).collect();
                    (
                        format!("{}: ", self.origin),
                        format!("Pfaffian constraint {} (a = [{}])", i + 1, a.join(", ")),
                        "a(q)ᵀq̇",
                    )
                }
                ConstraintSource::Holonomic(i) => {
                    let (h, place) = &self.holonomic[i];
                    let at = place.map_or_else(
                        || format!("{}: ", self.origin),
                        |(line, col)| format!("{}:{line}:{col}: ", self.origin),
                    );
                    (
                        at,
                        format!(
                            "holonomic constraint {} (`{h}` = 0) at velocity level",
                            i + 1
                        ),
                        "∇h(q)ᵀq̇",
                    )
                }
            };
            return Err(VelocityError::Violated {
                at,
                row: name,
                relation,
                constraint: row.source,
                residual: r,
                tolerance,
                scale: s,
            });
        }
        Ok(())
    }
}

/// Checks that q̇ satisfies every constraint row of the model at q, A(q)ᵀq̇ = 0,
/// within the relative `tolerance` τ, with the parameters at their current values
/// (see the module docs). Fails with the first row that does not hold.
///
/// ```
/// use kinodyn::constraints::{VelocityError, check_velocities};
/// use kinodyn::model::Model;
/// // the unicycle rolls without side slip: sin θ ẋ − cos θ ẏ = 0
/// let uni = Model::load("unicycle_dynamic").unwrap();
/// assert!(check_velocities(&uni, &[0.0, 0.0, 0.0], &[1.0, 0.0, 0.5], 1e-9).is_ok());
/// let slip = check_velocities(&uni, &[0.0, 0.0, 0.0], &[1.0, 0.25, 0.5], 1e-9);
/// assert!(matches!(slip, Err(VelocityError::Violated { residual, .. }) if residual == -0.25));
/// ```
pub fn check_velocities(
    model: &Model,
    q: &[f64],
    qdot: &[f64],
    tolerance: f64,
) -> Result<(), VelocityError> {
    VelocityCheck::new(model).check(q, qdot, &model.parameter_values(), tolerance)
}
