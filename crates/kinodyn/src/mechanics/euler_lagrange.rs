//! The Euler-Lagrange equations M(q)q̈ + b(q, q̇) = B(q)u.
//!
//! With L = T − V, T = ½ q̇ᵀM(q)q̇, the equations d/dt ∂L/∂q̇ − ∂L/∂q = f_ext + Bu
//! read M q̈ + b = B u with
//!
//! b = Ṁq̇ − ½∇_q(q̇ᵀMq̇) + ∇V − f_ext,
//!
//! where (Ṁq̇)ᵢ = Σⱼₖ ∂Mᵢⱼ/∂qₖ q̇ₖ q̇ⱼ and ½∇ᵢ(q̇ᵀMq̇) = ½ Σⱼₖ ∂Mⱼₖ/∂qᵢ q̇ⱼ q̇ₖ: the
//! velocity product terms (Coriolis and centrifugal forces, N or N m).

use super::derivative::derivative;
use kinodyn_sym::normal::Frac;
use kinodyn_sym::normal::convert::{from_expr, to_expr};
use kinodyn_sym::{Expr, Symbol};

/// ∂M/∂q of a symmetric M (n × n), kept sparse: the derivatives ∂Mᵢⱼ/∂qₖ (i ≤ j)
/// that are not identically 0, each computed once. Memory grows with their number,
/// not as n³: a 400-coordinate diagonal M has 400 entries and at most 160 000
/// derivatives to try, of which a constant M keeps none.
#[derive(Debug, Clone, Default)]
pub(crate) struct MassDerivatives {
    /// (i, j, k, ∂Mᵢⱼ/∂qₖ) with i ≤ j and the derivative ≢ 0.
    pub(crate) entries: Vec<(usize, usize, usize, Frac)>,
}

/// ∂Mᵢⱼ/∂qₖ for all i ≤ j and k, skipping the entries that are 0 and the derivatives
/// that vanish.
pub(crate) fn mass_derivatives(m: &[Vec<Frac>], q: &[Symbol]) -> MassDerivatives {
    let n = m.len();
    let mut entries = Vec::new();
    for i in 0..n {
        for j in i..n {
            if m[i][j].is_zero() {
                continue;
            }
            for (k, &qk) in q.iter().enumerate() {
                let d = derivative(&m[i][j], qk);
                if !d.is_zero() {
                    entries.push((i, j, k, d));
                }
            }
        }
    }
    MassDerivatives { entries }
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
