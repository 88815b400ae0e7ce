//! `kinodyn.Model`: a loaded model (its variant merged in, its parameter values
//! set), with its derivations kept once derived.
//!
//! Parameter values (`params={"l1": 0.5}`) are numbers or constant expressions
//! (`"pi/6"`). As the command line's `--param`, each is both the model's numeric
//! value (`Model::with_params`, used by evaluation, compilation and simulation)
//! and an exact expression bound into the derived objects (a float is bound as
//! its shortest decimal, `0.1` as 1/10).
//!
//! This file holds the model and what the other calls read of it (the library's
//! model, its derivations, the names of its state and inputs); the methods that
//! Python calls are in `model_methods`, so that the calls' own files depend on
//! this one and not the other way round.

use crate::errors::{model_error, value_error};
use kinodyn::derive::{Derivation, DeriveError, DeriveOptions, derive, kinematics};
use kinodyn::model::{Model, ModelKind};
use kinodyn_sym::{Expr, Symbol};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::sync::{Arc, OnceLock};

/// A parameter value as the caller gave it: its number and its exact expression.
#[derive(Debug, Clone)]
pub struct Override {
    /// The parameter's name.
    pub name: String,
    /// Its value as a number.
    pub value: f64,
    /// Its value as written (a float as its shortest decimal), for pickling.
    pub text: String,
    /// Its value as an exact expression of numbers.
    pub expr: Expr,
}

impl Override {
    /// `name = text`, `text` an expression of numbers.
    fn parse(name: &str, text: &str) -> PyResult<Override> {
        let expr = kinodyn_sym::parse(text)
            .map_err(|e| PyValueError::new_err(format!("params[{name:?}] = {text:?}: {e}")))?;
        let value = kinodyn_sym::eval(&expr, &[]).map_err(|e| {
            PyValueError::new_err(format!(
                "params[{name:?}] = {text:?}: the value must be a number or an expression of \
                 numbers, but it has the symbol `{}`",
                e.0
            ))
        })?;
        if !value.is_finite() {
            return Err(PyValueError::new_err(format!(
                "params[{name:?}] = {text:?} is not finite"
            )));
        }
        Ok(Override {
            name: name.to_string(),
            value,
            text: text.to_string(),
            expr,
        })
    }

    /// A value from Python: a string is an expression, anything else a float.
    fn from_py(name: &str, value: &Bound<'_, PyAny>) -> PyResult<Override> {
        if let Ok(s) = value.cast::<PyString>() {
            return Override::parse(name, &s.to_cow()?);
        }
        let v: f64 = value.extract().map_err(|_| {
            PyValueError::new_err(format!(
                "params[{name:?}]: expected a number or an expression string, got {}",
                value
                    .repr()
                    .map_or_else(|_| "?".to_string(), |r| r.to_string())
            ))
        })?;
        if !v.is_finite() {
            return Err(PyValueError::new_err(format!(
                "params[{name:?}] = {v} is not finite"
            )));
        }
        // Rust prints the shortest decimal that reads back as `v`, never an exponent.
        Override::parse(name, &format!("{v}"))
    }
}

