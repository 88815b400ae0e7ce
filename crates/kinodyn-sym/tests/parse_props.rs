//! Property tests of the parser and the text printer.
//!
//! - The parser returns `Ok` or a `ParseError`, and never panics, on any string.
//! - For random expressions `e`, `parse(e.to_string())` has the value of `e` at
//!   random points, and the same normal form.

use kinodyn_sym::{Expr, Func, Rational, eval, normal, parse};
use proptest::prelude::*;

/// Characters of the expression language, so that random strings reach deep into the
/// grammar rather than failing at the first character.
const ALPHABET: &[char] = &[
    '0', '1', '2', '3', '4', '5', '6', '7', '8', '9', 'a', 'e', 'i', 'n', 'p', 's', 'x', 'y', 'q',
    'z', '_', '+', '-', '*', '/', '^', '(', ')', '.', ' ', ',', 'E',
];

/// Words of the language, spliced between characters to form calls and constants.
const WORDS: &[&str] = &[
    "sin(", "cos(", "atan2(", "sqrt(", "pi", "1e-3", "2^", "-", "x",
];

fn language_string() -> impl Strategy<Value = String> {
    let piece = prop_oneof![
        3 => prop::sample::select(ALPHABET).prop_map(String::from),
        1 => prop::sample::select(WORDS).prop_map(String::from),
    ];
    prop::collection::vec(piece, 0..40).prop_map(|v| v.concat())
}

/// `a² + 1`, positive everywhere.
fn positive(a: Expr) -> Expr {
    a.powi(2) + Expr::one()
}

/// `f` applied inside its domain: ln and sqrt of a positive argument, asin and acos
/// of a tanh.
fn apply(f: Func, a: Expr, b: Expr) -> Expr {
    match f {
        Func::Ln | Func::Sqrt => Expr::call(f, vec![positive(a)]),
        Func::Asin | Func::Acos => Expr::call(f, vec![Expr::call(Func::Tanh, vec![a])]),
        Func::Atan2 => Expr::call(f, vec![a, b]),
        _ => Expr::call(f, vec![a]),
    }
}

fn leaf() -> impl Strategy<Value = Expr> {
    prop_oneof![
        4 => prop::sample::select(&["x", "y", "z"][..]).prop_map(Expr::sym),
        2 => (-6i64..=6, 1i64..=4).prop_map(|(n, d)| Expr::num(Rational::new(n, d))),
        1 => Just(Expr::pi()),
    ]
}

/// Random expressions in x, y, z built with the constructors.
fn expression() -> impl Strategy<Value = Expr> {
    leaf().prop_recursive(4, 32, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| a + b),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| a - b),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| a * b),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| a / positive(b)),
            (inner.clone()).prop_map(|a| -a),
            (inner.clone(), 1i64..=3).prop_map(|(a, n)| a.powi(n)),
            (inner.clone(), -3i64..=3, 1i64..=3)
                .prop_map(|(a, n, d)| Expr::pow(positive(a), Expr::num(Rational::new(n, d)))),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr::pow(positive(a), b)),
            (
                prop::sample::select(Func::ALL.to_vec()),
                inner.clone(),
                inner
            )
                .prop_map(|(f, a, b)| apply(f, a, b)),
        ]
    })
}

/// A bound on the polynomial degree of `e`'s expansion (atoms count 1): the normal
/// form expands powers, so the round-trip test keeps to expressions whose expansion
/// stays small.
fn expansion_degree(e: &Expr) -> i64 {
    use kinodyn_sym::Node;
    match e.node() {
        Node::Pow(b, n) => {
            let k = n.as_num().and_then(|r| r.to_i64()).map_or(1, i64::abs);
            k.saturating_mul(expansion_degree(b))
        }
        Node::Add(xs) => xs.iter().map(expansion_degree).max().unwrap_or(0),
        Node::Mul(xs) => xs.iter().map(expansion_degree).fold(0, i64::saturating_add),
        Node::Call(_, xs) => xs.iter().map(expansion_degree).max().unwrap_or(0).max(1),
        _ => 1,
    }
}

/// Equal, both NaN, or within 1e-9 relative.
fn agree(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn parser_never_panics_on_any_string(s in any::<String>()) {
        let _ = parse(&s);
    }

    #[test]
    fn parser_never_panics_on_strings_of_the_language(s in language_string()) {
        if let Err(e) = parse(&s) {
            // The column lies within the input or just past its end.
            prop_assert!(e.column >= 1 && e.column <= s.chars().count() + 1, "{s:?}: {e}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    #[test]
    fn printed_expressions_parse_back_to_the_same_values(
        e in expression(),
        p in prop::array::uniform3(-2.0f64..2.0),
    ) {
        let text = e.to_string();
        let back = parse(&text).map_err(|err| TestCaseError::fail(format!("{text:?}: {err}")))?;
        let at = [("x", p[0]), ("y", p[1]), ("z", p[2])];
        let (v, w) = (eval(&e, &at).expect("bound"), eval(&back, &at).expect("bound"));
        prop_assert!(agree(v, w), "{text}: {v} vs {w} after reparsing {back}");
    }

    #[test]
    fn printed_expressions_parse_back_to_the_same_normal_form(e in expression()) {
        prop_assume!(expansion_degree(&e) <= 12);
        let text = e.to_string();
        let back = parse(&text).map_err(|err| TestCaseError::fail(format!("{text:?}: {err}")))?;
        prop_assert_eq!(normal(&back), normal(&e), "{} reparsed as {}", text, back);
    }
}
