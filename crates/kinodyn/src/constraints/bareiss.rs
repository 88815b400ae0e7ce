//! Fraction-free (Bareiss) elimination: the solution of A X = B for a square matrix
//! of normal forms, as X = Y / d with d = ±det A and Y = ±adj(A) B.
//!
//! Gauss-Jordan over quotients ([`super::gaussian_elimination`]) divides by each pivot
//! at once; with the entries of a mass matrix the quotients of quotients grow without
//! bound and the pivots chosen (say cos θ sin θ) put spurious singularities into the
//! result (a division by sin 2θ where the true solution is smooth). Bareiss's
//! elimination keeps every intermediate entry a minor of A:
//!
//! a⁽ᵏ⁾ᵢⱼ = (a⁽ᵏ⁻¹⁾ₖₖ a⁽ᵏ⁻¹⁾ᵢⱼ − a⁽ᵏ⁻¹⁾ᵢₖ a⁽ᵏ⁻¹⁾ₖⱼ) / a⁽ᵏ⁻²⁾ₖ₋₁,ₖ₋₁,
//!
//! where the division is exact (Sylvester's identity), so polynomial entries stay
//! polynomials of degree at most k times theirs. The last pivot is ±det A, and back
//! substitution yᵢ = (d bᵢ − Σⱼ₍ⱼ₌ᵢ₊₁₎ aᵢⱼ yⱼ) / aᵢᵢ is exact too. The only
//! denominator of the result is then det A itself: X is singular exactly where A is.
//!
//! Rows are swapped to the simplest nonzero pivot of each column (a constant first,
//! then the fewest terms), decided exactly in normal form. When the normal form cannot
//! find an exact division (its work limit), the quotient is kept as a quotient: the
//! result is still right, only larger.
//!
//! ```
//! use kinodyn::constraints::bareiss::solve;
//! use kinodyn::constraints::gaussian_elimination::to_frac;
//! use kinodyn_sym::normal::convert::to_expr;
//! use kinodyn_sym::{equivalent, parse};
//! let m = |rows: &[&[&str]]| -> Vec<Vec<kinodyn_sym::Expr>> {
//!     rows.iter().map(|r| r.iter().map(|s| parse(s).unwrap()).collect()).collect()
//! };
//! // [cos t, −sin t; sin t, cos t] x = (1, 0): x = (cos t, −sin t), det = 1.
//! let a = to_frac(&m(&[&["cos(t)", "-sin(t)"], &["sin(t)", "cos(t)"]]));
//! let b = to_frac(&m(&[&["1"], &["0"]]));
//! let s = solve(&a, &b).unwrap();
//! let x0 = to_expr(&s.solution(0, 0));
//! assert!(equivalent(&x0, &parse("cos(t)").unwrap()));
//! assert!(equivalent(&to_expr(&s.determinant), &parse("1").unwrap())
//!     || equivalent(&to_expr(&s.determinant), &parse("-1").unwrap()));
//! ```

use kinodyn_sym::Rational;
use kinodyn_sym::normal::Frac;

/// The solution X = Y / d of A X = B (A: N × N, B: N × r).
#[derive(Debug, Clone)]
pub struct FractionFreeSolution {
    /// Y = d X, N × r (rows).
    pub numerators: Vec<Vec<Frac>>,
    /// d = ±det A, nonzero as a function.
    pub determinant: Frac,
}

impl FractionFreeSolution {
    /// Xᵢⱼ = Yᵢⱼ / d.
    pub fn solution(&self, i: usize, j: usize) -> Frac {
        let inv = self
            .determinant
            .recip()
            .expect("the determinant is nonzero");
        self.numerators[i][j].mul(&inv)
    }
}

fn weight(f: &Frac) -> usize {
    if f.as_constant().is_some() {
        0
    } else {
        f.num.terms.len() + f.den.terms.len()
    }
}

/// (p·a − c·b) / prev, the Bareiss update.
fn update(p: &Frac, a: &Frac, c: &Frac, b: &Frac, prev_inv: &Frac) -> Frac {
    let pa = if a.is_zero() { a.clone() } else { p.mul(a) };
    let cb = if c.is_zero() || b.is_zero() {
        Frac::constant(Rational::ZERO)
    } else {
        c.mul(b)
    };
    let num = pa.add(&cb.neg());
    if num.is_zero() {
        num
    } else {
        num.mul(prev_inv)
    }
}

