//! `kinodyn.System`: a model compiled by `kinodyn::compiled::system` (its
//! parameter values folded in), evaluated at one state or at a stack of N states
//! in one call.
//!
//! `f(x, u)` is ẋ = f(x) + g(x)u: `x` of shape (n,) or (N, n), `u` of shape (m,)
//! or (N, m) (one u for every state, or one per state; None is u = 0). The N rows
//! are evaluated in Rust with the GIL released, split over the machine's cores,
//! each thread with its own copy of the system (the compiled tapes are shared).
//! A state where f does not exist (a singular mass matrix) raises `ValueError`
//! naming its row.

use crate::arrays::{Points, array, points};
use crate::errors::value_error;
use crate::model::PyModel;
use kinodyn::compiled::{
    self, Baumgarte, CompiledSystem, Form, PseudoAccelerationSystem, SystemSpec,
};
use kinodyn::sim::System;
use numpy::{PyArrayDyn, PyArrayMethods, PyReadwriteArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::Mutex;

/// Rows per thread below which a call stays on one thread.
const ROWS_PER_THREAD: usize = 4096;

/// A model compiled as ẋ = f(x, u) (see the module docs of `kinodyn`).
///
/// Call it as `f(x, u)`; `f.jacobians(x, u)` gives (∂ẋ/∂x, ∂ẋ/∂u); `f.energy(x)`
/// the energy T + V where the form has one. `f.state` and `f.inputs` name the
/// columns of x and u.
#[pyclass(name = "System", module = "kinodyn", frozen)]
pub struct PySystem {
    model: Py<PyModel>,
    system: Mutex<CompiledSystem>,
    form: Form,
    state: Vec<String>,
    inputs: Vec<String>,
}

/// The form named `name` (`Form::name`), for `Model.compile` and `simulate`.
pub fn form(name: &str) -> PyResult<Form> {
    let forms = [
        Form::Kinematic,
        Form::Unconstrained,
        Form::DynamicExtension,
        Form::Reduced,
        Form::Multipliers {
            baumgarte: Baumgarte::default(),
        },
        Form::PseudoAccelerations,
    ];
    forms.into_iter().find(|f| f.name() == name).ok_or_else(|| {
        let names: Vec<&str> = forms.iter().map(|f| f.name()).collect();
        PyValueError::new_err(format!("form {name:?}: the forms are {}", names.join(", ")))
    })
}

/// The model's system in `form` (its own when None).
pub fn build(py: Python<'_>, model: &PyModel, form_name: Option<&str>) -> PyResult<CompiledSystem> {
    let spec = SystemSpec {
        form: form_name.map(form).transpose()?,
        // machine code compiled at run time where available
        backend: compiled::Backend::default(),
    };
    let m = model.model();
    py.detach(|| compiled::system(m, &spec))
        .map_err(|e| match e {
            compiled::CompiledSystemError::Model(e) => crate::errors::model_error(py, &e),
            e => value_error(e),
        })
}

/// `Model.compile`.
pub fn compile(model: &Bound<'_, PyModel>, form_name: Option<&str>) -> PyResult<PySystem> {
    let py = model.py();
    let spec_form = form_name.map(form).transpose()?;
    let system = build(py, model.get(), form_name)?;
    let model_ref = model.get();
    Ok(PySystem {
        model: model.clone().unbind(),
        form: spec_form.unwrap_or_else(|| Form::of(model_ref.model())),
        state: system.state_names(),
        inputs: system.input_names(),
        system: Mutex::new(system),
    })
}

/// The rows of x and u, with the number of rows N of a stacked call.
struct Call {
    x: Points,
    u: Points,
    count: Option<usize>,
}

impl Call {
    fn x(&self, row: usize, n: usize) -> &[f64] {
        let r = if self.x.count.is_some() { row } else { 0 };
        &self.x.values[r * n..(r + 1) * n]
    }
    fn u(&self, row: usize, m: usize) -> &[f64] {
        let r = if self.u.count.is_some() { row } else { 0 };
        &self.u.values[r * m..(r + 1) * m]
    }
    fn rows(&self) -> usize {
        self.count.unwrap_or(1)
    }
}

/// Evaluates `each(system, row, out)` for every row, `width` outputs a row, over
/// threads; the first row that fails, with its reason, is the error.
fn map_rows<F>(
    system: &CompiledSystem,
    rows: usize,
    width: usize,
    each: F,
) -> Result<Vec<f64>, (usize, String)>
where
    F: Fn(&CompiledSystem, usize, &mut [f64]) -> Result<(), String> + Sync,
{
    let mut out = vec![0.0; rows * width];
    map_rows_into(system, width, &mut out, each)?;
    Ok(out)
}

/// [`map_rows`] into `out` (rows × `width`, row-major), given by the caller: a
/// call on a stack of states that reuses its result array allocates nothing.
fn map_rows_into<F>(
    system: &CompiledSystem,
    width: usize,
    out: &mut [f64],
    each: F,
) -> Result<(), (usize, String)>
where
    F: Fn(&CompiledSystem, usize, &mut [f64]) -> Result<(), String> + Sync,
{
    if width == 0 || out.is_empty() {
        return Ok(());
    }
    let rows = out.len() / width;
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let threads = cores.min(rows.div_ceil(ROWS_PER_THREAD)).max(1);
    let per_thread = rows.div_ceil(threads);
    let run = |sys: &CompiledSystem, first: usize, chunk: &mut [f64]| {
        for (k, row_out) in chunk.chunks_mut(width).enumerate() {
            each(sys, first + k, row_out).map_err(|e| (first + k, e))?;
        }
        Ok(())
    };
    if threads == 1 {
        return run(system, 0, out);
    }
    let results: Vec<Result<(), (usize, String)>> = std::thread::scope(|s| {
        let handles: Vec<_> = out
            .chunks_mut(per_thread * width)
            .enumerate()
            .map(|(t, chunk)| {
                let sys = system.clone();
                let run = &run;
                s.spawn(move || run(&sys, t * per_thread, chunk))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|_| Err((0, "a worker thread failed".to_string())))
            })
            .collect()
    });
    for r in results {
        r?;
    }
    Ok(())
}

