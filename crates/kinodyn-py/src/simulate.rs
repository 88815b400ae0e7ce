//! `Model.simulate` and `kinodyn.Trajectory`: one run of `kinodyn::sim::simulate`
//! of the model's compiled system, with the options and defaults of
//! `kinodyn simulate` (the run starts at t = 0; dopri5 with rtol = atol = 1e-9;
//! u = 0 when no input is given).
//!
//! The input u(t, x) is m numbers (constant), m expression strings of `t`, the
//! state names and the parameters (compiled, as `--u`), or a Python callable
//! `u(t, x)` returning m values. The run releases the GIL; a callable takes it
//! back at each call, and an exception it raises ends the run and is raised.

use crate::arrays::{array, points, series, values};
use crate::errors::value_error;
use crate::model::PyModel;
use crate::system::build;
use kinodyn::constraints::{check_holonomic, check_holonomic_at};
use kinodyn::sim::{
    Budget, Dop853Options, Dopri5Options, ExpressionInput, Input, Interpolation, Method, Options,
    Output, Piecewise, Segment, Status, System, Table, Trajectory, simulate,
};
use kinodyn_sym::Symbol;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// The options of a run as the caller gave them.
pub struct Run<'a> {
    /// `"rk4"`, `"dopri5"` or `"dop853"`.
    pub method: &'a str,
    /// The final time (s), > 0.
    pub tf: f64,
    /// The relative tolerance of the adaptive methods.
    pub rtol: Option<f64>,
    /// Their absolute tolerance.
    pub atol: Option<f64>,
    /// rk4's step, or the adaptive methods' output spacing (s).
    pub dt: Option<f64>,
    /// The most steps of the run.
    pub max_steps: u64,
    /// The most samples of the run.
    pub max_samples: usize,
    /// τ of |hᵢ(q₀)| ≤ τ · max(1, Σ|terms|) for the initial configuration.
    pub holonomic_tolerance: f64,
}

/// The default relative and absolute tolerance of the adaptive methods.
const DEFAULT_TOLERANCE: f64 = 1e-9;

fn positive(name: &str, v: f64, what: &str) -> PyResult<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(PyValueError::new_err(format!(
            "{name} = {v}: {what} must be finite and > 0"
        )))
    }
}

/// The library's options for `run`, refused as `kinodyn simulate` refuses its
/// flags (a grid of more steps or samples than the budget allows, before any work).
pub fn options(run: &Run<'_>) -> PyResult<Options> {
    let tf = positive("tf", run.tf, "the final time (the run starts at t = 0)")?;
    let dt = run.dt.map(|d| positive("dt", d, "the step")).transpose()?;
    if run.max_steps == 0 {
        return Err(PyValueError::new_err(
            "max_steps = 0: a run needs at least 1 step",
        ));
    }
    if run.max_samples == 0 {
        return Err(PyValueError::new_err(
            "max_samples = 0: a run records at least its initial sample",
        ));
    }
    let budget = Budget {
        max_steps: run.max_steps,
        max_samples: run.max_samples,
    };
    let adaptive = match run.method {
        "rk4" => false,
        "dopri5" | "dop853" => true,
        other => {
            return Err(PyValueError::new_err(format!(
                "method {other:?}: the methods are \"rk4\", \"dopri5\" and \"dop853\""
            )));
        }
    };
    if let Some(dt) = dt {
        let samples = (tf / dt - 1e-9).ceil().max(1.0) + 1.0;
        if !adaptive && samples - 1.0 > budget.max_steps as f64 {
            return Err(PyValueError::new_err(format!(
                "dt = {dt}: tf/dt = {:.3e} steps, more than the max_steps = {} a run may take",
                tf / dt,
                budget.max_steps
            )));
        }
        if samples > budget.max_samples as f64 {
            return Err(PyValueError::new_err(format!(
                "dt = {dt}: tf/dt = {:.3e} samples, more than the max_samples = {} a run may \
                 record",
                tf / dt,
                budget.max_samples
            )));
        }
    }
    let opts = if adaptive {
        let tolerance = |name: &str, given: Option<f64>| match given {
            None => Ok(DEFAULT_TOLERANCE),
            Some(v) => positive(name, v, "the tolerance"),
        };
        let (rtol, atol) = (tolerance("rtol", run.rtol)?, tolerance("atol", run.atol)?);
        let method = if run.method == "dop853" {
            Method::Dop853(Dop853Options {
                rtol,
                atol,
                ..Dop853Options::default()
            })
        } else {
            Method::Dopri5(Dopri5Options {
                rtol,
                atol,
                ..Dopri5Options::default()
            })
        };
        let opts = Options::new(0.0, tf, method);
        match dt {
            Some(dt) => opts.with_output(Output::Every(dt)),
            None => opts,
        }
    } else {
        if run.rtol.is_some() || run.atol.is_some() {
            return Err(PyValueError::new_err(
                "rtol, atol: rk4 takes a fixed step (dt) and no tolerance; use method=\"dopri5\" \
                 or \"dop853\"",
            ));
        }
        let dt = dt.ok_or_else(|| {
            PyValueError::new_err("dt: method=\"rk4\" needs its step, e.g. dt=0.01")
        })?;
        Options::new(0.0, tf, Method::Rk4 { dt })
    };
    Ok(opts.with_budget(budget))
}

