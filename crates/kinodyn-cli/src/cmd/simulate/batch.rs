//! `--batch N --seed S --vary NAME=LO..HI …`: N runs whose initial states or
//! parameters are drawn uniformly from the ranges, reproducible from the seed, run
//! across the cores by [`kinodyn::sim::batch`].
//!
//! - A varied state sets that component of x₀; a varied parameter is set in the
//!   compiled model of the run (the parameters stay tape inputs; nothing is
//!   compiled per run).
//! - `--out FILE.csv`: every run's samples, with a `run` column (0-based) first;
//!   `--out FILE.json`: an array of runs, each with `run`, `x0`, `params` and the
//!   keys of a single run.
//! - On stdout, the summary: runs per status, and over the runs the min, mean and
//!   max of the final state and of the energy drift.
//!
//! The batch exits with code 1 when any run ended in a failure status.

use super::Setup;
use super::output::{self, OutFormat, energy_drift};
use super::progress::Progress;
use crate::input::BadInput;
use crate::report::Element;
use kinodyn::model::Model;
use kinodyn::sim::batch::{self, BatchError, BatchResult, BatchSpec, Nominal, Vary};
use serde_json::{Map, Value, json};
use std::fmt::Write;
use std::path::Path;
use std::sync::Mutex;

/// The most runs `--batch` may ask for.
const MAX_RUNS: usize = 1_000_000;

/// The batch asked for, or `None` for a single run; `--seed` and `--vary` need
/// `--batch`.
pub fn spec(
    runs: Option<usize>,
    seed: Option<u64>,
    vary: &[String],
) -> Result<Option<BatchSpec>, BadInput> {
    let Some(runs) = runs else {
        if seed.is_some() {
            return Err(BadInput("--seed: only with --batch N".to_string()));
        }
        if let Some(v) = vary.first() {
            return Err(BadInput(format!("--vary {v}: only with --batch N")));
        }
        return Ok(None);
    };
    if runs == 0 {
        return Err(BadInput(
            "--batch 0: the number of runs must be > 0".to_string(),
        ));
    }
    if runs > MAX_RUNS {
        return Err(BadInput(format!(
            "--batch {runs}: at most {MAX_RUNS} runs (every run's trajectory is kept in memory)"
        )));
    }
    let mut ranges: Vec<Vary> = Vec::with_capacity(vary.len());
    for text in vary {
        let v: Vary = text.parse().map_err(|e| BadInput(format!("{e}")))?;
        if ranges.iter().any(|r| r.name == v.name) {
            return Err(BadInput(format!(
                "--vary {text}: `{}` is varied more than once",
                v.name
            )));
        }
        ranges.push(v);
    }
    Ok(Some(BatchSpec {
        runs,
        seed: seed.unwrap_or(0),
        vary: ranges,
    }))
}

/// The names of `spec`'s ranges that are parameters of `model`.
pub fn varied_parameters(spec: &BatchSpec, model: &Model) -> Vec<String> {
    spec.vary
        .iter()
        .filter(|v| model.parameters().iter().any(|p| p.name == v.name))
        .map(|v| v.name.clone())
        .collect()
}

/// The statistics of a list of numbers: (min, mean, max), or `None` if empty.
fn stats(values: &[f64]) -> Option<(f64, f64, f64)> {
    if values.is_empty() {
        return None;
    }
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Some((lo, values.iter().sum::<f64>() / values.len() as f64, hi))
}

/// Runs the batch, writes `--out`, prints the summary.
pub fn run(
    s: &Setup,
    spec: &BatchSpec,
    out: Option<OutFormat>,
    path: Option<&Path>,
    json: bool,
) -> anyhow::Result<()> {
    let nominal = Nominal {
        states: s.states.clone(),
        x0: s.x0.clone(),
        params: s
            .model
            .parameters()
            .iter()
            .map(|p| p.name.clone())
            .collect(),
    };
    let family = Mutex::new(s.family.clone());
    let make = |draw: &[(String, f64)]| {
        family
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .instance(draw)
    };
    let bar = Progress::new(spec.runs as u64, "runs");
    let result = batch::run(spec, &nominal, &s.opts, &s.input, make, &|done, _| {
        bar.set(done as u64)
    });
    bar.finish();
    let result = result.map_err(|e| batch_error(e, s))?;
    if let (Some(format), Some(path)) = (out, path) {
        let text = match format {
            OutFormat::Csv => runs_csv(&result, s),
            OutFormat::Json => runs_json(&result, s).to_string(),
        };
        output::write(path, &text)?;
    }
    if json {
        output::print(&format!("{}\n", summary_json(&result, s, spec)))?;
    } else {
        output::print(&summary_text(&result, s, spec))?;
    }
    let failed: usize = result
        .summary
        .status
        .iter()
        .filter(|(st, _)| !st.is_success())
        .map(|(_, n)| n)
        .sum();
    if failed == 0 {
        Ok(())
    } else {
        Err(anyhow::anyhow!(
            "{failed} of {} runs ended in a failure status; every run is written",
            spec.runs
        ))
    }
}

