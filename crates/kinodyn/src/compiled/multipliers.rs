//! The multiplier form of a nonholonomic dynamic model, compiled and run:
//!
//! x = (q, q̇) ∈ ℝ²ⁿ,  K(q)q̈ + n(q, q̇) = A(q)λ + S(q)u,
//!
//! (n = K̇q̇ − ½∇(q̇ᵀKq̇) + ∇V − f_ext, the external forces inside) with the k
//! multipliers λ fixed by the constraints at acceleration level, Baumgarte
//! stabilised. For a Pfaffian row, e = aᵢ(q)ᵀq̇ obeys ė + 2α e = 0; for a holonomic
//! row (a = ∇h), c = hᵢ(q) obeys c̈ + 2α ċ + β² c = 0. Both are
//!
//! aᵢᵀq̈ = γᵢ := −q̇ᵀ(∂aᵢ/∂q)q̇ − 2α aᵢᵀq̇ − β² hᵢ(q)   (hᵢ = 0 for a Pfaffian row),
//!
//! and q̈, λ solve the saddle-point system (n + k unknowns, LU with partial pivoting)
//!
//! ⎡ K   −A ⎤ ⎡ q̈ ⎤   ⎡ S u − n ⎤
//! ⎣ Aᵀ   0 ⎦ ⎣ λ  ⎦ = ⎣    γ    ⎦.
//!
//! With α = β = 0 this is the plain index-1 form Aᵀq̈ + Ȧᵀq̇ = 0, whose velocity
//! residual Aᵀq̇ is not corrected and drifts with the integration error; with α > 0
//! it decays at the rate 2α (s⁻¹). The residual reported is max(|aᵢᵀq̇|, |hᵢ(q)|);
//! the energy is E = ½ q̇ᵀKq̇ + V(q) (J). A singular saddle matrix (K not positive
//! definite on the constraints, or dependent rows) is
//! [`SystemError::SingularMassMatrix`]. The Jacobians of ẋ
//! ([`MultiplierSystem::jacobians`]) differentiate the saddle-point system.

mod jacobians;

use super::backend::compile;
use super::constants::fold;
use super::lu;
use super::system::dynamic_state_names;
use crate::constrained_dynamics::{ConstrainedDynamics, ConstrainedDynamicsError};
use crate::mechanics::MechanicsError;
use crate::model::Model;
use crate::sim::{System, SystemError};
use kinodyn_sym::compile::Workspace;
use kinodyn_sym::{Expr, Symbol, Tape};
use std::cell::RefCell;
use std::sync::Arc;

/// The Baumgarte gains: Pfaffian rows ė + 2αe = 0, holonomic rows
/// c̈ + 2αċ + β²c = 0 (α, β in s⁻¹). The default α = β = 10 s⁻¹ is critically
/// damped with a time constant of 0.05 s for the velocity error; [`Baumgarte::OFF`]
/// (α = β = 0) leaves the constraint uncorrected.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Baumgarte {
    /// α (s⁻¹), the damping of the velocity-level error.
    pub alpha: f64,
    /// β (s⁻¹), the stiffness on the position-level error of holonomic rows.
    pub beta: f64,
}

impl Baumgarte {
    /// No stabilisation: Aᵀq̈ + Ȧᵀq̇ = 0 alone.
    pub const OFF: Baumgarte = Baumgarte {
        alpha: 0.0,
        beta: 0.0,
    };

    /// The critically damped gains α = β = `alpha` (s⁻¹).
    pub fn critical(alpha: f64) -> Baumgarte {
        Baumgarte { alpha, beta: alpha }
    }
}

impl Default for Baumgarte {
    fn default() -> Self {
        Baumgarte::critical(10.0)
    }
}