/// Solves A X = B fraction-free (see the module docs), or `None` when A is singular
/// as a matrix of functions.
///
/// # Panics
/// If A is not square or B has not N rows of one length (programmer misuse).
pub fn solve(a: &[Vec<Frac>], b: &[Vec<Frac>]) -> Option<FractionFreeSolution> {
    let n = a.len();
    assert_eq!(b.len(), n, "B has the rows of A");
    let r = b.first().map_or(0, Vec::len);
    let mut m: Vec<Vec<Frac>> = a
        .iter()
        .zip(b)
        .map(|(ar, br)| {
            assert_eq!(ar.len(), n, "A is square");
            assert_eq!(br.len(), r, "every row of B has r entries");
            ar.iter().chain(br).cloned().collect()
        })
        .collect();
    if n == 0 {
        return Some(FractionFreeSolution {
            numerators: Vec::new(),
            determinant: Frac::constant(Rational::ONE),
        });
    }
    let width = n + r;
    let mut prev_inv = Frac::constant(Rational::ONE);
    for k in 0..n {
        let pivot = (k..n)
            .filter(|&i| !m[i][k].is_zero())
            .min_by_key(|&i| weight(&m[i][k]))?;
        m.swap(k, pivot);
        let (top, rest) = m.split_at_mut(k + 1);
        let pr = &top[k];
        for row in rest.iter_mut() {
            let c = row[k].clone();
            for j in k + 1..width {
                row[j] = update(&pr[k], &row[j], &c, &pr[j], &prev_inv);
            }
            row[k] = Frac::constant(Rational::ZERO);
        }
        prev_inv = m[k][k].recip().expect("a nonzero pivot");
    }
    let d = m[n - 1][n - 1].clone();
    let mut y: Vec<Vec<Frac>> = vec![vec![Frac::constant(Rational::ZERO); r]; n];
    for i in (0..n).rev() {
        if i == n - 1 {
            // a_nn = d: y_n = d b_n / d = b_n.
            y[i] = m[i][n..].to_vec();
            continue;
        }
        let inv = m[i][i].recip().expect("a nonzero pivot");
        for c in 0..r {
            let mut acc = d.mul(&m[i][n + c]);
            for j in i + 1..n {
                if !m[i][j].is_zero() && !y[j][c].is_zero() {
                    acc = acc.add(&m[i][j].mul(&y[j][c]).neg());
                }
            }
            y[i][c] = if acc.is_zero() { acc } else { acc.mul(&inv) };
        }
    }
    Some(FractionFreeSolution {
        numerators: y,
        determinant: d,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constraints::gaussian_elimination::to_frac;
    use kinodyn_sym::normal::convert::to_expr;
    use kinodyn_sym::{Expr, equivalent, parse};

    fn m(rows: &[&[&str]]) -> Vec<Vec<Expr>> {
        rows.iter()
            .map(|r| r.iter().map(|s| parse(s).unwrap()).collect())
            .collect()
    }

    #[test]
    fn a_singular_matrix_has_no_solution() {
        let a = to_frac(&m(&[&["x", "x*y"], &["1", "y"]]));
        assert!(solve(&a, &to_frac(&m(&[&["1"], &["1"]]))).is_none());
    }

    #[test]
    fn the_determinant_is_the_only_denominator() {
        // A = [a, b; c, d] x = (1, 0): x = (d, −c)/(ad − bc), no other divisor.
        let a = to_frac(&m(&[&["a", "b"], &["c", "d"]]));
        let s = solve(&a, &to_frac(&m(&[&["1"], &["0"]]))).unwrap();
        let det = to_expr(&s.determinant);
        assert!(
            equivalent(&det, &parse("a*d - b*c").unwrap())
                || equivalent(&det, &parse("b*c - a*d").unwrap()),
            "{det}"
        );
        assert!(s.numerators.iter().flatten().all(Frac::is_poly));
        assert!(equivalent(
            &to_expr(&s.solution(0, 0)),
            &parse("d/(a*d - b*c)").unwrap()
        ));
        assert!(equivalent(
            &to_expr(&s.solution(1, 0)),
            &parse("-c/(a*d - b*c)").unwrap()
        ));
    }

    #[test]
    fn a_zero_leading_entry_is_pivoted_around() {
        // The saddle-point shape [k, −a; a, 0].
        let a = to_frac(&m(&[&["0", "1"], &["1", "0"]]));
        let s = solve(&a, &to_frac(&m(&[&["2"], &["3"]]))).unwrap();
        assert!(equivalent(
            &to_expr(&s.solution(0, 0)),
            &parse("3").unwrap()
        ));
        assert!(equivalent(
            &to_expr(&s.solution(1, 0)),
            &parse("2").unwrap()
        ));
    }
}