/// `out` of a call: a writeable, C-contiguous float64 NumPy array of `shape`,
/// borrowed for writing (refused while another borrow of it is alive).
fn writable<'py>(
    out: &Bound<'py, PyAny>,
    shape: &[usize],
) -> PyResult<PyReadwriteArrayDyn<'py, f64>> {
    let array = out
        .cast::<PyArrayDyn<f64>>()
        .map_err(|_| PyValueError::new_err("out: expected a float64 numpy.ndarray"))?;
    if array.shape() != shape || !array.is_c_contiguous() {
        return Err(PyValueError::new_err(format!(
            "out: expected a C-contiguous array of shape {shape:?}, got shape {:?}{}",
            array.shape(),
            if array.is_c_contiguous() {
                ""
            } else {
                ", not C-contiguous"
            }
        )));
    }
    array
        .try_readwrite()
        .map_err(|e| PyValueError::new_err(format!("out: {e}")))
}

impl PySystem {
    fn call(&self, x: &Bound<'_, PyAny>, u: Option<&Bound<'_, PyAny>>) -> PyResult<Call> {
        let x = points(x, "x", &self.state)?;
        let u = match u {
            Some(u) if !u.is_none() => points(u, "u", &self.inputs)?,
            _ => Points {
                values: vec![0.0; self.inputs.len()],
                count: None,
            },
        };
        let count = match (x.count, u.count) {
            (Some(a), Some(b)) if a != b => {
                return Err(PyValueError::new_err(format!(
                    "x has {a} rows and u has {b}: give one u, or one per state"
                )));
            }
            (Some(a), _) | (None, Some(a)) => Some(a),
            (None, None) => None,
        };
        Ok(Call { x, u, count })
    }

    fn system(&self) -> CompiledSystem {
        match self.system.lock() {
            Ok(s) => s.clone(),
            Err(poisoned) => poisoned.into_inner().clone(),
        }
    }

