//! `Model.eval`: the report of `kinodyn::evaluation::evaluate` at a point, as a dict
//! of NumPy arrays under the keys of `kinodyn eval --json`.
//!
//! The point is given as the command line gives it: `q` always; the velocities as
//! `qdot` where the state holds q̇ (a dynamic model) or `v` where it holds
//! pseudo-velocities (nonholonomic dynamic, dynamic extension), 0 when absent; `u`
//! the inputs (a kinematic model's pseudo-velocities), whose entries appear only
//! when it is given; `qddot` the accelerations of τ where the model has them.

use crate::arrays::{array, vector};
use crate::errors::value_error;
use crate::model::PyModel;
use kinodyn::derive::{Derivation, Value, Velocities};
use kinodyn::evaluation::{Point, evaluate, symbolic_jacobians};
use kinodyn_sym::Symbol;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The arguments of `Model.eval` as given.
pub struct Given<'a, 'py> {
    /// The configuration q.
    pub q: &'a Bound<'py, PyAny>,
    /// q̇ of a dynamic model.
    pub qdot: Option<&'a Bound<'py, PyAny>>,
    /// The pseudo-velocities v of a state (q, v).
    pub v: Option<&'a Bound<'py, PyAny>>,
    /// The inputs u.
    pub u: Option<&'a Bound<'py, PyAny>>,
    /// The accelerations of τ.
    pub qddot: Option<&'a Bound<'py, PyAny>>,
}

fn names(symbols: &[Symbol]) -> Vec<String> {
    symbols.iter().map(|s| s.name().to_string()).collect()
}

/// An argument the model's state does not take, refused naming it.
fn refuse(d: &Derivation, given: &Given<'_, '_>) -> PyResult<()> {
    let why = match &d.velocities {
        Velocities::None => "its state is q alone (give its pseudo-velocities v as u)".to_string(),
        Velocities::Coordinates(_) => "its state is (q, qdot)".to_string(),
        Velocities::Pseudo(v) if d.accelerations.is_empty() => format!(
            "its state is (q, v) (give v = ({}) as v, the accelerations v_dot as u)",
            names(v).join(", ")
        ),
        Velocities::Pseudo(v) => format!(
            "its state is (q, v) with q_dot = G(q) v: give the pseudo-velocities ({}) as v",
            names(v).join(", ")
        ),
    };
    let takes_qdot = matches!(d.velocities, Velocities::Coordinates(_));
    let takes_v = matches!(d.velocities, Velocities::Pseudo(_));
    for (arg, is_given, takes) in [
        ("qdot", given.qdot.is_some(), takes_qdot),
        ("v", given.v.is_some(), takes_v),
        ("qddot", given.qddot.is_some(), !d.accelerations.is_empty()),
    ] {
        if is_given && !takes {
            return Err(PyValueError::new_err(format!(
                "{arg}: `{}` is a {} model; {why}",
                d.report.model, d.report.kind
            )));
        }
    }
    Ok(())
}

/// The values of `names` from `obj` into `point`.
fn bind(point: &mut Point, obj: &Bound<'_, PyAny>, what: &str, names: &[String]) -> PyResult<()> {
    for (n, v) in names.iter().zip(vector(obj, what, names)?) {
        point.values.insert(Symbol::new(n), v);
    }
    Ok(())
}

/// `Model.eval`: see the module docs.
pub fn eval<'py>(
    py: Python<'py>,
    model: &PyModel,
    given: &Given<'_, 'py>,
    jacobians: bool,
) -> PyResult<Bound<'py, PyDict>> {
    // Symbolic Jacobians where the derivation has them; a nonholonomic dynamic model's
    // come from its compiled reduced form at the point, as for `kinodyn eval`.
    let symbolic = jacobians && symbolic_jacobians(model.model().kind());
    let d = py.detach(|| model.derivation(symbolic, false))?;
    refuse(&d, given)?;
    let mut point = Point {
        inputs: given.u.is_some(),
        accelerations: given.qddot.is_some(),
        jacobians,
        ..Point::default()
    };
    bind(&mut point, given.q, "q", &names(&d.coordinates))?;
    let (arg, velocities, v) = match &d.velocities {
        Velocities::None => ("qdot", None, &[][..]),
        Velocities::Coordinates(qdot) => ("qdot", given.qdot, &qdot[..]),
        Velocities::Pseudo(v) => ("v", given.v, &v[..]),
    };
    match velocities {
        Some(obj) => bind(&mut point, obj, arg, &names(v))?,
        None => point.values.extend(v.iter().map(|s| (*s, 0.0))),
    }
    if let Some(u) = given.u {
        bind(&mut point, u, "u", &d.report.inputs)?;
    }
    if let Some(a) = given.qddot {
        bind(&mut point, a, "qddot", &names(&d.accelerations))?;
    }
    let m = model.model();
    let values = py.detach(|| evaluate(&d, m, &point)).map_err(value_error)?;
    let out = PyDict::new(py);
    for e in values.entries() {
        let a = match &e.value {
            Value::Vector(xs) => array(py, &[xs.len()], xs.clone())?,
            Value::Matrix(rows) => {
                let (r, c) = e.value.dims();
                array(py, &[r, c], rows.iter().flatten().copied().collect())?
            }
        };
        out.set_item(e.key.json(), a)?;
    }
    Ok(out)
}
