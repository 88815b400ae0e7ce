//! `Model.simulate_batch`: N runs of `kinodyn::sim::simulate`, one from each row
//! of x₀ and/or each set of parameter values p, with the same input and options,
//! spread over threads with the GIL released; the start time and the terminal
//! event (an expression string) of `Model.simulate` apply to every run.
//!
//! Without `params` every run is of the model's compiled system (its parameter
//! values folded in), so run i equals `Model.simulate` from row i bit for bit.
//! With `params` (a dict name → one value, or N values) the runs are members of
//! the model's system family (`kinodyn::compiled::family`): the parameters stay
//! inputs of the compiled tapes and each run sets its own, so nothing is derived
//! or compiled per run; a member equals the model built at those values to
//! rounding.
//!
//! A run depends only on its own x₀ and p, not on the thread that takes it nor on
//! how the rows are split between calls: the rows split in chunks (over a Dask
//! cluster, `kinodyn.dask`) give the same bits as the whole batch in one call.

use crate::arrays::{array, points, series};
use crate::errors::{model_error, value_error};
use crate::events::{Condition, condition};
use crate::inputs::{Raised, Signals, input};
use crate::model::PyModel;
use crate::simulate::{Run, check_initial, options};
use crate::system::{build, form};
use crate::trajectory::PyTrajectory;
use kinodyn::compiled::{self, CompiledSystem, CompiledSystemError, SystemFamily, SystemSpec};
use kinodyn::sim::{System, SystemError, Trajectory, simulate};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// The parameter values of the runs: `names` (p of them) and one value each,
/// either the same for every run (`count` None) or one per run (`count` N; the
/// values N × p, row-major).
struct Draws {
    names: Vec<String>,
    values: Vec<f64>,
    count: Option<usize>,
}

impl Draws {
    /// The (name, value) pairs of run `i`.
    fn row(&self, i: usize) -> Vec<(&str, f64)> {
        let p = self.names.len();
        let r = if self.count.is_some() { i } else { 0 };
        self.names
            .iter()
            .zip(&self.values[r * p..(r + 1) * p])
            .map(|(n, v)| (n.as_str(), *v))
            .collect()
    }
}

/// `params`: a dict from parameter names of the model to a number (every run) or
/// a 1-D array of N numbers (one per run), every value finite.
fn draws(model: &PyModel, params: Option<&Bound<'_, PyAny>>) -> PyResult<Draws> {
    let none = Draws {
        names: Vec::new(),
        values: Vec::new(),
        count: None,
    };
    let Some(params) = params.filter(|p| !p.is_none()) else {
        return Ok(none);
    };
    let dict = params.cast::<PyDict>().map_err(|_| {
        PyValueError::new_err(
            "params: expected a dict from parameter names to a number or N numbers",
        )
    })?;
    let known: Vec<&str> = model
        .model()
        .parameters()
        .iter()
        .map(|p| p.name.as_str())
        .collect();
    let mut names = Vec::new();
    let mut columns: Vec<Vec<f64>> = Vec::new();
    let mut count: Option<usize> = None;
    for (key, value) in dict.iter() {
        let name: String = key
            .extract()
            .map_err(|_| PyValueError::new_err("params: the keys are parameter names (str)"))?;
        if !known.contains(&name.as_str()) {
            return Err(PyValueError::new_err(format!(
                "params[{name:?}]: the model has no parameter {name:?}; its parameters are [{}]",
                known.join(", ")
            )));
        }
        let what = format!("params[{name:?}]");
        let column = if value.len().is_err() {
            let v: f64 = value.extract().map_err(|_| {
                PyValueError::new_err(format!("{what}: expected a number or N numbers"))
            })?;
            vec![v]
        } else {
            let c = series(&value, &what)?;
            match count {
                Some(k) if k != c.len() => {
                    return Err(PyValueError::new_err(format!(
                        "{what}: {} values, but another parameter has {k}",
                        c.len()
                    )));
                }
                _ => count = Some(c.len()),
            }
            c
        };
        if let Some(v) = column.iter().find(|v| !v.is_finite()) {
            return Err(PyValueError::new_err(format!("{what}: {v} is not finite")));
        }
        names.push(name);
        columns.push(column);
    }
    if names.is_empty() {
        return Ok(none);
    }
    let rows = count.unwrap_or(1);
    let mut values = Vec::with_capacity(rows * names.len());
    for i in 0..rows {
        for c in &columns {
            values.push(if c.len() == 1 && count != Some(1) {
                c[0]
            } else {
                c[i]
            });
        }
    }
    Ok(Draws {
        names,
        values,
        count,
    })
}

