//! The accessibility distribution and its filtration by bracket length.
//!
//! For vector fields X₁, …, X_r on an n-dimensional space (the columns gⱼ of G(q) for
//! a driftless system; f and the gⱼ for a system with drift), the filtration
//!
//! Δ₁ = span{Xᵢ} ⊂ Δ₂ = Δ₁ + span{[Xᵢ, Xⱼ]} ⊂ Δ₃ = Δ₂ + span{[Xᵢ, [Xⱼ, X_k]]} ⊂ …
//!
//! grows until it is involutive: its limit Δ̄ is the involutive closure of Δ₁, the
//! accessibility distribution. With rₖ = dim Δₖ at generic points:
//!
//! - the **growth vector** is (r₁, r₂, …, r_s), stopping at the first level where the
//!   rank stops growing (the unicycle's is (2, 3), the car's (2, 3, 4));
//! - the **degree of nonholonomy** is s, the bracket length at which Δ̄ is reached (1
//!   when Δ₁ is already involutive);
//! - the **rank condition** (Chow): a driftless system is controllable where
//!   dim Δ̄ = n; with drift, dim Δ̄ = n is the accessibility rank condition.
//!
//! Brackets are built by differentiation without the normal form (their values are
//! what the ranks need): the normal form of a bracket of large quotients (a dynamic
//! model's M⁻¹b) can be far larger than its DAG. [`Accessibility::normalized_basis`]
//! simplifies the basis on demand. A bracket that vanishes identically evaluates to 0
//! and never raises a rank.
//!
//! Δₖ is spanned by left-normed brackets [X_{i₁}, [X_{i₂}, … X_{iₖ}]], so level k
//! brackets each Xᵢ with the fields kept at level k − 1. A bracket that does not raise
//! the generic rank is not kept: if Y = Σ c_Z Z over kept fields, then
//! [Xᵢ, Y] = Σ c_Z [Xᵢ, Z] + (Xᵢ c_Z) Z adds nothing new. Ranks are generic ranks at
//! random points ([`super::generic_rank`]).
//!
//! At a given point x₀, the rank is that of every bracket computed (kept or not),
//! together with any rank known from elsewhere (the Kalman rank of the linearisation
//! at an equilibrium, see [`accessibility_with_known_rank`]). The rank at a point never
//! exceeds the generic rank, so once they are equal the point is *regular*. Below it,
//! brackets are formed further at that point alone, all of them (the pruning argument
//! above holds at generic points, not at a given one), up to bracket length n + 2 or
//! [`POINT_FIELD_LIMIT`] fields. Every rank found is a lower bound of the true rank at
//! x₀, so the outcome is one of three ([`PointRankStatus`]): *regular* (the generic
//! rank was reached), *singular* (every bracket up to length n + 2 was formed and
//! their rank stays below), or *not computed* (the search stopped at its limit first;
//! the rank found is only a lower bound, and the point may well be regular).

use super::generic_rank::{SamplePoints, evaluate_field, numeric_rank, ranks_at_points};
use super::lie_bracket::lie_bracket_unsimplified;
use kinodyn_sym::normal;
use kinodyn_sym::{Expr, Symbol, UnboundSymbol};

/// The most brackets formed when searching the rank at one given point.
pub const POINT_FIELD_LIMIT: usize = 256;

/// A vector field of the filtration: a generator or a bracket of generators.
#[derive(Debug, Clone)]
pub struct BracketField {
    /// The bracket as a word in the generators' names, e.g. `[g1, [g1, g2]]`.
    pub word: String,
    /// Its bracket length (1 for a generator).
    pub level: usize,
    /// Its components (n entries), as built by differentiation (not simplified).
    pub field: Vec<Expr>,
}

/// What the bracket search at one point decided (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PointRankStatus {
    /// The rank at the point equals the generic rank.
    Regular,
    /// Every bracket up to length n + 2 was formed at the point, and their rank stays
    /// below the generic rank.
    Singular,
    /// The search stopped at [`POINT_FIELD_LIMIT`] brackets below the generic rank:
    /// the rank found is a lower bound, and nothing is decided.
    NotComputed,
}

impl PointRankStatus {
    /// The name used in reports: `regular`, `singular` or `not_computed`.
    pub fn name(self) -> &'static str {
        match self {
            PointRankStatus::Regular => "regular",
            PointRankStatus::Singular => "singular",
            PointRankStatus::NotComputed => "not_computed",
        }
    }
}

/// The rank of the accessibility distribution at one given point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PointRank {
    /// dim of the span of all computed brackets at the point (with a rank known from
    /// elsewhere): the rank there when `status` is regular or singular, a lower bound
    /// when it is not computed.
    pub rank: usize,
    /// The generic rank, dim Δ̄.
    pub generic_rank: usize,
    /// What the search decided.
    pub status: PointRankStatus,
}

