//! Numeric evaluation of a kinematic model q̇ = G(q)v, with the parameters p folded
//! in as constants or kept as tape inputs (q̇ = G(q, p)v, p set per member of a
//! family without compiling again).

use super::CompiledSystemError;
use super::backend::{Backend, compile, compile_with_jacobian, current_backend};
use super::constants::fold;
use crate::derive::kinematics;
use crate::mechanics::MechanicsError;
use crate::model::Model;
use kinodyn_sym::compile::Workspace;
use kinodyn_sym::{Expr, Symbol, Tape};
use std::cell::RefCell;
use std::sync::{Arc, OnceLock};

/// Compiled G(q) (n × m) of q̇ = G(q)v, with ∂/∂q; parameters folded in
/// ([`CompiledKinematics::new`]) or kept as tape inputs
/// ([`CompiledKinematics::with_parameter_inputs`]).
///
/// The tape of ∂G/∂q is compiled on the first call of
/// [`jacobians`](CompiledKinematics::jacobians) (and then shared by the clones), so
/// that a simulation, which needs q̇ only, does not pay for it.
///
/// ```
/// use kinodyn::compiled::CompiledKinematics;
/// use kinodyn::model::Model;
/// let uni = CompiledKinematics::from_model(&Model::load("unicycle").unwrap()).unwrap();
/// let mut qdot = [0.0; 3];
/// uni.xdot(&[0.0, 0.0, 0.0], &[2.0, 0.5], &mut qdot);
/// assert_eq!(qdot, [2.0, 0.0, 0.5]);
/// ```
#[derive(Clone)]
pub struct CompiledKinematics {
    n: usize,
    m: usize,
    /// q̇ = G(q)v with inputs (q, v, p), for [`xdot`](CompiledKinematics::xdot):
    /// the products with the zero entries of G never run.
    qdot: Arc<Tape>,
    /// G(q) and ∂G/∂q, for the Jacobians: built on first use.
    tape: Arc<OnceLock<Tape>>,
    /// G(q) flattened row-major (parameters folded, or not), the inputs (q, p) and
    /// q, to build `tape` from.
    source: Arc<(Vec<Expr>, Vec<Symbol>, Vec<Symbol>)>,
    /// The backend the kinematics were built with, for `tape`.
    backend: Backend,
    /// The values of the parameters that are tape inputs (empty when folded).
    parameters: Vec<f64>,
    scratch: RefCell<Scratch>,
}

/// One workspace and output buffer per tape (a workspace keeps its tape's
/// constants loaded between calls), and the arguments (v, p) of the q̇ tape.
#[derive(Clone)]
struct Scratch {
    qdot: Workspace,
    jacobian: (Workspace, Vec<f64>),
    velocities_and_parameters: Vec<f64>,
}

impl std::fmt::Debug for CompiledKinematics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CompiledKinematics")
            .field("n", &self.n)
            .field("m", &self.m)
            .finish_non_exhaustive()
    }
}

impl CompiledKinematics {
    /// The model's G(q) ([`crate::derive::kinematics()`]: the file's, or derived from
    /// its constraints) with its current parameter values. Fails with
    /// [`CompiledSystemError::Derive`] for a model without one (an unconstrained
    /// dynamic model: [`crate::model::WrongKind`]).
    pub fn from_model(model: &Model) -> Result<CompiledKinematics, CompiledSystemError> {
        let k = kinematics(model)?;
        let values = model.parameter_bindings();
        Ok(CompiledKinematics::new(
            &model.coordinate_symbols(),
            &k.g,
            &values,
        )?)
    }

    /// G(q) (n × m) in the coordinates `q`, with the symbols of `values` folded in.
    pub fn new(
        q: &[Symbol],
        g: &[Vec<Expr>],
        values: &[(Symbol, f64)],
    ) -> Result<CompiledKinematics, MechanicsError> {
        let flat: Vec<Expr> = g.iter().flatten().cloned().collect();
        let flat = fold(&flat, values)?;
        CompiledKinematics::build(q, g, flat, &[])
    }

    /// G(q, p) (n × m) in the coordinates `q`, with the symbols of `parameters` as
    /// inputs of the tapes, set to their values (change them with
    /// [`CompiledKinematics::set_parameters`]).
    ///
    /// ```
    /// use kinodyn::compiled::CompiledKinematics;
    /// use kinodyn::model::Model;
    /// let car = Model::load("car_rwd").unwrap();
    /// let g = kinodyn::derive::kinematics(&car).unwrap().g;
    /// let q = car.coordinate_symbols();
    /// let mut k = CompiledKinematics::with_parameter_inputs(&q, &g, &car.parameter_bindings())
    ///     .unwrap();
    /// k.set_parameters(&[2.0, 0.6]); // l = 2 m, phi_max
    /// let mut qdot = [0.0; 4];
    /// k.xdot(&[0.0, 0.0, 0.0, 0.5], &[1.0, 0.0], &mut qdot);
    /// assert!((qdot[2] - 0.5f64.tan() / 2.0).abs() < 1e-15); // θ̇ = v tan φ / l
    /// ```
    pub fn with_parameter_inputs(
        q: &[Symbol],
        g: &[Vec<Expr>],
        parameters: &[(Symbol, f64)],
    ) -> Result<CompiledKinematics, MechanicsError> {
        let flat: Vec<Expr> = g.iter().flatten().cloned().collect();
        CompiledKinematics::build(q, g, flat, parameters)
    }

