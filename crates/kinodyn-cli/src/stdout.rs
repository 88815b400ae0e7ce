//! Writing results on stdout.
//!
//! Every command prints through [`print`], so that a reader that has gone (a closed
//! pipe, `kinodyn models | head -1`) ends the output quietly instead of making the
//! program panic, as `println!` would. Nothing is printed once a size limit of the
//! normal form has been hit (a result past the limit is not a result): the command
//! then ends with that limit's error.

use std::io::Write;

/// Prints `text` on stdout as it is; a closed pipe ends the output quietly, any
/// other write failure is an error.
pub fn print(text: &str) -> anyhow::Result<()> {
    if kinodyn_sym::limits::tripped() {
        anyhow::bail!("nothing printed: a size limit of the normal form was hit");
    }
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(anyhow::anyhow!("writing to stdout: {e}"))
        }
        _ => Ok(()),
    }
}

/// Writes on stdout through `write`, buffered; a closed pipe ends the output
/// quietly, any other write failure is an error. For output too large to build
/// in memory first (a trajectory's JSON).
pub fn print_with(write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> anyhow::Result<()> {
    let stdout = std::io::stdout().lock();
    let mut w = std::io::BufWriter::with_capacity(1 << 16, stdout);
    match write(&mut w).and_then(|()| w.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(anyhow::anyhow!("writing to stdout: {e}"))
        }
        _ => Ok(()),
    }
}

/// Prints `text` and a line break.
pub fn println(text: &str) -> anyhow::Result<()> {
    print(&format!("{text}\n"))
}
