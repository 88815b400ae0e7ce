//! The mass matrix of a system of rigid bodies, and the kinetic energy.
//!
//! Body k with mass mₖ (kg) at pₖ(q) (m) and, in the plane, orientation θₖ(q) with
//! inertia Iₖ (kg m²) about its centre of mass has T = ½ mₖ|ṗₖ|² + ½ Iₖ θ̇ₖ², and
//! ṗₖ = Jₖ q̇, θ̇ₖ = Jωₖ q̇ with Jₖ = ∂pₖ/∂q (2 × n or 3 × n) and Jωₖ = ∂θₖ/∂q
//! (1 × n). Hence T = ½ q̇ᵀ M q̇ with
//!
//! M(q) = Σₖ mₖ JₖᵀJₖ + Iₖ JωₖᵀJωₖ  (n × n, symmetric).

use super::accumulate::{Sum, monomial2};
use super::derivative::derivative;
use crate::model::Body;
use kinodyn_sym::normal::Frac;
use kinodyn_sym::normal::convert::{from_expr, to_expr};
use kinodyn_sym::normal::generator::sym_id;
use kinodyn_sym::normal::output::ExprBuilder;
use kinodyn_sym::{Expr, Rational, Symbol};

/// M(q) = Σₖ mₖ JₖᵀJₖ + Iₖ JωₖᵀJωₖ of `bodies` in the coordinates `q`, in normal form.
///
/// ```
/// use kinodyn::mechanics::mass_matrix_from_bodies;
/// use kinodyn::model::Model;
/// use kinodyn_sym::{equivalent, parse};
/// let m = Model::load("cart_pole").unwrap();
/// let mm = mass_matrix_from_bodies(m.bodies(), &m.coordinate_symbols());
/// assert!(equivalent(&mm[0][1], &parse("mp*lc*cos(theta)").unwrap()));
/// ```
pub fn mass_matrix_from_bodies(bodies: &[Body], q: &[Symbol]) -> Vec<Vec<Expr>> {
    symmetric_to_exprs(&bodies_mass_matrix(bodies, q), &mut ExprBuilder::new())
}

/// T = ½ q̇ᵀ M q̇ (J) for a mass matrix M (n × n) and velocities q̇, in normal form.
pub fn kinetic_energy(m: &[Vec<Expr>], qdot: &[Symbol]) -> Expr {
    let mf: Vec<Vec<Frac>> = m
        .iter()
        .map(|r| r.iter().map(from_expr).collect())
        .collect();
    to_expr(&kinetic_energy_frac(&mf, qdot))
}

/// M(q) of `bodies` as normal forms.
pub(crate) fn bodies_mass_matrix(bodies: &[Body], q: &[Symbol]) -> Vec<Vec<Frac>> {
    let n = q.len();
    let mut sums: Vec<Vec<Sum>> = (0..n)
        .map(|_| (0..n).map(|_| Sum::new()).collect())
        .collect();
    for body in bodies {
        let mass = from_expr(&body.mass);
        // Rows of Jₖ, then the row Jωₖ, each with its weight (mₖ or Iₖ).
        let mut rows: Vec<(Frac, Vec<Frac>)> = Vec::new();
        for p in &body.position {
            let p = from_expr(p);
            rows.push((
                mass.clone(),
                q.iter().map(|&qi| derivative(&p, qi)).collect(),
            ));
        }
        if let (Some(inertia), Some(angle)) = (&body.inertia, &body.angle) {
            let th = from_expr(angle);
            rows.push((
                from_expr(inertia),
                q.iter().map(|&qi| derivative(&th, qi)).collect(),
            ));
        }
        for (weight, row) in &rows {
            let weighted: Vec<Frac> = row
                .iter()
                .map(|d| {
                    if d.is_zero() {
                        d.clone()
                    } else {
                        weight.mul(d)
                    }
                })
                .collect();
            for i in 0..n {
                if weighted[i].is_zero() {
                    continue;
                }
                for j in i..n {
                    if row[j].is_zero() {
                        continue;
                    }
                    sums[i][j].add(&weighted[i].mul(&row[j]));
                }
            }
        }
    }
    let mut m: Vec<Vec<Frac>> = vec![vec![Frac::constant(Rational::ZERO); n]; n];
    for (i, row) in sums.into_iter().enumerate() {
        for (j, s) in row.into_iter().enumerate().skip(i) {
            let v = s.finish();
            m[j][i] = v.clone();
            m[i][j] = v;
        }
    }
    m
}

/// T = ½ q̇ᵀ M q̇ as a normal form.
pub(crate) fn kinetic_energy_frac(m: &[Vec<Frac>], qdot: &[Symbol]) -> Frac {
    let ids: Vec<u32> = qdot.iter().map(|&s| sym_id(s)).collect();
    let half = Rational::new(1, 2);
    let mut t = Sum::new();
    for i in 0..m.len() {
        t.add_term_times(&half, &monomial2(ids[i], ids[i]), &m[i][i]);
        for j in i + 1..m.len() {
            t.add_term_times(&Rational::ONE, &monomial2(ids[i], ids[j]), &m[i][j]);
        }
    }
    t.finish()
}

/// A symmetric matrix of normal forms as expressions, each pair Mᵢⱼ = Mⱼᵢ converted once.
pub(crate) fn symmetric_to_exprs(m: &[Vec<Frac>], out: &mut ExprBuilder) -> Vec<Vec<Expr>> {
    let n = m.len();
    let mut e = vec![vec![Expr::zero(); n]; n];
    for i in 0..n {
        for j in i..n {
            let v = out.frac(&m[i][j]);
            e[j][i] = v.clone();
            e[i][j] = v;
        }
    }
    e
}
