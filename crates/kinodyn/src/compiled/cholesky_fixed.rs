//! M y = r for a small symmetric positive definite M of a size known at compile
//! time: the Cholesky factorisation M = L Lᵀ and both substitutions on the stack,
//! unrolled by the compiler. The same arithmetic and the same pivot test as
//! [`super::cholesky`], without its loops over a run-time size.

use super::cholesky::NotPositiveDefinite;

/// Solves M y = r in place (`r` becomes y), M given by its lower triangle in the
/// row-major N × N buffer `m` (the upper triangle is not read).
pub(crate) fn solve<const N: usize>(m: &[f64], r: &mut [f64]) -> Result<(), NotPositiveDefinite> {
    let (m, r) = (&m[..N * N], &mut r[..N]);
    let mut l = [[0.0f64; N]; N];
    let mut inv = [0.0f64; N];
    let scale = (0..N).fold(0.0f64, |s, i| s.max(m[i * N + i].abs()));
    let tol = scale * (N as f64) * f64::EPSILON;
    for j in 0..N {
        let mut d = m[j * N + j];
        for k in 0..j {
            d -= l[j][k] * l[j][k];
        }
        if d.is_nan() || d <= tol {
            return Err(NotPositiveDefinite { pivot: j, value: d });
        }
        let ljj = d.sqrt();
        l[j][j] = ljj;
        inv[j] = 1.0 / ljj;
        for i in j + 1..N {
            let mut s = m[i * N + j];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            l[i][j] = s * inv[j];
        }
    }
    let mut y = [0.0f64; N];
    for i in 0..N {
        let mut s = r[i];
        for k in 0..i {
            s -= l[i][k] * y[k];
        }
        y[i] = s * inv[i];
    }
    for i in (0..N).rev() {
        let mut s = y[i];
        for k in i + 1..N {
            s -= l[k][i] * y[k];
        }
        y[i] = s * inv[i];
    }
    r.copy_from_slice(&y);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::cholesky;

    #[test]
    fn agrees_with_the_run_time_sized_solve() {
        let m = [4.0, 2.0, 0.6, 2.0, 5.0, 1.0, 0.6, 1.0, 3.0];
        let y_true = [0.3, -1.2, 2.5];
        let mut r = [0.0; 3];
        for i in 0..3 {
            r[i] = (0..3).map(|j| m[i * 3 + j] * y_true[j]).sum();
        }
        let mut fixed = r;
        super::solve::<3>(&m, &mut fixed).unwrap();
        let mut l = m;
        cholesky::factor(&mut l, 3).unwrap();
        cholesky::solve(&l, 3, &mut r);
        for i in 0..3 {
            assert!((fixed[i] - y_true[i]).abs() < 1e-14);
            assert!((fixed[i] - r[i]).abs() < 1e-15);
        }
        let mut bad = [1.0, 2.0, 2.0, 1.0];
        let err = super::solve::<2>(&[1.0, 2.0, 2.0, 1.0], &mut bad[..2]).unwrap_err();
        assert_eq!(err.pivot, 1);
        assert!(super::solve::<2>(&[f64::NAN, 0.0, 0.0, 1.0], &mut [1.0, 1.0]).is_err());
    }
}
