//! Why a list of expressions could not be compiled.

/// Why a list of expressions could not be compiled.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CompileError {
    /// A symbol of an expression is not among the inputs.
    #[error("symbol `{symbol}` in expression {index} is not among the inputs")]
    UnboundSymbol {
        /// The symbol's name.
        symbol: String,
        /// Index (0-based) of the first expression containing it.
        index: usize,
    },
    /// A symbol is listed twice among the inputs.
    #[error("input `{0}` is listed more than once")]
    DuplicateInput(String),
}
