//! What a run prints and writes: the JSON object of a trajectory, its text summary,
//! the `--out` file.

use super::Setup;
use crate::input::BadInput;
use crate::report::Element;
use kinodyn::sim::Trajectory;
use kinodyn::sim::batch::Draw;
use serde_json::{Map, Value, json};
use std::path::Path;

/// The format of `--out`, from the file's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutFormat {
    /// Comma-separated values, one row per sample.
    Csv,
    /// One JSON value.
    Json,
}

impl OutFormat {
    /// The format of `path`: `.csv` or `.json` (any case); anything else is a
    /// [`BadInput`] naming `--out`.
    pub fn of(path: &Path) -> Result<OutFormat, BadInput> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("csv") => Ok(OutFormat::Csv),
            Some("json") => Ok(OutFormat::Json),
            _ => Err(BadInput(format!(
                "--out {}: the file must end in .csv or .json (the extension decides the format)",
                path.display()
            ))),
        }
    }
}

/// Writes `text` to `path`, or fails naming `--out` and the file.
pub fn write(path: &Path, text: &str) -> anyhow::Result<()> {
    std::fs::write(path, text)
        .map_err(|e| anyhow::anyhow!("--out {}: cannot write the file: {e}", path.display()))
}

/// The energy drift max_k |E(t_k) − E(t₀)| (J) over the finite samples, where the
/// trajectory records the energy.
pub fn energy_drift(traj: &Trajectory) -> Option<f64> {
    let e = traj.energy.as_ref()?;
    let e0 = *e.first()?;
    if !e0.is_finite() {
        return None;
    }
    Some(
        e.iter()
            .filter(|v| v.is_finite())
            .fold(0.0f64, |d, v| d.max((v - e0).abs())),
    )
}

/// A trajectory as JSON: the contract's `t`, `x`, `u`, `energy` or
/// `constraint_residual`, `status`, then `stats`, `states`, `inputs`, `method` and
/// `energy_drift`; a batch's run also has `run` first (`run`: its index and draw).
pub fn run_json(traj: &Trajectory, s: &Setup, run: Option<(usize, &Draw)>) -> Value {
    let mut o = Map::new();
    if let Some((i, draw)) = run {
        o.insert("run".into(), json!(i));
        o.insert("x0".into(), json!(draw.x0));
        let p: Map<String, Value> = draw
            .params
            .iter()
            .map(|(n, v)| (n.clone(), json!(v)))
            .collect();
        o.insert("params".into(), Value::Object(p));
    }
    if let Ok(Value::Object(t)) = serde_json::to_value(traj) {
        o.extend(t);
    }
    o.insert("states".into(), json!(s.states));
    o.insert("inputs".into(), json!(s.inputs));
    o.insert("method".into(), json!(s.method.name()));
    if let Some(d) = energy_drift(traj) {
        o.insert("energy_drift".into(), json!(d));
    }
    Value::Object(o)
}

/// `name = value, …` of a state.
pub fn named(names: &[String], values: &[f64]) -> String {
    names
        .iter()
        .zip(values)
        .map(|(n, v)| format!("{n} = {}", v.text()))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The summary of one run for a person: how it ended and when, the work done, the
/// final state by name, and the energy and its drift where the model has one.
pub fn run_text(traj: &Trajectory, s: &Setup) -> String {
    let (t, x) = traj.last().unwrap_or((s.opts.t0, &s.x0));
    let st = &traj.stats;
    let mut out = format!(
        "{}, {}: {} at t = {} s\n",
        s.model.name(),
        s.method.name(),
        traj.status,
        t.text()
    );
    out += &format!(
        "steps:   {} accepted, {} rejected, {} evaluations; {} samples\n",
        st.accepted_steps,
        st.rejected_steps,
        st.rhs_evaluations,
        traj.len()
    );
    out += &format!("final:   {}\n", named(&s.states, x));
    if let (Some(e), Some(d)) = (traj.energy.as_ref(), energy_drift(traj)) {
        out += &format!(
            "energy:  E(0) = {} J, E(end) = {} J, max |E - E(0)| = {d:.3e} J\n",
            e[0].text(),
            e.last().copied().unwrap_or(f64::NAN).text()
        );
    }
    if let Some(r) = traj.constraint_residual.as_ref() {
        let worst = r.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        out += &format!("constraint residual: max {worst:.3e}\n");
    }
    out
}

pub use crate::stdout::print;
