//! The Euler-Lagrange equations M(q)q̈ + b(q, q̇) = B(q)u.
//!
//! With L = T − V, T = ½ q̇ᵀM(q)q̇, the equations d/dt ∂L/∂q̇ − ∂L/∂q = f_ext + Bu
//! read M q̈ + b = B u with
//!
//! b = Ṁq̇ − ½∇_q(q̇ᵀMq̇) + ∇V − f_ext,
//!
//! where (Ṁq̇)ᵢ = Σⱼₖ ∂Mᵢⱼ/∂qₖ q̇ₖ q̇ⱼ and ½∇ᵢ(q̇ᵀMq̇) = ½ Σⱼₖ ∂Mⱼₖ/∂qᵢ q̇ⱼ q̇ₖ: the
//! velocity product terms (Coriolis and centrifugal forces, N or N m).

use super::accumulate::{Sum, monomial2};
use super::derivative::derivative;
use kinodyn_sym::normal::Frac;
use kinodyn_sym::normal::convert::{from_expr, to_expr};
use kinodyn_sym::normal::generator::sym_id;
use kinodyn_sym::{Expr, Rational, Symbol};

/// ∂M/∂q: `d[k][i][j]` = ∂Mᵢⱼ/∂qₖ, for a symmetric M (each derivative computed once).
pub(crate) type MassDerivatives = Vec<Vec<Vec<Frac>>>;

/// ∂Mᵢⱼ/∂qₖ for all i, j, k, using Mᵢⱼ = Mⱼᵢ.
pub(crate) fn mass_derivatives(m: &[Vec<Frac>], q: &[Symbol]) -> MassDerivatives {
    let n = m.len();
    q.iter()
        .map(|&qk| {
            let mut d = vec![vec![Frac::constant(Rational::ZERO); n]; n];
            for i in 0..n {
                for j in i..n {
                    let v = derivative(&m[i][j], qk);
                    d[j][i] = v.clone();
                    d[i][j] = v;
                }
            }
            d
        })
        .collect()
}

/// Ṁq̇ − ½∇_q(q̇ᵀMq̇) from the derivatives of M.
pub(crate) fn velocity_terms(dm: &MassDerivatives, qdot: &[Symbol]) -> Vec<Frac> {
    let n = qdot.len();
    let ids: Vec<u32> = qdot.iter().map(|&s| sym_id(s)).collect();
    let (one, minus_half) = (Rational::ONE, Rational::new(-1, 2));
    (0..n)
        .map(|i| {
            let mut s = Sum::new();
            for j in 0..n {
                for k in 0..n {
                    let mono = monomial2(ids[j], ids[k]);
                    s.add_term_times(&one, &mono, &dm[k][i][j]);
                    s.add_term_times(&minus_half, &mono, &dm[i][j][k]);
                }
            }
            s.finish()
        })
        .collect()
}

/// Ṁq̇ − ½∇_q(q̇ᵀMq̇) (n entries) for a symmetric M(q) (n × n) in the coordinates q
/// with velocities q̇, in normal form. Serves M of a dynamic model and K(q) of a
/// constrained one alike.
///
/// ```
/// use kinodyn::mechanics::velocity_product_terms;
/// use kinodyn_sym::{equivalent, parse, Symbol};
/// let p = |s| parse(s).unwrap();
/// // A point in polar coordinates: M = diag(m, m r²).
/// let m = vec![vec![p("m"), p("0")], vec![p("0"), p("m*r^2")]];
/// let q = [Symbol::new("r"), Symbol::new("phi")];
/// let qd = [Symbol::new("r_dot"), Symbol::new("phi_dot")];
/// let c = velocity_product_terms(&m, &q, &qd);
/// assert!(equivalent(&c[0], &p("-m*r*phi_dot^2")));
/// assert!(equivalent(&c[1], &p("2*m*r*r_dot*phi_dot")));
/// ```
pub fn velocity_product_terms(m: &[Vec<Expr>], q: &[Symbol], qdot: &[Symbol]) -> Vec<Expr> {
    let mf: Vec<Vec<Frac>> = m
        .iter()
        .map(|r| r.iter().map(from_expr).collect())
        .collect();
    velocity_terms(&mass_derivatives(&mf, q), qdot)
        .iter()
        .map(to_expr)
        .collect()
}

/// b = (Ṁq̇ − ½∇(q̇ᵀMq̇)) + ∇V − f_ext, entry by entry.
pub(crate) fn bias(velocity: &[Frac], grad_v: &[Frac], external: &[Frac]) -> Vec<Frac> {
    velocity
        .iter()
        .zip(grad_v)
        .zip(external)
        .map(|((c, g), f)| c.add(g).add(&f.neg()))
        .collect()
}
