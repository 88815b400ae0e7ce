//! The constrained dynamic model of a nonholonomic dynamic model file, symbolically:
//!
//! K(q)q̈ + n(q, q̇) = A(q)λ + S(q)u,  A(q)ᵀq̇ = 0,  h(q) = 0,
//!
//! with K the file's `mass_matrix`, S its `input_matrix`, and n the Euler-Lagrange
//! terms of [`crate::mechanics`] with the external forces moved to the left
//! (n = K̇q̇ − ½∇(q̇ᵀKq̇) + ∇V − f_ext: the `b` of [`EquationsOfMotion`]).
//!
//! The k constraint rows aᵢᵀ are the Pfaffian rows, then ∇hᵢ for each holonomic
//! constraint hᵢ(q) = 0 ([`crate::constraints::pfaffian`]); a file that gives only G
//! has the n − m rows spanning the null space of Gᵀ. G(q) is the file's (checked:
//! AᵀG = 0 at sample points) or derived from the rows. The pseudo-velocities v are
//! named by `[kinematics] inputs`, else `v1, …, v_m`.
//!
//! From these: the reduced model q̇ = Gv, M v̇ + b = B u with M = GᵀKG,
//! b = GᵀKĠv + Gᵀn, B = GᵀS ([`crate::nonholonomic_reduction::reduce`]), the
//! multipliers λ(q, v, u) ([`ConstrainedDynamics::multipliers`]) and the
//! velocity-product terms (Ȧᵀq̇)ᵢ = q̇ᵀ(∂aᵢ/∂q)q̇ of the acceleration-level constraint
//! Aᵀq̈ + Ȧᵀq̇ = 0 ([`ConstrainedDynamics::adot_qdot`]).
//!
//! ```
//! use kinodyn::constrained_dynamics::ConstrainedDynamics;
//! use kinodyn::model::Model;
//! use kinodyn_sym::{equivalent, parse};
//! let c = ConstrainedDynamics::from_model(&Model::load("unicycle_dynamic").unwrap()).unwrap();
//! // Example 4: M = diag(m, J), b = 0, B = I.
//! assert!(equivalent(&c.reduced.mass_matrix[1][1], &parse("J").unwrap()));
//! assert!(c.reduced.b.iter().all(|b| b.is_zero()));
//! assert_eq!(c.v_names(), ["v", "omega"]);
//! ```

use crate::constraints::feasible_directions::{
    FeasibleDirectionsError, check_feasible_directions, feasible_directions,
};
use crate::constraints::gaussian_elimination::{null_space, to_frac};
use crate::constraints::pfaffian::constraint_rows;
use crate::lie::generic_rank::{SAMPLE_COUNT, SamplePoints};
use crate::mechanics::{EquationsOfMotion, MechanicsError, equations_of_motion};
use crate::model::{Model, ModelKind, WrongKind};
use crate::nonholonomic_reduction::{
    ConstrainedSystem, ReducedModel, ReductionError, multipliers, reduce,
};
use kinodyn_sym::normal::convert::to_expr;
use kinodyn_sym::{Expr, Symbol, diff, normal};
use rustc_hash::FxHashMap;

