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
//! - **Numerical rank.** Each vector is scaled to unit largest entry, then Gaussian
//!   elimination with complete pivoting counts the pivots larger than
//!   [`RANK_TOLERANCE`] × max(rows, columns). With entries of order one, generic
//!   ranks are decided with a wide margin; a field that vanishes identically but
//!   evaluates to rounding noise (say 1e-16) is scaled too, so it is zeroed first
//!   when its largest entry is below [`ZERO_TOLERANCE`].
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

/// The numerical rank of the vectors `columns` (each of one length n), by Gaussian
/// elimination with complete pivoting after scaling each vector to unit largest entry.
pub fn numeric_rank(columns: &[Vec<f64>]) -> usize {
    let mut m: Vec<Vec<f64>> = columns
        .iter()
        .filter_map(|c| {
            let big = c.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            (big > ZERO_TOLERANCE).then(|| c.iter().map(|x| x / big).collect())
        })
        .collect();
    let rows = m.len();
    if rows == 0 {
        return 0;
    }
    let cols = m[0].len();
    let tol = RANK_TOLERANCE * rows.max(cols) as f64;
    let mut rank = 0;
    for r in 0..rows.min(cols) {
        let (mut pi, mut pj, mut best) = (r, 0, 0.0);
        for (i, row) in m.iter().enumerate().skip(r) {
            for (j, x) in row.iter().enumerate() {
                if x.abs() > best {
                    (pi, pj, best) = (i, j, x.abs());
                }
            }
        }
        if best <= tol {
            break;
        }
        m.swap(r, pi);
        let pivot_row = m[r].clone();
        for row in m.iter_mut().skip(r + 1) {
            let f = row[pj] / pivot_row[pj];
            for (x, p) in row.iter_mut().zip(&pivot_row) {
                *x -= f * p;
            }
            row[pj] = 0.0;
        }
        for x in m[r].iter_mut() {
            *x = 0.0;
        }
        rank += 1;
    }
    rank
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
