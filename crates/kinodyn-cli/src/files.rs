//! The files a command reads and writes, handled so that no run loses data or
//! reads without bound.
//!
//! - Inputs are read with a size limit ([`read_limited`]): a file larger than
//!   the limit (`/dev/zero`, a mistaken path) is bad input, not an exhausted
//!   memory. The limit is [`DEFAULT_MAX_DATA_BYTES`], raised with the global
//!   `--max-data-bytes` ([`crate::bounds`]).
//! - Before any work starts, [`Paths::check`] refuses an output that is also an
//!   input or another output (compared by canonical path, so `./y.csv`, `y.csv`
//!   and a symbolic link to it are the same file), an output in a directory that
//!   does not exist or cannot be written, and an output that is a directory or
//!   read-only: all bad input (exit code 2).
//! - Outputs are written to a temporary file in their directory and renamed into
//!   place ([`write_atomic`]): a reader never sees a half-written file, and a run
//!   that fails while writing leaves the previous file as it was. An existing
//!   output is replaced, as compilers and plotting tools replace theirs.

use crate::input::BadInput;
use std::fs::File;
use std::io::{self, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

/// The largest data file read by default (256 MiB).
pub const DEFAULT_MAX_DATA_BYTES: u64 = 256 << 20;

/// Why an input file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file could not be opened or read.
    #[error("cannot read: {0}")]
    Io(#[from] io::Error),
    /// The file is larger than the limit (bytes).
    #[error(
        "the file is larger than {limit} bytes, the data-file limit; raise it with --max-data-bytes"
    )]
    TooLarge {
        /// The limit (bytes).
        limit: u64,
    },
    /// The file is not UTF-8 text.
    #[error("the file is not UTF-8 text")]
    NotText,
}

/// The text of `path`, read up to `limit` bytes: more is [`ReadError::TooLarge`]
/// (found after reading limit + 1 bytes at most, so that an endless file such as
/// `/dev/zero` is refused too).
pub fn read_limited(path: &Path, limit: u64) -> Result<String, ReadError> {
    let file = File::open(path)?;
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge { limit });
    }
    String::from_utf8(bytes).map_err(|_| ReadError::NotText)
}

/// The files a command reads and writes, each with the flag that names it
/// (`--out`, `--u-table`, `the input` …), checked together before any work.
#[derive(Debug, Default)]
pub struct Paths {
    inputs: Vec<(String, PathBuf)>,
    outputs: Vec<(String, PathBuf)>,
}

impl Paths {
    /// No files.
    pub fn new() -> Paths {
        Paths::default()
    }

    /// Adds an input file, named `flag` in messages.
    pub fn input(&mut self, flag: &str, path: &Path) -> &mut Paths {
        self.inputs.push((flag.to_string(), path.to_path_buf()));
        self
    }

    /// Adds an output file, named `flag` in messages.
    pub fn output(&mut self, flag: &str, path: &Path) -> &mut Paths {
        self.outputs.push((flag.to_string(), path.to_path_buf()));
        self
    }

    /// Refuses an output that is an input or another output, or that cannot be
    /// written (its directory missing or not writable, the path a directory or
    /// read-only). Inputs that do not exist are left to their reader's error.
    pub fn check(&self) -> Result<(), BadInput> {
        let inputs: Vec<(&str, &Path, PathBuf)> = self
            .inputs
            .iter()
            .filter_map(|(f, p)| Some((f.as_str(), p.as_path(), p.canonicalize().ok()?)))
            .collect();
        let mut seen: Vec<(&str, &Path, PathBuf)> = Vec::new();
        for (flag, path) in &self.outputs {
            let target = writable(flag, path)?;
            let resolved = path.canonicalize().ok();
            let same =
                |other: &Path| other == target || resolved.as_deref().is_some_and(|r| r == other);
            if let Some((in_flag, in_path, _)) = inputs.iter().find(|(_, _, c)| same(c)) {
                return Err(BadInput(format!(
                    "{flag} {}: is also the input {in_flag} {}; writing it would replace the \
                     input (choose another output file)",
                    path.display(),
                    in_path.display()
                )));
            }
            if let Some((other_flag, other, _)) = seen.iter().find(|(_, _, c)| same(c)) {
                return Err(BadInput(format!(
                    "{flag} {}: is also the output {other_flag} {}; one would replace the other \
                     (choose two files)",
                    path.display(),
                    other.display()
                )));
            }
            seen.push((flag, path, target));
        }
        Ok(())
    }
}