impl PointRank {
    /// Whether the point is known to be singular (rank < generic rank with every
    /// bracket up to length n + 2 formed); `false` when regular or not computed.
    pub fn singular(&self) -> bool {
        self.status == PointRankStatus::Singular
    }
}

/// The filtration Δ₁ ⊂ Δ₂ ⊂ … ⊂ Δ̄ of a set of vector fields.
#[derive(Debug, Clone)]
pub struct Accessibility {
    /// The dimension n of the space.
    pub n: usize,
    /// (r₁, …, r_s): generic ranks of Δ₁, …, Δ_s, strictly increasing.
    pub growth_vector: Vec<usize>,
    /// Fields whose span is Δ̄ at generic points (one per unit of rank), in level order.
    pub basis: Vec<BracketField>,
    /// The rank at the given point, if one was given.
    pub at_point: Option<PointRank>,
}

impl Accessibility {
    /// dim Δ̄ at generic points (0 for no fields).
    pub fn dimension(&self) -> usize {
        self.growth_vector.last().copied().unwrap_or(0)
    }
    /// The degree of nonholonomy s: the length of the growth vector.
    pub fn degree_of_nonholonomy(&self) -> usize {
        self.growth_vector.len()
    }
    /// The basis fields in normal form (may be slow for large quotients).
    pub fn normalized_basis(&self) -> Vec<Vec<Expr>> {
        self.basis
            .iter()
            .map(|b| b.field.iter().map(normal).collect())
            .collect()
    }
    /// The rank condition: dim Δ̄ = n at generic points.
    pub fn full_rank(&self) -> bool {
        self.dimension() == self.n
    }
}

struct Candidate {
    word: String,
    level: usize,
    field: Vec<Expr>,
    values: Vec<Option<Vec<f64>>>,
    generator: Option<usize>,
}

/// The filtration generated by `generators` (each with n = `state.len()` components,
/// named by `names`), with generic ranks over `points`, and the rank at `at` if given.
///
/// Fails only when an expression has a symbol that neither `points` nor `at` binds.
///
/// ```
/// use kinodyn::lie::accessibility::accessibility;
/// use kinodyn::lie::generic_rank::SamplePoints;
/// use kinodyn_sym::{parse, Symbol};
/// let q: Vec<Symbol> = ["x", "y", "theta"].map(Symbol::new).to_vec();
/// let p = |s: &str| parse(s).unwrap();
/// let g1 = vec![p("cos(theta)"), p("sin(theta)"), p("0")];
/// let g2 = vec![p("0"), p("0"), p("1")];
/// let pts = SamplePoints::new(&q, &Default::default(), 5, 1);
/// let a = accessibility(&[g1, g2], &["g1".into(), "g2".into()], &q, &pts, None).unwrap();
/// assert_eq!(a.growth_vector, [2, 3]);
/// assert_eq!(a.degree_of_nonholonomy(), 2);
/// ```
pub fn accessibility(
    generators: &[Vec<Expr>],
    names: &[String],
    state: &[Symbol],
    points: &SamplePoints,
    at: Option<&SamplePoints>,
) -> Result<Accessibility, UnboundSymbol> {
    accessibility_with_known_rank(generators, names, state, points, at, 0)
}

