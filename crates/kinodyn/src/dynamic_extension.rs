//! The dynamic extension of a kinematic model (the lecture's "dynamic vs kinematic
//! model"): q̇ = G(q)v with the pseudo-velocities v made states and their rates the
//! inputs,
//!
//! ```text
//! x = (q, v) ∈ ℝⁿ⁺ᵐ,   a = v̇ ∈ ℝᵐ,   ẋ = f(x) + g(x)a,   f = (G(q)v, 0),   g = (0, Iₘ).
//! ```
//!
//! A model file asks for it with `extension = "dynamic"` (in a variant, for the
//! built-in vehicles: their variant `dynamic`); its kind is
//! [`ModelKind::DynamicExtension`] and its inputs are named `<v>_dot`.
//!
//! - [`extended_control_system`]: the symbolic ẋ = f(x) + g(x)a, for the analysis
//!   (it is [`crate::nonholonomic_reduction::dynamic_extension`] of the model's G,
//!   given or derived from its constraints: [`kinematics`](fn@crate::derive::kinematics)).
//! - The compiled one, a simulated system with its Jacobians, is
//!   [`crate::compiled::ExtendedSystem`].

use crate::derive::{DeriveError, kinematics};
use crate::lie::ControlSystem;
use crate::model::{Model, ModelKind, WrongKind};
use crate::nonholonomic_reduction::dynamic_extension;

/// The symbolic dynamic extension ẋ = (G(q)v, 0) + (0, I)a of `model`, state
/// (q, v), inputs `<v>_dot`.
///
/// Fails with [`DeriveError::WrongKind`] unless `model` is of kind
/// [`ModelKind::DynamicExtension`], and as [`kinematics`](fn@kinematics) does when
/// its G(q) cannot be had.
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
pub fn extended_control_system(model: &Model) -> Result<ControlSystem, DeriveError> {
    if model.kind() != ModelKind::DynamicExtension {
        return Err(WrongKind::new(
            model,
            "the fields of the dynamic extension x_dot = (G(q) v, 0) + (0, I) a",
            &[ModelKind::DynamicExtension],
        )
        .into());
    }
    let k = kinematics(model)?;
    Ok(dynamic_extension(
        &k.g,
        &model.coordinate_symbols(),
        &k.inputs,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_an_extension_is_one() {
        let uni = Model::load("unicycle").unwrap();
        let e = extended_control_system(&uni).unwrap_err();
        assert!(
            matches!(&e, DeriveError::WrongKind(w) if w.kind == ModelKind::Kinematic),
            "{e}"
        );
        assert!(e.to_string().contains("`unicycle` is kinematic"), "{e}");
    }
}