/// A batch that cannot start: an unknown `--vary` name lists the names it may be.
fn batch_error(e: BatchError, s: &Setup) -> anyhow::Error {
    match e {
        BatchError::UnknownName(name) => {
            let params: Vec<&str> = s
                .model
                .parameters()
                .iter()
                .map(|p| p.name.as_str())
                .collect();
            BadInput(format!(
                "--vary: `{name}` is neither a state ({}) nor a parameter ({})",
                s.states.join(", "),
                if params.is_empty() {
                    "none".to_string()
                } else {
                    params.join(", ")
                }
            ))
            .into()
        }
        BatchError::Sim(e) => super::sim_error(e),
    }
}

/// Every run's samples as one CSV: `run`, then the columns of a single run.
fn runs_csv(result: &BatchResult, s: &Setup) -> String {
    let mut out = String::new();
    for (i, traj) in result.runs.iter().enumerate() {
        let csv = traj.to_csv(&s.states, &s.inputs);
        let mut lines = csv.lines();
        let header = lines.next().unwrap_or("");
        if i == 0 {
            let _ = writeln!(out, "run,{header}");
        }
        for line in lines {
            let _ = writeln!(out, "{i},{line}");
        }
    }
    out
}

/// Every run as a JSON array.
fn runs_json(result: &BatchResult, s: &Setup) -> Value {
    Value::Array(
        result
            .runs
            .iter()
            .zip(&result.draws)
            .enumerate()
            .map(|(i, (traj, d))| output::run_json(traj, s, Some((i, d))))
            .collect(),
    )
}

/// The energy drifts of the runs that record the energy.
fn drifts(result: &BatchResult) -> Vec<f64> {
    result.runs.iter().filter_map(energy_drift).collect()
}

/// The summary as JSON: `runs`, `seed`, `vary`, `status` (runs per status),
/// `states`, `final_min`, `final_mean`, `final_max`, and `energy_drift` ({min, mean,
/// max}) where the model has an energy.
fn summary_json(result: &BatchResult, s: &Setup, spec: &BatchSpec) -> Value {
    let sum = &result.summary;
    let mut o = Map::new();
    o.insert("runs".into(), json!(sum.runs));
    o.insert("seed".into(), json!(spec.seed));
    let vary: Vec<Value> = spec
        .vary
        .iter()
        .map(|v| json!({"name": v.name, "lo": v.lo, "hi": v.hi}))
        .collect();
    o.insert("vary".into(), Value::Array(vary));
    let status: Map<String, Value> = sum
        .status
        .iter()
        .map(|(st, n)| (st.as_str().to_string(), json!(n)))
        .collect();
    o.insert("status".into(), Value::Object(status));
    o.insert("states".into(), json!(s.states));
    o.insert("final_min".into(), json!(sum.final_min));
    o.insert("final_mean".into(), json!(sum.final_mean));
    o.insert("final_max".into(), json!(sum.final_max));
    if let Some((lo, mean, hi)) = stats(&drifts(result)) {
        o.insert(
            "energy_drift".into(),
            json!({"min": lo, "mean": mean, "max": hi}),
        );
    }
    o.insert("method".into(), json!(s.method.name()));
    Value::Object(o)
}

/// The summary for a person.
fn summary_text(result: &BatchResult, s: &Setup, spec: &BatchSpec) -> String {
    let sum = &result.summary;
    let mut out = format!(
        "{}, {}: {} runs, seed {}\n",
        s.model.name(),
        s.method.name(),
        sum.runs,
        spec.seed
    );
    for v in &spec.vary {
        let _ = writeln!(
            out,
            "vary:    {} in [{}, {})",
            v.name,
            v.lo.text(),
            v.hi.text()
        );
    }
    let counts: Vec<String> = sum
        .status
        .iter()
        .map(|(st, n)| format!("{st} {n}"))
        .collect();
    let _ = writeln!(out, "status:  {}", counts.join(", "));
    let width = s.states.iter().map(String::len).max().unwrap_or(0).max(5);
    let _ = writeln!(
        out,
        "final {:<w$} {:>14} {:>14} {:>14}",
        "state",
        "min",
        "mean",
        "max",
        w = width
    );
    for (i, name) in s.states.iter().enumerate() {
        let _ = writeln!(
            out,
            "      {name:<width$} {:>14} {:>14} {:>14}",
            sum.final_min[i].text(),
            sum.final_mean[i].text(),
            sum.final_max[i].text()
        );
    }
    if let Some((lo, mean, hi)) = stats(&drifts(result)) {
        let _ = writeln!(
            out,
            "energy drift max |E - E(0)|: min {lo:.3e}, mean {mean:.3e}, max {hi:.3e} J"
        );
    }
    out
}
