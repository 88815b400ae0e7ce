//! A kinematic model q̇ = G(q, p)v whose parameters p stay inputs of the compiled
//! tape, so that a batch sets each run's draw of p without compiling again.

use kinodyn::mechanics::MechanicsError;
use kinodyn::model::Model;
use kinodyn::sim::{System, SystemError};
use kinodyn_sym::compile::Workspace;
use kinodyn_sym::{Symbol, Tape, compile};
use std::cell::RefCell;
use std::sync::Arc;

/// q̇ = G(q, p)v: G (n × m) compiled with inputs (q, p).
#[derive(Debug, Clone)]
pub struct ParametricKinematics {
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

impl ParametricKinematics {
    /// The model's G(q, p) with every parameter p a tape input, set to its current
    /// value. Fails when the model gives no G.
    pub fn from_model(model: &Model) -> Result<ParametricKinematics, MechanicsError> {
        let g = model
            .kinematics_g()
            .ok_or_else(|| MechanicsError::NoKinematics(model.name().to_string()))?;
        let n = model.coordinates().len();
        let m = g.first().map_or(0, Vec::len);
        let flat: Vec<_> = g.iter().flatten().cloned().collect();
        let mut inputs: Vec<Symbol> = model.coordinate_symbols();
        inputs.extend(model.parameters().iter().map(|p| p.symbol));
        let tape = compile(&flat, &inputs)?;
        let mut args = vec![0.0; n];
        args.extend(model.parameters().iter().map(|p| p.value));
        let input_names = match model.kinematics_inputs() {
            Some(names) => names.to_vec(),
            None => (1..=m).map(|i| format!("v{i}")).collect(),
        };
        Ok(ParametricKinematics {
            n,
            m,
            scratch: RefCell::new(Scratch {
                args,
                g: vec![0.0; tape.n_outputs()],
                ws: tape.workspace(),
            }),
            tape: Arc::new(tape),
            state_names: model
                .coordinate_names()
                .iter()
                .map(|s| s.to_string())
                .collect(),
            input_names,
        })
    }

    /// Sets the parameter values p, in the model's parameter order.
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

impl System for ParametricKinematics {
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
    use kinodyn::compiled::KinematicSystem;

    /// With its parameters set, the parametric G equals the one compiled with them
    /// folded in (the car's wheelbase l enters θ̇ = v tan φ / l).
    #[test]
    fn agrees_with_the_folded_model() {
        let car = Model::load("car_rwd").unwrap();
        let mut p = ParametricKinematics::from_model(&car).unwrap();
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
