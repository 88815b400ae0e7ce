//! Resource bounds: inputs that would take unbounded time or memory are refused
//! quickly as bad input (exit 2), naming the bound and the flag that raises it.

mod common;

use common::{failure, kinodyn, temp};
use std::time::{Duration, Instant};

/// The error text with miette's line wrapping undone: words joined by single spaces,
/// the frame's `│` and `×` dropped, a word broken at a hyphen joined again.
fn unwrapped(e: &str) -> String {
    let words: Vec<&str> = e
        .split_whitespace()
        .filter(|w| *w != "│" && *w != "×")
        .collect();
    words.join(" ").replace("- ", "-")
}

#[test]
fn show_dev_zero_is_refused_without_reading_it_to_the_end() {
    let t = Instant::now();
    let (code, e) = failure(&["show", "/dev/zero"]);
    let e = unwrapped(&e);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("longer than 4194304 bytes"), "{e}");
    assert!(e.contains("--max-file-bytes"), "{e}");
    assert!(t.elapsed() < Duration::from_secs(10), "{:?}", t.elapsed());
}

#[test]
fn a_model_file_over_the_size_limit_is_refused_and_the_limit_can_be_raised() {
    let path = temp("bounds_long_model.toml");
    let mut text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/unicycle.toml"),
    )
    .unwrap();
    // Pad with comments past 4 MiB: the file is valid, only too long.
    let line = format!("# {}\n", "padding ".repeat(16));
    while text.len() <= 4 << 20 {
        text.push_str(&line);
    }
    std::fs::write(&path, &text).unwrap();
    let p = path.to_str().unwrap();
    let (code, e) = failure(&["show", p]);
    let e = unwrapped(&e);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("longer than 4194304 bytes"), "{e}");
    assert!(e.contains("--max-file-bytes"), "{e}");
    let raised = kinodyn(&["show", p, "--max-file-bytes", "8000000", "--json"]);
    assert!(
        raised.status.success(),
        "{}",
        String::from_utf8_lossy(&raised.stderr)
    );
    let (code, e) = failure(&["derive", "unicycle", "--max-file-bytes", "x"]);
    assert_eq!(code, 2, "{e}");
    let _ = std::fs::remove_file(&path);
}

#[test]
fn a_directory_is_not_a_model_file() {
    let (code, e) = failure(&["show", std::env::temp_dir().to_str().unwrap()]);
    let e = unwrapped(&e);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("directory"), "{e}");
}

fn alphabet_sum() -> String {
    ('a'..='z').map(String::from).collect::<Vec<_>>().join("+")
}

#[test]
fn expr_simplify_of_the_alphabet_sum_to_the_eighth_is_bad_input_within_seconds() {
    let t = Instant::now();
    let (code, e) = failure(&["expr", "simplify", &format!("({})^8", alphabet_sum())]);
    assert!(t.elapsed() < Duration::from_secs(10), "{:?}", t.elapsed());
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("564,110,001 term products"), "{e}");
    assert!(e.contains("--max-products"), "{e}");
    // (1 + x)^800 has 801 terms: computed.
    let out = kinodyn(&["expr", "simplify", "(1+x)^800"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // With a raised degree, (1 + x)^1200 is computed too; by default it is refused.
    let (code, e) = failure(&["expr", "simplify", "(1+x)^1200"]);
    assert_eq!(code, 2, "{e}");
    assert!(
        e.contains("degree 1,200") && e.contains("--max-degree"),
        "{e}"
    );
    let out = kinodyn(&["--max-degree", "1200", "expr", "simplify", "(1+x)^1200"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A model file of a few hundred bytes whose potential is (a + … + z)⁸ (with `tt` for
/// `t`, which is reserved).
fn alphabet_model() -> std::path::PathBuf {
    let names: Vec<String> = ('a'..='z')
        .filter(|c| *c != 'x')
        .map(|c| if c == 't' { "tt".into() } else { c.to_string() })
        .collect();
    let mut sum = names.clone();
    sum.push("x".into());
    let text = format!(
        "format = 1\nname = \"alphabet\"\n[coordinates]\nx = {{}}\n[parameters]\n{}\n\
         [dynamics]\nmass_matrix = [[\"1\"]]\npotential = \"({})^8\"\n",
        names
            .iter()
            .map(|n| format!("{n} = 1"))
            .collect::<Vec<_>>()
            .join("\n"),
        sum.join("+")
    );
    assert!(text.len() < 500, "{}", text.len());
    let path = temp("bounds_alphabet.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_model_whose_potential_is_too_large_is_refused_by_every_command() {
    let path = alphabet_model();
    let p = path.to_str().unwrap();
    let commands: [&[&str]; 5] = [
        &["show", p],
        &["derive", p],
        &["eval", p, "--q", "0"],
        &["analyze", p],
        &["simulate", p, "--x0", "0,0", "--tf", "1"],
    ];
    for args in commands {
        let t = Instant::now();
        let (code, e) = failure(args);
        assert!(
            t.elapsed() < Duration::from_secs(10),
            "{args:?}: {:?}",
            t.elapsed()
        );
        let e = unwrapped(&e);
        assert_eq!(code, 2, "{args:?}: {e}");
        assert!(e.contains("dynamics.potential"), "{args:?}: {e}");
        assert!(e.contains(":33:13:"), "the line of the key: {e}");
        assert!(e.contains("term products"), "{args:?}: {e}");
        assert!(e.contains("--max-products N"), "the flag raising it: {e}");
    }
    let _ = std::fs::remove_file(&path);
}
