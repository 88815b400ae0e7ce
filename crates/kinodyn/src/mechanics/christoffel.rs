//! The Coriolis matrix from the Christoffel symbols of the first kind.
//!
//! cᵢⱼₖ = ½(∂Mᵢⱼ/∂qₖ + ∂Mᵢₖ/∂qⱼ − ∂Mⱼₖ/∂qᵢ) and Cᵢⱼ(q, q̇) = Σₖ cᵢⱼₖ q̇ₖ give
//! C q̇ = Ṁq̇ − ½∇(q̇ᵀMq̇), and with this choice Ṁ − 2C is skew-symmetric
//! (Ṁ − 2C = ∂M/∂q · q̇ − 2C has entries Σₖ (∂Mⱼₖ/∂qᵢ − ∂Mᵢₖ/∂qⱼ) q̇ₖ).

use super::accumulate::{Sum, monomial1};
use super::euler_lagrange::{MassDerivatives, mass_derivatives};
use kinodyn_sym::normal::Frac;
use kinodyn_sym::normal::convert::{from_expr, to_expr};
use kinodyn_sym::normal::generator::sym_id;
use kinodyn_sym::{Expr, Rational, Symbol};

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

/// C q̇ (n entries): (C q̇)ᵢ = Σⱼ Cᵢⱼ q̇ⱼ = Ṁq̇ − ½∇(q̇ᵀMq̇).
pub(crate) fn times_velocity(c: &[Vec<Frac>], qdot: &[Symbol]) -> Vec<Frac> {
    let ids: Vec<u32> = qdot.iter().map(|&s| sym_id(s)).collect();
    c.iter()
        .map(|row| {
            let mut s = Sum::new();
            for (cij, &id) in row.iter().zip(&ids) {
                s.add_term_times(&Rational::ONE, &monomial1(id), cij);
            }
            s.finish()
        })
        .collect()
}
