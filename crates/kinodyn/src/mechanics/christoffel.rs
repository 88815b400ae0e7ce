//! The Coriolis matrix from the Christoffel symbols of the first kind.
//!
//! cᵢⱼₖ = ½(∂Mᵢⱼ/∂qₖ + ∂Mᵢₖ/∂qⱼ − ∂Mⱼₖ/∂qᵢ) and Cᵢⱼ(q, q̇) = Σₖ cᵢⱼₖ q̇ₖ give
//! C q̇ = Ṁq̇ − ½∇(q̇ᵀMq̇), and with this choice Ṁ − 2C is skew-symmetric
//! (Ṁ − 2C = ∂M/∂q · q̇ − 2C has entries Σₖ (∂Mⱼₖ/∂qᵢ − ∂Mᵢₖ/∂qⱼ) q̇ₖ).

use super::accumulate::{Sum, monomial1, monomial2};
use super::mass_derivatives::{MassDerivatives, mass_derivatives};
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

/// The entries (a, b) of a symmetric matrix that the stored (i, j), i ≤ j, stands
/// for: one on the diagonal, two off it.
fn placements(i: usize, j: usize) -> impl Iterator<Item = (usize, usize)> {
    std::iter::once((i, j)).chain((i != j).then_some((j, i)))
}

/// Cᵢⱼ = Σₖ cᵢⱼₖ q̇ₖ from the derivatives of M. Each nonzero D = ∂Mₐᵦ/∂q_c enters
/// through the three terms of cᵢⱼₖ, once per placement (p, r) of (a, b):
/// ½D q̇_c into C_pr, ½D q̇_r into C_pc, and −½D q̇_r into C_cp.
pub(crate) fn coriolis(dm: &MassDerivatives, qdot: &[Symbol]) -> Vec<Vec<Frac>> {
    let n = qdot.len();
    let ids: Vec<u32> = qdot.iter().map(|&s| sym_id(s)).collect();
    let (half, minus_half) = (Rational::new(1, 2), Rational::new(-1, 2));
    let mut sums: Vec<Vec<Sum>> = (0..n)
        .map(|_| (0..n).map(|_| Sum::new()).collect())
        .collect();
    for (a, b, c, d) in &dm.entries {
        for (p, r) in placements(*a, *b) {
            sums[p][r].add_term_times(&half, &monomial1(ids[*c]), d);
            sums[p][*c].add_term_times(&half, &monomial1(ids[r]), d);
            sums[*c][p].add_term_times(&minus_half, &monomial1(ids[r]), d);
        }
    }
    sums.into_iter()
        .map(|row| row.into_iter().map(Sum::finish).collect())
        .collect()
}

/// C(q, q̇)q̇ = Ṁq̇ − ½∇(q̇ᵀMq̇) (n entries) straight from the derivatives of M, without
/// forming C: (Ṁq̇)ᵢ = Σⱼₖ ∂Mᵢⱼ/∂qₖ q̇ⱼq̇ₖ and ½∇ᵢ(q̇ᵀMq̇) = ½ Σⱼₖ ∂Mⱼₖ/∂qᵢ q̇ⱼq̇ₖ, so each
/// nonzero D = ∂Mₐᵦ/∂q_c adds D q̇ᵦq̇_c to row a (and D q̇ₐq̇_c to row b when a ≠ b), and
/// −½D q̇ₐq̇ᵦ to row c once per placement of (a, b).
pub(crate) fn velocity_terms(dm: &MassDerivatives, qdot: &[Symbol]) -> Vec<Frac> {
    let n = qdot.len();
    let ids: Vec<u32> = qdot.iter().map(|&s| sym_id(s)).collect();
    let (one, minus_half) = (Rational::ONE, Rational::new(-1, 2));
    let mut sums: Vec<Sum> = (0..n).map(|_| Sum::new()).collect();
    for (a, b, c, d) in &dm.entries {
        for (p, r) in placements(*a, *b) {
            sums[p].add_term_times(&one, &monomial2(ids[r], ids[*c]), d);
            sums[*c].add_term_times(&minus_half, &monomial2(ids[p], ids[r]), d);
        }
    }
    sums.into_iter().map(Sum::finish).collect()
}
