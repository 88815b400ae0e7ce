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