/// K q̈ + n = Aλ + S u with Baumgarte-stabilised constraints, as a [`System`] with
/// state (q, q̇) and inputs u.
///
/// ```
/// use kinodyn::compiled::{Baumgarte, MultiplierSystem};
/// use kinodyn::model::Model;
/// use kinodyn::sim::System;
/// let model = Model::load("unicycle_dynamic").unwrap();
/// let uni = MultiplierSystem::from_model(&model, Baumgarte::default()).unwrap();
/// assert_eq!(uni.state_names(), ["x", "y", "theta", "x_dot", "y_dot", "theta_dot"]);
/// // Driving straight along x at 1 m/s with u = (1, 0): ẍ = u1/m = 1, no side force.
/// let (mut qdd, mut lambda) = ([0.0; 3], [0.0; 1]);
/// uni.solve(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0], &[1.0, 0.0], &mut qdd, &mut lambda).unwrap();
/// assert!((qdd[0] - 1.0).abs() < 1e-14 && qdd[1].abs() < 1e-14 && lambda[0].abs() < 1e-14);
/// ```
#[derive(Clone)]
pub struct MultiplierSystem {
    n: usize,
    p: usize,
    k: usize,
    baumgarte: Baumgarte,
    tape: Arc<Tape>,
    /// The values of the parameters that are tape inputs after (q, q̇) (empty when
    /// they are folded in).
    parameters: Vec<f64>,
    scratch: RefCell<Scratch>,
    lambda: RefCell<Vec<f64>>,
    state_names: Vec<String>,
    input_names: Vec<String>,
}

#[derive(Clone)]
struct Scratch {
    ws: Workspace,
    vals: Vec<f64>,
    saddle: Vec<f64>,
    rhs: Vec<f64>,
    pivots: Vec<usize>,
}

impl std::fmt::Debug for MultiplierSystem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MultiplierSystem")
            .field("n", &self.n)
            .field("p", &self.p)
            .field("k", &self.k)
            .field("baumgarte", &self.baumgarte)
            .finish_non_exhaustive()
    }
}

/// Offsets of the tape outputs [K (n × n), n (n), S (n × p), Aᵀ (k × n), Ȧᵀq̇ (k),
/// h (k), V].
#[derive(Clone, Copy)]
struct Layout {
    nb: usize,
    s: usize,
    a: usize,
    adq: usize,
    h: usize,
    v: usize,
}

impl MultiplierSystem {
    /// The multiplier form of a nonholonomic dynamic model, compiled with its current
    /// parameter values, stabilised with `baumgarte`.
    pub fn from_model(
        model: &Model,
        baumgarte: Baumgarte,
    ) -> Result<MultiplierSystem, ConstrainedDynamicsError> {
        let c = ConstrainedDynamics::from_model(model)?;
        let values = model.parameter_bindings();
        MultiplierSystem::new(&c, &values, baumgarte, dynamic_state_names(model))
    }

    /// Compiles the multiplier form of `c` with the symbols of `values` folded in,
    /// with the 2n `state_names`.
    ///
    /// # Panics
    /// If the number of names is not 2n (programmer misuse).
    pub fn new(
        c: &ConstrainedDynamics,
        values: &[(Symbol, f64)],
        baumgarte: Baumgarte,
        state_names: Vec<String>,
    ) -> Result<MultiplierSystem, ConstrainedDynamicsError> {
        let exprs = fold(&outputs(c), values)?;
        MultiplierSystem::build(c, &exprs, &[], baumgarte, state_names)
    }

    /// Compiles the multiplier form of `c` with the symbols of `parameters` as
    /// inputs of the tape, set to their values (change them with
    /// [`MultiplierSystem::set_parameters`]), with the 2n `state_names`.
    ///
    /// # Panics
    /// If the number of names is not 2n (programmer misuse).
    pub fn with_parameter_inputs(
        c: &ConstrainedDynamics,
        parameters: &[(Symbol, f64)],
        baumgarte: Baumgarte,
        state_names: Vec<String>,
    ) -> Result<MultiplierSystem, ConstrainedDynamicsError> {
        MultiplierSystem::build(c, &outputs(c), parameters, baumgarte, state_names)
    }

