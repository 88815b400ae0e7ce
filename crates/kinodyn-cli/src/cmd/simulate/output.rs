//! What a run prints and writes: the JSON object of a trajectory, its text summary,
//! the `--out` file.
//!
//! The trajectory's CSV and JSON are written as they are produced, through a
//! buffer, never built in memory first: a run of N samples needs the memory of
//! its samples (8 bytes a value) and a fixed buffer, not that of its text.

use super::setup::{Names, Setup};
use crate::input::BadInput;
use crate::report::Element;
use kinodyn::sim::Trajectory;
use kinodyn::sim::batch::Draw;
use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};
use std::io::{self, Write};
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

/// Writes the trajectory of one run to `path` in `format`.
pub fn write_run(
    path: &Path,
    format: OutFormat,
    traj: &Trajectory,
    s: &Setup,
) -> anyhow::Result<()> {
    crate::files::write_atomic("--out", path, |w| match format {
        OutFormat::Csv => traj.write_csv(w, &s.states, &s.inputs),
        OutFormat::Json => write_json(w, &RunJson::new(traj, &s.names(), None)),
    })
}

/// Writes `value` as JSON to `w`.
pub fn write_json(w: &mut dyn Write, value: &impl Serialize) -> io::Result<()> {
    serde_json::to_writer(w, value).map_err(io::Error::from)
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
/// `energy_drift`; a batch's run also has `run`, `x0` and `params` first (its
/// index and draw), a drawn run `plot` last. Serialised as it is written.
#[derive(Serialize)]
pub struct RunJson<'a> {
    #[serde(flatten)]
    run: Option<RunHead<'a>>,
    #[serde(flatten)]
    traj: &'a Trajectory,
    states: &'a [String],
    inputs: &'a [String],
    method: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    energy_drift: Option<f64>,
    /// What `--plot` drew: `file` and `pictures`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plot: Option<serde_json::Value>,
}

/// A batch run's index and draw.
#[derive(Serialize)]
struct RunHead<'a> {
    run: usize,
    x0: &'a [f64],
    params: Params<'a>,
}

/// The drawn parameters as an object, by name in the order drawn.
struct Params<'a>(&'a [(String, f64)]);

impl Serialize for Params<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (name, value) in self.0 {
            map.serialize_entry(name, value)?;
        }
        map.end()
    }
}

impl<'a> RunJson<'a> {
    /// The JSON of `traj` of a run of `names`, with the batch run `run` (index and
    /// draw) where it is one.
    pub fn new(traj: &'a Trajectory, names: &Names<'a>, run: Option<(usize, &'a Draw)>) -> Self {
        RunJson {
            run: run.map(|(i, d)| RunHead {
                run: i,
                x0: &d.x0,
                params: Params(&d.params),
            }),
            traj,
            states: names.states,
            inputs: names.inputs,
            method: names.method,
            energy_drift: energy_drift(traj),
            plot: None,
        }
    }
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