/// The systems of the runs: the model's own for every run, or the family whose
/// member a run takes by its parameter values.
#[derive(Clone)]
enum Systems {
    One(CompiledSystem),
    Family(SystemFamily),
}

/// The model's family of systems in the form `form_name` (its own when None).
fn family(py: Python<'_>, model: &PyModel, form_name: Option<&str>) -> PyResult<SystemFamily> {
    let spec = SystemSpec {
        form: form_name.map(form).transpose()?,
        // machine code compiled at run time where available
        backend: compiled::Backend::default(),
    };
    let m = model.model();
    py.detach(|| compiled::family(m, &spec))
        .map_err(|e| match e {
            CompiledSystemError::Model(e) => model_error(py, &e),
            e => value_error(e),
        })
}

/// A system whose runs record no energy: a batch that keeps only the final states
/// drops the samples anyway, and a run evaluates E(x) = T + V (J) twice at every
/// accepted step (to check the step's state and to record it) beside the step's
/// six ẋ. The integration, and so x(t_f), is the same.
struct WithoutEnergy<'a>(&'a CompiledSystem);

impl System for WithoutEnergy<'_> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn n_inputs(&self) -> usize {
        self.0.n_inputs()
    }
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), SystemError> {
        self.0.rhs(t, x, u, dx)
    }
    fn constraint_residual(&self, x: &[f64]) -> Option<f64> {
        self.0.constraint_residual(x)
    }
    fn state_names(&self) -> Vec<String> {
        self.0.state_names()
    }
    fn input_names(&self) -> Vec<String> {
        self.0.input_names()
    }
}

/// What a run leaves: its trajectory, or only its final state.
enum Kept {
    Whole(Trajectory),
    Last(Vec<f64>),
}

/// What a batch gives back: every trajectory, or only the final states.
pub enum Outcome {
    /// The N trajectories, in row order.
    Trajectories(Vec<PyTrajectory>),
    /// The final states, N × n (NaN rows for the runs that did not succeed).
    Final(Py<PyAny>),
}