    /// The leading shape of a result: (N,) of a stacked call, () of a single one.
    fn shape(count: Option<usize>, rest: &[usize]) -> Vec<usize> {
        count.into_iter().chain(rest.iter().copied()).collect()
    }

    /// A failure at `row` as an exception (naming the row of a stacked call).
    fn failed(count: Option<usize>, (row, why): (usize, String)) -> PyErr {
        match count {
            Some(_) => PyValueError::new_err(format!("row {row} of x: {why}")),
            None => PyValueError::new_err(why),
        }
    }
}

/// The Jacobians of `system` at (x, u), where its form has them compiled.
fn jacobians_at(
    system: &CompiledSystem,
    x: &[f64],
    u: &[f64],
    dfdx: &mut [f64],
    dfdu: &mut [f64],
) -> Result<(), String> {
    match system {
        CompiledSystem::Kinematic(k) => {
            k.kinematics().jacobians(x, u, dfdx, dfdu);
            Ok(())
        }
        CompiledSystem::Unconstrained(d) => {
            d.dynamics().jacobians(x, u, dfdx, dfdu).map_err(singular)
        }
        CompiledSystem::DynamicExtension(e) => {
            e.jacobians(x, dfdx, dfdu);
            Ok(())
        }
        CompiledSystem::Reduced(r) => r.jacobians(x, u, dfdx, dfdu).map_err(singular),
        CompiledSystem::PseudoAccelerations(a) => pseudo_acceleration_jacobians(a, x, dfdx, dfdu),
        CompiledSystem::Multipliers(s) => s.jacobians(x, u, dfdx, dfdu).map_err(|e| e.to_string()),
        _ => Err("no compiled Jacobians in this form".to_string()),
    }
}

fn singular(e: impl std::fmt::Display) -> String {
    format!("the mass matrix M(q) is singular or not positive definite: {e}")
}

/// The Jacobians of ẋ = (G(q)v, a) at x = (q, v), shapes (n + m) × (n + m) and
/// (n + m) × m: the rows of q̇ are those of the reduced model's ∂ẋ/∂x (which do
/// not depend on u), the rows of v̇ = a are 0 in x and the identity in a.
fn pseudo_acceleration_jacobians(
    system: &PseudoAccelerationSystem,
    x: &[f64],
    dfdx: &mut [f64],
    dfda: &mut [f64],
) -> Result<(), String> {
    let reduced = system.reduced();
    let (w, m, p) = (reduced.dim(), system.n_inputs(), reduced.n_inputs());
    let n = w - m;
    let mut dfdu = vec![0.0; w * p];
    reduced
        .jacobians(x, &vec![0.0; p], dfdx, &mut dfdu)
        .map_err(singular)?;
    dfdx[n * w..].fill(0.0);
    dfda.fill(0.0);
    for c in 0..m {
        dfda[(n + c) * m + c] = 1.0;
    }
    Ok(())
}

