//! Expressions, vectors and matrices of a model file, parsed and shape-checked.
//!
//! An expression is a TOML string in the expression language or a TOML number (read
//! exactly: `0.5` is 1/2). A parse error inside a string is placed at its own column:
//! the string's span, plus one for the opening quote (three for `"""`), plus the
//! parser's offset; a string with escapes is placed at its start.

use super::context::Ctx;
use super::error::{ErrorKind, ModelError};
use super::file::{Matrix, RawExpr, Row};
use super::scope::{Allowed, Scope};
use kinodyn_sym::{Expr, Rational, parse};
use toml::Spanned;

/// A size the file must match: `n` things, one per `what`.
#[derive(Clone, Copy)]
pub(crate) struct Dim {
    pub n: usize,
    pub sym: &'static str,
    pub what: &'static str,
}

impl Dim {
    fn describe(&self) -> String {
        format!("{} = {} (one per {})", self.sym, self.n, self.what)
    }
}

/// Parses one expression and checks its symbols against `scope`.
pub(crate) fn expr(
    ctx: &Ctx,
    scope: &Scope,
    raw: &Spanned<RawExpr>,
    allowed: Allowed,
    what: &str,
) -> Result<Expr, ModelError> {
    let span = raw.span();
    let e = match raw.get_ref() {
        RawExpr::Int(n) => Expr::int(*n),
        RawExpr::Float(x) => float(*x).ok_or_else(|| {
            ctx.err(
                ErrorKind::Value,
                Some(span.clone()),
                format!("{what}: {x} is not a finite number"),
            )
        })?,
        RawExpr::Text(s) => parse(s).map_err(|pe| {
            let at = ctx.inner_offset(&span, s, pe.offset);
            ctx.err(
                ErrorKind::Expression,
                Some(at..at + 1),
                format!("{what}: {}", pe.message),
            )
        })?,
    };
    scope.check(ctx, &e, raw, allowed, what)?;
    // Every expression of a model is brought to normal form by the derivations: one
    // whose normal form is over the size limits is bad input, refused here, at its key.
    kinodyn_sym::checked(|| kinodyn_sym::normal::convert::from_expr(&e)).map_err(|limit| {
        ctx.err(ErrorKind::TooLarge, Some(span), format!("{what}: {limit}"))
            .with_size_limit(limit.kind)
    })?;
    Ok(e)
}

/// The exact rational value of a finite float (its shortest round-trip decimal).
fn float(x: f64) -> Option<Expr> {
    if !x.is_finite() {
        return None;
    }
    let r = Rational::parse_decimal(&format!("{:e}", x.abs()))?;
    let e = Expr::num(r);
    Some(if x < 0.0 { -e } else { e })
}

/// A vector of expressions, of length `len` when given.
pub(crate) fn vector(
    ctx: &Ctx,
    scope: &Scope,
    row: &Row,
    len: Option<Dim>,
    allowed: Allowed,
    what: &str,
) -> Result<Vec<Expr>, ModelError> {
    if let Some(d) = len {
        if row.get_ref().len() != d.n {
            return Err(ctx.err(
                ErrorKind::Shape,
                Some(row.span()),
                format!(
                    "{what} has {} entries; expected {}",
                    row.get_ref().len(),
                    d.describe()
                ),
            ));
        }
    }
    row.get_ref()
        .iter()
        .map(|e| expr(ctx, scope, e, allowed, what))
        .collect()
}

/// A matrix given as rows: `rows` rows, each of `cols` entries (or all of one length
/// when `cols` is `None`). An empty matrix has no columns.
pub(crate) fn matrix(
    ctx: &Ctx,
    scope: &Scope,
    m: &Matrix,
    rows: Option<Dim>,
    cols: Option<Dim>,
    allowed: Allowed,
    what: &str,
) -> Result<Vec<Vec<Expr>>, ModelError> {
    let given = m.get_ref();
    if let Some(d) = rows {
        if given.len() != d.n {
            return Err(ctx.err(
                ErrorKind::Shape,
                Some(m.span()),
                format!("{what} has {} rows; expected {}", given.len(), d.describe()),
            ));
        }
    }
    let first = given.first().map(|r| r.get_ref().len());
    given
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let len = row.get_ref().len();
            match cols {
                Some(d) if len != d.n => Err(ctx.err(
                    ErrorKind::Shape,
                    Some(row.span()),
                    format!("row {} of {what} has {len} entries; expected {}", i + 1, d.describe()),
                )),
                None if Some(len) != first => Err(ctx.err(
                    ErrorKind::Shape,
                    Some(row.span()),
                    format!("row {} of {what} has {len} entries, row 1 has {}; rows must have equal length", i + 1, first.unwrap_or(0)),
                )),
                _ => vector(ctx, scope, row, None, allowed, what),
            }
        })
        .collect()
}
