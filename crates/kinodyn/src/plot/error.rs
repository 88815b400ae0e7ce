//! Why a picture could not be drawn.

use super::data::Data;

/// Why a picture could not be drawn.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PlotError {
    /// A column the picture needs is not in the data.
    #[error("no column `{name}` for the {role} picture; the data has {available}")]
    UnknownColumn {
        /// The picture asking: "xy" (path), "config" or "series".
        role: &'static str,
        /// The missing name.
        name: String,
        /// The columns there are, comma separated.
        available: String,
    },
}

impl PlotError {
    pub(super) fn unknown(role: &'static str, name: &str, data: &Data) -> PlotError {
        PlotError::UnknownColumn {
            role,
            name: name.to_string(),
            available: data.names().join(", "),
        }
    }
}
