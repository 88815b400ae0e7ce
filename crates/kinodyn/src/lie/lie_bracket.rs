//! The Lie bracket of two vector fields.
//!
//! \[f, g\](q) = (∂g/∂q) f − (∂f/∂q) g, the rate at which the flows of f and g fail to
//! commute: following f, g, −f, −g for time ε each moves q by ε²[f, g] + O(ε³). It is
//! what a driftless system q̇ = G(q)v can reach beyond span G (the unicycle's
//! [g₁, g₂] is the sideways motion its constraint forbids instantaneously).
//!
//! Computed symbolically, each component taken to the normal form, so that a bracket
//! that vanishes is the expression 0 and brackets can be compared exactly.

use kinodyn_sym::{Expr, Symbol, diff, normal};

/// [f, g] = (∂g/∂q) f − (∂f/∂q) g, in normal form.
///
/// `f` and `g` are vector fields with n components (one per coordinate of `q`, n = q.len()).
/// Panics if their lengths differ from n (programmer misuse).
///
/// ```
/// use kinodyn::lie::lie_bracket;
/// use kinodyn_sym::{parse, Symbol, equivalent};
/// let q = [Symbol::new("x"), Symbol::new("y"), Symbol::new("theta")];
/// let g1 = [parse("cos(theta)").unwrap(), parse("sin(theta)").unwrap(), parse("0").unwrap()];
/// let g2 = [parse("0").unwrap(), parse("0").unwrap(), parse("1").unwrap()];
/// let b = lie_bracket(&g1, &g2, &q);
/// assert!(equivalent(&b[0], &parse("sin(theta)").unwrap()));
/// assert!(equivalent(&b[1], &parse("-cos(theta)").unwrap()));
/// assert!(b[2].is_zero());
/// ```
pub fn lie_bracket(f: &[Expr], g: &[Expr], q: &[Symbol]) -> Vec<Expr> {
    lie_bracket_unsimplified(f, g, q)
        .iter()
        .map(normal)
        .collect()
}

/// [f, g] = (∂g/∂q) f − (∂f/∂q) g as built by differentiation, without the normal
/// form: the same function, cheaper to build and to evaluate for large fields (the
/// normal form of a bracket of quotients can be far larger than its DAG).
pub fn lie_bracket_unsimplified(f: &[Expr], g: &[Expr], q: &[Symbol]) -> Vec<Expr> {
    let n = q.len();
    assert_eq!(
        f.len(),
        n,
        "lie_bracket: f has {} components, q has {n}",
        f.len()
    );
    assert_eq!(
        g.len(),
        n,
        "lie_bracket: g has {} components, q has {n}",
        g.len()
    );
    (0..n)
        .map(|i| {
            let mut terms = Vec::with_capacity(2 * n);
            for (j, qj) in q.iter().enumerate() {
                if !f[j].is_zero() {
                    let dg = diff(&g[i], *qj);
                    if !dg.is_zero() {
                        terms.push(dg * &f[j]);
                    }
                }
                if !g[j].is_zero() {
                    let df = diff(&f[i], *qj);
                    if !df.is_zero() {
                        terms.push(-(df * &g[j]));
                    }
                }
            }
            Expr::add_all(terms)
        })
        .collect()
}

/// The number of distinct nodes of the DAG of `field`.
pub fn dag_size(field: &[Expr]) -> usize {
    let mut seen = rustc_hash::FxHashSet::default();
    for e in field {
        e.visit(&mut |_| {}, &mut seen);
    }
    seen.len()
}

/// Whether every component of `field` is identically 0 (in normal form).
pub fn is_zero_field(field: &[Expr]) -> bool {
    field.iter().all(kinodyn_sym::normal::is_zero)
}
