//! The control form ẋ = f(x) + g(x)u of M(q)q̈ + b(q, q̇) = B(q)u.
//!
//! With x = (q, q̇) (2n entries): f(x) = (q̇, −M⁻¹b), g(x) = (0, M⁻¹B) (2n × m). The
//! inverse is kept factored: [`ControlForm`] holds M, −b and B, and M⁻¹ is applied
//! numerically (a Cholesky solve, see [`crate::compiled`]). An explicit symbolic
//! inverse M⁻¹ = adj(M)/det M is built only on request, for n ≤ 3
//! ([`explicit_inverse`], [`ControlForm::explicit`]); beyond that its size explodes.

use super::{EquationsOfMotion, MechanicsError};
use kinodyn_sym::normal::Frac;
use kinodyn_sym::normal::convert::{from_expr, to_expr};
use kinodyn_sym::{Expr, Rational, Symbol};

/// ẋ = f(x) + g(x)u in factored form: f = (q̇, M⁻¹·drift_force),
/// g = (0, M⁻¹·input_matrix).
#[derive(Debug, Clone)]
pub struct ControlForm {
    /// The state x = (q, q̇), 2n symbols.
    pub state: Vec<Symbol>,
    /// The inputs u, m symbols.
    pub inputs: Vec<Symbol>,
    /// The upper half of f: q̇ (n entries).
    pub velocity: Vec<Expr>,
    /// M(q), n × n.
    pub mass_matrix: Vec<Vec<Expr>>,
    /// −b(q, q̇), n entries: M q̈ = −b + B u. Kept factored as the product (−1) · b
    /// with b in normal form (one node per entry, rather than b rebuilt term by term
    /// with every sign flipped); [`ControlForm::explicit`] brings it to normal form.
    pub drift_force: Vec<Expr>,
    /// B(q), n × m.
    pub input_matrix: Vec<Vec<Expr>>,
}

/// The control form in explicit symbols: f(x) (2n) and g(x) (2n × m) in normal form.
#[derive(Debug, Clone)]
pub struct ExplicitControlForm {
    /// The state x = (q, q̇).
    pub state: Vec<Symbol>,
    /// The inputs u.
    pub inputs: Vec<Symbol>,
    /// f(x) = (q̇, −M⁻¹b).
    pub f: Vec<Expr>,
    /// g(x) = (0, M⁻¹B).
    pub g: Vec<Vec<Expr>>,
}

/// The factored control form of `eom`.
pub fn control_form(eom: &EquationsOfMotion) -> ControlForm {
    let mut state = eom.q.clone();
    state.extend_from_slice(&eom.qdot);
    ControlForm {
        state,
        inputs: eom.inputs.clone(),
        velocity: eom.qdot.iter().map(|&s| Expr::symbol(s)).collect(),
        mass_matrix: eom.mass_matrix.clone(),
        drift_force: eom.b.iter().map(|b| -b).collect(),
        input_matrix: eom.input_matrix.clone(),
    }
}

impl ControlForm {
    /// f and g with M⁻¹ written out ([`explicit_inverse`]); n ≤ 3 only. Fails as
    /// [`explicit_inverse`] does, and with [`MechanicsError::SizeLimit`].
    pub fn explicit(&self) -> Result<ExplicitControlForm, MechanicsError> {
        kinodyn_sym::limits::checked_as("M^-1 = adj(M)/det M", || self.explicit_unchecked())?
    }

    fn explicit_unchecked(&self) -> Result<ExplicitControlForm, MechanicsError> {
        let inv = inverse_frac(&self.mass_matrix)?;
        let n = inv.len();
        let m = self.inputs.len();
        let drift: Vec<Frac> = self.drift_force.iter().map(from_expr).collect();
        let b: Vec<Vec<Frac>> = self
            .input_matrix
            .iter()
            .map(|r| r.iter().map(from_expr).collect())
            .collect();
        let dot = |row: &[Frac], col: &dyn Fn(usize) -> Frac| {
            (0..n).fold(Frac::constant(Rational::ZERO), |acc, j| {
                acc.add(&row[j].mul(&col(j)))
            })
        };
        let mut f = self.velocity.clone();
        let mut g = vec![vec![Expr::zero(); m]; n];
        for i in 0..n {
            f.push(to_expr(&dot(&inv[i], &|j| drift[j].clone())));
            let row: Vec<Expr> = (0..m)
                .map(|c| to_expr(&dot(&inv[i], &|j| b[j][c].clone())))
                .collect();
            g.push(row);
        }
        Ok(ExplicitControlForm {
            state: self.state.clone(),
            inputs: self.inputs.clone(),
            f,
            g,
        })
    }
}

