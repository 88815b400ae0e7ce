//! Numeric evaluation of a kinematic model q̇ = G(q)v.

use super::CompiledSystemError;
use super::constants::fold;
use crate::derive::kinematics;
use crate::mechanics::MechanicsError;
use crate::model::Model;
use kinodyn_sym::compile::{Workspace, compile, compile_with_jacobian};
use kinodyn_sym::{Expr, Symbol, Tape};
use std::cell::RefCell;
use std::sync::{Arc, OnceLock};

/// Compiled G(q) (n × m) of q̇ = G(q)v, with ∂/∂q; parameters folded in.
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
    /// q̇ = G(q)v with inputs (q, v), for [`xdot`](CompiledKinematics::xdot):
    /// the products with the zero entries of G never run.
    qdot: Arc<Tape>,
    /// G(q) and ∂G/∂q, for the Jacobians: built on first use.
    tape: Arc<OnceLock<Tape>>,
    /// G(q) flattened row-major (parameters folded) and q, to build `tape` from.
    source: Arc<(Vec<Expr>, Vec<Symbol>)>,
    scratch: RefCell<Scratch>,
}

/// One workspace and output buffer per tape (a workspace keeps its tape's
/// constants loaded between calls).
#[derive(Clone)]
struct Scratch {
    qdot: Workspace,
    jacobian: (Workspace, Vec<f64>),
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
        let n = q.len();
        let m = g.first().map_or(0, Vec::len);
        let flat: Vec<Expr> = g.iter().flatten().cloned().collect();
        let flat = fold(&flat, values)?;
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
        let qdot = compile(&qdot, &[q, &v].concat())?;
        let scratch = Scratch {
            qdot: Workspace::new(),
            jacobian: (Workspace::new(), vec![0.0; n * m * (1 + n)]),
        };
        Ok(CompiledKinematics {
            n,
            m,
            qdot: Arc::new(qdot),
            tape: Arc::new(OnceLock::new()),
            source: Arc::new((flat, q.to_vec())),
            scratch: RefCell::new(scratch),
        })
    }

    /// q̇ = G(q)v into `out` (n).
    pub fn xdot(&self, q: &[f64], v: &[f64], out: &mut [f64]) {
        assert_eq!(v.len(), self.m, "v has m = {} entries", self.m);
        let ws = &mut self.scratch.borrow_mut().qdot;
        self.qdot.eval_split(q, v, out, ws);
    }

    /// ∂q̇/∂q (n × n, entries Σ_c ∂G_ic/∂q_j v_c) and ∂q̇/∂v = G (n × m), row-major.
    pub fn jacobians(&self, q: &[f64], v: &[f64], dfdq: &mut [f64], dfdv: &mut [f64]) {
        let (n, m) = (self.n, self.m);
        assert_eq!(dfdq.len(), n * n, "df/dq is n × n");
        assert_eq!(dfdv.len(), n * m, "df/dv is n × m");
        let tape = self.tape.get_or_init(|| {
            let (flat, q) = &*self.source;
            // The values compiled over the same inputs, so the derivatives (whose
            // symbols are among theirs) do too.
            compile_with_jacobian(flat, q, q).expect("the symbols of G are among q")
        });
        let (ws, buf) = &mut self.scratch.borrow_mut().jacobian;
        tape.eval(q, buf, ws);
        let (g, d) = buf.split_at(n * m);
        dfdv.copy_from_slice(g);
        for i in 0..n {
            for j in 0..n {
                dfdq[i * n + j] = (0..m).map(|c| d[(i * m + c) * n + j] * v[c]).sum();
            }
        }
    }
}
