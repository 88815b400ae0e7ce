//! Whether a configuration satisfies a model's holonomic constraints hᵢ(q) = 0.
//!
//! A simulation preserves hᵢ only as well as it starts: the reduced form keeps
//! q̇ tangent to the constraint surface, so an initial q off the surface stays
//! off it, and the multiplier form's stabilisation drags q back with a
//! transient that is not the model's motion. So an initial state is checked
//! first: the residual rᵢ = hᵢ(q₀) (in the units of hᵢ) must satisfy
//!
//! |rᵢ| ≤ τ · sᵢ(q₀),  sᵢ(q) = max(1, Σₖ |tᵢₖ(q)|),
//!
//! where tᵢₖ are the terms of hᵢ as a sum (hᵢ itself when it is not a sum) and τ
//! is a relative tolerance ([`HOLONOMIC_TOLERANCE`] = 10⁻⁹ by default). The scale
//! sᵢ is what rounding makes of hᵢ: x² + y² − l² with l = 1000 at a point of the
//! circle sums terms of 10⁶, and its residual is a rounding of 10⁶ · 2⁻⁵² in size.
//! A constraint whose terms are all small is held to the absolute τ.

use crate::model::Model;
use kinodyn_sym::{Expr, Node, Symbol, eval};
use std::collections::HashMap;

/// The default relative tolerance τ of [`check_holonomic`]: |hᵢ(q)| ≤ τ·sᵢ(q).
pub const HOLONOMIC_TOLERANCE: f64 = 1e-9;

/// A configuration that does not satisfy a holonomic constraint.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HolonomicError {
    /// The configuration has another number of coordinates than the model's n.
    #[error("expected {expected} coordinates, got {got}")]
    Length {
        /// n.
        expected: usize,
        /// The number given.
        got: usize,
    },
    /// |hᵢ(q)| exceeds τ·sᵢ(q) (or is not a number).
    #[error(
        "{at}holonomic constraint {row} (`{h}` = 0) is violated: h(q) = {residual:e}, \
         more than the tolerance {tolerance:e} · {scale:e}"
    )]
    Violated {
        /// `origin:line:column: ` of the constraint's entry in the model file, or
        /// empty when it has no place.
        at: String,
        /// The constraint's entry in `[constraints] holonomic`, from 1.
        row: usize,
        /// hᵢ as written.
        h: String,
        /// hᵢ(q), in the units of hᵢ.
        residual: f64,
        /// τ, relative.
        tolerance: f64,
        /// sᵢ(q), in the units of hᵢ.
        scale: f64,
    },
}

/// The values of the coordinates (n values, in order) and the parameters (at their
/// current values).
fn bindings(model: &Model, q: &[f64]) -> HashMap<Symbol, f64> {
    let mut values: HashMap<Symbol, f64> = model.parameter_values();
    values.extend(
        model
            .coordinate_symbols()
            .into_iter()
            .zip(q.iter().copied()),
    );
    values
}

/// The residuals hᵢ(q) of the model's holonomic constraints at the
/// configuration `q` (n values, the model's coordinates in order), with the
/// parameters at their current values; one value per constraint, in file order
/// (NaN where hᵢ is undefined at q).
///
/// ```
/// use kinodyn::constraints::holonomic_residuals;
/// use kinodyn::model::Model;
/// // a point on a circle of radius l = 2: h = x² + y² − l²
/// let text = "[coordinates]\nx = {}\ny = {}\n[parameters]\nl = 2.0\n\
///             [constraints]\nholonomic = [\"x^2 + y^2 - l^2\"]\n";
/// let model = Model::from_str(text, "ring.toml").unwrap();
/// assert_eq!(holonomic_residuals(&model, &[2.0, 0.0]), [0.0]);
/// assert_eq!(holonomic_residuals(&model, &[1.0, 1.0]), [-2.0]);
/// ```
///
/// # Panics
/// If `q` does not have n values (programmer misuse; [`check_holonomic`] returns
/// an error instead).
pub fn holonomic_residuals(model: &Model, q: &[f64]) -> Vec<f64> {
    assert_eq!(
        q.len(),
        model.coordinates().len(),
        "holonomic_residuals: n coordinates"
    );
    residuals_at(model, &bindings(model, q))
}

/// hᵢ at the values of the coordinates and parameters by symbol.
fn residuals_at(model: &Model, values: &HashMap<Symbol, f64>) -> Vec<f64> {
    model
        .holonomic()
        .iter()
        .map(|h| eval(h, values).unwrap_or(f64::NAN))
        .collect()
}

/// The scales sᵢ(q) = max(1, Σₖ |tᵢₖ(q)|) of the model's holonomic constraints at
/// `q` (the terms tᵢₖ of hᵢ as a sum), in the units of hᵢ; one per constraint.
///
/// # Panics
/// If `q` does not have n values.
pub fn holonomic_scales(model: &Model, q: &[f64]) -> Vec<f64> {
    assert_eq!(
        q.len(),
        model.coordinates().len(),
        "holonomic_scales: n coordinates"
    );
    scales_at(model, &bindings(model, q))
}

/// sᵢ at the values of the coordinates and parameters by symbol.
fn scales_at(model: &Model, values: &HashMap<Symbol, f64>) -> Vec<f64> {
    let size = |e: &Expr| eval(e, values).map_or(f64::NAN, f64::abs);
    model
        .holonomic()
        .iter()
        .map(|h| {
            let sum = match h.node() {
                Node::Add(terms) => terms.iter().map(size).sum(),
                _ => size(h),
            };
            sum.max(1.0)
        })
        .collect()
}

/// Checks that `q` satisfies every holonomic constraint of the model within the
/// relative `tolerance` τ: |hᵢ(q)| ≤ τ·sᵢ(q) for each i. Fails with the first
/// constraint that does not (a NaN residual fails too), naming its place in the
/// model file.
pub fn check_holonomic(model: &Model, q: &[f64], tolerance: f64) -> Result<(), HolonomicError> {
    check_holonomic_at(model, q, &model.parameter_values(), tolerance)
}

/// [`check_holonomic`] with the parameters at `parameters` (every parameter's
/// value by symbol) instead of the model's current values: a batch's draw.
pub fn check_holonomic_at(
    model: &Model,
    q: &[f64],
    parameters: &HashMap<Symbol, f64>,
    tolerance: f64,
) -> Result<(), HolonomicError> {
    let n = model.coordinates().len();
    if q.len() != n {
        return Err(HolonomicError::Length {
            expected: n,
            got: q.len(),
        });
    }
    let mut values = parameters.clone();
    values.extend(
        model
            .coordinate_symbols()
            .into_iter()
            .zip(q.iter().copied()),
    );
    let residuals = residuals_at(model, &values);
    let scales = scales_at(model, &values);
    for (i, h) in model.holonomic().iter().enumerate() {
        let (r, s) = (residuals[i], scales[i]);
        // false for a NaN residual or scale, which fails
        let within = r.abs() <= tolerance * s;
        if !within {
            let at = model
                .holonomic_position(i)
                .map_or_else(String::new, |(line, col)| {
                    format!("{}:{line}:{col}: ", model.origin())
                });
            return Err(HolonomicError::Violated {
                at,
                row: i + 1,
                h: h.to_string(),
                residual: r,
                tolerance,
                scale: s,
            });
        }
    }
    Ok(())
}
