//! The dynamic extension of a kinematic model (the lecture's "dynamic vs kinematic
//! model"): q̇ = G(q)v with the pseudo-velocities v made states and their rates the
//! inputs,
//!
//! ```text
//! x = (q, v) ∈ ℝⁿ⁺ᵐ,   a = v̇ ∈ ℝᵐ,   ẋ = f(x) + g(x)a,   f = (G(q)v, 0),   g = (0, Iₘ).
//! ```
//!
//! A model file asks for it with `extension = "dynamic"` (in a variant, for the
//! built-in vehicles: `--variant dynamic`); its kind is
//! [`ModelKind::DynamicExtension`] and its inputs are named `<v>_dot`.
//!
//! - [`extended_control_system`]: the symbolic ẋ = f(x) + g(x)a, for the analysis
//!   (it is [`crate::nonholonomic_reduction::dynamic_extension`] of the model's G).
//! - The compiled one, a simulated system with its Jacobians, is
//!   [`crate::compiled::ExtendedSystem`].

use crate::lie::ControlSystem;
use crate::model::{Model, ModelKind};
use crate::nonholonomic_reduction::dynamic_extension;
use kinodyn_sym::Symbol;

/// The model is not a dynamic extension, or gives no G.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "model `{0}` is not the dynamic extension of a kinematic model (give it `extension = \"dynamic\"`, for the built-in vehicles `--variant dynamic`)"
)]
pub struct NotAnExtension(pub String);

/// The symbolic dynamic extension ẋ = (G(q)v, 0) + (0, I)a of `model`, state
/// (q, v), inputs `<v>_dot`. Fails unless `model` is of kind
/// [`ModelKind::DynamicExtension`].
///
/// ```
/// use kinodyn::dynamic_extension::extended_control_system;
/// use kinodyn::model::Model;
/// let car = Model::load("car_rwd").unwrap().with_variant("dynamic").unwrap();
/// let s = extended_control_system(&car).unwrap();
/// let names: Vec<String> = s.state.iter().map(|s| s.to_string()).collect();
/// assert_eq!(names, ["x", "y", "theta", "phi", "v", "omega"]);
/// assert_eq!(s.inputs.iter().map(|s| s.to_string()).collect::<Vec<_>>(), ["v_dot", "omega_dot"]);
/// assert!(s.g[4][0].is_one() && s.g[0][0].is_zero());
/// ```
pub fn extended_control_system(model: &Model) -> Result<ControlSystem, NotAnExtension> {
    let (g, v) = pieces(model)?;
    Ok(dynamic_extension(g, &model.coordinate_symbols(), &v))
}

fn pieces(model: &Model) -> Result<(&[Vec<kinodyn_sym::Expr>], Vec<Symbol>), NotAnExtension> {
    let not = || NotAnExtension(model.name().to_string());
    if model.kind() != ModelKind::DynamicExtension {
        return Err(not());
    }
    let g = model.kinematics_g().ok_or_else(not)?;
    let v = model
        .kinematics_inputs()
        .ok_or_else(not)?
        .iter()
        .map(|s| Symbol::new(s))
        .collect();
    Ok((g, v))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_an_extension_is_one() {
        let uni = Model::load("unicycle").unwrap();
        assert!(extended_control_system(&uni).is_err());
    }
}
