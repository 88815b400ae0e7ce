//! The names of a compiled system's states and inputs, owned.

use crate::model::Model;

/// The names of symbols, owned.
pub(super) fn symbol_names(symbols: &[kinodyn_sym::Symbol]) -> Vec<String> {
    symbols.iter().map(|s| s.name().to_string()).collect()
}

/// The names of the n coordinates q, owned.
pub(super) fn coordinate_names(model: &Model) -> Vec<String> {
    model
        .coordinate_names()
        .iter()
        .map(|s| s.to_string())
        .collect()
}
