//! The input u(t, x) of a run, from one of:
//!
//! - `--u EXPR,...`: m expressions of `t`, the states and the parameters;
//! - `--segment DURATION:EXPR,...` (repeatable): segments one after another, each
//!   with m expressions of its own time `t` (from 0 at the segment's start) and the
//!   states; the last segment goes on past its end;
//! - `--segments FILE.json`: the same from a file with the key `segments`, a list
//!   of `{"inputs": [...], "duration": T}` (numbers or expression strings), as
//!   `kinodyn steer --json` prints a plan;
//! - `--u-table FILE.csv`: samples with a header `t,NAME,...` naming the model's
//!   inputs in order, interpolated linearly (or held, `--hold`);
//!
//! or u = 0 when none is given. Parameters enter at their nominal values, so a
//! parameter a batch varies may not appear in an expression. The files are read
//! up to `--max-data-bytes`.

use crate::args::expressions;
use crate::files::read_limited;
use crate::input::BadInput;
use kinodyn::model::Model;
use kinodyn::sim::{ExpressionInput, Input, Interpolation, Piecewise, Segment, Table};
use kinodyn_sym::{Expr, Symbol};
use std::path::Path;

/// Where the input comes from, as the flags give it (at most one of them).
#[derive(Debug, Clone, Copy)]
pub struct Sources<'a> {
    /// `--u`.
    pub u: Option<&'a str>,
    /// `--segment`, in order.
    pub segments: &'a [String],
    /// `--segments`.
    pub segments_file: Option<&'a Path>,
    /// `--u-table`.
    pub table: Option<&'a Path>,
    /// `--hold`: zero-order hold of the table's samples.
    pub hold: bool,
    /// `--max-data-bytes`: the largest file read.
    pub max_bytes: u64,
}

/// What an input expression may name, and what it must not.
struct Names<'a> {
    inputs: &'a [String],
    states: &'a [String],
    params: Vec<(&'a str, f64)>,
    varied: &'a [String],
}

/// The input of the run: m values at each (t, x).
pub fn signal(
    given: Sources<'_>,
    inputs: &[String],
    states: &[String],
    model: &Model,
    varied: &[String],
) -> Result<Input, BadInput> {
    let names = Names {
        inputs,
        states,
        params: model
            .parameters()
            .iter()
            .map(|p| (p.name.as_str(), p.value))
            .collect(),
        varied,
    };
    if let Some(text) = given.u {
        return names.expression_input("--u", text);
    }
    if !given.segments.is_empty() {
        let segments = given
            .segments
            .iter()
            .map(|s| names.segment(s))
            .collect::<Result<Vec<_>, _>>()?;
        return Ok(Input::Piecewise(Piecewise::new(0.0, segments)));
    }
    if let Some(path) = given.segments_file {
        return segments_file(&names, path, given.max_bytes);
    }
    if let Some(path) = given.table {
        return table(inputs, path, given.hold, given.max_bytes);
    }
    if given.hold {
        return Err(BadInput(
            "--hold: holds the samples of --u-table, which is not given".to_string(),
        ));
    }
    Ok(Input::constant(&vec![0.0; inputs.len()]))
}

impl Names<'_> {
    /// m expressions of `text`, checked, compiled.
    fn expression_input(&self, flag: &str, text: &str) -> Result<Input, BadInput> {
        let exprs = expressions(flag.trim_start_matches('-'), text)?;
        self.check(flag, text, &exprs)?;
        let e = ExpressionInput::new(&exprs, self.states, &self.params)
            .map_err(|e| BadInput(format!("{flag}: {e}")))?;
        Ok(Input::Expression(e))
    }

    /// One `--segment DURATION:EXPR,...`.
    fn segment(&self, text: &str) -> Result<Segment, BadInput> {
        let Some((duration, exprs)) = text.split_once(':') else {
            return Err(BadInput(format!(
                "--segment {text}: expected DURATION:EXPR,... (`--segment \"2: 1, 0.5*t\"`)"
            )));
        };
        let duration = positive_duration(&format!("--segment {text}"), duration.trim())?;
        Ok(Segment {
            duration,
            input: self.expression_input("--segment", exprs.trim())?,
        })
    }

    /// The expressions have m entries and name only t, the states and the
    /// parameters no batch varies.
    fn check(&self, flag: &str, text: &str, exprs: &[Expr]) -> Result<(), BadInput> {
        if exprs.len() != self.inputs.len() {
            return Err(BadInput(format!(
                "{flag} {text}: expected {} expression(s) ({}), got {}",
                self.inputs.len(),
                if self.inputs.is_empty() {
                    "the model has no inputs".to_string()
                } else {
                    self.inputs.join(", ")
                },
                exprs.len()
            )));
        }
        for (i, e) in exprs.iter().enumerate() {
            for sym in e.symbols() {
                let name = sym.name();
                if self.varied.iter().any(|v| **v == *name) {
                    return Err(BadInput(format!(
                        "--vary {name}: the parameter appears in {flag} (entry {}); input \
                         expressions take the parameters' nominal values, so a batch cannot \
                         vary it",
                        i + 1
                    )));
                }
                let known = sym == Symbol::new("t")
                    || self.states.iter().any(|s| **s == *name)
                    || self.params.iter().any(|(p, _)| *p == &*name);
                if !known {
                    let params: Vec<&str> = self.params.iter().map(|(p, _)| *p).collect();
                    return Err(BadInput(format!(
                        "{flag}: entry {} `{e}` has the unknown name `{name}`; the inputs may \
                         use t, the states ({}) and the parameters ({})",
                        i + 1,
                        self.states.join(", "),
                        if params.is_empty() {
                            "none".to_string()
                        } else {
                            params.join(", ")
                        }
                    )));
                }
            }
        }
        Ok(())
    }
}