/// `Model.simulate_batch` (see the module docs): `threads` threads (default: the
/// machine's cores); with `final_only`, only x(t_f) of each run is kept, NaN for a
/// run whose status is not a success.
#[allow(clippy::too_many_arguments)]
pub fn batch(
    py: Python<'_>,
    model: &PyModel,
    x0: &Bound<'_, PyAny>,
    params: Option<&Bound<'_, PyAny>>,
    u: &Signals<'_, '_>,
    events: Option<&Bound<'_, PyAny>>,
    form_name: Option<&str>,
    run: &Run<'_>,
    threads: Option<usize>,
    final_only: bool,
) -> PyResult<Outcome> {
    let opts = options(run)?;
    if u.u.is_some_and(|u| u.is_callable()) {
        return Err(PyValueError::new_err(
            "u: simulate_batch takes numbers or expression strings; a Python callable would \
             hold the GIL at every step (use simulate for it)",
        ));
    }
    let threads = match threads {
        Some(0) => return Err(PyValueError::new_err("threads = 0: at least 1 thread")),
        Some(t) => t,
        None => std::thread::available_parallelism().map_or(1, usize::from),
    };
    let draws = draws(model, params)?;
    let systems = if draws.names.is_empty() {
        Systems::One(build(py, model, form_name)?)
    } else {
        Systems::Family(family(py, model, form_name)?)
    };
    let nominal = match &systems {
        Systems::One(s) => s,
        Systems::Family(f) => f.nominal(),
    };
    let (states, inputs) = (nominal.state_names(), nominal.input_names());
    let n = states.len();
    let starts = points(x0, "x0", &states)?;
    let count = match (starts.count, draws.count) {
        (Some(a), Some(b)) if a != b => {
            return Err(PyValueError::new_err(format!(
                "x0 has {a} rows and params {b} values each: give one x0 or one per run, and \
                 one value or one per run"
            )));
        }
        (Some(a), _) | (None, Some(a)) => a,
        (None, None) => 1,
    };
    let x0_row = |i: usize| -> &[f64] {
        let r = if starts.count.is_some() { i } else { 0 };
        &starts.values[r * n..(r + 1) * n]
    };
    let symbols: Vec<(String, kinodyn_sym::Symbol)> = model
        .model()
        .parameters()
        .iter()
        .map(|p| (p.name.clone(), p.symbol))
        .collect();
    for i in 0..count {
        let row = x0_row(i);
        if let Some(j) = row.iter().position(|v| !v.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "x0 row {i}: {} = {} is not finite",
                states[j], row[j]
            )));
        }
        let at = (!draws.names.is_empty()).then(|| {
            let mut at = model.model().parameter_values();
            for (name, v) in draws.row(i) {
                if let Some((_, s)) = symbols.iter().find(|(n, _)| n == name) {
                    at.insert(*s, v);
                }
            }
            at
        });
        check_initial(
            model,
            &states,
            row,
            at.as_ref(),
            run.holonomic_tolerance,
            &format!("x0 row {i}"),
        )?;
    }
    let raised: Raised = Arc::new(Mutex::new(None));
    let input = input(model, run.t0, u, &states, &inputs, &raised)?;
    let event = condition(model, events, run.event_direction, &states, &raised)?;
    if event.as_ref().is_some_and(Condition::is_callable) {
        return Err(PyValueError::new_err(
            "events: simulate_batch takes an expression string; a Python callable would \
             hold the GIL at every step (use simulate for it)",
        ));
    }
    let final_state = |t: &Trajectory| -> Vec<f64> {
        let x = t.x.as_flat();
        if t.status.is_success() && x.len() >= n {
            x[x.len() - n..].to_vec()
        } else {
            vec![f64::NAN; n]
        }
    };
    let (draws, x0_row) = (&draws, &x0_row);
    let runs = py.detach(move || {
        let slots: Vec<Mutex<Option<Kept>>> = (0..count).map(|_| Mutex::new(None)).collect();
        let next = AtomicUsize::new(0);
        let failed: Mutex<Option<String>> = Mutex::new(None);
        let (opts, event) = (&opts, &event);
        std::thread::scope(|s| {
            for _ in 0..threads.min(count) {
                let (systems, input) = (systems.clone(), input.clone());
                // each thread its own copy of the event's g
                let opts = match event {
                    Some(c) => opts.clone().with_event(c.event()),
                    None => opts.clone(),
                };
                let (slots, next, failed) = (&slots, &next, &failed);
                s.spawn(move || {
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        if i >= count {
                            break;
                        }
                        let member;
                        let sys = match &systems {
                            Systems::One(s) => s,
                            Systems::Family(f) => {
                                member = f.instance(&draws.row(i));
                                &member
                            }
                        };
                        let mut u = input.clone();
                        let ran = if final_only {
                            simulate(&WithoutEnergy(sys), &mut u, x0_row(i), &opts)
                        } else {
                            simulate(sys, &mut u, x0_row(i), &opts)
                        };
                        match ran {
                            Ok(t) => {
                                let kept = if final_only {
                                    Kept::Last(final_state(&t))
                                } else {
                                    Kept::Whole(t)
                                };
                                if let Ok(mut slot) = slots[i].lock() {
                                    *slot = Some(kept);
                                }
                            }
                            Err(e) => {
                                if let Ok(mut f) = failed.lock() {
                                    *f = Some(e.to_string());
                                }
                                break;
                            }
                        }
                    }
                });
            }
        });
        if let Some(why) = failed.into_inner().ok().flatten() {
            return Err(why);
        }
        slots
            .into_iter()
            .map(|s| {
                s.into_inner()
                    .ok()
                    .flatten()
                    .ok_or_else(|| "a run was lost".to_string())
            })
            .collect::<Result<Vec<_>, String>>()
    });
    let runs = runs.map_err(PyValueError::new_err)?;
    if final_only {
        let mut x = Vec::with_capacity(count * n);
        for r in runs {
            if let Kept::Last(row) = r {
                x.extend_from_slice(&row);
            }
        }
        return Ok(Outcome::Final(array(py, &[count, n], x)?.unbind()));
    }
    runs.into_iter()
        .map(|r| match r {
            Kept::Whole(t) => PyTrajectory::new(py, &t, states.clone(), inputs.clone(), run.method),
            Kept::Last(_) => Err(PyValueError::new_err("a run was lost")),
        })
        .collect::<PyResult<Vec<_>>>()
        .map(Outcome::Trajectories)
}
