//! The LU factorisation P M = L U with partial pivoting of a square matrix, and the
//! solve M y = r, for the (indefinite) saddle-point systems of constrained dynamics.
//!
//! In place on a row-major n × n buffer: L (unit diagonal, below) and U (on and
//! above) overwrite the matrix, the row permutation goes to `pivots`. A pivot that is
//! zero (or NaN) beyond rounding, relative to the largest entry of the matrix, reports
//! the matrix as singular.

/// The matrix is (numerically) singular.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("the matrix is singular: pivot {pivot} is {value:e}")]
pub struct Singular {
    /// Index (0-based) of the failing pivot column.
    pub pivot: usize,
    /// The largest candidate pivot found in that column.
    pub value: f64,
}

/// Overwrites `a` (n × n, row-major) with L and U of P a = L U; `pivots[i]` is the row
/// swapped into row i at step i.
pub fn factor(a: &mut [f64], n: usize, pivots: &mut [usize]) -> Result<(), Singular> {
    debug_assert_eq!(a.len(), n * n);
    debug_assert_eq!(pivots.len(), n);
    let scale = a.iter().fold(0.0f64, |s, x| s.max(x.abs()));
    let tol = scale * (n as f64) * f64::EPSILON * 16.0;
    for j in 0..n {
        let (mut p, mut best) = (j, a[j * n + j].abs());
        for i in j + 1..n {
            let x = a[i * n + j].abs();
            if x > best {
                (p, best) = (i, x);
            }
        }
        if best.is_nan() || best <= tol {
            return Err(Singular {
                pivot: j,
                value: best,
            });
        }
        pivots[j] = p;
        if p != j {
            for c in 0..n {
                a.swap(j * n + c, p * n + c);
            }
        }
        let inv = 1.0 / a[j * n + j];
        for i in j + 1..n {
            let l = a[i * n + j] * inv;
            a[i * n + j] = l;
            if l != 0.0 {
                for c in j + 1..n {
                    a[i * n + c] -= l * a[j * n + c];
                }
            }
        }
    }
    Ok(())
}

/// Solves M y = r in place (`r` becomes y), with L, U and `pivots` from [`factor`].
pub fn solve(lu: &[f64], n: usize, pivots: &[usize], r: &mut [f64]) {
    for (j, &p) in pivots.iter().enumerate().take(n) {
        r.swap(j, p);
    }
    for i in 0..n {
        let mut s = r[i];
        for k in 0..i {
            s -= lu[i * n + k] * r[k];
        }
        r[i] = s;
    }
    for i in (0..n).rev() {
        let mut s = r[i];
        for k in i + 1..n {
            s -= lu[i * n + k] * r[k];
        }
        r[i] = s / lu[i * n + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_saddle_point_system() {
        // [K -a; a^T 0] with K = diag(2, 3), a = (1, 1): indefinite, zero diagonal.
        let m = [2.0, 0.0, -1.0, 0.0, 3.0, -1.0, 1.0, 1.0, 0.0];
        let y_true = [0.7, -0.7, 1.4];
        let mut r = [0.0; 3];
        for i in 0..3 {
            r[i] = (0..3).map(|j| m[i * 3 + j] * y_true[j]).sum();
        }
        let (mut lu, mut piv) = (m, [0; 3]);
        factor(&mut lu, 3, &mut piv).unwrap();
        solve(&lu, 3, &piv, &mut r);
        for i in 0..3 {
            assert!((r[i] - y_true[i]).abs() < 1e-14, "{r:?}");
        }
    }

    #[test]
    fn reports_singular_matrices() {
        let mut a = [1.0, 2.0, 2.0, 4.0];
        assert_eq!(factor(&mut a, 2, &mut [0; 2]).unwrap_err().pivot, 1);
        let mut nan = [f64::NAN, 0.0, 0.0, 1.0];
        assert!(factor(&mut nan, 2, &mut [0; 2]).is_err());
    }
}
