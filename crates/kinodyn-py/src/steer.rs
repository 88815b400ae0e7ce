//! `kinodyn.steer`: `kinodyn::plan::steer`, as a dict with the keys and values of
//! `kinodyn steer --json` (docs/cli.md; without `plot`): the report is serialised as
//! the command line serialises it and read back by Python's `json`.

use crate::model::PyModel;
use kinodyn::plan::steer::{SteerError, SteerMethod, SteerOptions, SteerVehicle};
use kinodyn::plan::{PlanError, Pose};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A pose [x, y, θ] from a sequence of three numbers.
fn pose(which: &str, v: Vec<f64>) -> PyResult<Pose> {
    <[f64; 3]>::try_from(v.as_slice()).map_err(|_| {
        PyValueError::new_err(format!(
            "{which}: expected 3 numbers (x, y, theta), got {}",
            v.len()
        ))
    })
}

/// A steering error as a Python exception: what the request gets wrong (a model
/// that is not a vehicle, a planner the vehicle does not offer, a bound out of
/// range) is a `ValueError`; a planner finding no path, or a simulation that fails,
/// a `RuntimeError`.
fn steer_error(e: SteerError) -> PyErr {
    match e {
        SteerError::Plan {
            source: PlanError::NoPath { .. },
            ..
        }
        | SteerError::Compile(_)
        | SteerError::Simulation(_)
        | SteerError::RunStatus(_)
        | SteerError::NoSamples => PyRuntimeError::new_err(e.to_string()),
        e => PyValueError::new_err(e.to_string()),
    }
}

/// `kinodyn.steer(model, start, goal, method=None, v_max=1.0, omega_max=1.0,
/// phi_max=None, tolerance=1e-6)`: the plan from `start` to `goal` (poses x, y, θ in
/// m, m, rad) by the planner for the vehicle the model's G(q) is, run through the
/// model's own simulation; a dict with the keys of `kinodyn steer --json`. A plan
/// that misses the goal by more than `tolerance` has `status` "missed".
#[pyfunction]
#[pyo3(signature = (model, start, goal, method=None, v_max=1.0, omega_max=1.0, phi_max=None, tolerance=1e-6))]
#[allow(clippy::too_many_arguments)]
pub fn steer<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    start: Vec<f64>,
    goal: Vec<f64>,
    method: Option<&str>,
    v_max: f64,
    omega_max: f64,
    phi_max: Option<f64>,
    tolerance: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let start = pose("start", start)?;
    let goal = pose("goal", goal)?;
    let method = match method {
        None => None,
        Some(name) => Some(SteerMethod::from_name(name).ok_or_else(|| {
            let names: Vec<&str> = SteerMethod::ALL.iter().map(|m| m.name()).collect();
            PyValueError::new_err(format!(
                "method {name:?}: expected one of {}",
                names.join(", ")
            ))
        })?),
    };
    let options = SteerOptions {
        method,
        v_max,
        omega_max,
        phi_max,
        tolerance,
    };
    let m = model.model();
    let text = py.detach(|| -> PyResult<String> {
        let report = SteerVehicle::of(m)
            .and_then(|v| v.steer(m, &start, &goal, &options))
            .map_err(steer_error)?;
        serde_json::to_string(&report).map_err(|e| PyRuntimeError::new_err(e.to_string()))
    })?;
    Ok(py
        .import("json")?
        .getattr("loads")?
        .call1((text,))?
        .cast_into::<PyDict>()?)
}
