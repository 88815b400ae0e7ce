//! Generic rank of a set of vector fields, decided numerically at random points.
//!
//! The rank of a distribution spanned by analytic vector fields X₁, …, X_r(q) is
//! lower semicontinuous: it takes its largest value, the *generic* rank, on an open
//! dense set, and drops only on a thin (measure-zero) singular set. So the generic rank
//! is the largest numerical rank found at a few random points.
//!
//! - **Points.** [`SamplePoints`] draws the coordinates from a fixed-seed generator in
//!   [−1.2, 1.2] (away from the singularities of tan at ±π/2, and with sin, cos of
//!   every argument well away from 0 on most draws), with the parameters at the
//!   model's values. The same input always gives the same points, hence the same
//!   result. Points where any value is not finite are skipped.
//! - **Numerical rank.** Each vector is scaled to unit largest entry, then the
//!   singular value decomposition (nalgebra's SVD) counts the singular values
//!   σᵢ > [`RANK_TOLERANCE`] · max(rows, columns) · σ₁. With entries of order one,
//!   σ₁ ≥ 1, and generic ranks are decided with a wide margin: rounding puts the
//!   singular values of a dependent set near 10⁻¹⁶ · σ₁, far below the tolerance,
//!   and the smallest singular value is the distance to the nearest matrix of lower
//!   rank, so the count is the rank of every matrix within that distance. A field that
//!   vanishes identically but evaluates to rounding noise (say 1e-16) is scaled too,
//!   so it is zeroed first when its largest entry is below [`ZERO_TOLERANCE`].
//!
//! Limits: a rank decided at random points is right with probability one for analytic
//! fields, not with certainty; a distribution whose rank drops on a set that the draws
//! keep hitting (a field ∝ x with x drawn near 0) would need more points.

use kinodyn_sym::{Expr, Symbol, eval};
use rustc_hash::FxHashMap;

/// Relative pivot tolerance of [`numeric_rank`] (per unit of matrix size).
pub const RANK_TOLERANCE: f64 = 1e-9;
/// Absolute size below which an evaluated vector counts as zero.
pub const ZERO_TOLERANCE: f64 = 1e-12;
/// How many random points decide a generic rank.
pub const SAMPLE_COUNT: usize = 5;

/// Random points of the configuration (or state) space, with fixed values for the
/// other symbols (parameters), drawn deterministically.
#[derive(Debug, Clone)]
pub struct SamplePoints {
    /// One binding per point: every variable and every fixed symbol.
    pub points: Vec<FxHashMap<Symbol, f64>>,
}

impl SamplePoints {
    /// `count` points with each of `vars` drawn in [−1.2, 1.2] and the symbols of
    /// `fixed` at their values. `seed` selects the sequence.
    pub fn new(vars: &[Symbol], fixed: &FxHashMap<Symbol, f64>, count: usize, seed: u64) -> Self {
        let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        let mut next = || {
            // xorshift64*: uniform in [0, 1).
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
        };
        let points = (0..count)
            .map(|_| {
                let mut p = fixed.clone();
                for v in vars {
                    p.insert(*v, -1.2 + 2.4 * next());
                }
                p
            })
            .collect();
        SamplePoints { points }
    }

    /// The one point `at` (for the rank at a given point).
    pub fn single(at: FxHashMap<Symbol, f64>) -> Self {
        SamplePoints { points: vec![at] }
    }
}

/// The values of the vector field `field` (n entries) at each point; `None` at a
/// point where a value is not finite. Fails on a symbol without a value.
pub fn evaluate_field(
    field: &[Expr],
    points: &SamplePoints,
) -> Result<Vec<Option<Vec<f64>>>, kinodyn_sym::UnboundSymbol> {
    points
        .points
        .iter()
        .map(|p| {
            let v = field
                .iter()
                .map(|e| eval(e, p))
                .collect::<Result<Vec<f64>, _>>()?;
            Ok(v.iter().all(|x| x.is_finite()).then_some(v))
        })
        .collect()
}

