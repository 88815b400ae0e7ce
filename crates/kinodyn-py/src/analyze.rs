//! `Model.analyze`: `kinodyn::analysis::report`, as a dict with the keys and values
//! of `kinodyn analyze --json` (docs/cli.md): the report is serialised as the command
//! line serialises it and read back by Python's `json`, so the two agree key by key.

use crate::errors::value_error;
use crate::model::PyModel;
use kinodyn::analysis::report::report;
use kinodyn_sym::Symbol;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

/// The point of `at`: name → number or constant expression.
fn point(at: Option<&Bound<'_, PyDict>>) -> PyResult<Option<Vec<(Symbol, f64)>>> {
    let Some(at) = at else {
        return Ok(None);
    };
    let mut out = Vec::new();
    for (k, v) in at.iter() {
        let name: String = k
            .extract()
            .map_err(|_| PyValueError::new_err("at: the names must be strings"))?;
        let value = if let Ok(s) = v.cast::<PyString>() {
            let text = s.to_cow()?;
            let e = kinodyn_sym::parse(&text)
                .map_err(|e| PyValueError::new_err(format!("at[{name:?}] = {text:?}: {e}")))?;
            kinodyn_sym::eval(&e, &[]).map_err(|e| {
                PyValueError::new_err(format!(
                    "at[{name:?}] = {text:?}: the value must be a number or an expression of \
                     numbers, but it has the symbol `{}`",
                    e.0
                ))
            })?
        } else {
            v.extract::<f64>()
                .map_err(|_| PyValueError::new_err(format!("at[{name:?}]: expected a number")))?
        };
        out.push((Symbol::new(&name), value));
    }
    Ok(Some(out))
}

/// `Model.analyze`.
pub fn analyze<'py>(
    py: Python<'py>,
    model: &PyModel,
    at: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let at = point(at)?;
    let m = model.model();
    let text = py.detach(|| -> PyResult<String> {
        let r = report(m, at.as_deref()).map_err(value_error)?;
        serde_json::to_string(&r).map_err(value_error)
    })?;
    Ok(py
        .import("json")?
        .getattr("loads")?
        .call1((text,))?
        .cast_into::<PyDict>()?)
}
