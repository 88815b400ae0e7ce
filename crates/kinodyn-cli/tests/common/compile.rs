//! Compiling and running the code that `derive --format rust|c` generates.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The first C compiler on PATH (`cc`, `gcc`, `clang`), if any.
pub fn c_compiler() -> Option<&'static str> {
    ["cc", "gcc", "clang"].into_iter().find(|c| {
        Command::new(c)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    })
}

/// `rustc` (or `$RUSTC`), if it runs.
pub fn rustc() -> Option<String> {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".to_string());
    Command::new(&rustc)
        .arg("--version")
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|_| rustc)
}

/// A path in the temporary directory unique to this test process, `tag` and `ext`.
pub fn scratch(tag: &str, ext: &str) -> PathBuf {
    std::env::temp_dir().join(format!("kinodyn_code_{tag}_{}.{ext}", std::process::id()))
}

/// Runs `build`, asserting that it succeeds (the compiler's messages in the failure).
pub fn built(tag: &str, mut build: Command) {
    let out = build.output().expect("the compiler runs");
    assert!(
        out.status.success(),
        "{tag}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Writes `source` to a temporary file (extension `ext`), builds it by the command
/// `build(source file, executable)`, runs it and returns the numbers it prints,
/// one a line; asserts that the build and the run succeed.
pub fn compile_and_run(
    tag: &str,
    ext: &str,
    source: String,
    build: impl FnOnce(&Path, &Path) -> Command,
) -> Vec<f64> {
    let src = scratch(tag, ext);
    let exe = src.with_extension("bin");
    std::fs::write(&src, source).expect("a temporary source file");
    let out = build(&src, &exe).output().expect("the compiler runs");
    let _ = std::fs::remove_file(&src);
    assert!(
        out.status.success(),
        "{tag}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new(&exe).output().expect("runs");
    let _ = std::fs::remove_file(&exe);
    assert!(run.status.success(), "{tag}: status {:?}", run.status);
    String::from_utf8_lossy(&run.stdout)
        .lines()
        .map(|l| l.trim().parse().expect("a number"))
        .collect()
}

/// The C compiler's command for `sources` into the executable `exe`: C99, every
/// warning an error, linked with libm.
pub fn c_build(cc: &str, sources: &[&Path], exe: &Path) -> Command {
    let mut c = Command::new(cc);
    c.args(["-std=c99", "-Wall", "-Werror", "-O1"])
        .args(sources)
        .arg("-o")
        .arg(exe)
        .arg("-lm");
    c
}

/// rustc's command for the program `src` into `exe`, every warning an error (the
/// generated functions that `main` does not call allowed to be dead).
pub fn rust_build(rustc: &str, src: &Path, exe: &Path) -> Command {
    let mut c = Command::new(rustc);
    c.args([
        "--edition",
        "2021",
        "-D",
        "warnings",
        "-A",
        "dead_code",
        "-o",
    ])
    .arg(exe)
    .arg(src);
    c
}
