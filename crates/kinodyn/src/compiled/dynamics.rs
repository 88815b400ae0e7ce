//! Numeric evaluation of M(q)q̈ + b(q, q̇) = B(q)u and of its control form.

use super::acceleration::{self, AccelerationTape};
use super::backend::{Backend, compile, compile_with_jacobian, current_backend};
use super::cholesky::{self, NotPositiveDefinite};
use super::constants::fold;
use crate::mechanics::{EquationsOfMotion, MechanicsError, equations_of_motion};
use crate::model::Model;
use kinodyn_sym::compile::Workspace;
use kinodyn_sym::{Expr, Symbol, Tape};
use std::cell::RefCell;
use std::sync::{Arc, OnceLock};

/// Compiled M(q), b(q, q̇), B(q), their Jacobians and the energy T + V.
///
/// State x = (q, q̇) (2n), inputs u (m). Parameters are either folded in as
/// constants ([`CompiledDynamics::new`], [`CompiledDynamics::from_model`]) or kept
/// as inputs of the tapes ([`CompiledDynamics::with_parameter_inputs`], then
/// [`CompiledDynamics::set_parameters`]).
///
/// Evaluation allocates nothing: the scratch buffers live inside (so the value is
/// `Send` but not `Sync`; clone it per thread, the tapes are shared). The tape of
/// the Jacobians is compiled on the first call of
/// [`jacobians`](CompiledDynamics::jacobians), so that a simulation, which needs ẋ
/// only, does not pay for it.
///
/// ```
/// use kinodyn::compiled::CompiledDynamics;
/// use kinodyn::model::Model;
/// let arm = CompiledDynamics::from_model(&Model::load("planar_2link").unwrap()).unwrap();
/// let mut xdot = [0.0; 4];
/// arm.xdot(&[0.0, 0.0, 0.0, 0.0], &[0.0, 0.0], &mut xdot).unwrap();
/// assert_eq!(xdot, [0.0; 4]); // hanging down at rest: an equilibrium
/// ```
#[derive(Clone)]
pub struct CompiledDynamics {
    n: usize,
    m: usize,
    parameters: Vec<Symbol>,
    values: Arc<Tape>,
    /// The lower triangle of M, b and the non-constant entries of B, for q̈.
    acceleration: Arc<AccelerationTape>,
    /// Values and ∂/∂x of [M, b, B]: compiled on the first call of
    /// [`jacobians`](Self::jacobians), shared by the clones.
    jacobian: Arc<OnceLock<Tape>>,
    /// [M, b, B] (parameters folded or not), the tape inputs and x, to build
    /// `jacobian` from.
    source: Arc<JacobianSource>,
    energy: Arc<Tape>,
    scratch: RefCell<Scratch>,
}

/// What the Jacobian tape is compiled from.
struct JacobianSource {
    exprs: Vec<Expr>,
    inputs: Vec<Symbol>,
    state: Vec<Symbol>,
    /// The backend the system was built with.
    backend: Backend,
}

#[derive(Clone)]
struct Scratch {
    input: Vec<f64>,
    /// Registers of the values tape (its constants stay loaded).
    ws: Workspace,
    /// Registers of the Jacobian and energy tapes.
    ws_other: Workspace,
    /// Registers and outputs of the acceleration tape.
    accel: acceleration::Buffers,
    vals: Vec<f64>,
    jac: Vec<f64>,
    factor: Vec<f64>,
    rhs: Vec<f64>,
    qdd: Vec<f64>,
    energy: [f64; 2],
}

impl std::fmt::Debug for CompiledDynamics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CompiledDynamics")
            .field("n", &self.n)
            .field("m", &self.m)
            .field("parameters", &self.parameters)
            .finish_non_exhaustive()
    }
}

impl CompiledDynamics {
    /// The model's equations of motion with its current parameter values folded in.
    pub fn from_model(model: &Model) -> Result<CompiledDynamics, MechanicsError> {
        let eom = equations_of_motion(model)?;
        let values = model.parameter_bindings();
        CompiledDynamics::new(&eom, &values)
    }

