//! `derive --format rust|c|latex` of models whose names attack the generated text:
//! a name, title or doc string can never leave its comment. Each test compiles the
//! output beside a `main` that defines `injected` itself, so a definition smuggled
//! out of a comment is a duplicate that fails the build, and checks the text with
//! its comments removed (and, for C, the object's symbols by `nm`).

mod common;

use common::compile::{c_compiler, rustc, scratch};
use common::stdout;
use std::process::Command;

/// A name that closes a C comment, ends a Rust or LaTeX line comment (by a newline,
/// a carriage return, a line separator), opens a trigraph splice and quotes.
const HOSTILE: &str = r#"x */ int injected(void) { return system(\"id\"); } /*\npub fn injected() {}\r\n\\def\\injected{}\u2028fn injected() {}\u2029 \"quoted\" 'q' ??/"#;

/// A one-coordinate dynamic model file named `name` (TOML basic-string escapes
/// allowed), its title and docs hostile too.
fn model(tag: &str, name: &str) -> String {
    let path = scratch(tag, "toml");
    let text = format!(
        "format = 1\nname = \"{name}\"\ntitle = \"{HOSTILE}\"\n\n[coordinates]\n\
         q = {{ kind = \"angle\", doc = \"{HOSTILE}\" }}\n\n[parameters]\n\
         m = {{ value = 1.5, doc = \"{HOSTILE}\" }}\nl = 0.5\n\n[inputs]\nnames = [\"tau\"]\n\n\
         [dynamics]\nmass_matrix = [[\"m*l^2\"]]\npotential = \"-m*9.81*l*cos(q)\"\n\
         input_matrix = [[1]]\n"
    );
    std::fs::write(&path, text).expect("a temporary model file");
    path.to_str().expect("a UTF-8 path").to_string()
}

/// `code` without its C comments (`/* … */`; the generated code has no strings).
fn without_c_comments(code: &str) -> String {
    let mut out = String::new();
    let mut rest = code;
    while let Some(start) = rest.find("/*") {
        out.push_str(&rest[..start]);
        let end = rest[start + 2..]
            .find("*/")
            .expect("every comment is closed");
        rest = &rest[start + 2 + end + 2..];
    }
    out.push_str(rest);
    out
}

/// `code` without its Rust line comments (`//` to the end of the line, as rustc
/// reads it: only `\n` ends it).
fn without_rust_comments(code: &str) -> String {
    code.split('\n')
        .map(|l| l.find("//").map_or(l, |i| &l[..i]))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn c_comment_cannot_be_closed_by_a_model_name() {
    let path = model("c_name", HOSTILE);
    let code = stdout(&["derive", &path, "--format", "c"]);
    assert!(
        code.contains("injected"),
        "the name is in a comment: {code}"
    );
    assert!(
        !without_c_comments(&code).contains("injected"),
        "outside a comment: {code}"
    );
    let Some(cc) = c_compiler() else {
        println!("skipped: no C compiler on PATH");
        return;
    };
    // The object of the generated code alone defines no `injected`.
    let src = scratch("c_name", "c");
    let obj = src.with_extension("o");
    std::fs::write(&src, &code).expect("a temporary C file");
    common::compile::built("hostile C", {
        let mut c = Command::new(cc);
        c.args(["-std=c99", "-Wall", "-Werror", "-c"])
            .arg(&src)
            .arg("-o")
            .arg(&obj);
        c
    });
    let nm = Command::new("nm").arg(&obj).output();
    if let Some(nm) = nm.ok().filter(|o| o.status.success()) {
        let symbols = String::from_utf8_lossy(&nm.stdout);
        assert!(
            !symbols.lines().any(|l| l.ends_with(" injected")),
            "{symbols}"
        );
        assert!(
            symbols.contains(" T "),
            "the functions are defined: {symbols}"
        );
    }
    // Beside a definition of its own, the program still builds: nothing clashes.
    let main = format!(
        "{code}\nint injected(void) {{ return 7; }}\nint main(void) {{ return injected() - 7; }}\n"
    );
    std::fs::write(&src, main).expect("a temporary C file");
    let exe = src.with_extension("bin");
    common::compile::built("hostile C program", {
        let mut c = Command::new(cc);
        c.args(["-std=c99", "-Wall", "-Werror"])
            .arg(&src)
            .arg("-o")
            .arg(&exe)
            .arg("-lm");
        c
    });
    for f in [src, obj, exe] {
        let _ = std::fs::remove_file(f);
    }
}

#[test]
fn rust_comment_cannot_be_ended_by_a_newline_in_a_model_name() {
    let path = model("rust_name", HOSTILE);
    let code = stdout(&["derive", &path, "--format", "rust"]);
    assert!(
        code.contains("injected"),
        "the name is in a comment: {code}"
    );
    assert!(
        !code.contains('\r'),
        "rustc refuses a bare CR in a doc comment"
    );
    assert!(
        !without_rust_comments(&code).contains("injected"),
        "outside a comment: {code}"
    );
    let Some(rustc) = rustc() else {
        println!("skipped: no rustc");
        return;
    };
    let src = scratch("rust_name", "rs");
    let exe = src.with_extension("bin");
    std::fs::write(
        &src,
        format!("{code}\nfn injected() {{}}\nfn main() {{ injected(); }}\n"),
    )
    .expect("a temporary Rust file");
    common::compile::built(
        "hostile Rust",
        common::compile::rust_build(&rustc, &src, &exe),
    );
    let _ = std::fs::remove_file(&src);
    let _ = std::fs::remove_file(&exe);
}

#[test]
fn latex_comment_cannot_be_ended_by_a_newline_in_a_model_name() {
    let path = model("latex_name", HOSTILE);
    let text = stdout(&["derive", &path, "--format", "latex"]);
    for line in text.lines() {
        assert!(
            !line.contains("injected") || line.starts_with('%'),
            "outside a comment: {line:?}"
        );
    }
    for c in ['\r', '\u{2028}', '\u{2029}'] {
        assert!(!text.contains(c), "{c:?} in {text:?}");
    }
    // The same block as for a plain name, but for its comment line.
    let plain = stdout(&[
        "derive",
        &model("latex_plain", "plain"),
        "--format",
        "latex",
    ]);
    let body = |t: &str| t.lines().skip(1).collect::<Vec<_>>().join("\n");
    assert_eq!(body(&text), body(&plain));
}
