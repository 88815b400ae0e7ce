//! The potential energy and its gradient.
//!
//! Gravity with acceleration vector g (m/s², as long as the positions) acting on
//! bodies of mass mₖ at pₖ(q) has V_g = −Σₖ mₖ gᵀpₖ (J); the model's own potential
//! V_file(q) adds to it: V = V_g + V_file. The generalised gravity force enters the
//! dynamics as ∇V = ∂V/∂q (n entries, N or N m).

use super::accumulate::Sum;
use super::derivative::derivative;
use crate::model::Body;
use kinodyn_sym::normal::Frac;
use kinodyn_sym::normal::convert::{from_expr, to_expr};
use kinodyn_sym::{Expr, Rational, Symbol};

/// V_g = −Σₖ mₖ gᵀpₖ for `bodies` under the acceleration vector `gravity`, in normal
/// form. Entries of `gravity` beyond a body's dimension are ignored.
///
/// ```
/// use kinodyn::mechanics::gravity_potential;
/// use kinodyn::model::Model;
/// use kinodyn_sym::{equivalent, parse};
/// let m = Model::load("cart_pole").unwrap();
/// let v = gravity_potential(m.bodies(), m.gravity().unwrap());
/// assert!(equivalent(&v, &parse("-mp*g*lc*cos(theta)").unwrap()));
/// ```
pub fn gravity_potential(bodies: &[Body], gravity: &[Expr]) -> Expr {
    to_expr(&gravity_potential_frac(bodies, gravity))
}

/// ∇V = (∂V/∂q₁, …, ∂V/∂qₙ) in normal form.
pub fn gradient(v: &Expr, q: &[Symbol]) -> Vec<Expr> {
    let vf = from_expr(v);
    q.iter().map(|&qi| to_expr(&derivative(&vf, qi))).collect()
}

pub(crate) fn gravity_potential_frac(bodies: &[Body], gravity: &[Expr]) -> Frac {
    let g: Vec<Frac> = gravity.iter().map(from_expr).collect();
    let mut v = Sum::new();
    for body in bodies {
        let m = from_expr(&body.mass).neg();
        for (p, gr) in body.position.iter().zip(&g) {
            if gr.is_zero() {
                continue;
            }
            v.add(&m.mul(gr).mul(&from_expr(p)));
        }
    }
    v.finish()
}

/// V = V_g + V_file of a model's dynamics, in normal form.
pub(crate) fn potential_frac(
    bodies: &[Body],
    gravity: Option<&[Expr]>,
    potential: Option<&Expr>,
) -> Frac {
    let mut v = match gravity {
        Some(g) => gravity_potential_frac(bodies, g),
        None => Frac::constant(Rational::ZERO),
    };
    if let Some(p) = potential {
        v = v.add(&from_expr(p));
    }
    v
}
