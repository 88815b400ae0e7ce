//! The commands the README gives a new user work as written.

use std::process::Command;

const README: &str = include_str!("../../../README.md");
const CI: &str = include_str!("../../../.ci/run");

/// The lines of the README's fenced `sh` blocks.
fn shell_lines() -> Vec<&'static str> {
    let mut out = Vec::new();
    let mut inside = false;
    for line in README.lines() {
        if line.starts_with("```") {
            inside = line == "```sh";
        } else if inside {
            out.push(line.trim());
        }
    }
    out
}

/// Splits a shell command line into words: blanks separate, quotes group.
fn words(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut word = String::new();
    let mut quote: Option<char> = None;
    let mut started = false;
    for c in line.chars() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), c) => word.push(c),
            (None, '"' | '\'') => {
                quote = Some(c);
                started = true;
            }
            (None, '#') if !started => break,
            (None, c) if c.is_whitespace() => {
                if started {
                    out.push(std::mem::take(&mut word));
                    started = false;
                }
            }
            (None, c) => {
                word.push(c);
                started = true;
            }
        }
    }
    if started {
        out.push(word);
    }
    out
}

#[test]
fn quick_start_command_runs() {
    let prefix = "cargo run --release -p kinodyn-cli -- ";
    let first = shell_lines()[0];
    let args = first
        .strip_prefix(prefix)
        .expect("the first command runs the tool");
    let out = Command::new(env!("CARGO_BIN_EXE_kinodyn"))
        .args(words(args))
        .output()
        .expect("the kinodyn binary runs");
    assert!(
        out.status.success(),
        "{first}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!out.stdout.is_empty());
}

#[test]
fn test_command_is_the_one_ci_runs() {
    let test = shell_lines()[1];
    assert_eq!(test, "cargo test --workspace");
    assert!(
        CI.lines().any(|l| l.trim() == test),
        "{test} not in .ci/run"
    );
}

#[test]
fn examples_of_the_command_line_run() {
    // in order, in a fresh directory: the files one example writes, the next reads
    let dir = std::env::temp_dir().join(format!("kinodyn-readme-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch directory");
    for line in shell_lines().iter().filter(|l| l.starts_with("kinodyn ")) {
        let w = words(line);
        let out = Command::new(env!("CARGO_BIN_EXE_kinodyn"))
            .current_dir(&dir)
            .args(&w[1..])
            .output()
            .expect("the kinodyn binary runs");
        assert!(
            out.status.success(),
            "{line}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn words_split_like_a_shell() {
    assert_eq!(words(r#"a "b c" 'd'  # e"#), ["a", "b c", "d"]);
    assert_eq!(words(r#"x="1 + 2" --json"#), ["x=1 + 2", "--json"]);
}
