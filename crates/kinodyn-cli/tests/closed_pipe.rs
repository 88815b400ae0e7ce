//! A reader that has gone before the output (`kinodyn derive … | head -0`): the
//! commands end without a panic (Rust's `print!` would panic on the closed pipe).

use std::io::Read;
use std::process::{Command, Stdio};

/// Runs `kinodyn` with its stdout a pipe whose read end is closed before anything
/// is written; returns (exit code, stderr).
fn with_stdout_closed(args: &[&str]) -> (Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_kinodyn"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the kinodyn binary runs");
    drop(child.stdout.take());
    let mut stderr = String::new();
    child
        .stderr
        .take()
        .expect("stderr is piped")
        .read_to_string(&mut stderr)
        .expect("utf-8 errors");
    let status = child.wait().expect("the run ends");
    (status.code(), stderr)
}

#[test]
fn results_on_a_closed_pipe_end_without_a_panic() {
    let runs: [&[&str]; 6] = [
        &["derive", "planar_2link"],
        &["derive", "planar_2link", "--format", "json"],
        &["eval", "unicycle", "--q", "0,0,0.5", "--u", "1,2"],
        &["analyze", "unicycle"],
        &["models"],
        &["steer", "unicycle", "--from", "0,0,0", "--to", "1,1,0"],
    ];
    for args in runs {
        let (code, stderr) = with_stdout_closed(args);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert_ne!(code, Some(101), "{args:?}: {stderr}");
        assert_eq!(code, Some(0), "{args:?}: {stderr}");
    }
}
