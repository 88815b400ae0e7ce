//! The reduced model of a nonholonomic dynamic model, compiled and run:
//!
//! x = (q, v) ∈ ℝⁿ⁺ᵐ,  q̇ = G(q)v,  v̇ = M(q)⁻¹(B(q)u − b(q, v)),
//!
//! with M = GᵀKG (m × m), b = GᵀKĠv + Gᵀn (m), B = GᵀS (m × p) from
//! [`crate::nonholonomic_reduction`], M factored by Cholesky. The constraints hold
//! by construction: A(q)ᵀq̇ = AᵀGv = 0 identically, and the residual
//! max(|A(q)ᵀG(q)v|ᵢ, |hᵢ(q)|) is reported as a check (rounding, and for
//! holonomic rows the integration error of h(q)). The energy is
//! E = ½ vᵀM(q)v + V(q) (J), conserved when u = 0 and the model has no forces;
//! otherwise dE/dt = vᵀB u.
//!
//! The parameters are folded in as constants ([`ReducedSystem::new`]) or kept as
//! inputs of the tape ([`ReducedSystem::with_parameter_inputs`], set by
//! [`ReducedSystem::set_parameters`]), for the members of a family.
//!
//! - [`ReducedSystem`]: the inputs are u; its Jacobians ∂ẋ/∂x, ∂ẋ/∂u by
//!   forward-mode differentiation of the tape ([`ReducedSystem::jacobians`]).
//! - [`PseudoAccelerationSystem`]: the inputs are the pseudo-accelerations a = v̇,
//!   ẋ = (G(q)v, 0) + (0, Iₘ)a, realised by u = B⁻¹(M a + b) when det(GᵀS) ≠ 0
//!   ([`ReducedSystem::input_for_pseudo_acceleration`]).

mod jacobians;

use super::backend::compile;
use super::cholesky::{self, NotPositiveDefinite};
use super::constants::fold;
use super::lu::{self, Singular};
use crate::constrained_dynamics::{ConstrainedDynamics, ConstrainedDynamicsError};
use crate::lie::generic_rank::{SAMPLE_COUNT, SamplePoints};
use crate::mechanics::MechanicsError;
use crate::model::Model;
use crate::nonholonomic_reduction::{ReductionError, input_condition, pseudo_acceleration_symbols};
use crate::sim::{System, SystemError};
use kinodyn_sym::compile::Workspace;
use kinodyn_sym::{Expr, Symbol, Tape};
use std::cell::RefCell;
use std::sync::Arc;

/// The reduced model M(q)v̇ + b(q, v) = B(q)u with q̇ = G(q)v, as a [`System`] with
/// state (q, v) and inputs u.
///
/// ```
/// use kinodyn::compiled::ReducedSystem;
/// use kinodyn::model::Model;
/// use kinodyn::sim::System;
/// let uni = ReducedSystem::from_model(&Model::load("unicycle_dynamic").unwrap()).unwrap();
/// assert_eq!(uni.state_names(), ["x", "y", "theta", "v", "omega"]);
/// let mut dx = [0.0; 5];
/// uni.rhs(0.0, &[0.0, 0.0, 0.0, 2.0, 0.0], &[1.0, 0.5], &mut dx).unwrap();
/// // M = diag(m, J) = diag(1, 0.1), b = 0, B = I: v̇ = u1/m, ω̇ = u2/J.
/// let want = [2.0, 0.0, 0.0, 1.0, 5.0];
/// assert!(dx.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-14));
/// ```
#[derive(Clone)]
pub struct ReducedSystem {
    n: usize,
    m: usize,
    p: usize,
    k: usize,
    tape: Arc<Tape>,
    /// The values of the parameters that are tape inputs after (q, v) (empty when
    /// they are folded in).
    parameters: Vec<f64>,
    scratch: RefCell<Scratch>,
    state_names: Vec<String>,
    input_names: Vec<String>,
}

#[derive(Clone)]
struct Scratch {
    ws: Workspace,
    vals: Vec<f64>,
    factor: Vec<f64>,
    rhs: Vec<f64>,
    pivots: Vec<usize>,
    qdot: Vec<f64>,
}

impl std::fmt::Debug for ReducedSystem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ReducedSystem")
            .field("n", &self.n)
            .field("m", &self.m)
            .field("p", &self.p)
            .field("k", &self.k)
            .field("state_names", &self.state_names)
            .finish_non_exhaustive()
    }
}

