//! Properties of the generated code's escapers and names on random text (a fixed
//! seed, so the run takes the same time every time):
//!
//! - no text ends the comment it is escaped for: a C comment `/* … */` closes only at
//!   its own `*/`, and no escaped text holds a line break, a control character or a
//!   bidirectional override;
//! - locals are injective and end in `_`, and a function of any model's names (their
//!   locals) reads each input once, from its own entry.

use kinodyn_sym::print::{c_comment, latex_comment, local_name, rust_comment};
use kinodyn_sym::{Expr, Symbol, rust_function};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

/// Characters that end a line for some lexer or editor.
const LINE_BREAKS: [char; 7] = [
    '\n', '\r', '\u{0B}', '\u{0C}', '\u{85}', '\u{2028}', '\u{2029}',
];

/// Text weighted toward the characters that matter: comment delimiters, line
/// breaks, trigraphs, backslashes, bidirectional controls, and any other character.
fn hostile_text() -> impl Strategy<Value = String> {
    let piece = prop_oneof![
        Just("*/".to_string()),
        Just("/*".to_string()),
        Just("*".to_string()),
        Just("/".to_string()),
        Just("??".to_string()),
        Just("\\".to_string()),
        Just("%".to_string()),
        prop::sample::select(LINE_BREAKS.to_vec()).prop_map(String::from),
        prop::sample::select(vec!['\u{202E}', '\u{2066}', '\u{200B}', '\u{FEFF}', '\0'])
            .prop_map(String::from),
        any::<char>().prop_map(String::from),
        "[ -~]{1,4}",
    ];
    prop::collection::vec(piece, 0..24).prop_map(|v| v.concat())
}

/// A name a model file accepts, weighted toward keywords and library names.
fn model_name() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(vec![
            "fn", "Some", "None", "Ok", "Err", "Self", "M_PI", "HUGE_VAL", "asm", "typeof", "int",
            "double", "x", "out", "t0", "m_0_1", "tol", "s_0", "main", "errno", "NULL",
        ])
        .prop_map(String::from),
        "[A-Za-z][A-Za-z0-9_]{0,6}",
    ]
}

fn config() -> Config {
    Config {
        cases: 2000,
        rng_seed: RngSeed::Fixed(0x6b69_6e6f),
        failure_persistence: None,
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn no_text_leaves_a_c_comment(text in hostile_text()) {
        let comment = format!("/* {} */", c_comment(&text));
        prop_assert_eq!(comment.find("*/"), Some(comment.len() - 2), "{:?}", comment);
        prop_assert!(!comment[2..].contains("/*"), "{:?}", comment);
        prop_assert!(!comment.contains("??"), "{:?}", comment);
        prop_assert!(!comment.chars().any(char::is_control), "{:?}", comment);
        prop_assert!(!comment.contains(LINE_BREAKS), "{:?}", comment);
    }

    #[test]
    fn no_text_ends_a_rust_or_latex_line_comment(text in hostile_text()) {
        for escaped in [rust_comment(&text), latex_comment(&text)] {
            prop_assert!(!escaped.contains(LINE_BREAKS), "{:?}", escaped);
            prop_assert!(!escaped.chars().any(char::is_control), "{:?}", escaped);
            prop_assert!(!escaped.contains(['\u{202E}', '\u{2066}', '\u{FEFF}']), "{:?}", escaped);
        }
    }

    #[test]
    fn locals_are_injective_and_end_in_an_underscore(a in model_name(), b in model_name()) {
        let (la, lb) = (local_name(&a).unwrap(), local_name(&b).unwrap());
        prop_assert!(la.ends_with('_') && la.starts_with(a.as_str()));
        prop_assert_eq!(la == lb, a == b);
    }

    #[test]
    fn each_input_is_bound_once_from_its_own_entry(
        names in prop::collection::btree_set(model_name(), 1..6)
    ) {
        let symbols: Vec<Symbol> = names.iter().map(|n| Symbol::new(n)).collect();
        let sum = Expr::add_all(symbols.iter().map(|s| Expr::symbol(*s)));
        let code = rust_function("f", &symbols, &[("y", vec![sum])]).unwrap();
        for (i, n) in names.iter().enumerate() {
            let binding = format!("    let {n}_ = x[{i}];\n");
            prop_assert_eq!(code.matches(&binding).count(), 1, "{}", code);
        }
    }
}
