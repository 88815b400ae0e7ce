//! A kinematic model q̇ = G(q, p)v whose parameters p stay inputs of the compiled
//! tape, so that a batch sets each run's draw of p without compiling again.
//!
//! The tape evaluates G (n × m) at (q, p); q̇ᵢ = Σ_c G_ic v_c is summed in column
//! order. With p set, it agrees with [`super::KinematicSystem`], whose p are
//! folded in, to rounding (the folded tape may simplify with the constants).

use super::backend::compile;
use crate::mechanics::MechanicsError;
use crate::sim::{System, SystemError};
use kinodyn_sym::compile::Workspace;
use kinodyn_sym::{Expr, Symbol, Tape};
use std::cell::RefCell;
use std::sync::Arc;

/// q̇ = G(q, p)v: G (n × m) compiled with inputs (q, p), as a [`System`] of state
/// q (n) and inputs v (m).
///
/// ```
/// use kinodyn::compiled::ParametricKinematicSystem;
/// use kinodyn::derive::kinematics;
/// use kinodyn::model::Model;
/// use kinodyn::sim::System;
/// let car = Model::load("car_rwd").unwrap();
/// let g = kinematics(&car).unwrap();
/// let p: Vec<_> = car.parameter_bindings();
/// let q = car.coordinate_names().iter().map(|s| s.to_string()).collect();
/// let v = g.inputs.iter().map(|s| s.to_string()).collect();
/// let mut s = ParametricKinematicSystem::new(&car.coordinate_symbols(), &g.g, &p, q, v).unwrap();
/// s.set_parameters(&[2.0, 0.6]); // l = 2 m, phi_max
/// let mut qdot = [0.0; 4];
/// s.rhs(0.0, &[0.0, 0.0, 0.0, 0.5], &[1.0, 0.0], &mut qdot).unwrap();
/// assert!((qdot[2] - 0.5f64.tan() / 2.0).abs() < 1e-15); // θ̇ = v tan φ / l
/// ```
#[derive(Debug, Clone)]
pub struct ParametricKinematicSystem {
    n: usize,
    m: usize,
    tape: Arc<Tape>,
    /// Tape arguments (q, p), the values of G (row-major) and the registers.
    scratch: RefCell<Scratch>,
    state_names: Vec<String>,
    input_names: Vec<String>,
}

#[derive(Debug, Clone)]
struct Scratch {
    args: Vec<f64>,
    g: Vec<f64>,
    ws: Workspace,
}

impl ParametricKinematicSystem {
    /// G(q, p) (n rows of m entries) in the coordinates `q`, with the symbols of
    /// `parameters` as tape inputs set to their values; `state_names` (n) and
    /// `input_names` (m) name q and v.
    ///
    /// # Panics
    /// If the numbers of names do not match G (programmer misuse).
    pub fn new(
        q: &[Symbol],
        g: &[Vec<Expr>],
        parameters: &[(Symbol, f64)],
        state_names: Vec<String>,
        input_names: Vec<String>,
    ) -> Result<ParametricKinematicSystem, MechanicsError> {
        let n = q.len();
        let m = g.first().map_or(0, Vec::len);
        assert_eq!(state_names.len(), n, "n state names");
        assert_eq!(input_names.len(), m, "m input names");
        let flat: Vec<Expr> = g.iter().flatten().cloned().collect();
        let mut inputs: Vec<Symbol> = q.to_vec();
        inputs.extend(parameters.iter().map(|(s, _)| *s));
        let tape = compile(&flat, &inputs)?;
        let mut args = vec![0.0; n];
        args.extend(parameters.iter().map(|(_, v)| *v));
        Ok(ParametricKinematicSystem {
            n,
            m,
            scratch: RefCell::new(Scratch {
                args,
                g: vec![0.0; tape.n_outputs()],
                ws: tape.workspace(),
            }),
            tape: Arc::new(tape),
            state_names,
            input_names,
        })
    }

    /// Sets the parameter values p, in the order they were given to
    /// [`new`](Self::new).
    ///
    /// # Panics
    /// On a length mismatch (programmer misuse).
    pub fn set_parameters(&mut self, values: &[f64]) {
        let n = self.n;
        let args = &mut self.scratch.get_mut().args;
        assert_eq!(values.len(), args.len() - n, "one value per parameter");
        args[n..].copy_from_slice(values);
    }
}

impl System for ParametricKinematicSystem {
    fn dim(&self) -> usize {
        self.n
    }
    fn n_inputs(&self) -> usize {
        self.m
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), SystemError> {
        let (n, m) = (self.n, self.m);
        let s = &mut *self.scratch.borrow_mut();
        s.args[..n].copy_from_slice(x);
        self.tape.eval(&s.args, &mut s.g, &mut s.ws);
        for i in 0..n {
            dx[i] = (0..m).map(|c| s.g[i * m + c] * u[c]).sum();
        }
        Ok(())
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
    use crate::compiled::KinematicSystem;
    use crate::derive::kinematics;
    use crate::model::Model;

    /// With its parameters set, the parametric G equals the one compiled with them
    /// folded in (the car's wheelbase l enters θ̇ = v tan φ / l).
    #[test]
    fn agrees_with_the_folded_model() {
        let car = Model::load("car_rwd").unwrap();
        let g = kinematics(&car).unwrap();
        let names = car
            .coordinate_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
        let mut p = ParametricKinematicSystem::new(
            &car.coordinate_symbols(),
            &g.g,
            &car.parameter_bindings(),
            names,
            g.inputs.iter().map(|s| s.to_string()).collect(),
        )
        .unwrap();
        let names: Vec<&str> = car.parameters().iter().map(|p| p.name.as_str()).collect();
        let values: Vec<f64> = names
            .iter()
            .map(|n| if *n == "l" { 1.7 } else { 0.6 })
            .collect();
        p.set_parameters(&values);
        let pairs: Vec<(&str, f64)> = names.iter().copied().zip(values.iter().copied()).collect();
        let folded = KinematicSystem::from_model(&car.with_params(&pairs).unwrap()).unwrap();
        let (x, u) = ([0.3, -0.2, 0.7, 0.25], [1.3, -0.4]);
        let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
        p.rhs(0.0, &x, &u, &mut a).unwrap();
        folded.rhs(0.0, &x, &u, &mut b).unwrap();
        for (a, b) in a.iter().zip(&b) {
            assert!((a - b).abs() < 1e-14, "{a} vs {b}");
        }
        assert!((a[2] - 1.3 * 0.25f64.tan() / 1.7).abs() < 1e-14);
    }
}