/// The numerical rank of the vectors `columns` (each of one length n): the number of
/// singular values above [`RANK_TOLERANCE`] · max(rows, columns) · σ₁, after scaling
/// each vector to unit largest entry.
///
/// ```
/// use kinodyn::lie::generic_rank::numeric_rank;
/// let dependent = [vec![1.0, 2.0, 3.0], vec![2.0, 4.0, 6.0 + 1e-15], vec![0.0, 1.0, 0.0]];
/// assert_eq!(numeric_rank(&dependent), 2);
/// ```
pub fn numeric_rank(columns: &[Vec<f64>]) -> usize {
    let scaled: Vec<Vec<f64>> = columns
        .iter()
        .filter_map(|c| {
            let big = c.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            (big > ZERO_TOLERANCE).then(|| c.iter().map(|x| x / big).collect())
        })
        .collect();
    let Some(n) = scaled.first().map(Vec::len) else {
        return 0;
    };
    let r = scaled.len();
    if n == 0 {
        return 0;
    }
    let m = nalgebra::DMatrix::from_fn(n, r, |i, j| scaled[j][i]);
    let sigma = m.singular_values();
    let largest = sigma.iter().fold(0.0f64, |a, s| a.max(*s));
    let tol = RANK_TOLERANCE * r.max(n) as f64 * largest;
    sigma.iter().filter(|s| **s > tol).count()
}

/// The rank at each point of the vectors whose values are `values[field][point]`;
/// points where some field is not finite are left out (`None`).
pub fn ranks_at_points(values: &[&[Option<Vec<f64>>]], count: usize) -> Vec<Option<usize>> {
    (0..count)
        .map(|p| {
            let cols: Option<Vec<Vec<f64>>> = values.iter().map(|v| v[p].clone()).collect();
            cols.map(|c| numeric_rank(&c))
        })
        .collect()
}

/// The generic rank of `fields` over `points`: the largest rank found.
pub fn generic_rank(
    fields: &[Vec<Expr>],
    points: &SamplePoints,
) -> Result<usize, kinodyn_sym::UnboundSymbol> {
    let values = fields
        .iter()
        .map(|f| evaluate_field(f, points))
        .collect::<Result<Vec<_>, _>>()?;
    let refs: Vec<&[Option<Vec<f64>>]> = values.iter().map(Vec::as_slice).collect();
    Ok(ranks_at_points(&refs, points.points.len())
        .into_iter()
        .flatten()
        .max()
        .unwrap_or(0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rank_of_known_matrices() {
        assert_eq!(numeric_rank(&[vec![1.0, 0.0], vec![0.0, 1.0]]), 2);
        assert_eq!(numeric_rank(&[vec![1.0, 2.0], vec![2.0, 4.0]]), 1);
        assert_eq!(numeric_rank(&[vec![1e-17, 0.0]]), 0);
        assert_eq!(
            numeric_rank(&[
                vec![1.0, 2.0, 3.0],
                vec![4.0, 5.0, 6.0],
                vec![7.0, 8.0, 9.0]
            ]),
            2
        );
        // Scaling per vector: a tiny but exact vector still counts.
        assert_eq!(numeric_rank(&[vec![1e-6, 0.0], vec![0.0, 1e3]]), 2);
    }

    #[test]
    fn products_of_random_factors_have_the_rank_of_their_inner_size() {
        // n × r times r × m has rank r for random factors: every r from 0 to min(n, m).
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for (n, m) in [(3, 3), (5, 2), (4, 7), (8, 8)] {
            for r in 0..=n.min(m) {
                let a: Vec<Vec<f64>> = (0..n).map(|_| (0..r).map(|_| next()).collect()).collect();
                let b: Vec<Vec<f64>> = (0..r).map(|_| (0..m).map(|_| next()).collect()).collect();
                let columns: Vec<Vec<f64>> = (0..m)
                    .map(|j| {
                        (0..n)
                            .map(|i| (0..r).map(|k| a[i][k] * b[k][j]).sum())
                            .collect()
                    })
                    .collect();
                assert_eq!(numeric_rank(&columns), r, "{n} x {m} of rank {r}");
            }
        }
    }

    #[test]
    fn points_are_deterministic_and_in_range() {
        let v = [Symbol::new("x"), Symbol::new("y")];
        let a = SamplePoints::new(&v, &FxHashMap::default(), 4, 7);
        let b = SamplePoints::new(&v, &FxHashMap::default(), 4, 7);
        for (p, q) in a.points.iter().zip(&b.points) {
            for s in &v {
                assert_eq!(p[s], q[s]);
                assert!(p[s].abs() <= 1.2);
            }
        }
        assert_ne!(a.points[0][&v[0]], a.points[1][&v[0]]);
    }
}
