//! Symbolic Gauss-Jordan elimination over quotients of Fourier polynomials.
//!
//! Matrices of [`Frac`] (the normal form N/D of [`kinodyn_sym::normal`](mod@kinodyn_sym::normal)) are reduced
//! to reduced row echelon form with exact arithmetic. Each pivot is the *simplest*
//! nonzero entry left (a nonzero constant first, then the entry with the fewest terms
//! in N and D), so that the quotients stay small and a pivot is never an expression
//! that merely looks nonzero: zero is decided exactly in normal form.
//!
//! Used for the null space of A(q)ᵀ (the feasible directions G(q)). Solves with a
//! matrix of mechanics (λ, M⁻¹b, B⁻¹) go through the fraction-free
//! [`super::bareiss`] instead: [`inverse`] here divides by every pivot and its
//! quotients grow without bound beyond a few rows.
//! A pivot is nonzero as a function; it may vanish on a singular set, where the
//! results (which divide by it) do not hold.

use super::common_factors::without_common_factors;
use kinodyn_sym::Expr;
use kinodyn_sym::Rational;
use kinodyn_sym::normal::Frac;
use kinodyn_sym::normal::convert::{from_expr, to_expr};
use kinodyn_sym::normal::poly::Poly;

/// A matrix of normal forms, as rows.
pub type FracMatrix = Vec<Vec<Frac>>;

/// The normal forms of a matrix of expressions.
pub fn to_frac(m: &[Vec<Expr>]) -> FracMatrix {
    m.iter()
        .map(|r| r.iter().map(from_expr).collect())
        .collect()
}

/// The expressions of a matrix of normal forms.
pub fn to_exprs(m: &[Vec<Frac>]) -> Vec<Vec<Expr>> {
    m.iter().map(|r| r.iter().map(to_expr).collect()).collect()
}

fn weight(f: &Frac) -> usize {
    if f.as_constant().is_some() {
        0
    } else {
        f.num.terms.len() + f.den.terms.len()
    }
}

/// a − c·b.
fn sub_mul(a: &Frac, c: &Frac, b: &Frac) -> Frac {
    if c.is_zero() || b.is_zero() {
        return a.clone();
    }
    a.add(&c.mul(b).neg())
}

/// The reduced row echelon form of `m` (rows × cols, every row the same length), in
/// place; returns the pivot columns, one per nonzero row, in row order.
/// Only the first `cols` columns are searched for pivots (the rest, an augmented
/// right-hand side, are carried along).
pub fn rref(m: &mut [Vec<Frac>], cols: usize) -> Vec<usize> {
    let rows = m.len();
    let mut pivots: Vec<usize> = Vec::new();
    for r in 0..rows {
        let mut best: Option<(usize, usize, usize)> = None;
        for (i, row) in m.iter().enumerate().skip(r) {
            for (j, x) in row.iter().enumerate().take(cols) {
                if pivots.contains(&j) || x.is_zero() {
                    continue;
                }
                let w = weight(x);
                if best.is_none_or(|(_, _, bw)| w < bw) {
                    best = Some((i, j, w));
                }
            }
        }
        let Some((pi, pj, _)) = best else { break };
        m.swap(r, pi);
        let inv = m[r][pj].recip().expect("pivot is nonzero");
        let pivot_row: Vec<Frac> = m[r].iter().map(|x| x.mul(&inv)).collect();
        m[r] = pivot_row.clone();
        for (i, row) in m.iter_mut().enumerate() {
            if i == r || row[pj].is_zero() {
                continue;
            }
            let c = row[pj].clone();
            for (x, p) in row.iter_mut().zip(&pivot_row) {
                *x = sub_mul(x, &c, p);
            }
        }
        pivots.push(pj);
    }
    pivots
}

/// A basis of the null space {x : M x = 0} of `m` (rows × `cols`): one vector per
/// non-pivot column, that column's entry 1. Each vector is then multiplied by the
/// denominators of its entries until all are polynomials (a column of G may be
/// rescaled by any nonzero function), and the factors that leaves common to all its
/// entries are divided out again ([`super::common_factors`]), so that the vector does
/// not vanish where only the multipliers do.
pub fn null_space(m: &[Vec<Frac>], cols: usize) -> Vec<Vec<Frac>> {
    let mut r: FracMatrix = m.to_vec();
    let pivots = rref(&mut r, cols);
    let zero = Frac::constant(Rational::ZERO);
    (0..cols)
        .filter(|j| !pivots.contains(j))
        .map(|free| {
            let mut v = vec![zero.clone(); cols];
            v[free] = Frac::constant(Rational::ONE);
            for (row, &p) in pivots.iter().enumerate() {
                v[p] = r[row][free].neg();
            }
            let (v, multipliers) = clear_denominators(v);
            without_common_factors(v, &multipliers, free)
        })
        .collect()
}

