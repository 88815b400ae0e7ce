//! The methods of `kinodyn.Model` that Python calls: loading a model (built-in, from
//! a file, from text), its properties, and the calls that derive, evaluate, compile,
//! simulate and analyse it, each handed to the file of its own.
//!
//! A model pickles as its file's text, origin, variant and the parameter values as
//! given; unpickling reads the text again, so the copy is the same model.

use crate::errors::model_error;
use crate::inputs::Signals;
use crate::model::{PyModel, overrides};
use crate::trajectory::PyTrajectory;
use crate::{analyze, batch, derivation, evaluate, simulate, system};
use kinodyn::model::{Model, builtin};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

#[pymethods]
impl PyModel {
    /// The built-in model `name` (see `kinodyn.builtin_models()`), with `variant`
    /// merged in and `params` set.
    #[staticmethod]
    #[pyo3(signature = (name, variant=None, params=None))]
    fn builtin(
        py: Python<'_>,
        name: &str,
        variant: Option<&str>,
        params: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let Some(b) = builtin::get(name) else {
            let known: Vec<&str> = builtin::list().iter().map(|(n, _)| *n).collect();
            return Err(PyValueError::new_err(format!(
                "`{name}` is not a built-in model; the built-in models are: {}",
                known.join(", ")
            )));
        };
        let model = Model::from_str(b.text, &format!("{}.toml", b.name))
            .map_err(|e| model_error(py, &e))?;
        PyModel::new(py, model, variant, overrides(params)?)
    }

    /// The model file at `path` (a `str` or `os.PathLike`), read up to 4 MiB. As on
    /// the command line, a built-in model's name wins over a file of that name:
    /// write `./unicycle` for the file.
    #[staticmethod]
    #[pyo3(signature = (path, variant=None, params=None))]
    fn load(
        py: Python<'_>,
        path: std::path::PathBuf,
        variant: Option<&str>,
        params: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let path = path.to_string_lossy();
        let model = Model::load(&path).map_err(|e| model_error(py, &e))?;
        PyModel::new(py, model, variant, overrides(params)?)
    }

    /// A model from the text of a model file; `origin` names it in error messages.
    #[staticmethod]
    #[pyo3(signature = (text, variant=None, params=None, origin="<string>"))]
    fn from_toml(
        py: Python<'_>,
        text: &str,
        variant: Option<&str>,
        params: Option<&Bound<'_, PyAny>>,
        origin: &str,
    ) -> PyResult<Self> {
        let model = Model::from_str(text, origin).map_err(|e| model_error(py, &e))?;
        PyModel::new(py, model, variant, overrides(params)?)
    }

    /// The same model with these parameter values set on top of its own.
    fn with_params(&self, py: Python<'_>, params: &Bound<'_, PyAny>) -> PyResult<Self> {
        PyModel::with_overrides(
            py,
            self.model().clone(),
            self.overrides().to_vec(),
            overrides(Some(params))?,
        )
    }

    /// The model file's variant `name` merged in (variants do not stack: it starts
    /// from the file), the parameter values kept.
    #[pyo3(name = "with_variant")]
    fn py_with_variant(&self, py: Python<'_>, name: &str) -> PyResult<Self> {
        PyModel::with_variant(self, py, name)
    }

    /// The model's name.
    #[getter]
    fn name(&self) -> &str {
        self.model().name()
    }

    /// A one-line description.
    #[getter]
    fn title(&self) -> &str {
        self.model().title()
    }

    /// The file name (or built-in name) it was read from.
    #[getter]
    fn origin(&self) -> &str {
        self.model().origin()
    }