/// The overrides of a `params` mapping, in its order.
pub fn overrides(params: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<Override>> {
    let Some(params) = params else {
        return Ok(Vec::new());
    };
    if params.is_none() {
        return Ok(Vec::new());
    }
    let dict = params.cast::<PyDict>().map_err(|_| {
        PyValueError::new_err("params: expected a dict of parameter names to values")
    })?;
    dict.iter()
        .map(|(k, v)| {
            let name: String = k
                .extract()
                .map_err(|_| PyValueError::new_err("params: the names must be strings"))?;
            Override::from_py(&name, &v)
        })
        .collect()
}

/// The derivations of a model, derived on first use: without and with the
/// Jacobians, each with and without M⁻¹ written out.
type Derivations = [OnceLock<Result<Arc<Derivation>, DeriveError>>; 4];

/// The names of the state x and of the inputs u, found on first use.
type Names = OnceLock<Result<(Vec<String>, Vec<String>), DeriveError>>;

/// A model of a mechanical system.
///
/// Load one with `Model.builtin(name)`, `Model.load(path)` or
/// `Model.from_toml(text)`; each takes `variant=` (a `[variants.NAME]` of the
/// file) and `params=` (parameter values, numbers or constant expressions such as
/// `"pi/6"`).
#[pyclass(name = "Model", module = "kinodyn", frozen)]
pub struct PyModel {
    model: Model,
    overrides: Vec<Override>,
    derivations: Derivations,
    names: Names,
}

impl PyModel {
    /// `model` with `variant` merged in and `params` applied.
    pub fn new(
        py: Python<'_>,
        model: Model,
        variant: Option<&str>,
        params: Vec<Override>,
    ) -> PyResult<Self> {
        let model = match variant {
            Some(v) => model.with_variant(v).map_err(|e| model_error(py, &e))?,
            None => model,
        };
        PyModel::with_overrides(py, model, Vec::new(), params)
    }

    /// `model` (carrying `old`) with the values `new` set on top.
    pub fn with_overrides(
        py: Python<'_>,
        model: Model,
        old: Vec<Override>,
        new: Vec<Override>,
    ) -> PyResult<Self> {
        let values: Vec<(&str, f64)> = new.iter().map(|o| (o.name.as_str(), o.value)).collect();
        let model = model
            .with_params(&values)
            .map_err(|e| model_error(py, &e))?;
        let mut overrides = old;
        for o in new {
            overrides.retain(|p| p.name != o.name);
            overrides.push(o);
        }
        Ok(PyModel {
            model,
            overrides,
            derivations: Default::default(),
            names: OnceLock::new(),
        })
    }

    /// The library's model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The parameter values set on the model, as given, in the order set.
    pub fn overrides(&self) -> &[Override] {
        &self.overrides
    }

    /// The same model (its parameter values kept) with the file's variant `name`
    /// merged in; variants do not stack: it starts from the file.
    pub fn with_variant(&self, py: Python<'_>, name: &str) -> PyResult<Self> {
        let model = self
            .model
            .with_variant(name)
            .map_err(|e| model_error(py, &e))?;
        Ok(PyModel {
            model,
            overrides: self.overrides.clone(),
            derivations: Default::default(),
            names: OnceLock::new(),
        })
    }

    /// The model's derivation, derived once per set of options.
    pub fn derivation(&self, jacobians: bool, explicit_inverse: bool) -> PyResult<Arc<Derivation>> {
        let slot = &self.derivations[usize::from(jacobians) + 2 * usize::from(explicit_inverse)];
        slot.get_or_init(|| {
            let options = DeriveOptions {
                overrides: self
                    .overrides
                    .iter()
                    .map(|o| (Symbol::new(&o.name), o.expr.clone()))
                    .collect(),
                jacobians,
                explicit_inverse,
            };
            derive(&self.model, &options).map(Arc::new)
        })
        .clone()
        .map_err(value_error)
    }

    /// The names of the state x and of the inputs u of ẋ = f(x) + g(x)u: q and the
    /// pseudo-velocities v (kinematic); (q, q̇) and u (dynamic); (q, v) and u
    /// (nonholonomic dynamic); (q, v) and v̇ (dynamic extension).
    pub fn state_and_inputs(&self) -> PyResult<(Vec<String>, Vec<String>)> {
        self.names
            .get_or_init(|| {
                let m = &self.model;
                let q: Vec<String> = m.coordinate_names().iter().map(|s| s.to_string()).collect();
                let names =
                    |s: &[Symbol]| s.iter().map(|s| s.name().to_string()).collect::<Vec<_>>();
                Ok(match m.kind() {
                    ModelKind::Kinematic => (q, names(&kinematics(m)?.inputs)),
                    ModelKind::Dynamic => {
                        let mut x = q;
                        x.extend(names(&m.velocity_symbols()));
                        (x, m.inputs().to_vec())
                    }
                    ModelKind::NonholonomicDynamic | ModelKind::DynamicExtension => {
                        let mut x = q;
                        x.extend(names(&kinematics(m)?.inputs));
                        (x, m.inputs().to_vec())
                    }
                })
            })
            .clone()
            .map_err(value_error)
    }
}
