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
//! - [`ExtendedSystem`]: the compiled one, a [`System`] for `sim`, with the Jacobians
//!   ∂ẋ/∂x = `[[∂(Gv)/∂q, G], [0, 0]]` and ∂ẋ/∂a = `[[0], [Iₘ]]`.

use crate::compiled::CompiledKinematics;
use crate::lie::ControlSystem;
use crate::mechanics::MechanicsError;
use crate::model::{Model, ModelKind};
use crate::nonholonomic_reduction::dynamic_extension;
use crate::sim::{System, SystemError};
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

/// The compiled dynamic extension, x = (q, v), inputs a = v̇, as a [`System`].
///
/// ```
/// use kinodyn::dynamic_extension::ExtendedSystem;
/// use kinodyn::model::Model;
/// use kinodyn::sim::System;
/// let uni = Model::load("unicycle").unwrap().with_variant("dynamic").unwrap();
/// let s = ExtendedSystem::from_model(&uni).unwrap();
/// assert_eq!(s.state_names(), ["x", "y", "theta", "v", "omega"]);
/// let mut dx = [0.0; 5];
/// s.rhs(0.0, &[0.0, 0.0, 0.0, 2.0, 0.5], &[1.0, -1.0], &mut dx).unwrap();
/// assert_eq!(dx, [2.0, 0.0, 0.5, 1.0, -1.0]);
/// ```
#[derive(Debug, Clone)]
pub struct ExtendedSystem {
    kinematics: CompiledKinematics,
    n: usize,
    m: usize,
    state_names: Vec<String>,
    input_names: Vec<String>,
}

/// Why an [`ExtendedSystem`] could not be built.
#[derive(Debug, Clone, thiserror::Error)]
pub enum ExtensionError {
    /// The model is not a dynamic extension.
    #[error(transparent)]
    NotAnExtension(#[from] NotAnExtension),
    /// G(q) did not compile.
    #[error(transparent)]
    Mechanics(#[from] MechanicsError),
}

impl ExtendedSystem {
    /// The model's G(q) compiled with its current parameter values.
    pub fn from_model(model: &Model) -> Result<ExtendedSystem, ExtensionError> {
        let (g, v) = pieces(model)?;
        let values = model.parameter_bindings();
        let kinematics = CompiledKinematics::new(&model.coordinate_symbols(), g, &values)?;
        let mut state_names: Vec<String> = model
            .coordinate_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
        state_names.extend(v.iter().map(|s| s.to_string()));
        Ok(ExtendedSystem {
            kinematics,
            n: model.coordinates().len(),
            m: v.len(),
            state_names,
            input_names: model.inputs().to_vec(),
        })
    }

    /// ẋ = (G(q)v, a) into `out` (n + m).
    pub fn xdot(&self, x: &[f64], a: &[f64], out: &mut [f64]) {
        let (n, m) = (self.n, self.m);
        assert_eq!(x.len(), n + m, "x = (q, v) has n + m entries");
        assert_eq!(a.len(), m, "a has m entries");
        self.kinematics.xdot(&x[..n], &x[n..], &mut out[..n]);
        out[n..n + m].copy_from_slice(a);
    }

    /// ∂ẋ/∂x ((n + m) × (n + m)) = `[[∂(Gv)/∂q, G], [0, 0]]` and ∂ẋ/∂a
    /// ((n + m) × m) = `[[0], [Iₘ]]`, row-major.
    pub fn jacobians(&self, x: &[f64], dfdx: &mut [f64], dfda: &mut [f64]) {
        let (n, m) = (self.n, self.m);
        let w = n + m;
        assert_eq!(dfdx.len(), w * w, "dfdx is (n + m) × (n + m)");
        assert_eq!(dfda.len(), w * m, "dfda is (n + m) × m");
        let (mut dq, mut gm) = (vec![0.0; n * n], vec![0.0; n * m]);
        self.kinematics
            .jacobians(&x[..n], &x[n..], &mut dq, &mut gm);
        dfdx.fill(0.0);
        dfda.fill(0.0);
        for i in 0..n {
            dfdx[i * w..i * w + n].copy_from_slice(&dq[i * n..(i + 1) * n]);
            dfdx[i * w + n..(i + 1) * w].copy_from_slice(&gm[i * m..(i + 1) * m]);
        }
        for j in 0..m {
            dfda[(n + j) * m + j] = 1.0;
        }
    }
}

impl System for ExtendedSystem {
    fn dim(&self) -> usize {
        self.n + self.m
    }
    fn n_inputs(&self) -> usize {
        self.m
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), SystemError> {
        self.xdot(x, u, dx);
        match dx.iter().position(|v| !v.is_finite()) {
            None => Ok(()),
            Some(i) => Err(SystemError::NonFinite(format!(
                "d{}/dt = {}",
                self.state_names[i], dx[i]
            ))),
        }
    }
    fn state_names(&self) -> Vec<String> {
        self.state_names.clone()
    }
    fn input_names(&self) -> Vec<String> {
        self.input_names.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Jacobians against central differences of `xdot` (car_fwd, a generic state).
    #[test]
    fn jacobians_are_the_derivatives_of_xdot() {
        let car = Model::load("car_fwd")
            .unwrap()
            .with_variant("dynamic")
            .unwrap();
        let s = ExtendedSystem::from_model(&car).unwrap();
        let x = [0.3, -1.2, 0.7, 0.25, 1.5, -0.4];
        let a = [0.2, 0.9];
        let (mut dfdx, mut dfda) = (vec![0.0; 36], vec![0.0; 12]);
        s.jacobians(&x, &mut dfdx, &mut dfda);
        let h = 1e-6;
        for j in 0..6 {
            let (mut xp, mut xm) = (x, x);
            xp[j] += h;
            xm[j] -= h;
            let (mut fp, mut fm) = ([0.0; 6], [0.0; 6]);
            s.xdot(&xp, &a, &mut fp);
            s.xdot(&xm, &a, &mut fm);
            for i in 0..6 {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                assert!((dfdx[i * 6 + j] - fd).abs() < 1e-8, "({i}, {j})");
            }
        }
        for j in 0..2 {
            let (mut ap, mut am) = (a, a);
            ap[j] += h;
            am[j] -= h;
            let (mut fp, mut fm) = ([0.0; 6], [0.0; 6]);
            s.xdot(&x, &ap, &mut fp);
            s.xdot(&x, &am, &mut fm);
            for i in 0..6 {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                assert!((dfda[i * 2 + j] - fd).abs() < 1e-8, "a ({i}, {j})");
            }
        }
    }

    #[test]
    fn only_an_extension_is_one() {
        let uni = Model::load("unicycle").unwrap();
        assert!(extended_control_system(&uni).is_err());
        assert!(ExtendedSystem::from_model(&uni).is_err());
    }
}
