//! `kinodyn.Trajectory`: the samples of a run of `kinodyn::sim::simulate` as NumPy
//! arrays, with how the run ended and its work counters.

use crate::arrays::array;
use kinodyn::sim::{Status, Trajectory};
use pyo3::prelude::*;
use pyo3::types::PyDict;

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
    /// The Python view of `traj`, whose columns are named `state` and `inputs`.
    pub fn new(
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
