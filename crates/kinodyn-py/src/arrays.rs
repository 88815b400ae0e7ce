//! NumPy arrays in and out: anything `numpy.asarray` takes, read as contiguous,
//! aligned float64; results returned as new float64 arrays (vectors 1-D, matrices 2-D, a
//! stack of N of either with a leading axis of length N).

use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{IntoPyArray, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// `obj` as a C-contiguous, aligned float64 array (a copy only where it is not one
/// already; a number becomes an array of one); complex values are refused, not
/// cast to their real parts.
fn float_array<'py>(obj: &Bound<'py, PyAny>, what: &str) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    let py = obj.py();
    let numpy = py.import("numpy")?;
    let raw = numpy.getattr("asarray")?.call1((obj,))?;
    if raw.getattr("dtype")?.getattr("kind")?.extract::<String>()? == "c" {
        return Err(PyValueError::new_err(format!(
            "{what}: expected real numbers, got complex values"
        )));
    }
    // C-contiguous and aligned: an array unpickled from a byte buffer (as Dask
    // sends them) may be contiguous but misaligned, which a slice cannot view
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    let contiguous = numpy
        .getattr("ascontiguousarray")?
        .call((raw,), Some(&kwargs))?;
    numpy
        .getattr("require")?
        .call1((contiguous, "float64", "CA"))?
        .extract()
}

/// `names` for a message: `(q1, q2)`, or `no values` when there are none.
fn listed(names: &[String]) -> String {
    if names.is_empty() {
        "no values".to_string()
    } else {
        format!("({})", names.join(", "))
    }
}

/// One value per name: a sequence or 1-D array of `names.len()` finite numbers.
/// `what` names the argument in messages.
pub fn vector(obj: &Bound<'_, PyAny>, what: &str, names: &[String]) -> PyResult<Vec<f64>> {
    values(obj, what, names, true)
}

/// One value per name, as [`vector`]; NaN and infinities pass unless `finite`.
pub fn values(
    obj: &Bound<'_, PyAny>,
    what: &str,
    names: &[String],
    finite: bool,
) -> PyResult<Vec<f64>> {
    let a = float_array(obj, what)?;
    if a.ndim() > 1 {
        return Err(PyValueError::new_err(format!(
            "{what}: expected a vector of {} values {}, got an array of shape {:?}",
            names.len(),
            listed(names),
            a.shape()
        )));
    }
    let values = a.as_slice()?.to_vec();
    if values.len() != names.len() {
        return Err(PyValueError::new_err(format!(
            "{what}: expected {} values {}, got {}",
            names.len(),
            listed(names),
            values.len()
        )));
    }
    if let Some(i) = values.iter().position(|v| finite && !v.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{what}: {} = {} is not finite",
            names[i], values[i]
        )));
    }
    Ok(values)
}

/// A 1-D array of any length (a series of times); `what` names the argument.
pub fn series(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<f64>> {
    let a = float_array(obj, what)?;
    if a.ndim() != 1 {
        return Err(PyValueError::new_err(format!(
            "{what}: expected a 1-D array, got an array of shape {:?}",
            a.shape()
        )));
    }
    Ok(a.as_slice()?.to_vec())
}

/// Points of `width` values each: one (shape `(width,)`) or a stack of N (shape
/// `(N, width)`), flat row by row, with N (`None` for a single point).
pub struct Points {
    /// The values, N × width, row-major.
    pub values: Vec<f64>,
    /// N, or `None` for a single point.
    pub count: Option<usize>,
}

/// `obj` read as [`Points`] of `width` values (named `names`); `what` names the
/// argument in messages.
pub fn points(obj: &Bound<'_, PyAny>, what: &str, names: &[String]) -> PyResult<Points> {
    let a = float_array(obj, what)?;
    let width = names.len();
    let shape = a.shape().to_vec();
    let count = match shape.as_slice() {
        [w] if *w == width => None,
        [n, w] if *w == width => Some(*n),
        _ => {
            return Err(PyValueError::new_err(format!(
                "{what}: expected shape ({width},) or (N, {width}), one column per value {}, \
                 got an array of shape {shape:?}",
                listed(names)
            )));
        }
    };
    Ok(Points {
        values: a.as_slice()?.to_vec(),
        count,
    })
}

/// A new float64 array of `shape` holding `values` (row-major).
pub fn array<'py>(
    py: Python<'py>,
    shape: &[usize],
    values: Vec<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let a = ArrayD::from_shape_vec(IxDyn(shape), values)
        .map_err(|e| PyValueError::new_err(format!("array of shape {shape:?}: {e}")))?;
    Ok(a.into_pyarray(py).into_any())
}
