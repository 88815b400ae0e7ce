//! M y = r for a small symmetric positive definite M of a size known at compile
//! time, by the square-root-free Cholesky factorisation M = L D Lᵀ (L unit lower
//! triangular, D diagonal), on the stack and unrolled by the compiler.
//!
//! Column by column: the pivots d_j = M_jj − Σ_{k<j} a_jk L_jk (= L̃_jj² of
//! M = L̃ L̃ᵀ, tested as [`super::cholesky`] tests them, against
//! tol = max_i |M_ii| · N · ε), r_j = 1/d_j, a_ij = M_ij − Σ_{k<j} a_ik L_jk
//! (= L_ij d_j) and L_ij = a_ij r_j for i > j; then w_i = r_i − Σ_{k<i} L_ik w_k
//! forwards and y_i = w_i r_i − Σ_{k>i} L_ki y_k backwards. No square roots and one
//! division per pivot: the chain of dependent operations is shorter than that of
//! L̃ L̃ᵀ, which is what counts when each call waits for the previous one (the
//! stages of an integrator). The same arithmetic, in the same order, as the
//! generated code's solve (`codegen/cholesky.rs`).

use super::cholesky::NotPositiveDefinite;

/// The index of M_ij (j ≤ i) in the packed lower triangle, row by row.
pub(crate) const fn packed(i: usize, j: usize) -> usize {
    i * (i + 1) / 2 + j
}

/// Solves M y = r in place (`r` becomes y), M given by its lower triangle packed
/// row by row (M_00, M_10, M_11, M_20, …: N(N + 1)/2 entries, see [`packed`]).
pub(crate) fn solve<const N: usize>(m: &[f64], r: &mut [f64]) -> Result<(), NotPositiveDefinite> {
    let (m, r) = (&m[..N * (N + 1) / 2], &mut r[..N]);
    let mut a = [[0.0f64; N]; N];
    let mut l = [[0.0f64; N]; N];
    let mut inv = [0.0f64; N];
    let scale = (0..N).fold(0.0f64, |s, i| s.max(m[packed(i, i)].abs()));
    let tol = scale * (N as f64) * f64::EPSILON;
    for j in 0..N {
        let mut d = m[packed(j, j)];
        for k in 0..j {
            d -= a[j][k] * l[j][k];
        }
        if d.is_nan() || d <= tol {
            return Err(NotPositiveDefinite { pivot: j, value: d });
        }
        inv[j] = 1.0 / d;
        for i in j + 1..N {
            let mut s = m[packed(i, j)];
            for k in 0..j {
                s -= a[i][k] * l[j][k];
            }
            a[i][j] = s;
            l[i][j] = s * inv[j];
        }
    }
    let mut w = [0.0f64; N];
    for i in 0..N {
        let mut s = r[i];
        for k in 0..i {
            s -= l[i][k] * w[k];
        }
        w[i] = s;
    }
    for i in (0..N).rev() {
        let mut s = w[i] * inv[i];
        for k in i + 1..N {
            s -= l[k][i] * r[k];
        }
        r[i] = s;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::cholesky;
    use super::packed;

    #[test]
    fn agrees_with_the_run_time_sized_solve() {
        let m = [4.0, 2.0, 0.6, 2.0, 5.0, 1.0, 0.6, 1.0, 3.0];
        let lower: Vec<f64> = (0..3)
            .flat_map(|i| (0..=i).map(move |j| (i, j)))
            .map(|(i, j)| m[i * 3 + j])
            .collect();
        assert_eq!(lower[packed(2, 1)], 1.0);
        let y_true = [0.3, -1.2, 2.5];
        let mut r = [0.0; 3];
        for i in 0..3 {
            r[i] = (0..3).map(|j| m[i * 3 + j] * y_true[j]).sum();
        }
        let mut fixed = r;
        super::solve::<3>(&lower, &mut fixed).unwrap();
        let mut l = m;
        cholesky::factor(&mut l, 3).unwrap();
        cholesky::solve(&l, 3, &mut r);
        for i in 0..3 {
            assert!((fixed[i] - y_true[i]).abs() < 1e-14);
            assert!((fixed[i] - r[i]).abs() < 1e-14);
        }
    }

    #[test]
    fn reports_the_failing_pivot_as_the_run_time_sized_factor_does() {
        // [[1, 2], [2, 1]]: d_1 = 1 − 4 = −3.
        let err = super::solve::<2>(&[1.0, 2.0, 1.0], &mut [1.0, 1.0]).unwrap_err();
        let mut full = [1.0, 2.0, 2.0, 1.0];
        assert_eq!(err, cholesky::factor(&mut full, 2).unwrap_err());
        assert_eq!(err.value, -3.0);
        assert!(super::solve::<2>(&[f64::NAN, 0.0, 1.0], &mut [1.0, 1.0]).is_err());
        assert_eq!(
            super::solve::<2>(&[1.0, 1.0, 1.0], &mut [1.0, 1.0])
                .unwrap_err()
                .pivot,
            1
        );
    }
}
