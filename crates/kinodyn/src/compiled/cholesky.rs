//! The Cholesky factorisation M = L Lᵀ of a symmetric positive definite matrix, and
//! the solve M y = r by forward and back substitution.
//!
//! In place on a row-major n × n buffer: L is written into the lower triangle (the
//! upper triangle is left as it was). A pivot that is not positive (or is NaN) beyond
//! rounding, relative to the largest diagonal entry, reports the matrix as not
//! positive definite.

/// M is not (numerically) symmetric positive definite.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("the mass matrix is not positive definite: pivot {pivot} is {value:e}")]
pub struct NotPositiveDefinite {
    /// Index (0-based) of the failing pivot.
    pub pivot: usize,
    /// Its value L_kk² before the square root.
    pub value: f64,
}

/// Overwrites the lower triangle of `a` (n × n, row-major) with L, M = L Lᵀ.
pub fn factor(a: &mut [f64], n: usize) -> Result<(), NotPositiveDefinite> {
    debug_assert_eq!(a.len(), n * n);
    let scale = (0..n).fold(0.0f64, |s, i| s.max(a[i * n + i].abs()));
    let tol = scale * (n as f64) * f64::EPSILON;
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        if d.is_nan() || d <= tol {
            return Err(NotPositiveDefinite { pivot: j, value: d });
        }
        let l = d.sqrt();
        a[j * n + j] = l;
        let inv = 1.0 / l;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s * inv;
        }
    }
    Ok(())
}

/// Solves L Lᵀ y = r in place (`r` becomes y), L from [`factor`].
pub fn solve(l: &[f64], n: usize, r: &mut [f64]) {
    for i in 0..n {
        let mut s = r[i];
        for k in 0..i {
            s -= l[i * n + k] * r[k];
        }
        r[i] = s / l[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = r[i];
        for k in i + 1..n {
            s -= l[k * n + i] * r[k];
        }
        r[i] = s / l[i * n + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_3x3_system() {
        let m = [4.0, 2.0, 0.6, 2.0, 5.0, 1.0, 0.6, 1.0, 3.0];
        let y_true = [0.3, -1.2, 2.5];
        let mut r = [0.0; 3];
        for i in 0..3 {
            r[i] = (0..3).map(|j| m[i * 3 + j] * y_true[j]).sum();
        }
        let mut l = m;
        factor(&mut l, 3).unwrap();
        solve(&l, 3, &mut r);
        for i in 0..3 {
            assert!((r[i] - y_true[i]).abs() < 1e-14);
        }
    }

    #[test]
    fn reports_indefinite_and_singular() {
        let mut a = [1.0, 2.0, 2.0, 1.0];
        assert_eq!(factor(&mut a, 2).unwrap_err().pivot, 1);
        let mut s = [1.0, 1.0, 1.0, 1.0];
        assert!(factor(&mut s, 2).is_err());
        let mut nan = [f64::NAN, 0.0, 0.0, 1.0];
        assert!(factor(&mut nan, 2).is_err());
    }
}
