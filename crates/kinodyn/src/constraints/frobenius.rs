//! How many of a set of constraints are holonomic (Frobenius).
//!
//! k independent constraints A(q)ᵀq̇ = 0 on n coordinates leave the distribution
//! Δ = span G(q) of dimension m = n − k. By Frobenius, Δ is integrable (all k
//! constraints holonomic) iff it is involutive. In general the motions stay on the
//! leaves of the involutive closure Δ̄ (the accessibility distribution of q̇ = G(q)v),
//! so with d = dim Δ̄:
//!
//! - holonomic_count = n − d: the independent functions hᵢ(q) constant on the leaves,
//!   i.e. the combinations of the constraints that are integrable;
//! - nonholonomic_count = k − holonomic_count.
//!
//! A single constraint taken alone may be nonholonomic while the set has a holonomic
//! combination; the counts are those of the set. Ranks (of G, and of Δ̄) are generic
//! ranks decided numerically at random points, with the tolerance
//! [`crate::lie::generic_rank::RANK_TOLERANCE`] relative to matrix size, after scaling
//! each vector to unit largest entry.

use crate::lie::accessibility::{Accessibility, accessibility};
use crate::lie::generic_rank::SamplePoints;
use kinodyn_sym::{Expr, Symbol, UnboundSymbol};

/// The counts of the constraints implied by G(q).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ConstraintCounts {
    /// k = n − rank G: the number of independent constraints.
    pub constraints: usize,
    /// d = dim Δ̄, the involutive closure of span G.
    pub closure_dimension: usize,
    /// n − d.
    pub holonomic: usize,
    /// k − (n − d).
    pub nonholonomic: usize,
}

/// The counts for the distribution spanned by the columns `g_columns` (each of n =
/// `q.len()` entries), with the filtration that decides them. Column names in the
/// filtration are g1, g2, ….
///
/// ```
/// use kinodyn::constraints::frobenius::constraint_counts;
/// use kinodyn::lie::generic_rank::SamplePoints;
/// use kinodyn_sym::{parse, Symbol};
/// let q: Vec<Symbol> = ["x", "y", "theta"].map(Symbol::new).to_vec();
/// let p = |s: &str| parse(s).unwrap();
/// let g = [vec![p("cos(theta)"), p("sin(theta)"), p("0")], vec![p("0"), p("0"), p("1")]];
/// let pts = SamplePoints::new(&q, &Default::default(), 5, 1);
/// let (c, _) = constraint_counts(&g, &q, &pts).unwrap();
/// assert_eq!((c.holonomic, c.nonholonomic), (0, 1));
/// ```
pub fn constraint_counts(
    g_columns: &[Vec<Expr>],
    q: &[Symbol],
    points: &SamplePoints,
) -> Result<(ConstraintCounts, Accessibility), UnboundSymbol> {
    let names: Vec<String> = (1..=g_columns.len()).map(|j| format!("g{j}")).collect();
    let acc = accessibility(g_columns, &names, q, points, None)?;
    let n = q.len();
    let rank_g = acc.growth_vector.first().copied().unwrap_or(0);
    let d = acc.dimension();
    let k = n - rank_g;
    let holonomic = n - d;
    Ok((
        ConstraintCounts {
            constraints: k,
            closure_dimension: d,
            holonomic,
            nonholonomic: k - holonomic,
        },
        acc,
    ))
}
