//! Properties of the printers on random expressions: the text printer's output parses
//! back to the same expression, and the LaTeX printer's output is well formed (braces
//! and `\left`/`\right` balanced, no empty group where an argument belongs).

mod common;

use common::expr;
use kinodyn_sym::{Expr, Node, latex, parse};
use proptest::prelude::*;

/// Does `e` hold 0 raised to a power, which the constructors leave unevaluated (0^-1)
/// and which the parser refuses to read back as a division by zero?
fn has_power_of_zero(e: &Expr) -> bool {
    match e.node() {
        Node::Pow(b, x) => b.is_zero() || has_power_of_zero(b) || has_power_of_zero(x),
        _ => e.children().iter().any(has_power_of_zero),
    }
}

fn balanced(s: &str) -> bool {
    let mut depth = 0i64;
    for c in s.chars() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            _ => {}
        }
        if depth < 0 {
            return false;
        }
    }
    depth == 0 && s.matches("\\left").count() == s.matches("\\right").count()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn text_parses_back(e in expr().prop_filter("a power of 0", |e| !has_power_of_zero(e))) {
        let text = e.to_string();
        let back = parse(&text).map_err(|err| TestCaseError::fail(format!("`{text}`: {err}")))?;
        prop_assert_eq!(back, e, "printed as `{}`", text);
    }

    #[test]
    fn latex_is_well_formed(e in expr()) {
        let tex = latex(&e);
        prop_assert!(balanced(&tex), "unbalanced: {}", tex);
        prop_assert!(!tex.contains("{}") && !tex.contains("\\left(\\right)"), "empty group: {}", tex);
        prop_assert!(!tex.contains("--") && !tex.contains("+ -"), "doubled sign: {}", tex);
    }
}
