//! `kinodyn.Derivation` and `kinodyn.Expressions`: the report of
//! `kinodyn::derive::derive` (the model's objects as expressions, under the keys of
//! `kinodyn derive --json`), read as a mapping from key to entry.
//!
//! An entry's elements are expression strings in the model-file expression
//! language (`m2*l1*lc2*cos(q2)`), as the JSON prints them; `.latex()` prints the
//! entry as a LaTeX `bmatrix`, a vector as a column.

use crate::sympy::Converter;
use kinodyn::derive::{Derivation, Entry, Key, Value};
use kinodyn_sym::Expr;
use pyo3::exceptions::{PyIndexError, PyKeyError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::sync::Arc;

/// The objects of a model as expressions: a read-only mapping from the keys of
/// `kinodyn derive --json` (`"M"`, `"b"`, `"f"`, `"g"`, `"xdot"`, …) to
/// `Expressions`, in the contract's order.
#[pyclass(name = "Derivation", module = "kinodyn", frozen)]
pub struct PyDerivation {
    derivation: Arc<Derivation>,
}

impl PyDerivation {
    /// The Python view of `derivation`.
    pub fn new(derivation: Arc<Derivation>) -> Self {
        PyDerivation { derivation }
    }

    fn entry(&self, key: &str) -> Option<&Entry<Expr>> {
        self.derivation
            .report
            .entries()
            .iter()
            .find(|e| e.key.json() == key)
    }

    fn expressions(&self, e: &Entry<Expr>) -> PyExpressions {
        PyExpressions {
            key: e.key,
            kind: self.derivation.report.kind,
            value: e.value.clone(),
        }
    }
}

/// The elements of a value as strings: a list for a vector, a list of rows for a
/// matrix.
fn strings<'py>(py: Python<'py>, value: &Value<Expr>) -> PyResult<Bound<'py, PyList>> {
    match value {
        Value::Vector(xs) => PyList::new(py, xs.iter().map(Expr::to_string)),
        Value::Matrix(rows) => PyList::new(
            py,
            rows.iter()
                .map(|r| PyList::new(py, r.iter().map(Expr::to_string)))
                .collect::<PyResult<Vec<_>>>()?,
        ),
    }
}

#[pymethods]
impl PyDerivation {
    /// The model's name.
    #[getter]
    fn model(&self) -> &str {
        &self.derivation.report.model
    }

    /// The model's kind.
    #[getter]
    fn kind(&self) -> &'static str {
        self.derivation.report.kind
    }

    /// The names of the state x.
    #[getter]
    fn state(&self) -> Vec<String> {
        self.derivation.report.state.clone()
    }

    /// The names of the inputs u.
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.derivation.report.inputs.clone()
    }

    /// The parameters left symbolic (those not given a value), in file order.
    #[getter]
    fn parameters(&self) -> Vec<String> {
        self.derivation
            .parameters
            .iter()
            .map(|s| s.name().to_string())
            .collect()
    }

    /// The keys, in the contract's order.
    fn keys(&self) -> Vec<&'static str> {
        self.derivation
            .report
            .entries()
            .iter()
            .map(|e| e.key.json())
            .collect()
    }

    /// (key, Expressions) pairs, in the contract's order.
    fn items(&self) -> Vec<(&'static str, PyExpressions)> {
        self.derivation
            .report
            .entries()
            .iter()
            .map(|e| (e.key.json(), self.expressions(e)))
            .collect()
    }

    /// The entries as `kinodyn derive --json` prints them: key → list (vector) or
    /// list of rows (matrix) of expression strings.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for e in self.derivation.report.entries() {
            d.set_item(e.key.json(), strings(py, &e.value)?)?;
        }
        Ok(d)
    }

    /// The entries as SymPy matrices (a vector as a column): key → `sympy.Matrix`,
    /// equal to the expressions of `kinodyn derive --json`. Needs SymPy (an
    /// optional dependency); raises `ImportError` without it.
    fn to_sympy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let mut convert = Converter::new(py)?;
        let d = PyDict::new(py);
        for e in self.derivation.report.entries() {
            d.set_item(e.key.json(), convert.matrix(&e.value)?)?;
        }
        Ok(d)
    }

    /// The whole report as one LaTeX display block (`amsmath`'s `aligned`).
    fn latex(&self) -> String {
        let lines: Vec<String> = self
            .derivation
            .report
            .entries()
            .iter()
            .map(|e| {
                format!(
                    "{} &= {}",
                    e.key.latex(self.derivation.report.kind),
                    self.expressions(e).latex()
                )
            })
            .collect();
        format!(
            "\\[\n\\begin{{aligned}}\n{}\n\\end{{aligned}}\n\\]\n",
            lines.join(" \\\\[1ex]\n")
        )
    }

    fn __getitem__(&self, key: &str) -> PyResult<PyExpressions> {
        match self.entry(key) {
            Some(e) => Ok(self.expressions(e)),
            None => Err(PyKeyError::new_err(format!(
                "{key:?}: the derivation of `{}` has the keys {}",
                self.derivation.report.model,
                self.keys().join(", ")
            ))),
        }
    }

    fn __contains__(&self, key: &str) -> bool {
        self.entry(key).is_some()
    }

    fn __len__(&self) -> usize {
        self.derivation.report.entries().len()
    }

    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        PyList::new(py, self.keys())?
            .try_iter()
            .map(Bound::into_any)
    }

    fn __repr__(&self) -> String {
        format!(
            "Derivation({:?}, kind={:?}, keys=[{}])",
            self.derivation.report.model,
            self.derivation.report.kind,
            self.keys().join(", ")
        )
    }
}

