//! The Python module `kinodyn._kinodyn`, re-exported by the package `kinodyn`: a
//! thin front over the `kinodyn` library. Every object it returns is computed by
//! the library (`kinodyn::derive`, `kinodyn::evaluation`, `kinodyn::compiled`,
//! `kinodyn::sim`, `kinodyn::analysis`, `kinodyn::plan`); this crate converts arguments and results
//! between Python (NumPy arrays, dicts, strings) and the library's types, and the
//! library's errors into Python exceptions. It has no mechanics of its own.

mod analyze;
mod arrays;
mod batch;
mod derivation;
mod errors;
mod evaluate;
mod events;
mod inputs;
mod model;
mod model_methods;
mod simulate;
mod steer;
mod sympy;
mod system;
mod trajectory;

use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The built-in models: name → one-line description.
#[pyfunction]
fn builtin_models(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for (name, title) in kinodyn::model::builtin::list() {
        d.set_item(name, title)?;
    }
    Ok(d)
}

/// The native part of the `kinodyn` package (import `kinodyn`, not this module).
#[pymodule]
fn _kinodyn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("ModelError", py.get_type::<errors::ModelError>())?;
    m.add_class::<model::PyModel>()?;
    m.add_class::<derivation::PyDerivation>()?;
    m.add_class::<derivation::PyExpressions>()?;
    m.add_class::<system::PySystem>()?;
    m.add_class::<trajectory::PyTrajectory>()?;
    m.add_function(wrap_pyfunction!(builtin_models, m)?)?;
    m.add_function(wrap_pyfunction!(steer::steer, m)?)?;
    Ok(())
}
