//! The resource bounds every command shares: global flags, each with its default.
//!
//! `--max-file-bytes` bounds how much of a model file is read (a longer file, or an
//! endless device such as `/dev/zero`, is bad input: exit 2). The values are set once,
//! by `main`, before any command runs.

use clap::Args;
use std::sync::OnceLock;

/// The global bound flags.
#[derive(Debug, Clone, Args)]
pub struct BoundArgs {
    /// Refuse a model file longer than BYTES (it is read no further).
    #[arg(
        long,
        global = true,
        value_name = "BYTES",
        default_value_t = kinodyn::model::DEFAULT_MAX_FILE_BYTES
    )]
    pub max_file_bytes: u64,
}

static BOUNDS: OnceLock<BoundArgs> = OnceLock::new();

/// Makes `b` the bounds of this run (the first call wins).
pub fn set(b: BoundArgs) {
    let _ = BOUNDS.set(b);
}

/// The longest model file read, in bytes.
pub fn max_file_bytes() -> u64 {
    BOUNDS
        .get()
        .map_or(kinodyn::model::DEFAULT_MAX_FILE_BYTES, |b| b.max_file_bytes)
}
