//! The error of a compilation to machine code.

/// Why a tape was not compiled to machine code.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum JitError {
    /// The JIT does not exist for this architecture.
    #[error("no JIT for this architecture")]
    Unavailable,
    /// Cranelift refused the host or the function.
    #[error("code generation failed: {0}")]
    Codegen(String),
}