/// As [`accessibility`], with `known_rank` a lower bound of the rank at `at` found by
/// other means: the dimension of a span of values at `at` of fields of the
/// accessibility algebra, such as the Kalman rank of the linearisation at an
/// equilibrium of the drift with u = 0, where ad_f^k gⱼ(x₀) = (−A)^k gⱼ(x₀). The search
/// at the point stops as soon as the rank found reaches the generic rank.
pub fn accessibility_with_known_rank(
    generators: &[Vec<Expr>],
    names: &[String],
    state: &[Symbol],
    points: &SamplePoints,
    at: Option<&SamplePoints>,
    known_rank: usize,
) -> Result<Accessibility, UnboundSymbol> {
    assert_eq!(
        generators.len(),
        names.len(),
        "accessibility: one name per generator"
    );
    let n = state.len();
    let count = points.points.len();
    let mut kept: Vec<Candidate> = Vec::new();
    let mut all_fields: Vec<Vec<Expr>> = Vec::new();
    let mut growth: Vec<usize> = Vec::new();
    let mut rank = 0;
    let mut level_fields: Vec<usize> = Vec::new(); // indices into `kept` of the last level
    for level in 1..=n.max(1) {
        let mut raw: Vec<(String, Vec<Expr>, Option<usize>)> = Vec::new();
        if level == 1 {
            for (i, (g, name)) in generators.iter().zip(names).enumerate() {
                raw.push((name.clone(), g.clone(), Some(i)));
            }
        } else {
            for (i, g) in generators.iter().enumerate() {
                for &k in &level_fields {
                    let y = &kept[k];
                    // [Xᵢ, Xⱼ] with j ≤ i repeats ±[Xⱼ, Xᵢ] at level 2.
                    if y.generator.is_some_and(|j| j <= i) {
                        continue;
                    }
                    let b = lie_bracket_unsimplified(g, &y.field, state);
                    raw.push((format!("[{}, {}]", names[i], y.word), b, None));
                }
            }
        }
        let mut new_fields = Vec::new();
        for (word, field, generator) in raw {
            all_fields.push(field.clone());
            let values = evaluate_field(&field, points)?;
            let mut cols: Vec<&[Option<Vec<f64>>]> =
                kept.iter().map(|c| c.values.as_slice()).collect();
            cols.push(&values);
            let r = ranks_at_points(&cols, count).into_iter().flatten().max();
            if r.unwrap_or(0) > rank {
                rank = r.unwrap_or(0);
                new_fields.push(kept.len());
                kept.push(Candidate {
                    word,
                    level,
                    field,
                    values,
                    generator,
                });
            }
        }
        if new_fields.is_empty() {
            break;
        }
        growth.push(rank);
        level_fields = new_fields;
        if rank == n {
            break;
        }
    }
    let at_point = match at {
        Some(at) => Some(rank_at_point(
            generators, state, at, all_fields, rank, known_rank,
        )?),
        None => None,
    };
    Ok(Accessibility {
        n,
        growth_vector: growth,
        basis: kept
            .into_iter()
            .map(|c| BracketField {
                word: c.word,
                level: c.level,
                field: c.field,
            })
            .collect(),
        at_point,
    })
}

/// The rank at the single point `at` of the brackets of `generators`: first of
/// `computed` (those of the generic filtration) and `known_rank`, then of longer
/// brackets, level by level, until it reaches `generic_rank` or the limits.
fn rank_at_point(
    generators: &[Vec<Expr>],
    state: &[Symbol],
    at: &SamplePoints,
    computed: Vec<Vec<Expr>>,
    generic_rank: usize,
    known_rank: usize,
) -> Result<PointRank, UnboundSymbol> {
    // A rank at a point never exceeds the generic rank (the largest rank anywhere).
    if known_rank >= generic_rank {
        return Ok(PointRank {
            rank: generic_rank,
            generic_rank,
            status: PointRankStatus::Regular,
        });
    }
    let mut values: Vec<Vec<f64>> = Vec::new();
    let push = |f: &[Expr], values: &mut Vec<Vec<f64>>| -> Result<(), UnboundSymbol> {
        if let Some(v) = evaluate_field(f, at)?.pop().flatten() {
            values.push(v);
        }
        Ok(())
    };
    for f in &computed {
        push(f, &mut values)?;
    }
    let found = |values: &[Vec<f64>]| numeric_rank(values).max(known_rank);
    let mut rank = found(&values);
    // The level-1 fields as indices into `generators`, so that [Xᵢ, Xⱼ] with j ≤ i is
    // skipped at level 2 (it is 0 or −[Xⱼ, Xᵢ]).
    let mut frontier: Vec<(Option<usize>, Vec<Expr>)> = generators
        .iter()
        .enumerate()
        .map(|(j, g)| (Some(j), g.clone()))
        .collect();
    let mut total = computed.len();
    let mut stopped = false;
    let n = state.len();
    'levels: for _ in 2..=n + 2 {
        if rank >= generic_rank {
            break;
        }
        let mut next = Vec::new();
        for (i, g) in generators.iter().enumerate() {
            for (j, y) in &frontier {
                if j.is_some_and(|j| j <= i) {
                    continue;
                }
                if total >= POINT_FIELD_LIMIT {
                    stopped = true;
                    break 'levels;
                }
                let b = lie_bracket_unsimplified(g, y, state);
                push(&b, &mut values)?;
                total += 1;
                next.push((None, b));
            }
        }
        rank = found(&values);
        if next.is_empty() {
            break;
        }
        frontier = next;
    }
    rank = found(&values).min(generic_rank);
    let status = if rank >= generic_rank {
        PointRankStatus::Regular
    } else if stopped {
        PointRankStatus::NotComputed
    } else {
        PointRankStatus::Singular
    };
    Ok(PointRank {
        rank,
        generic_rank,
        status,
    })
}
