//! The compiled dynamic extension of a kinematic model q̇ = G(q)v:
//!
//! ```text
//! x = (q, v) ∈ ℝⁿ⁺ᵐ,   a = v̇ ∈ ℝᵐ,   ẋ = (G(q)v, a),
//! ∂ẋ/∂x = [[∂(Gv)/∂q, G], [0, 0]],   ∂ẋ/∂a = [[0], [Iₘ]].
//! ```
//!
//! The symbolic ẋ = f(x) + g(x)a is [`crate::dynamic_extension`]'s; this is the
//! one a simulation runs.

use super::names::symbol_names;
use super::{CompiledKinematics, CompiledSystemError, Form};
use crate::derive::kinematics;
use crate::model::Model;
use crate::sim::{System, SystemError};

/// The compiled dynamic extension, x = (q, v), inputs a = v̇, as a [`System`].
///
/// ```
/// use kinodyn::compiled::ExtendedSystem;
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

impl ExtendedSystem {
    /// The model's dynamic extension, G(q) compiled with its current parameter
    /// values folded in. Fails unless the model is of kind
    /// [`ModelKind::DynamicExtension`](crate::model::ModelKind::DynamicExtension).
    pub fn from_model(model: &Model) -> Result<ExtendedSystem, CompiledSystemError> {
        ExtendedSystem::compile(model, false)
    }

    /// The model's dynamic extension with its parameters p as inputs of the tapes
    /// of G(q, p), set to their current values (change them with
    /// [`ExtendedSystem::set_parameters`]: a system per parameter set without
    /// compiling again). Fails as [`ExtendedSystem::from_model`] does.
    ///
    /// ```
    /// use kinodyn::compiled::ExtendedSystem;
    /// use kinodyn::model::Model;
    /// use kinodyn::sim::System;
    /// let car = Model::load("car_rwd").unwrap().with_variant("dynamic").unwrap();
    /// let mut s = ExtendedSystem::with_parameter_inputs(&car).unwrap();
    /// s.set_parameters(&[2.0, 0.6]); // l = 2 m, phi_max
    /// let mut dx = [0.0; 6];
    /// s.rhs(0.0, &[0.0, 0.0, 0.0, 0.5, 1.0, 0.0], &[0.0, 0.0], &mut dx).unwrap();
    /// assert!((dx[2] - 0.5f64.tan() / 2.0).abs() < 1e-15); // θ̇ = v tan φ / l
    /// ```
    pub fn with_parameter_inputs(model: &Model) -> Result<ExtendedSystem, CompiledSystemError> {
        ExtendedSystem::compile(model, true)
    }

    /// Sets the values of the parameter inputs, one per parameter of the model in
    /// file order.
    ///
    /// # Panics
    /// On a length mismatch, or when the parameters were folded in (programmer
    /// misuse).
    pub fn set_parameters(&mut self, values: &[f64]) {
        self.kinematics.set_parameters(values);
    }

    fn compile(
        model: &Model,
        parameter_inputs: bool,
    ) -> Result<ExtendedSystem, CompiledSystemError> {
        Form::DynamicExtension.check(model)?;
        let g = kinematics(model)?;
        let (q, parameters) = (model.coordinate_symbols(), model.parameter_bindings());
        let compiled = if parameter_inputs {
            CompiledKinematics::with_parameter_inputs(&q, &g.g, &parameters)?
        } else {
            CompiledKinematics::new(&q, &g.g, &parameters)?
        };
        let q = model
            .coordinate_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
        Ok(ExtendedSystem::new(
            compiled,
            q,
            symbol_names(&g.inputs),
            model.inputs().to_vec(),
        ))
    }

    /// The extension of a compiled G(q), with the names of q (n), of v (m) and of
    /// the pseudo-accelerations a (m).
    ///
    /// # Panics
    /// If the numbers of names do not match (programmer misuse).
    pub fn new(
        kinematics: CompiledKinematics,
        q: Vec<String>,
        v: Vec<String>,
        a: Vec<String>,
    ) -> ExtendedSystem {
        let (n, m) = (q.len(), v.len());
        assert_eq!(a.len(), m, "one pseudo-acceleration per pseudo-velocity");
        let mut state_names = q;
        state_names.extend(v);
        ExtendedSystem {
            kinematics,
            n,
            m,
            state_names,
            input_names: a,
        }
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
        assert!(matches!(
            ExtendedSystem::from_model(&uni),
            Err(CompiledSystemError::WrongKind(_))
        ));
    }
}
