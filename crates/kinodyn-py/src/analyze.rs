//! `Model.analyze`: `kinodyn::analysis::analyze_with` (a dynamic model's control
//! form from `kinodyn::derive::control_system`), as a dict with the keys and values
//! of `kinodyn analyze --json` (docs/cli.md): the object is built as the command
//! line builds it and read back by Python's `json`, so the two agree key by key.

use crate::errors::value_error;
use crate::model::PyModel;
use kinodyn::analysis::{Analysis, analyze_with};
use kinodyn::constraints::pfaffian::ConstraintSource;
use kinodyn::derive::{FieldsMethod, control_system};
use kinodyn::gaussian_control_form::RANK_TOLERANCE;
use kinodyn::lie::accessibility::PointRank;
use kinodyn::lie::generic_rank::SAMPLE_COUNT;
use kinodyn_sym::{Expr, Symbol};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use serde_json::{Value as Json, json};

/// Where a constraint row comes from (rows from 1).
fn source(s: ConstraintSource) -> (&'static str, usize) {
    match s {
        ConstraintSource::Pfaffian(i) => ("pfaffian", i + 1),
        ConstraintSource::Holonomic(i) => ("holonomic", i + 1),
    }
}

fn strings(v: &[Expr]) -> Vec<String> {
    v.iter().map(Expr::to_string).collect()
}

fn names(symbols: &[Symbol]) -> Vec<String> {
    symbols.iter().map(Symbol::to_string).collect()
}

/// The rank at the point, beside the generic rank.
fn point_rank(p: &PointRank) -> Json {
    json!({
        "rank": p.rank,
        "generic_rank": p.generic_rank,
        "singular": p.singular(),
        "status": p.status.name(),
    })
}

/// The analysis as the JSON object of `kinodyn analyze --json`.
fn to_json(a: &Analysis, method: FieldsMethod) -> Json {
    let constraints: Vec<Json> = a
        .constraints
        .iter()
        .map(|c| {
            let (from, row) = source(c.source);
            let mut o = json!({
                "source": from,
                "row": row,
                "class": c.class.as_str(),
                "a": strings(&c.a),
            });
            if let Some(h) = &c.h {
                o["h"] = Json::from(h.to_string());
            }
            o
        })
        .collect();
    let mut o = json!({
        "kind": a.kind.as_str(),
        "coordinates": names(&a.coordinates),
        "constraints": constraints,
        "holonomic_count": a.holonomic_count,
        "nonholonomic_count": a.nonholonomic_count,
        "growth_vector": a.growth_vector,
        "degree_of_nonholonomy": a.degree_of_nonholonomy,
        "controllable": a.controllable,
    });
    if let Some(p) = &a.at_point {
        o["at"] = point_rank(p);
    }
    if let Some(d) = &a.drift {
        o["state"] = json!(names(&d.system.state));
        o["inputs"] = json!(names(&d.system.inputs));
        o["accessible"] = Json::from(d.accessible);
        o["accessibility_growth_vector"] = json!(d.accessibility.growth_vector);
        if let Some(p) = &d.accessibility.at_point {
            o["accessibility_at"] = point_rank(p);
        }
        if let Some(l) = &d.linearization {
            o["linearization"] = json!({
                "A": l.a,
                "B": l.b,
                "rank": l.rank,
                "controllable": l.controllable,
                "equilibrium": l.equilibrium,
                "residual": l.residual,
            });
        }
        o["accessibility_method"] = json!({
            "fields": method.as_str(),
            "rank": "numeric",
            "points": SAMPLE_COUNT,
            "rank_tolerance": RANK_TOLERANCE,
        });
    }
    o
}

/// The point of `at`: name → number or constant expression.
fn point(at: Option<&Bound<'_, PyDict>>) -> PyResult<Option<Vec<(Symbol, f64)>>> {
    let Some(at) = at else {
        return Ok(None);
    };
    let mut out = Vec::new();
    for (k, v) in at.iter() {
        let name: String = k
            .extract()
            .map_err(|_| PyValueError::new_err("at: the names must be strings"))?;
        let value = if let Ok(s) = v.cast::<PyString>() {
            let text = s.to_cow()?;
            let e = kinodyn_sym::parse(&text)
                .map_err(|e| PyValueError::new_err(format!("at[{name:?}] = {text:?}: {e}")))?;
            kinodyn_sym::eval(&e, &[]).map_err(|e| {
                PyValueError::new_err(format!(
                    "at[{name:?}] = {text:?}: the value must be a number or an expression of \
                     numbers, but it has the symbol `{}`",
                    e.0
                ))
            })?
        } else {
            v.extract::<f64>()
                .map_err(|_| PyValueError::new_err(format!("at[{name:?}]: expected a number")))?
        };
        out.push((Symbol::new(&name), value));
    }
    Ok(Some(out))
}

/// `Model.analyze`.
pub fn analyze<'py>(
    py: Python<'py>,
    model: &PyModel,
    at: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let at = point(at)?;
    let m = model.model();
    let text = py.detach(|| -> PyResult<String> {
        let control = control_system(m).map_err(value_error)?;
        let analysis =
            analyze_with(m, control.as_ref().map(|c| &c.0), at.as_deref()).map_err(value_error)?;
        if let Some(l) = analysis
            .drift
            .as_ref()
            .and_then(|d| d.linearization.as_ref())
        {
            let finite = |m: &[Vec<f64>]| m.iter().flatten().all(|x| x.is_finite());
            if !finite(&l.a) || !finite(&l.b) {
                return Err(PyValueError::new_err(
                    "the linearization at the point is not finite (an entry of A or B is NaN \
                     or infinite): the point is off the domain of the model's functions, or \
                     the values overflow",
                ));
            }
        }
        let method = control.map_or(FieldsMethod::Explicit, |c| c.1);
        Ok(to_json(&analysis, method).to_string())
    })?;
    Ok(py
        .import("json")?
        .getattr("loads")?
        .call1((text,))?
        .cast_into::<PyDict>()?)
}
