//! The Coriolis matrix from the Christoffel symbols of the first kind.
//!
//! cᵢⱼₖ = ½(∂Mᵢⱼ/∂qₖ + ∂Mᵢₖ/∂qⱼ − ∂Mⱼₖ/∂qᵢ) and Cᵢⱼ(q, q̇) = Σₖ cᵢⱼₖ q̇ₖ give
//! C q̇ = Ṁq̇ − ½∇(q̇ᵀMq̇), and with this choice Ṁ − 2C is skew-symmetric
//! (Ṁ − 2C = ∂M/∂q · q̇ − 2C has entries Σₖ (∂Mⱼₖ/∂qᵢ − ∂Mᵢₖ/∂qⱼ) q̇ₖ).

use super::accumulate::{Sum, monomial1, monomial2};
use super::euler_lagrange::{MassDerivatives, mass_derivatives};
use kinodyn_sym::normal::Frac;
use kinodyn_sym::normal::convert::{from_expr, to_expr};
use kinodyn_sym::normal::generator::sym_id;
use kinodyn_sym::normal::output::ExprBuilder;
use kinodyn_sym::{Expr, Rational, Symbol};
use std::sync::{Arc, OnceLock};

/// C(q, q̇) of a derivation, built from ∂M/∂q on first use and kept.
///
/// Derefs to the n × n matrix of expressions in normal form, so `&eom.coriolis` reads as
/// `&[Vec<Expr>]`. Deriving M and b does not need C (b comes from the Christoffel
/// symbols directly, `velocity_terms`), and C is the largest output (n² entries, at
/// n = 12 about twice the terms of b), so it is converted only when asked for.
#[derive(Clone)]
pub struct CoriolisMatrix {
    dm: Arc<MassDerivatives>,
    qdot: Vec<Symbol>,
    matrix: OnceLock<Vec<Vec<Expr>>>,
}

impl CoriolisMatrix {
    /// C from `dm[k][i][j]` = ∂Mᵢⱼ/∂qₖ and the velocities.
    pub(crate) fn new(dm: MassDerivatives, qdot: Vec<Symbol>) -> CoriolisMatrix {
        CoriolisMatrix {
            dm: Arc::new(dm),
            qdot,
            matrix: OnceLock::new(),
        }
    }

    /// The matrix Cᵢⱼ = Σₖ cᵢⱼₖ q̇ₖ (built now if not yet).
    pub fn matrix(&self) -> &Vec<Vec<Expr>> {
        self.matrix.get_or_init(|| {
            let mut out = ExprBuilder::new();
            coriolis(&self.dm, &self.qdot)
                .iter()
                .map(|r| r.iter().map(|f| out.frac(f)).collect())
                .collect()
        })
    }
}

impl std::ops::Deref for CoriolisMatrix {
    type Target = Vec<Vec<Expr>>;

    fn deref(&self) -> &Vec<Vec<Expr>> {
        self.matrix()
    }
}

impl std::fmt::Debug for CoriolisMatrix {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.matrix().fmt(f)
    }
}

/// C(q, q̇) (n × n) of a symmetric M(q), Cᵢⱼ = Σₖ cᵢⱼₖ q̇ₖ, in normal form.
///
/// ```
/// use kinodyn::mechanics::coriolis_matrix;
/// use kinodyn_sym::{equivalent, parse, Symbol};
/// let p = |s| parse(s).unwrap();
/// let m = vec![vec![p("m"), p("0")], vec![p("0"), p("m*r^2")]];
/// let q = [Symbol::new("r"), Symbol::new("phi")];
/// let qd = [Symbol::new("r_dot"), Symbol::new("phi_dot")];
/// let c = coriolis_matrix(&m, &q, &qd);
/// assert!(equivalent(&c[0][1], &p("-m*r*phi_dot")));
/// assert!(equivalent(&c[1][0], &p("m*r*phi_dot")));
/// assert!(equivalent(&c[1][1], &p("m*r*r_dot")));
/// ```
pub fn coriolis_matrix(m: &[Vec<Expr>], q: &[Symbol], qdot: &[Symbol]) -> Vec<Vec<Expr>> {
    let mf: Vec<Vec<Frac>> = m
        .iter()
        .map(|r| r.iter().map(from_expr).collect())
        .collect();
    coriolis(&mass_derivatives(&mf, q), qdot)
        .iter()
        .map(|r| r.iter().map(to_expr).collect())
        .collect()
}

/// Cᵢⱼ = Σₖ cᵢⱼₖ q̇ₖ from `dm[k][i][j]` = ∂Mᵢⱼ/∂qₖ.
pub(crate) fn coriolis(dm: &MassDerivatives, qdot: &[Symbol]) -> Vec<Vec<Frac>> {
    let n = qdot.len();
    let ids: Vec<u32> = qdot.iter().map(|&s| sym_id(s)).collect();
    let (half, minus_half) = (Rational::new(1, 2), Rational::new(-1, 2));
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let mut s = Sum::new();
                    for k in 0..n {
                        let mono = monomial1(ids[k]);
                        s.add_term_times(&half, &mono, &dm[k][i][j]);
                        s.add_term_times(&half, &mono, &dm[j][i][k]);
                        s.add_term_times(&minus_half, &mono, &dm[i][j][k]);
                    }
                    s.finish()
                })
                .collect::<Vec<Frac>>()
        })
        .collect()
}

/// C(q, q̇)q̇ (n entries) straight from the Christoffel symbols, using their symmetry
/// cᵢⱼₖ = cᵢₖⱼ:
///
/// (C q̇)ᵢ = Σⱼ (∂Mᵢⱼ/∂qⱼ − ½ ∂Mⱼⱼ/∂qᵢ) q̇ⱼ² + Σ_{j<k} (∂Mᵢⱼ/∂qₖ + ∂Mᵢₖ/∂qⱼ − ∂Mⱼₖ/∂qᵢ) q̇ⱼq̇ₖ,
///
/// which equals Ṁq̇ − ½∇(q̇ᵀMq̇) with about half the additions of forming C first.
pub(crate) fn velocity_terms(dm: &MassDerivatives, qdot: &[Symbol]) -> Vec<Frac> {
    let n = qdot.len();
    let ids: Vec<u32> = qdot.iter().map(|&s| sym_id(s)).collect();
    let (one, minus_one, minus_half) = (Rational::ONE, Rational::int(-1), Rational::new(-1, 2));
    (0..n)
        .map(|i| {
            let mut s = Sum::new();
            for j in 0..n {
                let jj = monomial2(ids[j], ids[j]);
                s.add_term_times(&one, &jj, &dm[j][i][j]);
                s.add_term_times(&minus_half, &jj, &dm[i][j][j]);
                for k in j + 1..n {
                    let jk = monomial2(ids[j], ids[k]);
                    s.add_term_times(&one, &jk, &dm[k][i][j]);
                    s.add_term_times(&one, &jk, &dm[j][i][k]);
                    s.add_term_times(&minus_one, &jk, &dm[i][j][k]);
                }
            }
            s.finish()
        })
        .collect()
}
