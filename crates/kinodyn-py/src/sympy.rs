//! `to_sympy()`: the derived expressions as SymPy objects, built node by node from
//! the expression tree (not by parsing its text), so that SymPy holds the same
//! expression: a rational p/q as `sympy.Rational`, π as `sympy.pi`, a symbol as
//! `sympy.Symbol(name)` (no assumptions, so that `sympy.Symbol("q1")` of the
//! caller is the same symbol), sums, products and powers as `Add`, `Mul`, `Pow`,
//! and the functions as SymPy's (`ln` as `log`, `abs` as `Abs`).
//!
//! SymPy is optional: without it, `to_sympy()` raises `ImportError` saying how to
//! install it. A vector becomes a column `sympy.Matrix` (n × 1), a matrix a
//! `sympy.Matrix` of its rows.

use kinodyn::derive::Value;
use kinodyn_sym::{Expr, Func, Node};
use pyo3::exceptions::PyImportError;
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};
use std::collections::HashMap;

/// The `sympy` module, or an `ImportError` that says how to get it.
pub fn sympy(py: Python<'_>) -> PyResult<Bound<'_, PyModule>> {
    py.import("sympy").map_err(|e| {
        PyImportError::new_err(format!(
            "to_sympy() needs SymPy, an optional dependency of kinodyn: \
             `pip install sympy` ({e})"
        ))
    })
}

/// Converts expressions to SymPy, each shared subexpression once.
pub struct Converter<'py> {
    sympy: Bound<'py, PyModule>,
    /// SymPy objects of the nodes converted so far, by address (the expressions
    /// are hash-consed and kept alive by the caller during the conversion).
    done: HashMap<usize, Bound<'py, PyAny>>,
}

impl<'py> Converter<'py> {
    /// A converter; fails with `ImportError` without SymPy.
    pub fn new(py: Python<'py>) -> PyResult<Self> {
        Ok(Converter {
            sympy: sympy(py)?,
            done: HashMap::new(),
        })
    }

    fn call(&self, name: &str, args: Vec<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        let args = PyTuple::new(self.sympy.py(), args)?;
        self.sympy.getattr(name)?.call1(args)
    }

    /// The SymPy expression of `e`.
    pub fn expr(&mut self, e: &Expr) -> PyResult<Bound<'py, PyAny>> {
        if let Some(done) = self.done.get(&e.addr()) {
            return Ok(done.clone());
        }
        let py = self.sympy.py();
        let out = match e.node() {
            Node::Num(r) => {
                let text = format!("{}/{}", r.numer_big(), r.denom_big());
                self.call("Rational", vec![text.into_pyobject(py)?.into_any()])?
            }
            Node::Pi => self.sympy.getattr("pi")?,
            Node::Sym(s) => self.call("Symbol", vec![s.name().into_pyobject(py)?.into_any()])?,
            Node::Add(xs) | Node::Mul(xs) => {
                let args = xs.iter().map(|x| self.expr(x)).collect::<PyResult<_>>()?;
                let op = if matches!(e.node(), Node::Add(_)) {
                    "Add"
                } else {
                    "Mul"
                };
                self.call(op, args)?
            }
            Node::Pow(b, x) => {
                let args = vec![self.expr(b)?, self.expr(x)?];
                self.call("Pow", args)?
            }
            Node::Call(f, xs) => {
                let args = xs.iter().map(|x| self.expr(x)).collect::<PyResult<_>>()?;
                self.call(function(*f), args)?
            }
        };
        self.done.insert(e.addr(), out.clone());
        Ok(out)
    }

    /// A vector as a column `sympy.Matrix`, a matrix as the `sympy.Matrix` of its
    /// rows.
    pub fn matrix(&mut self, value: &Value<Expr>) -> PyResult<Bound<'py, PyAny>> {
        let py = self.sympy.py();
        let (rows, columns, elements): (usize, usize, Vec<&Expr>) = match value {
            Value::Vector(xs) => (xs.len(), 1, xs.iter().collect()),
            Value::Matrix(rows) => (
                rows.len(),
                rows.first().map_or(0, Vec::len),
                rows.iter().flatten().collect(),
            ),
        };
        let flat = elements
            .into_iter()
            .map(|x| self.expr(x))
            .collect::<PyResult<Vec<_>>>()?;
        // rows × columns given, so that an empty matrix keeps its shape
        self.call(
            "Matrix",
            vec![
                rows.into_pyobject(py)?.into_any(),
                columns.into_pyobject(py)?.into_any(),
                PyList::new(py, flat)?.into_any(),
            ],
        )
    }
}

/// SymPy's name of a function of the expression language.
fn function(f: Func) -> &'static str {
    match f {
        Func::Sin => "sin",
        Func::Cos => "cos",
        Func::Tan => "tan",
        Func::Exp => "exp",
        Func::Ln => "log",
        Func::Sqrt => "sqrt",
        Func::Abs => "Abs",
        Func::Sign => "sign",
        Func::Atan2 => "atan2",
        Func::Tanh => "tanh",
        Func::Asin => "asin",
        Func::Acos => "acos",
    }
}