    /// Sets the values of the parameter inputs, in the order they were given to
    /// [`MultiplierSystem::with_parameter_inputs`].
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
    }

    fn build(
        c: &ConstrainedDynamics,
        exprs: &[Expr],
        parameters: &[(Symbol, f64)],
        baumgarte: Baumgarte,
        state_names: Vec<String>,
    ) -> Result<MultiplierSystem, ConstrainedDynamicsError> {
        let (n, p, k) = (c.n_coordinates(), c.eom.inputs.len(), c.n_constraints());
        assert_eq!(state_names.len(), 2 * n, "2n state names");
        let mut inputs = c.eom.q.clone();
        inputs.extend_from_slice(&c.eom.qdot);
        inputs.extend(parameters.iter().map(|(s, _)| *s));
        let tape = compile(exprs, &inputs).map_err(MechanicsError::from)?;
        let w = n + k;
        let scratch = Scratch {
            ws: Workspace::new(),
            vals: vec![0.0; tape.n_outputs()],
            saddle: vec![0.0; w * w],
            rhs: vec![0.0; w],
            pivots: vec![0; w],
        };
        Ok(MultiplierSystem {
            n,
            p,
            k,
            baumgarte,
            tape: Arc::new(tape),
            parameters: parameters.iter().map(|(_, v)| *v).collect(),
            scratch: RefCell::new(scratch),
            lambda: RefCell::new(vec![0.0; k]),
            state_names,
            input_names: c.eom.inputs.iter().map(|s| s.name().to_string()).collect(),
        })
    }

    fn layout(&self) -> Layout {
        let (n, p, k) = (self.n, self.p, self.k);
        let nb = n * n;
        let s = nb + n;
        let a = s + n * p;
        let adq = a + k * n;
        let h = adq + k;
        Layout {
            nb,
            s,
            a,
            adq,
            h,
            v: h + k,
        }
    }

    /// n, the number of coordinates (the state has 2n entries).
    pub fn n_coordinates(&self) -> usize {
        self.n
    }

    /// k, the number of constraint rows (and multipliers).
    pub fn n_constraints(&self) -> usize {
        self.k
    }

    /// The Baumgarte gains in use.
    pub fn baumgarte(&self) -> Baumgarte {
        self.baumgarte
    }

    /// Changes the Baumgarte gains.
    pub fn set_baumgarte(&mut self, baumgarte: Baumgarte) {
        self.baumgarte = baumgarte;
    }

    fn eval(&self, s: &mut Scratch, x: &[f64]) {
        assert_eq!(x.len(), 2 * self.n, "state x = (q, q_dot) has 2n entries");
        self.tape
            .eval_split(x, &self.parameters, &mut s.vals, &mut s.ws);
    }

    /// q̈ (n) and λ (k) of the saddle-point system at x = (q, q̇) with inputs u (see
    /// the module docs). Fails with [`SystemError::SingularMassMatrix`] when the
    /// saddle matrix is singular.
    pub fn solve(
        &self,
        x: &[f64],
        u: &[f64],
        qddot: &mut [f64],
        lambda: &mut [f64],
    ) -> Result<(), SystemError> {
        let (n, p, k) = (self.n, self.p, self.k);
        assert_eq!(u.len(), p, "u has p = {p} entries");
        assert_eq!(qddot.len(), n, "q_ddot has n entries");
        assert_eq!(lambda.len(), k, "lambda has k entries");
        let l = self.layout();
        let w = n + k;
        let s = &mut *self.scratch.borrow_mut();
        self.eval(s, x);
        let (vals, saddle, rhs) = (&s.vals, &mut s.saddle, &mut s.rhs);
        saddle.fill(0.0);
        for i in 0..n {
            saddle[i * w..i * w + n].copy_from_slice(&vals[i * n..(i + 1) * n]);
            for j in 0..k {
                let a = vals[l.a + j * n + i];
                saddle[i * w + n + j] = -a;
                saddle[(n + j) * w + i] = a;
            }
            rhs[i] = -vals[l.nb + i] + (0..p).map(|c| vals[l.s + i * p + c] * u[c]).sum::<f64>();
        }
        let qdot = &x[n..];
        let Baumgarte { alpha, beta } = self.baumgarte;
        for j in 0..k {
            let e: f64 = (0..n).map(|i| vals[l.a + j * n + i] * qdot[i]).sum();
            rhs[n + j] = -vals[l.adq + j] - 2.0 * alpha * e - beta * beta * vals[l.h + j];
        }
        lu::factor(saddle, w, &mut s.pivots).map_err(|_| SystemError::SingularMassMatrix)?;
        lu::solve(saddle, w, &s.pivots, rhs);
        qddot.copy_from_slice(&rhs[..n]);
        lambda.copy_from_slice(&rhs[n..]);
        Ok(())
    }

    /// K(q) (n × n row-major), n(q, q̇) − f_ext (n), S(q) (n × p row-major) and the
    /// constraint rows Aᵀ (k × n row-major) at x = (q, q̇).
    pub fn terms(
        &self,
        x: &[f64],
        k_mat: &mut [f64],
        nb: &mut [f64],
        s_mat: &mut [f64],
        a_t: &mut [f64],
    ) {
        let l = self.layout();
        let s = &mut *self.scratch.borrow_mut();
        self.eval(s, x);
        k_mat.copy_from_slice(&s.vals[..l.nb]);
        nb.copy_from_slice(&s.vals[l.nb..l.s]);
        s_mat.copy_from_slice(&s.vals[l.s..l.a]);
        a_t.copy_from_slice(&s.vals[l.a..l.adq]);
    }

    /// max(|aᵢ(q)ᵀq̇|, |hᵢ(q)|) over the constraint rows (0 with none).
    pub fn residual(&self, x: &[f64]) -> f64 {
        let (n, k) = (self.n, self.k);
        let l = self.layout();
        let s = &mut *self.scratch.borrow_mut();
        self.eval(s, x);
        let qdot = &x[n..];
        (0..k).fold(0.0f64, |worst, j| {
            let e: f64 = (0..n).map(|i| s.vals[l.a + j * n + i] * qdot[i]).sum();
            worst.max(e.abs()).max(s.vals[l.h + j].abs())
        })
    }

    /// (T, V) at x = (q, q̇): T = ½ q̇ᵀK(q)q̇ and V(q) (J).
    pub fn energies(&self, x: &[f64]) -> (f64, f64) {
        let n = self.n;
        let l = self.layout();
        let s = &mut *self.scratch.borrow_mut();
        self.eval(s, x);
        let qd = &x[n..];
        let mut t = 0.0;
        for i in 0..n {
            for j in 0..n {
                t += qd[i] * s.vals[i * n + j] * qd[j];
            }
        }
        (0.5 * t, s.vals[l.v])
    }
}

