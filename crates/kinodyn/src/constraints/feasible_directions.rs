//! Feasible directions: G(q) (n × m) with A(q)ᵀG(q) = 0.
//!
//! The velocities allowed by A(q)ᵀq̇ = 0 are q̇ = G(q)v, the columns gⱼ of G spanning the
//! null space of Aᵀ (m = n − rank A). When a model gives no G, it is derived by exact
//! Gauss-Jordan elimination of Aᵀ ([`super::gaussian_elimination`]), each column then
//! freed of denominators and of the factors then common to all its entries
//! ([`super::common_factors`]): for the unicycle this gives the lecture's (cos θ, sin θ, 0)
//! and (0, 0, 1). A derived G need not equal a printed one; any basis of the same span
//! is right. Where a pivot of the elimination vanishes (a thin set), the derived
//! columns may lose rank.
//!
//! A given G is checked: AᵀG = 0 exactly in normal form, and full column rank m at
//! random points (a generic rank, [`crate::lie::generic_rank`]).

use super::gaussian_elimination::{null_space, to_frac};
use crate::lie::generic_rank::{SamplePoints, generic_rank};
use kinodyn_sym::normal::convert::to_expr;
use kinodyn_sym::{Expr, UnboundSymbol, normal};

/// Why a given G is not a matrix of feasible directions.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FeasibleDirectionsError {
    /// aᵢᵀgⱼ ≠ 0.
    #[error(
        "column {column} of G is not feasible: constraint row {row} gives a^T g = {residual}, not 0"
    )]
    NotFeasible {
        /// The column j of G (from 1).
        column: usize,
        /// The constraint row i (from 1).
        row: usize,
        /// aᵢᵀgⱼ in normal form.
        residual: String,
    },
    /// rank G < m at every sample point.
    #[error("G has {columns} columns but rank {rank} at generic points: its columns are dependent")]
    RankDeficient {
        /// m, the number of columns.
        columns: usize,
        /// The generic rank found.
        rank: usize,
    },
    /// A row of G or A has the wrong length.
    #[error("G has a row of {found} entries; expected {expected}")]
    Shape {
        /// The length found.
        found: usize,
        /// The length expected.
        expected: usize,
    },
    /// An expression has a symbol without a value.
    #[error(transparent)]
    Unbound(#[from] UnboundSymbol),
}

/// G(q), n × m (rows), whose columns span the null space of the k × n matrix Aᵀ given
/// by its rows `a_rows`; every entry in normal form. With no rows, G = Iₙ.
///
/// ```
/// use kinodyn::constraints::feasible_directions::feasible_directions;
/// use kinodyn_sym::{parse, equivalent};
/// let a = vec![vec![parse("sin(theta)").unwrap(), parse("-cos(theta)").unwrap(), parse("0").unwrap()]];
/// let g = feasible_directions(&a, 3);
/// assert_eq!(g[0].len(), 2);
/// for j in 0..2 {
///     let dot = &a[0][0] * &g[0][j] + &a[0][1] * &g[1][j] + &a[0][2] * &g[2][j];
///     assert!(equivalent(&dot, &parse("0").unwrap()));
/// }
/// ```
pub fn feasible_directions(a_rows: &[Vec<Expr>], n: usize) -> Vec<Vec<Expr>> {
    let columns = null_space(&to_frac(a_rows), n);
    (0..n)
        .map(|i| columns.iter().map(|c| to_expr(&c[i])).collect())
        .collect()
}

/// The columns g₁, …, g_m of G (given as n rows of m entries).
pub fn columns(g: &[Vec<Expr>]) -> Vec<Vec<Expr>> {
    let m = g.first().map_or(0, Vec::len);
    (0..m)
        .map(|j| g.iter().map(|r| r[j].clone()).collect())
        .collect()
}

/// Checks that `g` (n × m) is a matrix of feasible directions for the constraint rows
/// `a_rows` (k × n): AᵀG = 0 in normal form, and rank G = m at generic points.
pub fn check_feasible_directions(
    a_rows: &[Vec<Expr>],
    g: &[Vec<Expr>],
    points: &SamplePoints,
) -> Result<(), FeasibleDirectionsError> {
    let n = g.len();
    let m = g.first().map_or(0, Vec::len);
    for r in g {
        if r.len() != m {
            return Err(FeasibleDirectionsError::Shape {
                found: r.len(),
                expected: m,
            });
        }
    }
    for a in a_rows {
        if a.len() != n {
            return Err(FeasibleDirectionsError::Shape {
                found: a.len(),
                expected: n,
            });
        }
    }
    let cols = columns(g);
    for (j, c) in cols.iter().enumerate() {
        for (i, a) in a_rows.iter().enumerate() {
            let dot = normal(&Expr::add_all(a.iter().zip(c).map(|(x, y)| x * y)));
            if !dot.is_zero() {
                return Err(FeasibleDirectionsError::NotFeasible {
                    column: j + 1,
                    row: i + 1,
                    residual: dot.to_string(),
                });
            }
        }
    }
    let rank = generic_rank(&cols, points)?;
    if rank < m {
        return Err(FeasibleDirectionsError::RankDeficient { columns: m, rank });
    }
    Ok(())
}