    /// Compiles `eom` with the symbols of `values` replaced by their values (exact
    /// constants, folded by the compiler). Fails if a symbol other than q, q̇ is left
    /// without a value, or a value is not finite.
    pub fn new(
        eom: &EquationsOfMotion,
        values: &[(Symbol, f64)],
    ) -> Result<CompiledDynamics, MechanicsError> {
        let (exprs, energy) = outputs(eom);
        let exprs = fold(&exprs, values)?;
        let energy = fold(&energy, values)?;
        CompiledDynamics::build(eom, &exprs, &energy, Vec::new(), &[])
    }

    /// Compiles `eom` with `parameters` as inputs of the tapes, set to `values`
    /// (change them with [`CompiledDynamics::set_parameters`]).
    ///
    /// # Panics
    /// If `values` and `parameters` differ in length (programmer misuse).
    pub fn with_parameter_inputs(
        eom: &EquationsOfMotion,
        parameters: &[Symbol],
        values: &[f64],
    ) -> Result<CompiledDynamics, MechanicsError> {
        assert_eq!(parameters.len(), values.len(), "one value per parameter");
        let (exprs, energy) = outputs(eom);
        CompiledDynamics::build(eom, &exprs, &energy, parameters.to_vec(), values)
    }

    fn build(
        eom: &EquationsOfMotion,
        exprs: &[Expr],
        energy: &[Expr],
        parameters: Vec<Symbol>,
        values: &[f64],
    ) -> Result<CompiledDynamics, MechanicsError> {
        let (n, m) = (eom.q.len(), eom.inputs.len());
        let mut state = eom.q.clone();
        state.extend_from_slice(&eom.qdot);
        let mut inputs = state.clone();
        inputs.extend_from_slice(&parameters);
        let values_tape = compile(exprs, &inputs)?;
        let accel = AccelerationTape::new(exprs, &inputs, n, m)?;
        let energy_tape = compile(energy, &inputs)?;
        let mut input = vec![0.0; 2 * n];
        input.extend_from_slice(values);
        let scratch = Scratch {
            input,
            ws: values_tape.workspace(),
            ws_other: Workspace::new(),
            accel: accel.buffers(),
            vals: vec![0.0; values_tape.n_outputs()],
            jac: vec![0.0; exprs.len() * (1 + 2 * n)],
            factor: vec![0.0; n * n],
            rhs: vec![0.0; n],
            qdd: vec![0.0; n],
            energy: [0.0; 2],
        };
        Ok(CompiledDynamics {
            n,
            m,
            parameters,
            values: Arc::new(values_tape),
            acceleration: Arc::new(accel),
            jacobian: Arc::new(OnceLock::new()),
            source: Arc::new(JacobianSource {
                exprs: exprs.to_vec(),
                inputs,
                state,
                backend: current_backend(),
            }),
            energy: Arc::new(energy_tape),
            scratch: RefCell::new(scratch),
        })
    }

    /// The tape computing [M(q) row-major, b(q, q̇), B(q) row-major] from
    /// (q, q̇, parameter inputs).
    pub fn values_tape(&self) -> &Tape {
        &self.values
    }

    /// n, the number of coordinates (the state has 2n entries).
    pub fn n_coordinates(&self) -> usize {
        self.n
    }