/// Offsets of the tape outputs [M (m × m), b (m), B (m × p), G (n × m), Aᵀ (k × n),
/// h (k), V].
#[derive(Clone, Copy)]
struct Layout {
    b: usize,
    bm: usize,
    g: usize,
    a: usize,
    h: usize,
    v: usize,
}

impl ReducedSystem {
    /// The reduced model of a nonholonomic dynamic model, compiled with its current
    /// parameter values.
    pub fn from_model(model: &Model) -> Result<ReducedSystem, ConstrainedDynamicsError> {
        let c = ConstrainedDynamics::from_model(model)?;
        let values = model.parameter_bindings();
        ReducedSystem::new(&c, &values)
    }

    /// Compiles the reduced model of `c` with the symbols of `values` folded in as
    /// constants. Fails when a symbol other than q, v is left without a value.
    pub fn new(
        c: &ConstrainedDynamics,
        values: &[(Symbol, f64)],
    ) -> Result<ReducedSystem, ConstrainedDynamicsError> {
        let exprs = fold(&outputs(c), values)?;
        ReducedSystem::build(c, &exprs, &[])
    }

    /// Compiles the reduced model of `c` with the symbols of `parameters` as
    /// inputs of the tape, set to their values (change them with
    /// [`ReducedSystem::set_parameters`]: a system per parameter set without
    /// compiling again). Fails when a symbol other than q, v and these is left.
    ///
    /// ```
    /// use kinodyn::compiled::ReducedSystem;
    /// use kinodyn::constrained_dynamics::ConstrainedDynamics;
    /// use kinodyn::model::Model;
    /// use kinodyn::sim::System;
    /// let model = Model::load("unicycle_dynamic").unwrap();
    /// let c = ConstrainedDynamics::from_model(&model).unwrap();
    /// let mut uni = ReducedSystem::with_parameter_inputs(&c, &model.parameter_bindings()).unwrap();
    /// uni.set_parameters(&[2.0, 0.5]); // m = 2 kg, J = 0.5 kg m²
    /// let mut dx = [0.0; 5];
    /// uni.rhs(0.0, &[0.0, 0.0, 0.0, 1.0, 0.0], &[1.0, 1.0], &mut dx).unwrap();
    /// assert!((dx[3] - 0.5).abs() < 1e-15 && (dx[4] - 2.0).abs() < 1e-15); // u/m, u/J
    /// ```
    pub fn with_parameter_inputs(
        c: &ConstrainedDynamics,
        parameters: &[(Symbol, f64)],
    ) -> Result<ReducedSystem, ConstrainedDynamicsError> {
        ReducedSystem::build(c, &outputs(c), parameters)
    }

