//! Where the errors of a model file go: its name and text, and the place of a
//! mistake inside a string value.

use super::error::{ErrorKind, ModelError};
use std::ops::Range;
use std::sync::Arc;

/// Where errors go: the file's name and text.
pub(crate) struct Ctx<'a> {
    pub origin: &'a str,
    pub text: &'a Arc<str>,
}

impl Ctx<'_> {
    /// An error of `kind` at `span`.
    pub fn err(
        &self,
        kind: ErrorKind,
        span: Option<Range<usize>>,
        message: impl Into<String>,
    ) -> ModelError {
        ModelError::at(kind, self.origin, self.text, span, message)
    }

    /// The file offset of byte `offset` inside the string value `value` written at `span`;
    /// the start of `span` when the written text is not the value verbatim.
    pub fn inner_offset(&self, span: &Range<usize>, value: &str, offset: usize) -> usize {
        let Some(written) = self.text.get(span.clone()) else {
            return span.start;
        };
        let quote = if written.starts_with("\"\"\"") || written.starts_with("'''") {
            3
        } else {
            1
        };
        match written.get(quote..quote + value.len()) {
            Some(inner) if inner == value => span.start + quote + offset,
            _ => span.start,
        }
    }
}
