//! Errors of model files: one clear message, naming the file, line and column.
//!
//! A [`ModelError`] is a `miette::Diagnostic`: with miette's "fancy" handler (the
//! command line's) it prints the offending line with the span underlined; its plain
//! `Display` is `origin:line:column: message`.

use kinodyn_sym::limits::LimitKind;
use miette::{Diagnostic, LabeledSpan, NamedSource, SourceSpan};
use std::fmt;
use std::ops::Range;
use std::sync::Arc;

/// What kind of mistake a [`ModelError`] reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The file could not be read, or names no built-in model.
    Io,
    /// TOML syntax, or a value of the wrong type.
    Toml,
    /// A section or key that the format does not have.
    UnknownKey,
    /// `format` is not 1.
    Format,
    /// An expression that does not parse.
    Expression,
    /// A symbol that may not appear where it does.
    UnknownSymbol,
    /// A matrix or vector of the wrong shape.
    Shape,
    /// A mass matrix with M_ij ≠ M_ji.
    NotSymmetric,
    /// A name given twice, or a reserved name, or not an identifier.
    Name,
    /// A required key is missing, or keys that exclude each other are both given.
    Structure,
    /// A number that is not finite.
    Value,
    /// `with_variant` names no variant of the file.
    UnknownVariant,
    /// `with_params` names no parameter of the model.
    UnknownParameter,
    /// A holonomic constraint h(q) = 0 that has no solution, or is identically 0.
    Unsatisfiable,
    /// A mass matrix whose determinant is identically 0.
    Singular,
    /// A given G that does not fit the constraints (AᵀG ≠ 0, or rank G ≠ n − rank A).
    NotFeasible,
    /// A URDF file that cannot be read as a robot (XML, a missing link, a joint type
    /// that is not supported), at its line and column.
    Urdf,
    /// A bound was hit: a model file longer than its size limit, or an expression
    /// whose normal form exceeds the symbolic engine's size limits.
    TooLarge,
}

/// A bad model file or override: a typed error with its position.
#[derive(Debug, Clone, thiserror::Error)]
pub struct ModelError(Box<Inner>);

#[derive(Debug, Clone)]
struct Inner {
    kind: ErrorKind,
    message: String,
    origin: String,
    line_col: Option<(usize, usize)>,
    source_code: NamedSource<Arc<str>>,
    span: Option<SourceSpan>,
    size_limit: Option<LimitKind>,
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0.line_col {
            Some((l, c)) => write!(f, "{}:{l}:{c}: {}", self.0.origin, self.0.message),
            None => write!(f, "{}: {}", self.0.origin, self.0.message),
        }
    }
}

impl Diagnostic for ModelError {
    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        Some(&self.0.source_code)
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        let span = self.0.span?;
        let label = self.0.message.lines().next().unwrap_or("here").to_string();
        Some(Box::new(std::iter::once(LabeledSpan::new_with_span(
            Some(label),
            span,
        ))))
    }
}

impl ModelError {
    /// An error at byte range `span` of `text` (the file named `origin`).
    pub(crate) fn at(
        kind: ErrorKind,
        origin: &str,
        text: &Arc<str>,
        span: Option<Range<usize>>,
        message: impl Into<String>,
    ) -> ModelError {
        let span = span.map(|r| clamp(text, r));
        ModelError(Box::new(Inner {
            kind,
            message: message.into(),
            line_col: span.as_ref().map(|r| line_col(text, r.start)),
            span: span.map(|r| SourceSpan::from(r.start..r.end)),
            source_code: NamedSource::new(origin, text.clone()),
            origin: origin.to_string(),
            size_limit: None,
        }))
    }

    /// The error with `kind` recorded as the normal form's size limit it reports.
    pub(crate) fn with_size_limit(mut self, kind: LimitKind) -> ModelError {
        self.0.size_limit = Some(kind);
        self
    }

    /// What kind of mistake this is.
    pub fn kind(&self) -> ErrorKind {
        self.0.kind
    }

    /// The message alone, without origin and position.
    pub fn message(&self) -> &str {
        &self.0.message
    }

    /// The file name (or built-in model name) the error is in.
    pub fn origin(&self) -> &str {
        &self.0.origin
    }

    /// 1-based line and column (in characters) where the error starts, if it has a place.
    pub fn line_col(&self) -> Option<(usize, usize)> {
        self.0.line_col
    }

    /// Which of the normal form's size limits ([`kinodyn_sym::Limits`]) an expression
    /// of the file went over, for an [`ErrorKind::TooLarge`] error about an expression
    /// (`None` for a file longer than the limit of a model file, and for every other
    /// kind).
    pub fn size_limit(&self) -> Option<LimitKind> {
        self.0.size_limit
    }
}

/// Clamps a byte range to `text` and to character boundaries.
fn clamp(text: &str, r: Range<usize>) -> Range<usize> {
    let fix = |mut i: usize| {
        i = i.min(text.len());
        while !text.is_char_boundary(i) {
            i -= 1;
        }
        i
    };
    let (a, b) = (fix(r.start), fix(r.end));
    a..b.max(a)
}

/// 1-based (line, column) of byte `offset`, the column counted in characters.
pub(crate) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[start..].chars().count() + 1)
}
