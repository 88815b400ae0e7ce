//! The control form ẋ = f(x) + g(x)u of M(q)q̈ + b(q, q̇) = B(q)u for any n, with
//! M⁻¹ applied by symbolic Gaussian elimination *without* the normal form:
//!
//! ```text
//! x = (q, q̇),   f(x) = (q̇, −M⁻¹b),   g(x) = (0, M⁻¹B),
//! ```
//!
//! where M⁻¹[−b | B] is the solution X of M X = [−b | B] by forward elimination
//! (no pivoting: M is symmetric positive definite, so every leading pivot is positive
//! wherever M is) and back substitution, each step an expression built by the
//! constructors' light rewrites only. The entries are DAGs of O(n³) nodes over M, b
//! and B, instead of the adjugate over the determinant in normal form, whose size
//! explodes beyond n = 3 ([`crate::mechanics::explicit_inverse`]).
//!
//! The fields are exact functions (no truncation error): their Lie brackets are taken
//! by differentiating the DAG ([`crate::lie::lie_bracket::lie_bracket_unsimplified`])
//! and evaluated in f64 at random generic points, where the accessibility ranks are
//! decided numerically (Gaussian elimination with complete pivoting, relative
//! tolerance [`RANK_TOLERANCE`] × size, see [`crate::lie::generic_rank`]). This is
//! the `"gaussian_elimination"` method of `kinodyn analyze`'s accessibility for
//! dynamic models with n > 3.

use crate::lie::ControlSystem;
pub use crate::lie::generic_rank::RANK_TOLERANCE;
use crate::mechanics::EquationsOfMotion;
use kinodyn_sym::Expr;

/// The name of the method, as `kinodyn analyze --json` reports it.
pub const METHOD: &str = "gaussian_elimination";

/// X = M⁻¹R by Gaussian elimination on expressions, for M (n × n, nonsingular
/// leading minors) and R (n × k); no normal form is taken.
///
/// ```
/// use kinodyn::gaussian_control_form::solve;
/// use kinodyn_sym::{eval, parse};
/// let p = |s: &str| parse(s).unwrap();
/// let m = vec![vec![p("a"), p("c")], vec![p("c"), p("d")]];
/// let x = solve(&m, &[vec![p("1")], vec![p("0")]]);
/// let at = [("a", 2.0), ("c", 0.5), ("d", 3.0)];
/// // (M⁻¹)₁₁ = d / (a d − c²)
/// assert!((eval(&x[0][0], &at).unwrap() - 3.0 / 5.75).abs() < 1e-15);
/// ```
pub fn solve(m: &[Vec<Expr>], r: &[Vec<Expr>]) -> Vec<Vec<Expr>> {
    let n = m.len();
    assert_eq!(r.len(), n, "solve: R has n rows");
    let k = r.first().map_or(0, Vec::len);
    let mut a: Vec<Vec<Expr>> = m.to_vec();
    let mut rhs: Vec<Vec<Expr>> = r.to_vec();
    for p in 0..n {
        let pivot = a[p][p].clone();
        for i in p + 1..n {
            if a[i][p].is_zero() {
                continue;
            }
            let l = &a[i][p] * &pivot.recip();
            for j in p + 1..n {
                if !a[p][j].is_zero() {
                    a[i][j] = &a[i][j] - &(&l * &a[p][j]);
                }
            }
            for c in 0..k {
                if !rhs[p][c].is_zero() {
                    rhs[i][c] = &rhs[i][c] - &(&l * &rhs[p][c]);
                }
            }
            a[i][p] = Expr::zero();
        }
    }
    let mut x: Vec<Vec<Expr>> = vec![vec![Expr::zero(); k]; n];
    for i in (0..n).rev() {
        let inv = a[i][i].recip();
        for c in 0..k {
            let mut terms = vec![rhs[i][c].clone()];
            for j in i + 1..n {
                if !a[i][j].is_zero() && !x[j][c].is_zero() {
                    terms.push(-(&a[i][j] * &x[j][c]));
                }
            }
            let s = Expr::add_all(terms);
            x[i][c] = if s.is_zero() { s } else { &s * &inv };
        }
    }
    x
}

/// The control form of `eom` (state (q, q̇), inputs u) with M⁻¹ applied by
/// [`solve`]: f = (q̇, −M⁻¹b), g = (0, M⁻¹B).
pub fn control_system(eom: &EquationsOfMotion) -> ControlSystem {
    let n = eom.q.len();
    let m = eom.inputs.len();
    let r: Vec<Vec<Expr>> = (0..n)
        .map(|i| {
            let mut row = vec![-&eom.b[i]];
            row.extend(eom.input_matrix[i].iter().cloned());
            row
        })
        .collect();
    let x = solve(&eom.mass_matrix, &r);
    let mut f: Vec<Expr> = eom.qdot.iter().map(|&s| Expr::symbol(s)).collect();
    f.extend(x.iter().map(|row| row[0].clone()));
    let mut g = vec![vec![Expr::zero(); m]; n];
    g.extend(x.iter().map(|row| row[1..].to_vec()));
    let mut state = eom.q.clone();
    state.extend_from_slice(&eom.qdot);
    ControlSystem::new(state, eom.inputs.clone(), f, g)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compiled::CompiledDynamics;
    use crate::mechanics::equations_of_motion;
    use crate::model::Model;
    use kinodyn_sym::{Symbol, eval};
    use rustc_hash::FxHashMap;

    /// f and g against the compiled dynamics' Cholesky solve, at a generic state.
    #[test]
    fn fields_agree_with_the_cholesky_solve() {
        for name in ["planar_2link", "boat", "cart_pole", "acrobot"] {
            let model = Model::load(name).unwrap();
            let eom = equations_of_motion(&model).unwrap();
            let s = control_system(&eom);
            let compiled = CompiledDynamics::from_model(&model).unwrap();
            let (n, m) = (eom.q.len(), eom.inputs.len());
            let x: Vec<f64> = (0..2 * n).map(|i| 0.3 + 0.37 * i as f64).collect();
            let (mut f, mut g) = (vec![0.0; 2 * n], vec![0.0; 2 * n * m]);
            compiled.drift_and_input_fields(&x, &mut f, &mut g).unwrap();
            let mut at: FxHashMap<Symbol, f64> = model.parameter_values().into_iter().collect();
            at.extend(s.state.iter().copied().zip(x.iter().copied()));
            for i in 0..2 * n {
                let fi = eval(&s.f[i], &at).unwrap();
                assert!(
                    (fi - f[i]).abs() < 1e-12 * (1.0 + f[i].abs()),
                    "{name} f[{i}]"
                );
                for j in 0..m {
                    let gij = eval(&s.g[i][j], &at).unwrap();
                    let want = g[i * m + j];
                    assert!((gij - want).abs() < 1e-12 * (1.0 + want.abs()), "{name} g");
                }
            }
        }
    }
}