/// Why the constrained model of a file could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConstrainedDynamicsError {
    /// The model is not a nonholonomic dynamic model (constraints and dynamics).
    #[error(transparent)]
    WrongKind(#[from] WrongKind),
    /// The Euler-Lagrange derivation failed.
    #[error(transparent)]
    Mechanics(#[from] MechanicsError),
    /// The file's G does not fit its constraints.
    #[error("the kinematic model's G does not fit the constraints: {0}")]
    FeasibleDirections(#[from] FeasibleDirectionsError),
    /// The pseudo-acceleration form needs B = GᵀS square and invertible.
    #[error(
        "B(q) = G^T S is {m} x {p} of rank {rank}: the pseudo-accelerations cannot all be realised (det(G^T S) = 0)"
    )]
    InputsNotInvertible {
        /// The generic rank of B.
        rank: usize,
        /// m, its rows (pseudo-velocities).
        m: usize,
        /// p, its columns (inputs).
        p: usize,
    },
    /// The reduction failed (sizes, or a singular matrix).
    #[error(transparent)]
    Reduction(#[from] ReductionError),
}

/// The symbolic constrained model of a file (see the module docs). Sizes: n
/// coordinates, k constraint rows, m = n − k pseudo-velocities, p inputs.
#[derive(Debug, Clone)]
pub struct ConstrainedDynamics {
    /// The model's name.
    pub name: String,
    /// The Euler-Lagrange pieces: `mass_matrix` is K(q) (n × n), `b` is n(q, q̇) − f_ext,
    /// `input_matrix` is S(q) (n × p), with T and V (J).
    pub eom: EquationsOfMotion,
    /// The rows aᵢ(q)ᵀ (k of n entries): Aᵀ.
    pub a: Vec<Vec<Expr>>,
    /// hᵢ(q) for the rows that are holonomic constraints (a = ∇h), `None` for a
    /// Pfaffian row.
    pub h: Vec<Option<Expr>>,
    /// Whether G came from the file (else derived from the rows).
    pub g_given: bool,
    /// The constrained system handed to the reduction (f_ext = 0: it is inside n).
    pub system: ConstrainedSystem,
    /// The reduced model M v̇ + b = B u, with G.
    pub reduced: ReducedModel,
}

impl ConstrainedDynamics {
    /// The constrained model of a nonholonomic dynamic model file.
    pub fn from_model(model: &Model) -> Result<ConstrainedDynamics, ConstrainedDynamicsError> {
        if model.kind() != ModelKind::NonholonomicDynamic {
            return Err(WrongKind::new(
                model,
                "constrained dynamics (from [dynamics] and [constraints], or [kinematics] G)",
                &[ModelKind::NonholonomicDynamic],
            )
            .into());
        }
        let eom = equations_of_motion(model)?;
        let q = eom.q.clone();
        let n = q.len();
        let rows = constraint_rows(model);
        let mut a: Vec<Vec<Expr>> = rows.iter().map(|r| r.a.clone()).collect();
        let mut h: Vec<Option<Expr>> = rows.iter().map(|r| r.h.clone()).collect();
        let (g, g_given) = match model.kinematics_g() {
            Some(g) => {
                if a.is_empty() {
                    let gt: Vec<Vec<Expr>> = (0..g.first().map_or(0, Vec::len))
                        .map(|j| g.iter().map(|r| r[j].clone()).collect())
                        .collect();
                    a = null_space(&to_frac(&gt), n)
                        .iter()
                        .map(|row| row.iter().map(to_expr).collect())
                        .collect();
                    h = vec![None; a.len()];
                } else {
                    let params: FxHashMap<Symbol, f64> = model
                        .parameters()
                        .iter()
                        .map(|p| (p.symbol, p.value))
                        .collect();
                    let points = SamplePoints::new(&q, &params, SAMPLE_COUNT, 0x5eed);
                    check_feasible_directions(&a, g, &points)?;
                }
                (g.to_vec(), true)
            }
            None => (feasible_directions(&a, n), false),
        };
        let m = g.first().map_or(0, Vec::len);
        let v: Vec<Symbol> = match model.kinematics_inputs() {
            Some(names) if names.len() == m => names.iter().map(|s| Symbol::new(s)).collect(),
            _ => (1..=m).map(|j| Symbol::new(&format!("v{j}"))).collect(),
        };
        let system = ConstrainedSystem {
            q: q.clone(),
            qdot: eom.qdot.clone(),
            v,
            inputs: eom.inputs.clone(),
            mass_matrix: eom.mass_matrix.clone(),
            b: eom.b.clone(),
            f_ext: vec![Expr::zero(); n],
            a: a.clone(),
            s: eom.input_matrix.clone(),
            g,
        };
        let reduced = reduce(&system)?;
        Ok(ConstrainedDynamics {
            name: model.name().to_string(),
            eom,
            a,
            h,
            g_given,
            system,
            reduced,
        })
    }

    /// The names of the pseudo-velocities v.
    pub fn v_names(&self) -> Vec<String> {
        self.system.v.iter().map(|s| s.name().to_string()).collect()
    }

    /// n, the number of coordinates.
    pub fn n_coordinates(&self) -> usize {
        self.system.q.len()
    }

    /// k, the number of constraint rows.
    pub fn n_constraints(&self) -> usize {
        self.a.len()
    }

    /// m, the number of pseudo-velocities.
    pub fn n_pseudo_velocities(&self) -> usize {
        self.system.v.len()
    }

    /// (Ȧᵀq̇)ᵢ = q̇ᵀ(∂aᵢ/∂q)q̇ = Σₗ (∂(aᵢᵀq̇)/∂qₗ) q̇ₗ (k entries, in q and q̇): the
    /// velocity-product term of the acceleration-level constraint Aᵀq̈ + Ȧᵀq̇ = 0.
    pub fn adot_qdot(&self) -> Vec<Expr> {
        let qd: Vec<Expr> = self.system.qdot.iter().map(|s| Expr::symbol(*s)).collect();
        self.a
            .iter()
            .map(|ai| {
                let c = Expr::add_all(ai.iter().zip(&qd).map(|(x, y)| x * y));
                normal(&Expr::add_all(
                    self.system
                        .q
                        .iter()
                        .zip(&qd)
                        .map(|(ql, v)| diff(&c, *ql) * v),
                ))
            })
            .collect()
    }

    /// The residuals of the constraints as expressions in q and q̇: aᵢᵀq̇ (k).
    pub fn velocity_residuals(&self) -> Vec<Expr> {
        self.a
            .iter()
            .map(|ai| {
                normal(&Expr::add_all(
                    ai.iter()
                        .zip(&self.system.qdot)
                        .map(|(x, s)| x * Expr::symbol(*s)),
                ))
            })
            .collect()
    }

    /// λ(q, v, u) = (AᵀK⁻¹A)⁻¹[−Ȧᵀq̇ − AᵀK⁻¹(Su − n)] at q̇ = Gv (k entries,
    /// generalised forces per unit of aᵢ), solved fraction-free with no inverse
    /// ([`crate::nonholonomic_reduction::multipliers`]).
    pub fn multipliers(&self) -> Result<Vec<Expr>, ReductionError> {
        multipliers(&self.system)
    }

    /// n(q, q̇) − f_ext at q̇ = G(q)v (n entries): the Euler-Lagrange terms along
    /// the constrained motion, as a function of the reduced state (q, v).
    pub fn n_on_constraints(&self) -> Vec<Expr> {
        let gv: Vec<Expr> = self
            .system
            .g
            .iter()
            .map(|row| {
                Expr::add_all(
                    row.iter()
                        .zip(&self.system.v)
                        .map(|(x, s)| x * Expr::symbol(*s)),
                )
            })
            .collect();
        let map: FxHashMap<Symbol, Expr> = self.system.qdot.iter().copied().zip(gv).collect();
        self.eom
            .b
            .iter()
            .map(|e| normal(&kinodyn_sym::subs(e, &map)))
            .collect()
    }
}