/// `v` times the denominators of its entries, one at a time, until every entry is a
/// polynomial (bounded by the number of entries), with the denominators it was
/// multiplied by.
pub fn clear_denominators(mut v: Vec<Frac>) -> (Vec<Frac>, Vec<Poly>) {
    let mut multipliers = Vec::new();
    for _ in 0..v.len() {
        let Some(d) = v.iter().find(|x| !x.is_poly()).map(|x| x.den.clone()) else {
            break;
        };
        multipliers.push(d.clone());
        let d = Frac::poly(d);
        v = v.iter().map(|x| x.mul(&d)).collect();
    }
    (v, multipliers)
}

/// M⁻¹ for a square `m`, or `None` if it is singular as a matrix of functions.
pub fn inverse(m: &[Vec<Frac>]) -> Option<FracMatrix> {
    let n = m.len();
    let mut aug: FracMatrix = m
        .iter()
        .enumerate()
        .map(|(i, row)| {
            assert_eq!(row.len(), n, "inverse: the matrix is not square");
            let mut r = row.clone();
            r.extend((0..n).map(|j| Frac::constant(Rational::int(i64::from(i == j)))));
            r
        })
        .collect();
    let pivots = rref(&mut aug, n);
    if pivots.len() < n {
        return None;
    }
    let mut out = vec![Vec::new(); n];
    for (row, &p) in pivots.iter().enumerate() {
        out[p] = aug[row][n..].to_vec();
    }
    Some(out)
}

/// The product of two matrices of normal forms (a: r × s, b: s × t).
pub fn mat_mul(a: &[Vec<Frac>], b: &[Vec<Frac>]) -> FracMatrix {
    let t = b.first().map_or(0, Vec::len);
    a.iter()
        .map(|row| {
            (0..t)
                .map(|j| {
                    row.iter()
                        .zip(b)
                        .filter(|(x, brow)| !x.is_zero() && !brow[j].is_zero())
                        .fold(Frac::constant(Rational::ZERO), |acc, (x, brow)| {
                            acc.add(&x.mul(&brow[j]))
                        })
                })
                .collect()
        })
        .collect()
}

/// The transpose of a matrix of normal forms.
pub fn transpose(a: &[Vec<Frac>]) -> FracMatrix {
    let t = a.first().map_or(0, Vec::len);
    (0..t)
        .map(|j| a.iter().map(|r| r[j].clone()).collect())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use kinodyn_sym::{equivalent, parse};

    fn m(rows: &[&[&str]]) -> Vec<Vec<Expr>> {
        rows.iter()
            .map(|r| r.iter().map(|s| parse(s).unwrap()).collect())
            .collect()
    }

    #[test]
    fn inverse_of_a_rotation_is_its_transpose() {
        let r = m(&[&["cos(t)", "-sin(t)"], &["sin(t)", "cos(t)"]]);
        let inv = to_exprs(&inverse(&to_frac(&r)).unwrap());
        assert!(equivalent(&inv[0][0], &parse("cos(t)").unwrap()));
        assert!(equivalent(&inv[0][1], &parse("sin(t)").unwrap()));
        assert!(equivalent(&inv[1][0], &parse("-sin(t)").unwrap()));
        assert!(equivalent(&inv[1][1], &parse("cos(t)").unwrap()));
    }

    #[test]
    fn singular_matrix_has_no_inverse() {
        let s = m(&[&["x", "x*y"], &["1", "y"]]);
        assert!(inverse(&to_frac(&s)).is_none());
    }

    #[test]
    fn null_space_of_the_car_does_not_vanish_where_only_a_multiplier_does() {
        // The rear-wheel-drive car: its derived first column was sin θ times the
        // direction (ℓ cos φ cos θ, ℓ cos φ sin θ, sin φ, 0), zero at θ = 0.
        let a = to_frac(&m(&[
            &["sin(theta)", "-cos(theta)", "0", "0"],
            &["sin(theta + phi)", "-cos(theta + phi)", "-l*cos(phi)", "0"],
        ]));
        let ns = null_space(&a, 4);
        assert_eq!(ns.len(), 2);
        let at: rustc_hash::FxHashMap<kinodyn_sym::Symbol, f64> =
            [("theta", 0.0), ("phi", 0.3), ("l", 1.5)]
                .into_iter()
                .map(|(s, v)| (kinodyn_sym::Symbol::new(s), v))
                .collect();
        for v in &ns {
            let values: Vec<f64> = v
                .iter()
                .map(|x| kinodyn_sym::eval(&to_expr(x), &at).unwrap())
                .collect();
            let norm = values.iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!(
                norm > 0.1,
                "{:?} at θ = 0: {values:?}",
                v.iter().map(to_expr).collect::<Vec<_>>()
            );
        }
    }

    #[test]
    fn null_space_of_the_unicycle_constraint() {
        let a = to_frac(&m(&[&["sin(theta)", "-cos(theta)", "0"]]));
        let ns = null_space(&a, 3);
        assert_eq!(ns.len(), 2);
        for v in &ns {
            let dot = a[0]
                .iter()
                .zip(v)
                .fold(Frac::constant(Rational::ZERO), |s, (x, y)| s.add(&x.mul(y)));
            assert!(dot.is_zero());
            assert!(v.iter().all(Frac::is_poly));
        }
    }
}
