//! The library's errors as Python exceptions.
//!
//! - A bad model file is `kinodyn.ModelError` (a subclass of `ValueError`) with the
//!   attributes `file`, `line`, `column` (1-based; `None` where the error has no
//!   place), `kind` (`"expression"`, `"unknown_key"`, …) and `message`; its text
//!   is the library's `file:line:column: message`.
//! - Everything else that the input of a call gets wrong (a parameter the model does
//!   not have, a state of the wrong length, a form the model's kind does not take,
//!   an option out of range) is a `ValueError` with the library's message.

use kinodyn::model::{ErrorKind, ModelError as LibModelError};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

pyo3::create_exception!(
    kinodyn,
    ModelError,
    PyValueError,
    "A model file (or model text) that cannot be read: the attributes `file`, `line`, \
     `column` (1-based, None where the error has no place), `kind` and `message` say \
     where and what."
);

/// The snake-case name of an error kind (`UnknownKey` → `unknown_key`).
fn kind_name(kind: ErrorKind) -> String {
    let mut out = String::new();
    for (i, c) in format!("{kind:?}").chars().enumerate() {
        if c.is_ascii_uppercase() {
            if i > 0 {
                out.push('_');
            }
            out.push(c.to_ascii_lowercase());
        } else {
            out.push(c);
        }
    }
    out
}

/// A [`LibModelError`] as a Python exception: a wrong parameter or variant asked of a
/// model that was read is a `ValueError` (bad input of the call); a mistake of the
/// file is a `kinodyn.ModelError` with its place.
pub fn model_error(py: Python<'_>, e: &LibModelError) -> PyErr {
    match e.kind() {
        ErrorKind::UnknownParameter | ErrorKind::UnknownVariant => {
            return PyValueError::new_err(e.message().to_string());
        }
        ErrorKind::Value if e.line_col().is_none() => {
            return PyValueError::new_err(e.message().to_string());
        }
        _ => {}
    }
    let err = ModelError::new_err(e.to_string());
    let value = err.value(py);
    let (line, column) = match e.line_col() {
        Some((l, c)) => (Some(l), Some(c)),
        None => (None, None),
    };
    let set = || -> PyResult<()> {
        value.setattr("file", e.origin())?;
        value.setattr("line", line)?;
        value.setattr("column", column)?;
        value.setattr("kind", kind_name(e.kind()))?;
        value.setattr("message", e.message())?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(other) => other,
    }
}

/// Any other error of the library, as a `ValueError` with its message.
pub fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}