/// M⁻¹ = adj(M)/det M in normal form, for n ≤ 3.
///
/// Fails for n > 3 ([`MechanicsError::InverseTooLarge`]), when det M is
/// identically 0 ([`MechanicsError::SingularMatrix`]) and when a normal form would go
/// over the size limits ([`MechanicsError::SizeLimit`]).
///
/// ```
/// use kinodyn::mechanics::explicit_inverse;
/// use kinodyn_sym::{equivalent, parse};
/// let p = |s| parse(s).unwrap();
/// let inv = explicit_inverse(&[vec![p("a"), p("c")], vec![p("c"), p("d")]]).unwrap();
/// assert!(equivalent(&inv[0][1], &p("-c/(a*d - c^2)")));
/// ```
pub fn explicit_inverse(m: &[Vec<Expr>]) -> Result<Vec<Vec<Expr>>, MechanicsError> {
    kinodyn_sym::limits::checked_as("M^-1 = adj(M)/det M", || {
        Ok(inverse_frac(m)?
            .iter()
            .map(|r| r.iter().map(to_expr).collect())
            .collect())
    })?
}

fn inverse_frac(m: &[Vec<Expr>]) -> Result<Vec<Vec<Frac>>, MechanicsError> {
    let n = m.len();
    if n > 3 {
        return Err(MechanicsError::InverseTooLarge { n });
    }
    let a: Vec<Vec<Frac>> = m
        .iter()
        .map(|r| r.iter().map(from_expr).collect())
        .collect();
    let minor = |skip_r: usize, skip_c: usize| -> Vec<Vec<Frac>> {
        a.iter()
            .enumerate()
            .filter(|(r, _)| *r != skip_r)
            .map(|(_, row)| {
                row.iter()
                    .enumerate()
                    .filter(|(c, _)| *c != skip_c)
                    .map(|(_, v)| v.clone())
                    .collect()
            })
            .collect()
    };
    let det = determinant(&a);
    let Some(inv_det) = det.recip() else {
        return Err(MechanicsError::SingularMatrix);
    };
    let mut inv = vec![vec![Frac::constant(Rational::ZERO); n]; n];
    for i in 0..n {
        for j in 0..n {
            // (M⁻¹)ᵢⱼ = (−1)^(i+j) det(minor without row j, column i) / det M.
            let c = determinant(&minor(j, i));
            let c = if (i + j) % 2 == 1 { c.neg() } else { c };
            inv[i][j] = c.mul(&inv_det);
        }
    }
    Ok(inv)
}

/// det by cofactor expansion along the first row (small matrices only).
fn determinant(a: &[Vec<Frac>]) -> Frac {
    match a.len() {
        0 => Frac::constant(Rational::ONE),
        1 => a[0][0].clone(),
        2 => a[0][0].mul(&a[1][1]).add(&a[0][1].mul(&a[1][0]).neg()),
        n => {
            let mut acc = Frac::constant(Rational::ZERO);
            for c in 0..n {
                let sub: Vec<Vec<Frac>> = a[1..]
                    .iter()
                    .map(|row| {
                        row.iter()
                            .enumerate()
                            .filter(|(k, _)| *k != c)
                            .map(|(_, v)| v.clone())
                            .collect()
                    })
                    .collect();
                let term = a[0][c].mul(&determinant(&sub));
                acc = acc.add(&if c % 2 == 1 { term.neg() } else { term });
            }
            acc
        }
    }
}