#[pymethods]
impl PySystem {
    /// ẋ = f(x) + g(x)u at one state (shape (n,)) or at N (shape (N, n)); with
    /// `out` (a writeable C-contiguous float64 array of the result's shape) the
    /// result is written there and `out` returned, nothing allocated for it.
    #[pyo3(signature = (x, u=None, out=None))]
    fn __call__<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        u: Option<&Bound<'py, PyAny>>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let call = self.call(x, u)?;
        let (n, m) = (self.state.len(), self.inputs.len());
        let shape = PySystem::shape(call.count, &[n]);
        if let Some(given) = out.filter(|o| !o.is_none()) {
            let mut buffer = writable(given, &shape)?;
            let slice = buffer
                .as_slice_mut()
                .map_err(|_| PyValueError::new_err("out: expected a C-contiguous float64 array"))?;
            let (system, c) = (self.system(), &call);
            py.detach(move || {
                map_rows_into(&system, n, slice, |sys, row, dx| {
                    sys.rhs(0.0, c.x(row, n), c.u(row, m), dx)
                        .map_err(|e| e.to_string())
                })
            })
            .map_err(|e| PySystem::failed(call.count, e))?;
            return Ok(given.clone());
        }
        let (system, c) = (self.system(), &call);
        let out = py
            .detach(move || {
                map_rows(&system, c.rows(), n, |sys, row, dx| {
                    sys.rhs(0.0, c.x(row, n), c.u(row, m), dx)
                        .map_err(|e| e.to_string())
                })
            })
            .map_err(|e| PySystem::failed(call.count, e))?;
        array(py, &shape, out)
    }

    /// (∂ẋ/∂x, ∂ẋ/∂u) at one state, shapes (n, n) and (n, m), or at N, shapes
    /// (N, n, n) and (N, n, m). Compiled for every form: the reduced and the
    /// multiplier forms' by differentiating their tapes in dual numbers (exact to
    /// rounding), the pseudo-accelerations form's from the reduced model's rows of
    /// q̇ = G(q)v.
    #[pyo3(signature = (x, u=None))]
    fn jacobians<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        u: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let call = self.call(x, u)?;
        let (n, m) = (self.state.len(), self.inputs.len());
        let (system, c) = (self.system(), &call);
        let width = n * n + n * m;
        let out = py
            .detach(move || {
                map_rows(&system, c.rows(), width, |sys, row, out| {
                    let (dfdx, dfdu) = out.split_at_mut(n * n);
                    jacobians_at(sys, c.x(row, n), c.u(row, m), dfdx, dfdu)
                })
            })
            .map_err(|e| PySystem::failed(call.count, e))?;
        let (mut dfdx, mut dfdu) = (Vec::with_capacity(call.rows() * n * n), Vec::new());
        dfdu.reserve(call.rows() * n * m);
        for row in out.chunks(width.max(1)).take(call.rows()) {
            dfdx.extend_from_slice(&row[..n * n]);
            dfdu.extend_from_slice(&row[n * n..]);
        }
        if width == 0 {
            dfdx.clear();
            dfdu.clear();
        }
        Ok((
            array(py, &PySystem::shape(call.count, &[n, n]), dfdx)?,
            array(py, &PySystem::shape(call.count, &[n, m]), dfdu)?,
        ))
    }

    /// The energy T + V (J) at one state (a float) or at N (shape (N,)); None where
    /// the form has no energy (a kinematic model).
    fn energy<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Option<Bound<'py, PyAny>>> {
        let call = self.call(x, None)?;
        let n = self.state.len();
        let system = self.system();
        // whether the form has an energy, asked at x = 0 (a stack may have no rows)
        if system.energy(&vec![0.0; n]).is_none() {
            return Ok(None);
        }
        let c = &call;
        let out = py
            .detach(move || {
                map_rows(&system, c.rows(), 1, |sys, row, e| {
                    e[0] = sys.energy(c.x(row, n)).unwrap_or(f64::NAN);
                    Ok(())
                })
            })
            .map_err(|e| PySystem::failed(call.count, e))?;
        Ok(Some(match call.count {
            Some(k) => array(py, &[k], out)?,
            None => out[0].into_pyobject(py)?.into_any(),
        }))
    }

    /// The names of the state x (the columns of `x`).
    #[getter]
    fn state(&self) -> Vec<String> {
        self.state.clone()
    }

    /// The names of the inputs u (the columns of `u`).
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.inputs.clone()
    }

    /// The form: `"kinematic"`, `"unconstrained"`, `"dynamic_extension"`,
    /// `"reduced"`, `"multipliers"` or `"pseudo_accelerations"`.
    #[getter]
    fn form(&self) -> &'static str {
        self.form.name()
    }

    /// Pickling: the model and the form, compiled again when unpickled.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (&'static str,))> {
        Ok((self.model.bind(py).getattr("compile")?, (self.form.name(),)))
    }

    fn __repr__(&self) -> String {
        format!(
            "System(form={:?}, state=[{}], inputs=[{}])",
            self.form.name(),
            self.state.join(", "),
            self.inputs.join(", ")
        )
    }
}