    /// Sets the values of the parameter inputs, in the order they were given to
    /// [`CompiledKinematics::with_parameter_inputs`].
    ///
    /// # Panics
    /// On a length mismatch (programmer misuse).
    pub fn set_parameters(&mut self, values: &[f64]) {
        assert_eq!(
            values.len(),
            self.parameters.len(),
            "one value per parameter input"
        );
        self.parameters.copy_from_slice(values);
        let m = self.m;
        self.scratch.get_mut().velocities_and_parameters[m..].copy_from_slice(values);
    }

    /// The tapes of G(q) given flattened (`flat`, row-major), with the symbols of
    /// `parameters` as tape inputs after q (and v).
    fn build(
        q: &[Symbol],
        g: &[Vec<Expr>],
        flat: Vec<Expr>,
        parameters: &[(Symbol, f64)],
    ) -> Result<CompiledKinematics, MechanicsError> {
        let n = q.len();
        let m = g.first().map_or(0, Vec::len);
        let p: Vec<Symbol> = parameters.iter().map(|(s, _)| *s).collect();
        let values: Vec<f64> = parameters.iter().map(|(_, v)| *v).collect();
        // v by names no model file can give a symbol
        let v: Vec<Symbol> = (0..m)
            .map(|c| Symbol::new(&format!("kinodyn#v{c}")))
            .collect();
        let qdot: Vec<Expr> = (0..n)
            .map(|i| {
                Expr::add_all(
                    (0..m).map(|c| Expr::mul_all([flat[i * m + c].clone(), Expr::symbol(v[c])])),
                )
            })
            .collect();
        let qdot = compile(&qdot, &[q, &v, &p].concat())?;
        let mut velocities_and_parameters = vec![0.0; m];
        velocities_and_parameters.extend_from_slice(&values);
        let scratch = Scratch {
            qdot: Workspace::new(),
            jacobian: (Workspace::new(), vec![0.0; n * m * (1 + n)]),
            velocities_and_parameters,
        };
        Ok(CompiledKinematics {
            n,
            m,
            qdot: Arc::new(qdot),
            tape: Arc::new(OnceLock::new()),
            source: Arc::new((flat, [q, &p].concat(), q.to_vec())),
            backend: current_backend(),
            parameters: values,
            scratch: RefCell::new(scratch),
        })
    }

    /// q̇ = G(q)v into `out` (n).
    pub fn xdot(&self, q: &[f64], v: &[f64], out: &mut [f64]) {
        assert_eq!(v.len(), self.m, "v has m = {} entries", self.m);
        let s = &mut *self.scratch.borrow_mut();
        if self.parameters.is_empty() {
            self.qdot.eval_split(q, v, out, &mut s.qdot);
        } else {
            s.velocities_and_parameters[..self.m].copy_from_slice(v);
            self.qdot
                .eval_split(q, &s.velocities_and_parameters, out, &mut s.qdot);
        }
    }

    /// ∂q̇/∂q (n × n, entries Σ_c ∂G_ic/∂q_j v_c) and ∂q̇/∂v = G (n × m), row-major.
    pub fn jacobians(&self, q: &[f64], v: &[f64], dfdq: &mut [f64], dfdv: &mut [f64]) {
        let (n, m) = (self.n, self.m);
        assert_eq!(dfdq.len(), n * n, "df/dq is n × n");
        assert_eq!(dfdv.len(), n * m, "df/dv is n × m");
        let tape = self.tape.get_or_init(|| {
            let (flat, inputs, q) = &*self.source;
            // The values compiled over the same inputs, so the derivatives (whose
            // symbols are among theirs) do too.
            compile_with_jacobian(flat, inputs, q, self.backend)
                .expect("the symbols of G are among q, p")
        });
        let (ws, buf) = &mut self.scratch.borrow_mut().jacobian;
        tape.eval_split(q, &self.parameters, buf, ws);
        let (g, d) = buf.split_at(n * m);
        dfdv.copy_from_slice(g);
        for i in 0..n {
            for j in 0..n {
                dfdq[i * n + j] = (0..m).map(|c| d[(i * m + c) * n + j] * v[c]).sum();
            }
        }
    }
}
