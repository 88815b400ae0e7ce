//! `Model.simulate`: one run of `kinodyn::sim::simulate` of the model's compiled
//! system over [t₀, t_f] (t₀ = 0 by default), with the options and defaults of
//! `kinodyn simulate` (dopri5 with rtol = atol = 1e-9; u = 0 when no input is
//! given), the input of `inputs` and at most one terminal event (`events`); the
//! options and the check of the initial state that `batch` shares.
//!
//! The run releases the GIL; a callable input or event takes it back at each call,
//! and an exception it raises ends the run and is raised.

use crate::arrays::values;
use crate::errors::value_error;
use crate::events::condition;
use crate::inputs::{Raised, Signals, input};
use crate::model::PyModel;
use crate::system::build;
use crate::trajectory::PyTrajectory;
use kinodyn::constraints::{check_holonomic, check_holonomic_at};
use kinodyn::sim::{
    Budget, Dop853Options, Dopri5Options, Method, Options, Output, System, simulate,
};
use kinodyn_sym::Symbol;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// The options of a run as the caller gave them.
pub struct Run<'a> {
    /// `"rk4"`, `"dopri5"` or `"dop853"`.
    pub method: &'a str,
    /// The initial time t₀ (s).
    pub t0: f64,
    /// The final time t_f (s), > t₀.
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
    /// Which crossings of the event's g = 0 end the run: `"rising"`, `"falling"`,
    /// `"either"`.
    pub event_direction: &'a str,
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
    let (t0, tf) = (run.t0, run.tf);
    if !t0.is_finite() {
        return Err(PyValueError::new_err(format!(
            "t0 = {t0}: the initial time must be finite"
        )));
    }
    let span = positive(
        "tf - t0",
        tf - t0,
        "the final time less the initial time (tf > t0)",
    )?;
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
        let samples = (span / dt - 1e-9).ceil().max(1.0) + 1.0;
        if !adaptive && samples - 1.0 > budget.max_steps as f64 {
            return Err(PyValueError::new_err(format!(
                "dt = {dt}: tf/dt = {:.3e} steps, more than the max_steps = {} a run may take",
                span / dt,
                budget.max_steps
            )));
        }
        if samples > budget.max_samples as f64 {
            return Err(PyValueError::new_err(format!(
                "dt = {dt}: tf/dt = {:.3e} samples, more than the max_samples = {} a run may \
                 record",
                span / dt,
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
        let opts = Options::new(t0, tf, method);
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
        Options::new(t0, tf, Method::Rk4 { dt })
    };
    Ok(opts.with_budget(budget))
}

/// The initial configuration (the coordinates among the states) on the model's
/// holonomic constraints within `tolerance`, with the parameter values `at` (by
/// symbol; None: the model's own).
pub fn check_initial(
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
    events: Option<&Bound<'_, PyAny>>,
    form: Option<&str>,
    run: &Run<'_>,
) -> PyResult<PyTrajectory> {
    let opts = options(run)?;
    let system = build(py, model, form)?;
    let (states, inputs) = (system.state_names(), system.input_names());
    let x0 = values(x0, "x0", &states, true)?;
    check_initial(model, &states, &x0, None, run.holonomic_tolerance, "x0")?;
    let raised: Raised = Arc::new(Mutex::new(None));
    let mut input = input(model, run.t0, u, &states, &inputs, &raised)?;
    let opts = match condition(model, events, run.event_direction, &states, &raised)? {
        Some(c) => opts.with_event(c.event()),
        None => opts,
    };
    let x0_ref = &x0;
    let traj = py
        .detach(move || simulate(&system, &mut input, x0_ref, &opts))
        .map_err(value_error)?;
    if let Some(e) = raised.lock().ok().and_then(|mut r| r.take()) {
        return Err(e);
    }
    PyTrajectory::new(py, &traj, states, inputs, run.method)
}
