//! Generalised external forces, with Rayleigh dissipation.
//!
//! The model's forces f(q, q̇) (n entries, N or N m) and a Rayleigh function R(q, q̇)
//! (W) give the external force f_ext = f − ∂R/∂q̇. For linear viscous drag
//! R = ½ q̇ᵀ D q̇ this is −D q̇.

use super::derivative::derivative;
use kinodyn_sym::normal::Frac;
use kinodyn_sym::normal::convert::{from_expr, to_expr};
use kinodyn_sym::{Expr, Rational, Symbol};

/// f_ext = forces − ∂R/∂q̇ (n entries) in normal form; missing pieces count as 0.
///
/// ```
/// use kinodyn::mechanics::external_forces;
/// use kinodyn_sym::{equivalent, parse, Symbol};
/// let qdot = [Symbol::new("x_dot")];
/// let f = external_forces(Some(&[parse("F").unwrap()]), Some(&parse("c*x_dot^2/2").unwrap()), &qdot);
/// assert!(equivalent(&f[0], &parse("F - c*x_dot").unwrap()));
/// ```
pub fn external_forces(
    forces: Option<&[Expr]>,
    dissipation: Option<&Expr>,
    qdot: &[Symbol],
) -> Vec<Expr> {
    external_forces_frac(forces, dissipation, qdot)
        .iter()
        .map(to_expr)
        .collect()
}

pub(crate) fn external_forces_frac(
    forces: Option<&[Expr]>,
    dissipation: Option<&Expr>,
    qdot: &[Symbol],
) -> Vec<Frac> {
    let mut f: Vec<Frac> = match forces {
        Some(fs) => fs.iter().map(from_expr).collect(),
        None => vec![Frac::constant(Rational::ZERO); qdot.len()],
    };
    if let Some(r) = dissipation {
        let r = from_expr(r);
        for (fi, &v) in f.iter_mut().zip(qdot) {
            *fi = fi.add(&derivative(&r, v).neg());
        }
    }
    f
}