/// The directory of `path` (`.` for a bare file name).
fn directory(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// The canonical path `path` would be written at (its directory canonical, its
/// file name kept), after checking that it can be written there.
fn writable(flag: &str, path: &Path) -> Result<PathBuf, BadInput> {
    let shown = path.display();
    let bad = |why: String| BadInput(format!("{flag} {shown}: {why}"));
    let name = path
        .file_name()
        .ok_or_else(|| bad("not a file name".to_string()))?;
    let dir = directory(path);
    let canonical_dir = dir.canonicalize().map_err(|e| {
        bad(format!(
            "the directory {} cannot be used: {e}",
            dir.display()
        ))
    })?;
    if !canonical_dir.is_dir() {
        return Err(bad(format!("{} is not a directory", dir.display())));
    }
    if let Ok(meta) = std::fs::metadata(path) {
        if meta.is_dir() {
            return Err(bad("is a directory".to_string()));
        }
        if meta.permissions().readonly() {
            return Err(bad("the file is read-only".to_string()));
        }
    }
    // the probe is the temporary file a write would make, removed at once
    temporary(dir, name).map_err(|e| {
        bad(format!(
            "cannot write in the directory {}: {e}",
            dir.display()
        ))
    })?;
    Ok(canonical_dir.join(name))
}

/// A temporary file beside `dir/name`, removed when dropped unless persisted.
fn temporary(dir: &Path, name: &std::ffi::OsStr) -> io::Result<tempfile::NamedTempFile> {
    let mut prefix = std::ffi::OsString::from(".");
    prefix.push(name);
    prefix.push(".");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        // as an ordinary new file: 0666 less the umask
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    builder.tempfile_in(dir)
}

/// A file being written: a temporary file beside its path, buffered, renamed
/// into place by [`commit`](AtomicFile::commit); dropped without a commit, it is
/// removed and the path is left as it was.
pub struct AtomicFile {
    flag: String,
    path: PathBuf,
    tmp: BufWriter<tempfile::NamedTempFile>,
}

impl AtomicFile {
    /// Starts writing `path` (named `flag` in errors).
    pub fn create(flag: &str, path: &Path) -> anyhow::Result<AtomicFile> {
        let name = path
            .file_name()
            .ok_or_else(|| failure(flag, path, &"not a file name"))?;
        let tmp = temporary(directory(path), name).map_err(|e| failure(flag, path, &e))?;
        Ok(AtomicFile {
            flag: flag.to_string(),
            path: path.to_path_buf(),
            tmp: BufWriter::with_capacity(1 << 16, tmp),
        })
    }

    /// Where to write the contents.
    pub fn writer(&mut self) -> &mut BufWriter<tempfile::NamedTempFile> {
        &mut self.tmp
    }

    /// The error of a failed write of this file: the flag, the file and `e`.
    pub fn error(&self, e: &dyn std::fmt::Display) -> anyhow::Error {
        failure(&self.flag, &self.path, e)
    }

    /// Flushes the contents to disk and renames the file into place.
    pub fn commit(self) -> anyhow::Result<()> {
        let (flag, path) = (self.flag, self.path);
        let tmp = self
            .tmp
            .into_inner()
            .map_err(|e| failure(&flag, &path, e.error()))?;
        tmp.as_file()
            .sync_all()
            .map_err(|e| failure(&flag, &path, &e))?;
        tmp.persist(&path)
            .map_err(|e| failure(&flag, &path, &e.error))?;
        Ok(())
    }
}

/// `FLAG FILE: cannot write the file: why`.
fn failure(flag: &str, path: &Path, e: &dyn std::fmt::Display) -> anyhow::Error {
    anyhow::anyhow!("{flag} {}: cannot write the file: {e}", path.display())
}

/// Writes a file by `write` into a temporary file beside `path`, buffered, then
/// renames it into place. On any failure the temporary file is removed and
/// `path` is left as it was; the error names `flag` and the file.
pub fn write_atomic(
    flag: &str,
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> anyhow::Result<()> {
    let mut file = AtomicFile::create(flag, path)?;
    write(file.writer()).map_err(|e| file.error(&e))?;
    file.commit()
}

/// [`write_atomic`] of the bytes `bytes`.
pub fn write_bytes(flag: &str, path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    write_atomic(flag, path, |w| w.write_all(bytes))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("kinodyn-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join(name)
    }

    #[test]
    fn an_output_equal_to_an_input_or_another_output_is_refused() {
        let input = scratch("y.csv");
        std::fs::write(&input, "t,x\n0,1\n").unwrap();
        let dotted = input.parent().unwrap().join(".").join("y.csv");
        let e = Paths::new()
            .input("the input", &input)
            .output("-o", &dotted)
            .check()
            .unwrap_err();
        assert!(e.0.contains("is also the input"), "{}", e.0);
        let other = scratch("z.svg");
        let e = Paths::new()
            .output("--out", &other)
            .output("--plot", &other)
            .check()
            .unwrap_err();
        assert!(e.0.contains("--plot") && e.0.contains("--out"), "{}", e.0);
        assert!(
            Paths::new()
                .input("the input", &input)
                .output("-o", &other)
                .check()
                .is_ok()
        );
        // nothing was created by the checks
        assert!(!other.exists());
    }

    #[test]
    fn a_write_replaces_the_file_whole_and_a_failed_one_leaves_it() {
        let path = scratch("w.txt");
        write_bytes("--out", &path, b"first").unwrap();
        let e = write_atomic("--out", &path, |w| {
            w.write_all(b"partial")?;
            Err(io::Error::other("the run failed"))
        })
        .unwrap_err();
        assert!(e.to_string().contains("--out"), "{e}");
        assert_eq!(std::fs::read(&path).unwrap(), b"first");
        write_bytes("--out", &path, b"second").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"second");
        // no temporary file is left beside it
        let dir = path.parent().unwrap();
        let left: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(left.is_empty(), "{left:?}");
    }

    #[test]
    fn reading_stops_at_the_limit() {
        let path = scratch("big.txt");
        std::fs::write(&path, "0123456789").unwrap();
        assert_eq!(read_limited(&path, 10).unwrap(), "0123456789");
        assert!(matches!(
            read_limited(&path, 9),
            Err(ReadError::TooLarge { limit: 9 })
        ));
        #[cfg(unix)]
        assert!(matches!(
            read_limited(Path::new("/dev/zero"), 1 << 16),
            Err(ReadError::TooLarge { .. })
        ));
    }
}
