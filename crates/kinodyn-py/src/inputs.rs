//! The input u(t, x) of a run as the caller gives it: m numbers (constant), m
//! expression strings of `t`, the state names and the parameters (compiled, as
//! `kinodyn simulate --u`), a Python callable `u(t, x)` returning m values,
//! segments held one after another, or a table of samples.
//!
//! A callable runs with the GIL taken back at each call; an exception it raises is
//! kept (`Raised`), makes its values NaN, which ends the run, and is raised by the
//! caller of the run.

use crate::arrays::{array, points, series, values};
use crate::model::PyModel;
use kinodyn::sim::{ExpressionInput, Input, Interpolation, Piecewise, Segment, Table};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyString;
use std::sync::{Arc, Mutex};

/// The first exception a callable input raised during a run.
pub type Raised = Arc<Mutex<Option<PyErr>>>;

/// A Python callable `f(t, x)` as an input of m values (`what` names it in
/// messages); an exception (or a result that is not m numbers) is kept in `raised`
/// and makes the values NaN.
pub fn callable(f: Py<PyAny>, what: &'static str, inputs: Vec<String>, raised: Raised) -> Input {
    let m = inputs.len();
    Input::closure(m, move |t, x, out| {
        let failed = raised.lock().map_or(true, |r| r.is_some());
        if failed {
            out.fill(f64::NAN);
            return;
        }
        let result = Python::attach(|py| -> PyResult<Vec<f64>> {
            let x = array(py, &[x.len()], x.to_vec())?;
            let u = f.bind(py).call1((t, x))?;
            values(&u, what, &inputs, false)
        });
        match result {
            Ok(u) => out.copy_from_slice(&u),
            Err(e) => {
                out.fill(f64::NAN);
                if let Ok(mut r) = raised.lock() {
                    *r = Some(e);
                }
            }
        }
    })
}

/// Where the input of a run comes from: at most one of `u`, `segments`, `table`.
pub struct Signals<'a, 'py> {
    /// u: numbers, expressions or a callable.
    pub u: Option<&'a Bound<'py, PyAny>>,
    /// Segments (duration, inputs), one after another from t = 0.
    pub segments: Option<&'a Bound<'py, PyAny>>,
    /// Samples (t, U) interpolated.
    pub table: Option<&'a Bound<'py, PyAny>>,
    /// Hold each sample of the table until the next (zero-order hold).
    pub hold: bool,
}

/// m numbers (a constant input) or m expressions of `t`, the states and the
/// parameters (numbers among them are expressions too); `what` names the argument.
pub fn fixed(
    model: &PyModel,
    u: &Bound<'_, PyAny>,
    what: &str,
    states: &[String],
    inputs: &[String],
) -> PyResult<Input> {
    let items: Vec<Bound<'_, PyAny>> = if u.is_instance_of::<PyString>() {
        vec![u.clone()]
    } else {
        match u.try_iter() {
            Ok(it) => it.collect::<PyResult<_>>()?,
            Err(_) => vec![u.clone()],
        }
    };
    if !items.iter().any(|i| i.is_instance_of::<PyString>()) {
        return Ok(Input::constant(&values(u, what, inputs, true)?));
    }
    if items.len() != inputs.len() {
        return Err(PyValueError::new_err(format!(
            "{what}: expected {} expressions ({}), got {}",
            inputs.len(),
            inputs.join(", "),
            items.len()
        )));
    }
    let mut exprs = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        let text = item.str()?.to_string();
        let e = kinodyn_sym::parse(&text)
            .map_err(|e| PyValueError::new_err(format!("{what}[{i}] = {text:?}: {e}")))?;
        exprs.push(e);
    }
    let params: Vec<(&str, f64)> = model
        .model()
        .parameters()
        .iter()
        .map(|p| (p.name.as_str(), p.value))
        .collect();
    let e = ExpressionInput::new(&exprs, states, &params)
        .map_err(|e| PyValueError::new_err(format!("{what}: {e}")))?;
    Ok(Input::Expression(e))
}

/// `segments=[(duration, inputs), ...]` from `t0` on: each segment's inputs
/// (numbers or expressions of its own time `t`, from 0 at its start, and the
/// states) held for its duration (s, > 0); the last goes on past its end.
fn piecewise(
    model: &PyModel,
    t0: f64,
    segments: &Bound<'_, PyAny>,
    states: &[String],
    inputs: &[String],
) -> PyResult<Input> {
    let mut out = Vec::new();
    for (i, seg) in segments.try_iter()?.enumerate() {
        let seg = seg?;
        let what = format!("segments[{i}]");
        let (duration, u): (f64, Bound<'_, PyAny>) = seg
            .extract()
            .map_err(|_| PyValueError::new_err(format!("{what}: expected (duration, inputs)")))?;
        if !(duration.is_finite() && duration > 0.0) {
            return Err(PyValueError::new_err(format!(
                "{what}: the duration {duration} must be finite and > 0"
            )));
        }
        out.push(Segment {
            duration,
            input: fixed(model, &u, &what, states, inputs)?,
        });
    }
    if out.is_empty() {
        return Err(PyValueError::new_err(
            "segments: expected at least one segment",
        ));
    }
    Ok(Input::Piecewise(Piecewise::new(t0, out)))
}

/// `table=(t, U)`: samples at the strictly increasing times t (K,) of the inputs U
/// (K, m), interpolated linearly or held.
fn sampled(table: &Bound<'_, PyAny>, hold: bool, inputs: &[String]) -> PyResult<Input> {
    let (t, u): (Bound<'_, PyAny>, Bound<'_, PyAny>) = table.extract().map_err(|_| {
        PyValueError::new_err("table: expected (t, U), arrays of shapes (K,) and (K, m)")
    })?;
    let times = series(&t, "table t")?;
    let rows = points(&u, "table U", inputs)?;
    let m = inputs.len();
    let values: Vec<Vec<f64>> = match rows.count {
        Some(k) => (0..k)
            .map(|i| rows.values[i * m..(i + 1) * m].to_vec())
            .collect(),
        None => vec![rows.values],
    };
    let how = if hold {
        Interpolation::ZeroOrderHold
    } else {
        Interpolation::Linear
    };
    Table::new(inputs.to_vec(), times, values, how)
        .map(Input::Table)
        .map_err(|e| PyValueError::new_err(format!("table: {e}")))
}

/// The input of a run that starts at `t0` (see the module docs).
pub fn input(
    model: &PyModel,
    t0: f64,
    given: &Signals<'_, '_>,
    states: &[String],
    inputs: &[String],
    raised: &Raised,
) -> PyResult<Input> {
    let u = given.u.filter(|u| !u.is_none());
    let segments = given.segments.filter(|s| !s.is_none());
    let table = given.table.filter(|s| !s.is_none());
    if [u.is_some(), segments.is_some(), table.is_some()]
        .iter()
        .filter(|g| **g)
        .count()
        > 1
    {
        return Err(PyValueError::new_err(
            "u, segments, table: give the input one way only",
        ));
    }
    if given.hold && table.is_none() {
        return Err(PyValueError::new_err("hold: holds the samples of a table"));
    }
    if let Some(s) = segments {
        return piecewise(model, t0, s, states, inputs);
    }
    if let Some(t) = table {
        return sampled(t, given.hold, inputs);
    }
    let Some(u) = u else {
        return Ok(Input::constant(&vec![0.0; inputs.len()]));
    };
    if u.is_callable() {
        return Ok(callable(
            u.clone().unbind(),
            "u(t, x)",
            inputs.to_vec(),
            raised.clone(),
        ));
    }
    fixed(model, u, "u", states, inputs)
}
