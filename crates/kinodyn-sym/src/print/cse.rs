//! Common subexpression elimination, read off the hash-consed DAG.
//!
//! Because [`Expr`] is hash-consed, a subexpression that occurs twice is one node with
//! two parents. Counting the uses of each node over all the roots (one use per parent
//! edge, plus one per root) finds the shared subexpressions without any hashing of
//! trees: a compound node (not a symbol, a number or π) with two or more uses is worth
//! computing once into a temporary. The temporaries come out children first, so that
//! binding them in order never refers to one not yet bound.
//!
//! Limits: only syntactic sharing is found; `a*b*c` and `a*b*d` do not share `a*b`,
//! because the products are flat nodes.

use crate::expr::{Expr, Node};
use rustc_hash::{FxHashMap, FxHashSet};

/// The operands of a node, including both sides of a power.
pub(crate) fn operands(e: &Expr) -> Vec<Expr> {
    match e.node() {
        Node::Pow(b, x) => vec![b.clone(), x.clone()],
        _ => e.children().to_vec(),
    }
}

/// Is `e` a leaf (symbol, number or π), never worth a temporary?
pub(crate) fn is_atom(e: &Expr) -> bool {
    matches!(e.node(), Node::Sym(_) | Node::Num(_) | Node::Pi)
}

/// The compound subexpressions of `roots` used more than once, children first.
///
/// A use is one parent edge in the DAG or one occurrence among `roots`; so a root that
/// also occurs inside another root is listed too.
///
/// ```
/// use kinodyn_sym::{parse, print::common_subexpressions};
/// let roots = [parse("cos(q2)*m + 1").unwrap(), parse("cos(q2)^2").unwrap()];
/// let shared = common_subexpressions(&roots);
/// assert_eq!(shared, vec![parse("cos(q2)").unwrap()]);
/// ```
pub fn common_subexpressions(roots: &[Expr]) -> Vec<Expr> {
    bound_subexpressions(roots, &|_| Vec::new())
}

/// As [`common_subexpressions`], and also every compound operand that `forced(parent)`
/// names (a printer that must mention an operand twice asks for it this way).
pub(crate) fn bound_subexpressions(
    roots: &[Expr],
    forced: &dyn Fn(&Expr) -> Vec<Expr>,
) -> Vec<Expr> {
    let mut uses: FxHashMap<usize, usize> = FxHashMap::default();
    let mut bind: FxHashSet<usize> = FxHashSet::default();
    let mut seen = FxHashSet::default();
    for r in roots {
        *uses.entry(r.addr()).or_default() += 1;
        r.visit(
            &mut |e| {
                for c in operands(e) {
                    *uses.entry(c.addr()).or_default() += 1;
                }
                for c in forced(e) {
                    bind.insert(c.addr());
                }
            },
            &mut seen,
        );
    }
    bind.extend(uses.iter().filter(|&(_, &n)| n > 1).map(|(&a, _)| a));
    let mut order = Vec::new();
    let mut seen = FxHashSet::default();
    for r in roots {
        r.visit(
            &mut |e| {
                if !is_atom(e) && bind.contains(&e.addr()) {
                    order.push(e.clone());
                }
            },
            &mut seen,
        );
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse;

    fn p(s: &str) -> Expr {
        parse(s).expect("test expression parses")
    }

    #[test]
    fn nothing_shared() {
        assert!(common_subexpressions(&[p("a*b + sin(c)")]).is_empty());
        // Atoms are never bound, however often they occur.
        assert!(common_subexpressions(&[p("x*y + x + y^2"), p("x")]).is_empty());
    }

    #[test]
    fn shared_across_roots_children_first() {
        let roots = [p("sin(q1 + q2)*l"), p("cos(q1 + q2) + sin(q1 + q2)")];
        let shared = common_subexpressions(&roots);
        assert_eq!(shared, vec![p("q1 + q2"), p("sin(q1 + q2)")]);
    }

    #[test]
    fn a_root_used_inside_another_root_is_bound() {
        let roots = [p("a + b"), p("(a + b)^2")];
        assert_eq!(common_subexpressions(&roots), vec![p("a + b")]);
        // The same root twice is two uses as well.
        assert_eq!(common_subexpressions(&[p("a*b"), p("a*b")]), vec![p("a*b")]);
    }

    #[test]
    fn forced_operands_are_bound() {
        let roots = [p("(a + b)^2")];
        let forced = |e: &Expr| match e.node() {
            Node::Pow(b, _) => vec![b.clone()],
            _ => Vec::new(),
        };
        assert_eq!(bound_subexpressions(&roots, &forced), vec![p("a + b")]);
    }
}