    /// Sets the values of the parameter inputs, in the order they were given to
    /// [`ReducedSystem::with_parameter_inputs`].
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
    ) -> Result<ReducedSystem, ConstrainedDynamicsError> {
        let r = &c.reduced;
        let (n, m, p, k) = (
            c.n_coordinates(),
            c.n_pseudo_velocities(),
            r.inputs.len(),
            c.n_constraints(),
        );
        let mut inputs = r.q.clone();
        inputs.extend_from_slice(&r.v);
        inputs.extend(parameters.iter().map(|(s, _)| *s));
        let tape = compile(exprs, &inputs).map_err(MechanicsError::from)?;
        let scratch = Scratch {
            ws: Workspace::new(),
            vals: vec![0.0; tape.n_outputs()],
            factor: vec![0.0; m * m],
            rhs: vec![0.0; m],
            pivots: vec![0; m],
            qdot: vec![0.0; n],
        };
        let mut state_names: Vec<String> = r.q.iter().map(|s| s.name().to_string()).collect();
        state_names.extend(c.v_names());
        Ok(ReducedSystem {
            n,
            m,
            p,
            k,
            tape: Arc::new(tape),
            parameters: parameters.iter().map(|(_, v)| *v).collect(),
            scratch: RefCell::new(scratch),
            state_names,
            input_names: r.inputs.iter().map(|s| s.name().to_string()).collect(),
        })
    }

    fn layout(&self) -> Layout {
        let (n, m, p, k) = (self.n, self.m, self.p, self.k);
        let b = m * m;
        let bm = b + m;
        let g = bm + m * p;
        let a = g + n * m;
        let h = a + k * n;
        Layout {
            b,
            bm,
            g,
            a,
            h,
            v: h + k,
        }
    }

    /// n, the number of coordinates.
    pub fn n_coordinates(&self) -> usize {
        self.n
    }

    /// m, the number of pseudo-velocities (the state has n + m entries).
    pub fn n_pseudo_velocities(&self) -> usize {
        self.m
    }

    /// k, the number of constraint rows.
    pub fn n_constraints(&self) -> usize {
        self.k
    }

    fn eval(&self, s: &mut Scratch, x: &[f64]) {
        assert_eq!(
            x.len(),
            self.n + self.m,
            "state x = (q, v) has n + m entries"
        );
        self.tape
            .eval_split(x, &self.parameters, &mut s.vals, &mut s.ws);
    }

    /// M(q) (m × m row-major, kg or kg m²), b(q, v) (m) and B(q) (m × p row-major)
    /// at x = (q, v).
    pub fn terms(&self, x: &[f64], mass: &mut [f64], b: &mut [f64], input_matrix: &mut [f64]) {
        let l = self.layout();
        let s = &mut *self.scratch.borrow_mut();
        self.eval(s, x);
        mass.copy_from_slice(&s.vals[..l.b]);
        b.copy_from_slice(&s.vals[l.b..l.bm]);
        input_matrix.copy_from_slice(&s.vals[l.bm..l.g]);
    }

    /// G(q)v (n) at x = (q, v): q̇ along the constrained motion.
    pub fn qdot(&self, x: &[f64], qdot: &mut [f64]) {
        let l = self.layout();
        let s = &mut *self.scratch.borrow_mut();
        self.eval(s, x);
        self.gv(&s.vals, l, x, qdot);
    }

    fn gv(&self, vals: &[f64], l: Layout, x: &[f64], out: &mut [f64]) {
        let (n, m) = (self.n, self.m);
        let v = &x[n..];
        for i in 0..n {
            out[i] = (0..m).map(|j| vals[l.g + i * m + j] * v[j]).sum();
        }
    }

    /// ẋ = (G(q)v, M⁻¹(Bu − b)) into `out` (n + m). Fails when M(q) is not positive
    /// definite.
    pub fn xdot(&self, x: &[f64], u: &[f64], out: &mut [f64]) -> Result<(), NotPositiveDefinite> {
        let (n, m, p) = (self.n, self.m, self.p);
        assert_eq!(u.len(), p, "u has p = {p} entries");
        assert_eq!(out.len(), n + m, "xdot has n + m entries");
        let l = self.layout();
        let s = &mut *self.scratch.borrow_mut();
        self.eval(s, x);
        self.gv(&s.vals, l, x, &mut out[..n]);
        s.factor.copy_from_slice(&s.vals[..l.b]);
        cholesky::factor(&mut s.factor, m)?;
        for i in 0..m {
            out[n + i] =
                -s.vals[l.b + i] + (0..p).map(|j| s.vals[l.bm + i * p + j] * u[j]).sum::<f64>();
        }
        cholesky::solve(&s.factor, m, &mut out[n..]);
        Ok(())
    }

    /// f(x) = (G(q)v, −M⁻¹b) (n + m) and g(x) = (0, M⁻¹B) ((n + m) × p row-major)
    /// of ẋ = f(x) + g(x)u.
    pub fn drift_and_input_fields(
        &self,
        x: &[f64],
        f: &mut [f64],
        g: &mut [f64],
    ) -> Result<(), NotPositiveDefinite> {
        let (n, m, p) = (self.n, self.m, self.p);
        assert_eq!(f.len(), n + m, "f has n + m entries");
        assert_eq!(g.len(), (n + m) * p, "g is (n + m) × p");
        let l = self.layout();
        let s = &mut *self.scratch.borrow_mut();
        self.eval(s, x);
        self.gv(&s.vals, l, x, &mut f[..n]);
        s.factor.copy_from_slice(&s.vals[..l.b]);
        cholesky::factor(&mut s.factor, m)?;
        for i in 0..m {
            f[n + i] = -s.vals[l.b + i];
        }
        cholesky::solve(&s.factor, m, &mut f[n..]);
        g.fill(0.0);
        for c in 0..p {
            for i in 0..m {
                s.rhs[i] = s.vals[l.bm + i * p + c];
            }
            cholesky::solve(&s.factor, m, &mut s.rhs);
            for i in 0..m {
                g[(n + i) * p + c] = s.rhs[i];
            }
        }
        Ok(())
    }

    /// u = B(q)⁻¹(M(q)a + b(q, v)) (p = m entries) into `u`: the input that produces
    /// the pseudo-accelerations v̇ = a. Fails when B = GᵀS is singular at x (or not
    /// square: then the pivot reported is m).
    pub fn input_for_pseudo_acceleration(
        &self,
        x: &[f64],
        a: &[f64],
        u: &mut [f64],
    ) -> Result<(), Singular> {
        let (m, p) = (self.m, self.p);
        assert_eq!(a.len(), m, "a has m = {m} entries");
        assert_eq!(u.len(), p, "u has p = {p} entries");
        if p != m {
            return Err(Singular {
                pivot: m.min(p),
                value: 0.0,
            });
        }
        let l = self.layout();
        let s = &mut *self.scratch.borrow_mut();
        self.eval(s, x);
        for i in 0..m {
            u[i] = s.vals[l.b + i] + (0..m).map(|j| s.vals[i * m + j] * a[j]).sum::<f64>();
        }
        s.factor.copy_from_slice(&s.vals[l.bm..l.g]);
        lu::factor(&mut s.factor, m, &mut s.pivots)?;
        lu::solve(&s.factor, m, &s.pivots, u);
        Ok(())
    }

    /// max(|aᵢ(q)ᵀG(q)v|, |hᵢ(q)|) over the constraint rows at x = (q, v) (0 with none).
    pub fn residual(&self, x: &[f64]) -> f64 {
        let (n, k) = (self.n, self.k);
        let l = self.layout();
        let s = &mut *self.scratch.borrow_mut();
        self.eval(s, x);
        let mut qdot = std::mem::take(&mut s.qdot);
        self.gv(&s.vals, l, x, &mut qdot);
        let mut worst = 0.0f64;
        for i in 0..k {
            let e: f64 = (0..n).map(|j| s.vals[l.a + i * n + j] * qdot[j]).sum();
            worst = worst.max(e.abs()).max(s.vals[l.h + i].abs());
        }
        s.qdot = qdot;
        worst
    }

    /// (T, V) at x = (q, v): T = ½ vᵀM(q)v and V(q) (J).
    pub fn energies(&self, x: &[f64]) -> (f64, f64) {
        let (n, m) = (self.n, self.m);
        let l = self.layout();
        let s = &mut *self.scratch.borrow_mut();
        self.eval(s, x);
        let v = &x[n..];
        let mut t = 0.0;
        for i in 0..m {
            for j in 0..m {
                t += v[i] * s.vals[i * m + j] * v[j];
            }
        }
        (0.5 * t, s.vals[l.v])
    }
}