    /// `"kinematic"`, `"dynamic"`, `"nonholonomic_dynamic"` or `"dynamic_extension"`.
    #[getter]
    fn kind(&self) -> &'static str {
        self.model().kind().as_str()
    }

    /// The names of the n coordinates q, in file order.
    #[getter]
    fn coordinates(&self) -> Vec<String> {
        self.model()
            .coordinate_names()
            .iter()
            .map(|s| s.to_string())
            .collect()
    }

    /// The parameters and their current values, in file order.
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for p in self.model().parameters() {
            d.set_item(&p.name, p.value)?;
        }
        Ok(d)
    }

    /// The names of the inputs u of ẋ = f(x) + g(x)u (a kinematic model's are its
    /// pseudo-velocities v; a dynamic extension's the accelerations v̇).
    #[getter]
    fn inputs(&self) -> PyResult<Vec<String>> {
        Ok(self.state_and_inputs()?.1)
    }

    /// The names of the state x: q (kinematic), (q, q̇) (dynamic), or (q, v).
    #[getter]
    fn state(&self) -> PyResult<Vec<String>> {
        Ok(self.state_and_inputs()?.0)
    }

    /// The variant merged in, or None.
    #[getter]
    fn variant(&self) -> Option<&str> {
        self.model().variant()
    }

    /// The variants the file offers: name → description (None where it has none).
    #[getter]
    fn variants<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, doc) in self.model().variants() {
            d.set_item(name, doc.as_deref())?;
        }
        Ok(d)
    }

    /// The model as one model file of its own: the variant merged in and the
    /// parameter values written as the parameters' values.
    #[getter]
    fn text(&self) -> String {
        self.model().merged_text()
    }

    /// The model's objects as expressions (see `Derivation`): with `jacobians`, also
    /// ∂ẋ/∂x and ∂ẋ/∂u where they are symbolic; with `explicit_inverse` (dynamic
    /// models, n ≤ 3), f, g and ẋ with M(q)⁻¹ written out.
    #[pyo3(signature = (jacobians=false, explicit_inverse=false))]
    fn derive(
        &self,
        py: Python<'_>,
        jacobians: bool,
        explicit_inverse: bool,
    ) -> PyResult<derivation::PyDerivation> {
        let d = py.detach(|| self.derivation(jacobians, explicit_inverse))?;
        Ok(derivation::PyDerivation::new(d))
    }

    /// The model's objects as numbers at a point: a dict of NumPy arrays under the
    /// keys of `kinodyn eval --json`. `q` has n values; `qdot` (dynamic) or `v`
    /// (nonholonomic dynamic, dynamic extension) the velocities (default 0); `u` the
    /// inputs (for a kinematic model its pseudo-velocities): the entries that need
    /// them (`xdot`, `dfdx`, `dfdu`, `lambda`) appear only with `u`; `qddot` the
    /// accelerations of τ = M q̈ + b.
    #[pyo3(signature = (q, qdot=None, v=None, u=None, qddot=None, jacobians=false))]
    #[allow(clippy::too_many_arguments)]
    fn eval<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qdot: Option<&Bound<'py, PyAny>>,
        v: Option<&Bound<'py, PyAny>>,
        u: Option<&Bound<'py, PyAny>>,
        qddot: Option<&Bound<'py, PyAny>>,
        jacobians: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let point = evaluate::Given {
            q,
            qdot,
            v,
            u,
            qddot,
        };
        evaluate::eval(py, self, &point, jacobians)
    }

    /// The model compiled as a runnable system ẋ = f(x, u) (see `System`), in its
    /// own form or in `form` (`"reduced"`, `"multipliers"`,
    /// `"pseudo_accelerations"` for a nonholonomic dynamic model). It pickles as the
    /// model and the form.
    #[pyo3(signature = (form=None))]
    fn compile(slf: &Bound<'_, Self>, form: Option<&str>) -> PyResult<system::PySystem> {
        system::compile(slf, form)
    }

    /// One run from `x0` at `t0` (default 0) to `tf` (see `kinodyn.Trajectory`).
    ///
    /// `u`: None (u = 0), m numbers (constant), m expression strings of `t`, the
    /// state names and the parameters, or a callable `u(t, x)` returning m values.
    /// Or `segments=[(duration, inputs), ...]`, each segment's inputs in its own
    /// time `t`, the last going on past its end; or `table=(t, U)`, samples (K,)
    /// and (K, m) interpolated linearly (`hold=True`: held).
    /// `method`: `"dopri5"` (default), `"dop853"` (both adaptive, `rtol`, `atol`
    /// default 1e-9, `dt` the output spacing, absent: every step) or `"rk4"` (the
    /// fixed step `dt`, needed). A run that fails (a singular mass matrix, a
    /// non-finite value, a budget reached) returns the trajectory so far with its
    /// `status`.
    /// `events`: the condition g(t, x) of a terminal event, an expression string
    /// (of `t`, the states, the parameters) or a callable returning a number; the
    /// run ends where g crosses zero in `event_direction` (`"rising"`,
    /// `"falling"`, `"either"`), located to 1e-12 s, with the status `"event"`.
    #[pyo3(signature = (x0, tf, u=None, method="dopri5", rtol=None, atol=None, dt=None, form=None, max_steps=10_000_000, max_samples=10_000_000, holonomic_tolerance=1e-9, segments=None, table=None, hold=false, t0=0.0, events=None, event_direction="either"))]
    #[allow(clippy::too_many_arguments)]
    fn simulate(
        &self,
        py: Python<'_>,
        x0: &Bound<'_, PyAny>,
        tf: f64,
        u: Option<&Bound<'_, PyAny>>,
        method: &str,
        rtol: Option<f64>,
        atol: Option<f64>,
        dt: Option<f64>,
        form: Option<&str>,
        max_steps: u64,
        max_samples: usize,
        holonomic_tolerance: f64,
        segments: Option<&Bound<'_, PyAny>>,
        table: Option<&Bound<'_, PyAny>>,
        hold: bool,
        t0: f64,
        events: Option<&Bound<'_, PyAny>>,
        event_direction: &str,
    ) -> PyResult<PyTrajectory> {
        let run = simulate::Run {
            method,
            t0,
            tf,
            rtol,
            atol,
            dt,
            max_steps,
            max_samples,
            holonomic_tolerance,
            event_direction,
        };
        let signals = Signals {
            u,
            segments,
            table,
            hold,
        };
        simulate::single(py, self, x0, &signals, events, form, &run)
    }

    /// One run from each row of `x0` (shape (N, n), or one state for every run)
    /// and/or each set of parameter values `params` (a dict from parameter names to
    /// a number, or to N numbers: one per run), in parallel with the GIL released,
    /// on `threads` threads (default: the machine's cores): a list of N
    /// `Trajectory` in row order, or with `final_only=True` the (N, n) array of the
    /// final states x(tf) (a row of NaN for a run that did not succeed). The other
    /// arguments are those of `simulate`, except that `u` and `events` are numbers
    /// or expression strings (not callables).
    #[pyo3(signature = (x0, tf, u=None, method="dopri5", rtol=None, atol=None, dt=None, form=None, max_steps=10_000_000, max_samples=10_000_000, holonomic_tolerance=1e-9, segments=None, table=None, hold=false, threads=None, params=None, final_only=false, t0=0.0, events=None, event_direction="either"))]
    #[allow(clippy::too_many_arguments)]
    fn simulate_batch(
        &self,
        py: Python<'_>,
        x0: &Bound<'_, PyAny>,
        tf: f64,
        u: Option<&Bound<'_, PyAny>>,
        method: &str,
        rtol: Option<f64>,
        atol: Option<f64>,
        dt: Option<f64>,
        form: Option<&str>,
        max_steps: u64,
        max_samples: usize,
        holonomic_tolerance: f64,
        segments: Option<&Bound<'_, PyAny>>,
        table: Option<&Bound<'_, PyAny>>,
        hold: bool,
        threads: Option<usize>,
        params: Option<&Bound<'_, PyAny>>,
        final_only: bool,
        t0: f64,
        events: Option<&Bound<'_, PyAny>>,
        event_direction: &str,
    ) -> PyResult<Py<PyAny>> {
        let run = simulate::Run {
            method,
            t0,
            tf,
            rtol,
            atol,
            dt,
            max_steps,
            max_samples,
            holonomic_tolerance,
            event_direction,
        };
        let signals = Signals {
            u,
            segments,
            table,
            hold,
        };
        match batch::batch(
            py, self, x0, params, &signals, events, form, &run, threads, final_only,
        )? {
            batch::Outcome::Final(x) => Ok(x),
            batch::Outcome::Trajectories(runs) => Ok(runs.into_pyobject(py)?.into_any().unbind()),
        }
    }

    /// What `kinodyn analyze --json` reports, as a dict with the same keys; `at`
    /// (a dict of state and input values, the others 0) adds the ranks and the
    /// linearisation at that point.
    #[pyo3(signature = (at=None))]
    fn analyze<'py>(
        &self,
        py: Python<'py>,
        at: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        analyze::analyze(py, self, at)
    }

    fn __repr__(&self) -> String {
        let mut s = format!("Model({:?}, kind={:?}", self.model().name(), self.kind());
        if let Some(v) = self.model().variant() {
            s.push_str(&format!(", variant={v:?}"));
        }
        if !self.overrides().is_empty() {
            let p: Vec<String> = self
                .overrides()
                .iter()
                .map(|o| format!("{:?}: {}", o.name, o.text))
                .collect();
            s.push_str(&format!(", params={{{}}}", p.join(", ")));
        }
        s.push(')');
        s
    }

    /// Pickling: the model file's text, origin, variant and parameter values as
    /// given.
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let me = slf.get();
        let params = PyDict::new(py);
        for o in me.overrides() {
            params.set_item(&o.name, &o.text)?;
        }
        let restore = py.get_type::<PyModel>().getattr("_unpickle")?;
        let args = PyTuple::new(
            py,
            [
                me.model().text().into_pyobject(py)?.into_any(),
                me.model().origin().into_pyobject(py)?.into_any(),
                me.model().variant().into_pyobject(py)?.into_any(),
                params.into_any(),
            ],
        )?;
        Ok((restore, args))
    }

    /// The model of a pickle (see `__reduce__`).
    #[staticmethod]
    fn _unpickle(
        py: Python<'_>,
        text: &str,
        origin: &str,
        variant: Option<&str>,
        params: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let model = Model::from_str(text, origin).map_err(|e| model_error(py, &e))?;
        PyModel::new(py, model, variant, overrides(Some(params))?)
    }
}