/// The tape outputs [K (n × n), n (n), S (n × p), Aᵀ (k × n), Ȧᵀq̇ (k), h (k), V]
/// of the multiplier form of `c`, in the order of `Layout`.
fn outputs(c: &ConstrainedDynamics) -> Vec<Expr> {
    let mut exprs: Vec<Expr> = c.eom.mass_matrix.iter().flatten().cloned().collect();
    exprs.extend(c.eom.b.iter().cloned());
    exprs.extend(c.eom.input_matrix.iter().flatten().cloned());
    exprs.extend(c.a.iter().flatten().cloned());
    exprs.extend(c.adot_qdot());
    exprs.extend(c.h.iter().map(|h| h.clone().unwrap_or_else(Expr::zero)));
    exprs.push(c.eom.potential.clone());
    exprs
}

impl System for MultiplierSystem {
    fn dim(&self) -> usize {
        2 * self.n
    }
    fn n_inputs(&self) -> usize {
        self.p
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), SystemError> {
        let n = self.n;
        let (upper, lower) = dx.split_at_mut(n);
        upper.copy_from_slice(&x[n..]);
        self.solve(x, u, lower, &mut self.lambda.borrow_mut())
    }
    fn energy(&self, x: &[f64]) -> Option<f64> {
        let (t, v) = self.energies(x);
        Some(t + v)
    }
    fn constraint_residual(&self, x: &[f64]) -> Option<f64> {
        Some(self.residual(x))
    }
    fn state_names(&self) -> Vec<String> {
        self.state_names.clone()
    }
    fn input_names(&self) -> Vec<String> {
        self.input_names.clone()
    }
}