/// The tape outputs [M (m × m), b (m), B (m × p), G (n × m), Aᵀ (k × n), h (k), V]
/// of the reduced model of `c`, in the order of `Layout`.
fn outputs(c: &ConstrainedDynamics) -> Vec<Expr> {
    let r = &c.reduced;
    let mut exprs: Vec<Expr> = r.mass_matrix.iter().flatten().cloned().collect();
    exprs.extend(r.b.iter().cloned());
    exprs.extend(r.input_matrix.iter().flatten().cloned());
    exprs.extend(r.g.iter().flatten().cloned());
    exprs.extend(c.a.iter().flatten().cloned());
    exprs.extend(c.h.iter().map(|h| h.clone().unwrap_or_else(Expr::zero)));
    exprs.push(c.eom.potential.clone());
    exprs
}

impl System for ReducedSystem {
    fn dim(&self) -> usize {
        self.n + self.m
    }
    fn n_inputs(&self) -> usize {
        self.p
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), SystemError> {
        self.xdot(x, u, dx)
            .map_err(|_| SystemError::SingularMassMatrix)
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

/// The pseudo-acceleration form of a reduced model: x = (q, v),
/// ẋ = (G(q)v, 0) + (0, Iₘ)a, the inputs being a = v̇ (named `<v>_dot`). The input u
/// that realises a is [`PseudoAccelerationSystem::realising_input`],
/// u = B⁻¹(M a + b).
///
/// ```
/// use kinodyn::compiled::PseudoAccelerationSystem;
/// use kinodyn::model::Model;
/// use kinodyn::sim::System;
/// let uni = PseudoAccelerationSystem::from_model(&Model::load("unicycle_dynamic").unwrap()).unwrap();
/// assert_eq!(uni.input_names(), ["v_dot", "omega_dot"]);
/// let mut u = [0.0; 2];
/// uni.realising_input(&[0.0, 0.0, 0.0, 1.0, 0.0], &[2.0, 3.0], &mut u).unwrap();
/// assert!((u[0] - 2.0).abs() < 1e-15 && (u[1] - 0.3).abs() < 1e-15); // u = (m a1, J a2)
/// ```
#[derive(Debug, Clone)]
pub struct PseudoAccelerationSystem {
    reduced: ReducedSystem,
    input_names: Vec<String>,
}

impl PseudoAccelerationSystem {
    /// The pseudo-acceleration form of a nonholonomic dynamic model, its parameters
    /// folded in; fails unless B = GᵀS is square and of full rank at generic points
    /// (det(GᵀS) ≠ 0).
    pub fn from_model(model: &Model) -> Result<PseudoAccelerationSystem, ConstrainedDynamicsError> {
        PseudoAccelerationSystem::compile(model, false)
    }

    /// The pseudo-acceleration form with the parameters p as tape inputs of its
    /// reduced model ([`ReducedSystem::with_parameter_inputs`]), set to their
    /// current values (change them with [`PseudoAccelerationSystem::set_parameters`]).
    /// det(GᵀS) ≠ 0 is checked at generic points with p at these values; at other p,
    /// ẋ = (G(q)v, a) holds whatever B, and only the realising input needs B⁻¹.
    pub fn with_parameter_inputs(
        model: &Model,
    ) -> Result<PseudoAccelerationSystem, ConstrainedDynamicsError> {
        PseudoAccelerationSystem::compile(model, true)
    }

    /// Sets the values of the parameter inputs, one per parameter of the model in
    /// file order.
    ///
    /// # Panics
    /// On a length mismatch (programmer misuse).
    pub fn set_parameters(&mut self, values: &[f64]) {
        self.reduced.set_parameters(values);
    }

    fn compile(
        model: &Model,
        parameter_inputs: bool,
    ) -> Result<PseudoAccelerationSystem, ConstrainedDynamicsError> {
        let c = ConstrainedDynamics::from_model(model)?;
        let values = model.parameter_bindings();
        let fixed = values.iter().copied().collect();
        let mut vars = c.reduced.q.clone();
        vars.extend_from_slice(&c.reduced.v);
        let points = SamplePoints::new(&vars, &fixed, SAMPLE_COUNT, 0x5eed);
        let cond = input_condition(&c.reduced, &points).map_err(ReductionError::from)?;
        if !cond.invertible {
            return Err(ConstrainedDynamicsError::InputsNotInvertible {
                rank: cond.rank,
                m: cond.m,
                p: c.reduced.inputs.len(),
            });
        }
        let input_names = pseudo_acceleration_symbols(&c.reduced.v)
            .iter()
            .map(|s| s.name().to_string())
            .collect();
        let reduced = if parameter_inputs {
            ReducedSystem::with_parameter_inputs(&c, &values)?
        } else {
            ReducedSystem::new(&c, &values)?
        };
        Ok(PseudoAccelerationSystem {
            reduced,
            input_names,
        })
    }

    /// The reduced model inside.
    pub fn reduced(&self) -> &ReducedSystem {
        &self.reduced
    }

    /// u = B⁻¹(M a + b) at x: the input of the reduced model that gives v̇ = a.
    pub fn realising_input(&self, x: &[f64], a: &[f64], u: &mut [f64]) -> Result<(), Singular> {
        self.reduced.input_for_pseudo_acceleration(x, a, u)
    }
}

impl System for PseudoAccelerationSystem {
    fn dim(&self) -> usize {
        self.reduced.dim()
    }
    fn n_inputs(&self) -> usize {
        self.reduced.m
    }
    fn rhs(&self, _t: f64, x: &[f64], a: &[f64], dx: &mut [f64]) -> Result<(), SystemError> {
        let n = self.reduced.n;
        self.reduced.qdot(x, &mut dx[..n]);
        dx[n..].copy_from_slice(a);
        Ok(())
    }
    fn energy(&self, x: &[f64]) -> Option<f64> {
        self.reduced.energy(x)
    }
    fn constraint_residual(&self, x: &[f64]) -> Option<f64> {
        Some(self.reduced.residual(x))
    }
    fn state_names(&self) -> Vec<String> {
        self.reduced.state_names.clone()
    }
    fn input_names(&self) -> Vec<String> {
        self.input_names.clone()
    }
}