    /// m, the number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.m
    }

    /// The parameters that are inputs of the tapes (empty when folded).
    pub fn parameter_symbols(&self) -> &[Symbol] {
        &self.parameters
    }

    /// Sets the values of the parameter inputs, in the order of
    /// [`parameter_symbols`](Self::parameter_symbols).
    ///
    /// # Panics
    /// On a length mismatch (programmer misuse).
    pub fn set_parameters(&mut self, values: &[f64]) {
        assert_eq!(
            values.len(),
            self.parameters.len(),
            "one value per parameter"
        );
        let n = self.n;
        self.scratch.get_mut().input[2 * n..].copy_from_slice(values);
    }

    /// M(q) (n × n row-major, kg or kg m²), b(q, q̇) (n) and B(q) (n × m row-major)
    /// at x = (q, q̇).
    pub fn terms(&self, x: &[f64], mass: &mut [f64], b: &mut [f64], input_matrix: &mut [f64]) {
        let (n, m) = (self.n, self.m);
        let s = &mut *self.scratch.borrow_mut();
        self.eval_values(s, x);
        mass.copy_from_slice(&s.vals[..n * n]);
        b.copy_from_slice(&s.vals[n * n..n * n + n]);
        input_matrix.copy_from_slice(&s.vals[n * n + n..n * n + n + n * m]);
    }

    fn eval_values(&self, s: &mut Scratch, x: &[f64]) {
        assert_eq!(x.len(), 2 * self.n, "state x = (q, q_dot) has 2n entries");
        s.input[..2 * self.n].copy_from_slice(x);
        self.values.eval(&s.input, &mut s.vals, &mut s.ws);
    }

    /// q̈ solving M(q) q̈ = B(q)u − b(q, q̇) by Cholesky, into `qddot` (n).
    ///
    /// For n ≤ 8 the factorisation M = L D Lᵀ runs on the stack at a size fixed at
    /// compile time (unrolled); larger n use the run-time sized [`cholesky`]
    /// routines.
    ///
    /// Fails when M(q) is not positive definite.
    pub fn acceleration(
        &self,
        x: &[f64],
        u: &[f64],
        qddot: &mut [f64],
    ) -> Result<(), NotPositiveDefinite> {
        assert_eq!(x.len(), 2 * self.n, "state x = (q, q_dot) has 2n entries");
        let s = &mut *self.scratch.borrow_mut();
        let parameters = &s.input[2 * self.n..];
        self.acceleration
            .eval(x, parameters, u, qddot, &mut s.accel)
    }

    /// From values [M, b, B] (as laid out by the tapes): factor M into `factor`,
    /// q̈ = M⁻¹(Bu − b) into `qdd` (u = 0 when `None`).
    fn solve_acceleration(
        &self,
        vals: &[f64],
        u: Option<&[f64]>,
        factor: &mut [f64],
        qdd: &mut [f64],
    ) -> Result<(), NotPositiveDefinite> {
        let (n, m) = (self.n, self.m);
        if let Some(u) = u {
            assert_eq!(u.len(), m, "u has m = {m} entries");
        }
        factor.copy_from_slice(&vals[..n * n]);
        cholesky::factor(factor, n)?;
        let (b, bm) = (&vals[n * n..n * n + n], &vals[n * n + n..]);
        for i in 0..n {
            let mut r = -b[i];
            if let Some(u) = u {
                for l in 0..m {
                    r += bm[i * m + l] * u[l];
                }
            }
            qdd[i] = r;
        }
        cholesky::solve(factor, n, qdd);
        Ok(())
    }

    /// ẋ = f(x) + g(x)u = (q̇, M⁻¹(Bu − b)) into `out` (2n).
    ///
    /// Fails when M(q) is not positive definite.
    pub fn xdot(&self, x: &[f64], u: &[f64], out: &mut [f64]) -> Result<(), NotPositiveDefinite> {
        let n = self.n;
        assert_eq!(out.len(), 2 * n, "xdot has 2n entries");
        let (upper, lower) = out.split_at_mut(n);
        upper.copy_from_slice(&x[n..2 * n]);
        self.acceleration(x, u, lower)
    }

    /// f(x) = (q̇, −M⁻¹b) (2n) and g(x) = (0, M⁻¹B) (2n × m row-major).
    pub fn drift_and_input_fields(
        &self,
        x: &[f64],
        f: &mut [f64],
        g: &mut [f64],
    ) -> Result<(), NotPositiveDefinite> {
        let (n, m) = (self.n, self.m);
        assert_eq!(f.len(), 2 * n, "f has 2n entries");
        assert_eq!(g.len(), 2 * n * m, "g is 2n × m");
        let s = &mut *self.scratch.borrow_mut();
        self.eval_values(s, x);
        let vals = std::mem::take(&mut s.vals);
        let r = self.solve_acceleration(&vals, None, &mut s.factor, &mut f[n..]);
        s.vals = vals;
        r?;
        f[..n].copy_from_slice(&x[n..]);
        g.fill(0.0);
        for c in 0..m {
            for i in 0..n {
                s.rhs[i] = s.vals[n * n + n + i * m + c];
            }
            cholesky::solve(&s.factor, n, &mut s.rhs);
            for i in 0..n {
                g[(n + i) * m + c] = s.rhs[i];
            }
        }
        Ok(())
    }

    /// The inverse dynamics τ = M(q)q̈ + b(q, q̇) (n generalised forces) into `tau`.
    pub fn inverse_dynamics(&self, x: &[f64], qddot: &[f64], tau: &mut [f64]) {
        let n = self.n;
        let s = &mut *self.scratch.borrow_mut();
        self.eval_values(s, x);
        for i in 0..n {
            let mut t = s.vals[n * n + i];
            for j in 0..n {
                t += s.vals[i * n + j] * qddot[j];
            }
            tau[i] = t;
        }
    }

    /// The Jacobians of ẋ: ∂ẋ/∂x (2n × 2n) and ∂ẋ/∂u (2n × m), row-major, with
    /// ∂q̈/∂xⱼ = M⁻¹(∂(Bu − b)/∂xⱼ − (∂M/∂xⱼ) q̈) and ∂q̈/∂u = M⁻¹B.
    pub fn jacobians(
        &self,
        x: &[f64],
        u: &[f64],
        dfdx: &mut [f64],
        dfdu: &mut [f64],
    ) -> Result<(), NotPositiveDefinite> {
        let (n, m) = (self.n, self.m);
        let w = 2 * n;
        assert_eq!(dfdx.len(), w * w, "df/dx is 2n × 2n");
        assert_eq!(dfdu.len(), w * m, "df/du is 2n × m");
        assert_eq!(x.len(), w, "state x = (q, q_dot) has 2n entries");
        let s = &mut *self.scratch.borrow_mut();
        s.input[..w].copy_from_slice(x);
        let tape = self.jacobian.get_or_init(|| {
            let JacobianSource {
                exprs,
                inputs,
                state,
                backend,
            } = &*self.source;
            // The values compiled over the same inputs, and the derivatives have no
            // symbols the values lack.
            compile_with_jacobian(exprs, inputs, state, *backend).expect("compiled before")
        });
        tape.eval(&s.input, &mut s.jac, &mut s.ws_other);
        let n_vals = n * n + n + n * m;
        let (vals, d) = s.jac.split_at(n_vals);
        self.solve_acceleration(vals, Some(u), &mut s.factor, &mut s.qdd)?;
        dfdx.fill(0.0);
        dfdu.fill(0.0);
        for i in 0..n {
            dfdx[i * w + n + i] = 1.0;
        }
        // Row r of the value list, column j: d[r * w + j].
        let (b_row, bm_row) = (n * n, n * n + n);
        for j in 0..w {
            for i in 0..n {
                let mut r = -d[(b_row + i) * w + j];
                for l in 0..m {
                    r += d[(bm_row + i * m + l) * w + j] * u[l];
                }
                for l in 0..n {
                    r -= d[(i * n + l) * w + j] * s.qdd[l];
                }
                s.rhs[i] = r;
            }
            cholesky::solve(&s.factor, n, &mut s.rhs);
            for i in 0..n {
                dfdx[(n + i) * w + j] = s.rhs[i];
            }
        }
        for c in 0..m {
            for i in 0..n {
                s.rhs[i] = vals[bm_row + i * m + c];
            }
            cholesky::solve(&s.factor, n, &mut s.rhs);
            for i in 0..n {
                dfdu[(n + i) * m + c] = s.rhs[i];
            }
        }
        Ok(())
    }

    /// (T, V) at x = (q, q̇): kinetic and potential energy (J).
    pub fn energies(&self, x: &[f64]) -> (f64, f64) {
        let s = &mut *self.scratch.borrow_mut();
        assert_eq!(x.len(), 2 * self.n, "state x = (q, q_dot) has 2n entries");
        let parameters = &s.input[2 * self.n..];
        self.energy
            .eval_split(x, parameters, &mut s.energy, &mut s.ws_other);
        (s.energy[0], s.energy[1])
    }

    /// The total energy T + V (J) at x = (q, q̇).
    pub fn energy(&self, x: &[f64]) -> f64 {
        let (t, v) = self.energies(x);
        t + v
    }
}

/// The tape outputs: [M row-major, b, B row-major] and [T, V].
fn outputs(eom: &EquationsOfMotion) -> (Vec<Expr>, Vec<Expr>) {
    let mut e: Vec<Expr> = eom.mass_matrix.iter().flatten().cloned().collect();
    e.extend(eom.b.iter().cloned());
    e.extend(eom.input_matrix.iter().flatten().cloned());
    (e, vec![eom.kinetic_energy.clone(), eom.potential.clone()])
}
