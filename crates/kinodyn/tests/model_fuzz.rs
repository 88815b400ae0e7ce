//! Mutated built-in model files (characters deleted, inserted, swapped) give a model
//! or an error whose position lies in the text, and never a panic.

use kinodyn::model::{Model, builtin};
use proptest::prelude::*;

#[derive(Debug, Clone)]
enum Edit {
    Delete(usize),
    Insert(usize, char),
    Swap(usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    let chars = prop::sample::select(vec![
        '"', '\'', '[', ']', '{', '}', '=', ',', '.', '\n', '#', ' ', 'x', '_', '1', '-', '(', ')',
        '^', '/', 'θ', '\\',
    ]);
    prop_oneof![
        any::<usize>().prop_map(Edit::Delete),
        (any::<usize>(), chars).prop_map(|(i, c)| Edit::Insert(i, c)),
        any::<usize>().prop_map(Edit::Swap),
    ]
}

fn mutate(text: &str, edits: &[Edit]) -> String {
    let mut cs: Vec<char> = text.chars().collect();
    for e in edits {
        let n = cs.len().max(1);
        match *e {
            Edit::Delete(i) if !cs.is_empty() => {
                cs.remove(i % n);
            }
            Edit::Insert(i, c) => cs.insert(i % (cs.len() + 1), c),
            Edit::Swap(i) if cs.len() >= 2 => cs.swap(i % (n - 1), i % (n - 1) + 1),
            _ => {}
        }
    }
    cs.into_iter().collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn mutated_builtins_never_panic(which in 0..builtin::ALL.len(), edits in prop::collection::vec(edit(), 1..6)) {
        let text = mutate(builtin::ALL[which].text, &edits);
        match Model::from_str(&text, "mutated.toml") {
            Ok(m) => {
                for (name, _) in m.variants().to_vec() {
                    let _ = m.with_variant(&name);
                }
            }
            Err(e) => {
                if let Some((line, col)) = e.line_col() {
                    let lines: Vec<&str> = text.split('\n').collect();
                    prop_assert!(line >= 1 && line <= lines.len(), "{e}");
                    prop_assert!(col >= 1 && col <= lines[line - 1].chars().count() + 1, "{e}");
                }
                prop_assert!(!e.message().is_empty());
            }
        }
    }
}