/// A segment's duration: a positive finite number of seconds.
fn positive_duration(what: &str, text: &str) -> Result<f64, BadInput> {
    match text.parse::<f64>() {
        Ok(d) if d.is_finite() && d > 0.0 => Ok(d),
        _ => Err(BadInput(format!(
            "{what}: the duration `{text}` is not a number of seconds > 0"
        ))),
    }
}

/// `--segments FILE.json`.
fn segments_file(names: &Names<'_>, path: &Path, max_bytes: u64) -> Result<Input, BadInput> {
    let shown = path.display();
    let text =
        read_limited(path, max_bytes).map_err(|e| BadInput(format!("--segments {shown}: {e}")))?;
    let json: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
        BadInput(format!(
            "--segments {shown}:{}:{}: {e}",
            e.line(),
            e.column()
        ))
    })?;
    let list = json
        .get("segments")
        .and_then(|s| s.as_array())
        .filter(|s| !s.is_empty())
        .ok_or_else(|| {
            BadInput(format!(
                "--segments {shown}: expected an object with a non-empty list `segments` of \
                 {{\"inputs\": [...], \"duration\": T}}"
            ))
        })?;
    let mut segments = Vec::with_capacity(list.len());
    for (k, seg) in list.iter().enumerate() {
        let what = format!("--segments {shown}: segment {}", k + 1);
        let duration = seg
            .get("duration")
            .and_then(|d| d.as_f64())
            .filter(|d| d.is_finite() && *d > 0.0)
            .ok_or_else(|| BadInput(format!("{what}: `duration` must be a number > 0")))?;
        let entries = seg
            .get("inputs")
            .and_then(|i| i.as_array())
            .ok_or_else(|| BadInput(format!("{what}: `inputs` must be a list")))?;
        let texts = entries
            .iter()
            .map(|v| match v {
                serde_json::Value::Number(n) => Ok(n.to_string()),
                serde_json::Value::String(s) => Ok(s.clone()),
                _ => Err(BadInput(format!(
                    "{what}: an input must be a number or an expression string, not {v}"
                ))),
            })
            .collect::<Result<Vec<_>, _>>()?;
        let input = names.expression_input(&what, &texts.join(", "))?;
        segments.push(Segment { duration, input });
    }
    Ok(Input::Piecewise(Piecewise::new(0.0, segments)))
}

/// `--u-table FILE.csv`.
fn table(inputs: &[String], path: &Path, hold: bool, max_bytes: u64) -> Result<Input, BadInput> {
    let shown = path.display();
    let text =
        read_limited(path, max_bytes).map_err(|e| BadInput(format!("--u-table {shown}: {e}")))?;
    let how = if hold {
        Interpolation::ZeroOrderHold
    } else {
        Interpolation::Linear
    };
    let table = Table::from_csv(&text, how).map_err(|e| {
        BadInput(format!(
            "--u-table {shown}:{}:{}: {}",
            e.line, e.column, e.message
        ))
    })?;
    if table.names() != inputs {
        return Err(BadInput(format!(
            "--u-table {shown}: the header names the columns t,{}; the model's inputs are \
             t,{} (in this order)",
            table.names().join(","),
            inputs.join(",")
        )));
    }
    Ok(Input::Table(table))
}