/// The first exception a callable input raised during a run.
pub(crate) type Raised = Arc<Mutex<Option<PyErr>>>;

/// A Python callable `u(t, x)` as an input of m values; an exception (or a result
/// that is not m numbers) is kept in `raised` and makes u NaN, which ends the run.
fn callable(f: Py<PyAny>, inputs: Vec<String>, raised: Raised) -> Input {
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
            values(&u, "u(t, x)", &inputs, false)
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
fn fixed(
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

/// `segments=[(duration, inputs), ...]`: each segment's inputs (numbers or
/// expressions of its own time `t`, from 0 at its start, and the states) held for
/// its duration (s, > 0); the last goes on past its end.
fn piecewise(
    model: &PyModel,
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
    Ok(Input::Piecewise(Piecewise::new(0.0, out)))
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

/// The input of a run (see the module docs).
pub(crate) fn input(
    model: &PyModel,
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
        return piecewise(model, s, states, inputs);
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
            inputs.to_vec(),
            raised.clone(),
        ));
    }
    fixed(model, u, "u", states, inputs)
}

/// The initial configuration (the coordinates among the states) on the model's
/// holonomic constraints within `tolerance`, with the parameter values `at` (by
/// symbol; None: the model's own).
pub(crate) fn check_initial(
    model: &PyModel,
    states: &[String],
    x0: &[f64],
    at: Option<&HashMap<Symbol, f64>>,
    tolerance: f64,
    what: &str,
) -> PyResult<()> {
    if !(tolerance.is_finite() && tolerance >= 0.0) {
        return Err(PyValueError::new_err(format!(
            "holonomic_tolerance = {tolerance}: must be a finite number, 0 or more"
        )));
    }
    let m = model.model();
    if m.holonomic().is_empty() {
        return Ok(());
    }
    let q0: Option<Vec<f64>> = m
        .coordinate_names()
        .iter()
        .map(|c| states.iter().position(|s| s == c).map(|i| x0[i]))
        .collect();
    match q0 {
        Some(q0) => match at {
            Some(at) => check_holonomic_at(m, &q0, at, tolerance),
            None => check_holonomic(m, &q0, tolerance),
        }
        .map_err(|e| PyValueError::new_err(format!("{what}: {e}"))),
        None => Ok(()),
    }
}

