//! The unrolled dynamics committed under `benches/generated/` (`ur5_dynamics.rs`,
//! `panda_dynamics.rs` and their `.c` twins) are what
//! `kinodyn::codegen::unrolled_function` writes today, byte for byte.
//!
//! `KINODYN_BLESS=1 cargo test -p kinodyn --test unrolled_fresh` rewrites them.

#[path = "unrolled_support/robots.rs"]
mod robots;

use kinodyn::codegen::Target;
use std::path::PathBuf;

#[test]
fn committed_unrolled_code_is_fresh() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("benches/generated");
    let bless = std::env::var_os("KINODYN_BLESS").is_some_and(|v| v == "1");
    let mut stale = Vec::new();
    for robot in ["ur5", "panda"] {
        for (ext, target) in [("rs", Target::Rust), ("c", Target::C)] {
            let file = format!("{robot}_dynamics.{ext}");
            let want = robots::generated(robot, target);
            let path = dir.join(&file);
            if bless {
                std::fs::write(&path, &want).unwrap();
            }
            let have = std::fs::read_to_string(&path).unwrap_or_default();
            if have != want {
                stale.push(file);
            }
        }
    }
    assert!(
        stale.is_empty(),
        "stale generated code {stale:?}: run KINODYN_BLESS=1 cargo test -p kinodyn --test unrolled_fresh"
    );
}