/// One object of a derivation: a vector or matrix of expressions.
///
/// `str(e)` and `e.tolist()` give the expression strings; `e[i]` or `e[i, j]` one
/// element; `e.shape` is `(n,)` for a vector, `(rows, columns)` for a matrix;
/// `e.latex()` a LaTeX `bmatrix`.
#[pyclass(name = "Expressions", module = "kinodyn", frozen)]
pub struct PyExpressions {
    key: Key,
    kind: &'static str,
    value: Value<Expr>,
}

impl PyExpressions {
    fn latex(&self) -> String {
        let rows: Vec<Vec<Expr>> = self
            .value
            .rows()
            .into_iter()
            .map(|r| r.into_iter().cloned().collect())
            .collect();
        if rows.first().is_none_or(Vec::is_empty) {
            let (n, m) = self.value.dims();
            return format!(r"\left[\,\right]_{{{n} \times {m}}}");
        }
        kinodyn_sym::latex_matrix(&rows)
    }
}

#[pymethods]
impl PyExpressions {
    /// The key (`"M"`, `"xdot"`, …).
    #[getter]
    fn key(&self) -> &'static str {
        self.key.json()
    }

    /// The name with its arguments, `M(q)`, `xdot(x, u)`.
    #[getter]
    fn title(&self) -> &'static str {
        self.key.title(self.kind)
    }

    /// `(n,)` for a vector, `(rows, columns)` for a matrix.
    #[getter]
    fn shape<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(match &self.value {
            Value::Vector(xs) => (xs.len(),).into_pyobject(py)?.into_any(),
            Value::Matrix(_) => self.value.dims().into_pyobject(py)?.into_any(),
        })
    }

    /// The expression strings: a list (vector) or a list of rows (matrix).
    fn tolist<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        strings(py, &self.value)
    }

    /// The entry in LaTeX: a `bmatrix`, a vector as a column.
    /// The entry as a `sympy.Matrix` (a vector as a column, n × 1). Needs SymPy
    /// (an optional dependency); raises `ImportError` without it.
    fn to_sympy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Converter::new(py)?.matrix(&self.value)
    }

    #[pyo3(name = "latex")]
    fn py_latex(&self) -> String {
        self.latex()
    }

    fn __len__(&self) -> usize {
        match &self.value {
            Value::Vector(xs) => xs.len(),
            Value::Matrix(rows) => rows.len(),
        }
    }

    fn __getitem__(&self, py: Python<'_>, index: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let at = |len: usize, i: isize| -> PyResult<usize> {
            let j = if i < 0 { i + len as isize } else { i };
            if (0..len as isize).contains(&j) {
                Ok(j as usize)
            } else {
                Err(PyIndexError::new_err(format!(
                    "index {i} is out of range for {len} entries"
                )))
            }
        };
        match &self.value {
            Value::Vector(xs) => {
                let i: isize = index
                    .extract()
                    .map_err(|_| PyTypeError::new_err("a vector is indexed by one integer"))?;
                Ok(xs[at(xs.len(), i)?]
                    .to_string()
                    .into_pyobject(py)?
                    .into_any()
                    .unbind())
            }
            Value::Matrix(rows) => {
                if let Ok((i, j)) = index.extract::<(isize, isize)>() {
                    let r = &rows[at(rows.len(), i)?];
                    return Ok(r[at(r.len(), j)?]
                        .to_string()
                        .into_pyobject(py)?
                        .into_any()
                        .unbind());
                }
                let i: isize = index.extract().map_err(|_| {
                    PyTypeError::new_err("a matrix is indexed by (row, column) or by a row")
                })?;
                let r = &rows[at(rows.len(), i)?];
                Ok(PyList::new(py, r.iter().map(Expr::to_string))?
                    .into_any()
                    .unbind())
            }
        }
    }

    fn __str__(&self) -> String {
        match &self.value {
            Value::Vector(xs) => format!(
                "[{}]",
                xs.iter()
                    .map(Expr::to_string)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            Value::Matrix(rows) => {
                let rows: Vec<String> = rows
                    .iter()
                    .map(|r| {
                        format!(
                            "[{}]",
                            r.iter().map(Expr::to_string).collect::<Vec<_>>().join(", ")
                        )
                    })
                    .collect();
                format!("[{}]", rows.join(",\n "))
            }
        }
    }

    fn __repr__(&self) -> String {
        format!("Expressions({:?}, {})", self.key.json(), self.value.shape())
    }
}