/// `Model.simulate`.
pub fn single(
    py: Python<'_>,
    model: &PyModel,
    x0: &Bound<'_, PyAny>,
    u: &Signals<'_, '_>,
    form: Option<&str>,
    run: &Run<'_>,
) -> PyResult<PyTrajectory> {
    let opts = options(run)?;
    let system = build(py, model, form)?;
    let (states, inputs) = (system.state_names(), system.input_names());
    let x0 = values(x0, "x0", &states, true)?;
    check_initial(model, &states, &x0, None, run.holonomic_tolerance, "x0")?;
    let raised: Raised = Arc::new(Mutex::new(None));
    let mut input = input(model, u, &states, &inputs, &raised)?;
    let x0_ref = &x0;
    let traj = py
        .detach(move || simulate(&system, &mut input, x0_ref, &opts))
        .map_err(value_error)?;
    if let Some(e) = raised.lock().ok().and_then(|mut r| r.take()) {
        return Err(e);
    }
    PyTrajectory::new(py, &traj, states, inputs, run.method)
}

/// A simulated trajectory: the samples `t` (shape (N,)), `x` (N, n), `u` (N, m),
/// the diagnostics `energy` and `constraint_residual` (N,) where the system has
/// them (else None), and how the run ended: `status` (`"finished"`, `"event"`,
/// `"step_underflow"`, `"non_finite"`, `"singular_mass_matrix"`, `"step_budget"`,
/// `"sample_budget"`) and `success` (finished or event).
#[pyclass(name = "Trajectory", module = "kinodyn", frozen)]
pub struct PyTrajectory {
    #[pyo3(get)]
    t: Py<PyAny>,
    #[pyo3(get)]
    x: Py<PyAny>,
    #[pyo3(get)]
    u: Py<PyAny>,
    #[pyo3(get)]
    energy: Option<Py<PyAny>>,
    #[pyo3(get)]
    constraint_residual: Option<Py<PyAny>>,
    status: Status,
    /// The names of the state components (the columns of `x`).
    #[pyo3(get)]
    state: Vec<String>,
    /// The names of the inputs (the columns of `u`).
    #[pyo3(get)]
    inputs: Vec<String>,
    /// The integrator.
    #[pyo3(get)]
    method: String,
    rhs_evaluations: usize,
    accepted_steps: usize,
    rejected_steps: usize,
}

impl PyTrajectory {
    pub(crate) fn new(
        py: Python<'_>,
        traj: &Trajectory,
        state: Vec<String>,
        inputs: Vec<String>,
        method: &str,
    ) -> PyResult<Self> {
        let k = traj.t.len();
        let column = |v: &Option<Vec<f64>>| -> PyResult<Option<Py<PyAny>>> {
            v.as_ref()
                .map(|v| array(py, &[v.len()], v.clone()).map(Bound::unbind))
                .transpose()
        };
        Ok(PyTrajectory {
            t: array(py, &[k], traj.t.clone())?.unbind(),
            x: array(py, &[k, state.len()], traj.x.as_flat().to_vec())?.unbind(),
            u: array(py, &[k, inputs.len()], traj.u.as_flat().to_vec())?.unbind(),
            energy: column(&traj.energy)?,
            constraint_residual: column(&traj.constraint_residual)?,
            status: traj.status,
            state,
            inputs,
            method: method.to_string(),
            rhs_evaluations: traj.stats.rhs_evaluations,
            accepted_steps: traj.stats.accepted_steps,
            rejected_steps: traj.stats.rejected_steps,
        })
    }
}

#[pymethods]
impl PyTrajectory {
    /// How the run ended.
    #[getter]
    fn status(&self) -> &'static str {
        self.status.as_str()
    }

    /// Whether the run ended normally (`finished` or `event`).
    #[getter]
    fn success(&self) -> bool {
        self.status.is_success()
    }

    /// The work counters: `rhs_evaluations`, `accepted_steps`, `rejected_steps`.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("rhs_evaluations", self.rhs_evaluations)?;
        d.set_item("accepted_steps", self.accepted_steps)?;
        d.set_item("rejected_steps", self.rejected_steps)?;
        Ok(d)
    }

    fn __len__(&self, py: Python<'_>) -> PyResult<usize> {
        self.t.bind(py).len()
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "Trajectory(status={:?}, samples={}, state=[{}], inputs=[{}])",
            self.status.as_str(),
            self.__len__(py)?,
            self.state.join(", "),
            self.inputs.join(", ")
        ))
    }
}
