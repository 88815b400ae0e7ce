//! The Euler-Lagrange equations M(q)q̈ + b(q, q̇) = B(q)u.
//!
//! With L = T − V, T = ½ q̇ᵀM(q)q̇, the equations d/dt ∂L/∂q̇ − ∂L/∂q = f_ext + Bu
//! read M q̈ + b = B u with
//!
//! b = Ṁq̇ − ½∇_q(q̇ᵀMq̇) + ∇V − f_ext,
//!
//! where (Ṁq̇)ᵢ = Σⱼₖ ∂Mᵢⱼ/∂qₖ q̇ₖ q̇ⱼ and ½∇ᵢ(q̇ᵀMq̇) = ½ Σⱼₖ ∂Mⱼₖ/∂qᵢ q̇ⱼ q̇ₖ: the
//! velocity product terms (Coriolis and centrifugal forces, N or N m).

use super::mass_derivatives::mass_derivatives;
use kinodyn_sym::normal::Frac;
use kinodyn_sym::normal::convert::{from_expr, to_expr};
use kinodyn_sym::{Expr, Symbol};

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
    super::christoffel::velocity_terms(&mass_derivatives(&mf, q), qdot)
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
