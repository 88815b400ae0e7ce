//! `--batch N --seed S --vary NAME=LO..HI …`: N runs whose initial states or
//! parameters are drawn uniformly from the ranges, reproducible from the seed, run
//! across the cores by [`kinodyn::sim::batch`].
//!
//! - A varied state sets that component of x₀; a varied parameter is set in the
//!   run's member of the [`kinodyn::compiled::SystemFamily`] (the parameters stay
//!   tape inputs, and nothing is compiled per run).
//! - Before any run, every draw's initial state is checked against the model's
//!   constraints with the parameters drawn (`--holonomic-tolerance`,
//!   `--velocity-tolerance`): the first run off them is bad input (exit 2) naming
//!   the run, its draw, the constraint and the residual. The ranges are drawn
//!   independently, so a varied coordinate of a holonomic constraint (or a varied
//!   velocity of the multiplier form) is in practice always refused.
//! - `--out FILE.csv`: every run's samples, with a `run` column (0-based) first;
//!   `--out FILE.json`: an array of runs, each with `run`, `x0`, `params` and the
//!   keys of a single run.
//! - On stdout, the summary: runs per status, and over the runs the min, mean and
//!   max of the final state and of the energy drift.
//!
//! The runs are streamed: each is written to `--out` as soon as the runs before it
//! are, and only the summary is kept, so that the memory of a batch is that of a
//! few runs whatever N ([`kinodyn::sim::batch::run_each`]).
//!
//! The batch exits with code 1 when any run ended in a failure status.

use super::output::{self, OutFormat, RunJson, energy_drift};
use super::progress::Progress;
use super::setup::{Names, Setup, sim_error};
use crate::files::AtomicFile;
use crate::input::BadInput;
use crate::report::Element;
use kinodyn::constraints::InitialStateError;
use kinodyn::model::Model;
use kinodyn::sim::Trajectory;
use kinodyn::sim::batch::{self, BatchError, BatchSpec, Draw, Nominal, Summary, Vary, VaryError};
use serde_json::{Map, Value, json};
use std::fmt::Write as _;
use std::io::{self, Write};
use std::ops::ControlFlow;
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
        return Err(BadInput(format!("--batch {runs}: at most {MAX_RUNS} runs")));
    }
    let mut ranges: Vec<Vary> = Vec::with_capacity(vary.len());
    for text in vary {
        let v: Vary = text
            .parse()
            .map_err(|e: VaryError| BadInput(format!("--vary `{}`: {}", e.text, e.message)))?;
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

/// The min, mean and max of the runs' energy drifts, summed in run order.
#[derive(Debug, Clone, Copy)]
struct Drifts {
    min: f64,
    sum: f64,
    max: f64,
    count: usize,
}

impl Drifts {
    fn new() -> Drifts {
        Drifts {
            min: f64::INFINITY,
            sum: 0.0,
            max: f64::NEG_INFINITY,
            count: 0,
        }
    }

    fn add(&mut self, d: f64) {
        self.min = self.min.min(d);
        self.max = self.max.max(d);
        self.sum += d;
        self.count += 1;
    }

    /// (min, mean, max), or `None` if no run records an energy.
    fn stats(&self) -> Option<(f64, f64, f64)> {
        (self.count > 0).then(|| (self.min, self.sum / self.count as f64, self.max))
    }
}

/// What the batch writes to `--out`, run by run.
struct Writer<'a> {
    format: OutFormat,
    w: &'a mut (dyn Write + Send),
    names: Names<'a>,
}

impl Writer<'_> {
    /// Run i: its CSV rows (the header first for run 0) or its JSON object in the
    /// array.
    fn run(&mut self, i: usize, draw: &Draw, traj: &Trajectory) -> io::Result<()> {
        match self.format {
            OutFormat::Csv => {
                if i == 0 {
                    let header = traj.csv_header(self.names.states, self.names.inputs);
                    writeln!(self.w, "run,{header}")?;
                }
                traj.write_csv_rows(self.w, &[&i.to_string()])
            }
            OutFormat::Json => {
                self.w.write_all(if i == 0 { b"[" } else { b"," })?;
                output::write_json(self.w, &RunJson::new(traj, &self.names, Some((i, draw))))
            }
        }
    }

    /// The end of the file after the last run.
    fn end(&mut self, runs: usize) -> io::Result<()> {
        match self.format {
            OutFormat::Json if runs == 0 => self.w.write_all(b"[]"),
            OutFormat::Json => self.w.write_all(b"]"),
            OutFormat::Csv => Ok(()),
        }
    }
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
    check_draws(s, spec, &nominal)?;
    let family = Mutex::new(s.family.clone());
    let make = |draw: &[(String, f64)]| {
        family
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .instance(draw)
    };
    let mut file = match (out, path) {
        (Some(format), Some(path)) => Some((format, AtomicFile::create("--out", path)?)),
        _ => None,
    };
    let mut writer = file.as_mut().map(|(format, f)| Writer {
        format: *format,
        w: f.writer(),
        names: s.names(),
    });
    let mut drifts = Drifts::new();
    let mut failed_write: Option<io::Error> = None;
    let bar = Progress::new(spec.runs as u64, "runs");
    let summary = batch::run_each(
        spec,
        &nominal,
        &s.opts,
        &s.input,
        make,
        &|done, _| bar.set(done as u64),
        &mut |i, draw, traj| {
            if let Some(d) = energy_drift(traj) {
                drifts.add(d);
            }
            if let Some(w) = writer.as_mut() {
                if let Err(e) = w.run(i, draw, traj) {
                    failed_write = Some(e);
                    return ControlFlow::Break(());
                }
            }
            ControlFlow::Continue(())
        },
    );
    bar.finish();
    let summary = summary.map_err(|e| batch_error(e, s))?;
    if let Some(mut w) = writer {
        if failed_write.is_none() {
            failed_write = w.end(summary.runs).err();
        }
    }
    if let Some((_, f)) = file {
        if let Some(e) = failed_write {
            return Err(f.error(&e));
        }
        f.commit()?;
    }
    if json {
        output::print(&format!("{}\n", summary_json(&summary, &drifts, s, spec)))?;
    } else {
        output::print(&summary_text(&summary, &drifts, s, spec))?;
    }
    let failed: usize = summary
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

/// Every draw's initial state (and parameters) checked against the model's
/// constraints before any run ([`batch::check_draws`]): the first run off them is
/// bad input naming the run, its draw, the constraint and the residual. Without
/// `--vary` every run starts from the checked `--x0`.
fn check_draws(s: &Setup, spec: &BatchSpec, nominal: &Nominal) -> anyhow::Result<()> {
    if spec.vary.is_empty() || s.check.is_empty() {
        return Ok(());
    }
    let system = s.family.nominal();
    let refused = batch::check_draws(spec, nominal, |d: &Draw| {
        match super::setup::split_state(&s.model, &s.states, system, &d.x0) {
            Some((q, qdot)) => s.check.check(&q, qdot, &d.params),
            None => Ok(()),
        }
    })
    .map_err(|e| batch_error(e, s))?;
    let Some(r) = refused else {
        return Ok(());
    };
    let drawn: Vec<String> = spec
        .vary
        .iter()
        .map(|v| {
            let value = s
                .states
                .iter()
                .position(|n| *n == v.name)
                .map(|i| r.draw.x0[i])
                .or_else(|| {
                    r.draw
                        .params
                        .iter()
                        .find(|(n, _)| *n == v.name)
                        .map(|(_, x)| *x)
                })
                .unwrap_or(f64::NAN);
            format!("{} = {}", v.name, value.text())
        })
        .collect();
    let hint = match r.error {
        InitialStateError::Holonomic(_) => {
            "each range is drawn on its own, so a varied coordinate (or parameter) of a \
             holonomic constraint leaves its surface: vary the pseudo-velocities of the \
             reduced form, or the parameters and coordinates the constraints leave free, or \
             raise --holonomic-tolerance"
        }
        InitialStateError::Velocity(_) => {
            "each range is drawn on its own, so varied velocities (or the coordinates or \
             parameters of A(q)) leave A(q)ᵀq̇ = 0: vary the pseudo-velocities v of the reduced \
             form (q̇ = G(q)v) instead, or raise --velocity-tolerance"
        }
    };
    Err(BadInput(format!(
        "--vary: run {} ({}) starts off the constraints: {}; {hint}",
        r.run,
        drawn.join(", "),
        r.error
    ))
    .into())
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
        BatchError::Sim(e) => sim_error(e),
    }
}

/// The summary as JSON: `runs`, `seed`, `vary`, `status` (runs per status),
/// `states`, `final_min`, `final_mean`, `final_max`, and `energy_drift` ({min, mean,
/// max}) where the model has an energy.
fn summary_json(sum: &Summary, drifts: &Drifts, s: &Setup, spec: &BatchSpec) -> Value {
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
    if let Some((lo, mean, hi)) = drifts.stats() {
        o.insert(
            "energy_drift".into(),
            json!({"min": lo, "mean": mean, "max": hi}),
        );
    }
    o.insert("method".into(), json!(s.method.name()));
    Value::Object(o)
}

/// The summary for a person.
fn summary_text(sum: &Summary, drifts: &Drifts, s: &Setup, spec: &BatchSpec) -> String {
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
    // padded by hand: a format width is at most 65,535, a name may be longer
    let width = s
        .states
        .iter()
        .map(|n| n.chars().count())
        .max()
        .unwrap_or(0)
        .max(5);
    let _ = writeln!(
        out,
        "final {} {:>14} {:>14} {:>14}",
        padded("state", width),
        "min",
        "mean",
        "max",
    );
    for (i, name) in s.states.iter().enumerate() {
        let _ = writeln!(
            out,
            "      {} {:>14} {:>14} {:>14}",
            padded(name, width),
            sum.final_min[i].text(),
            sum.final_mean[i].text(),
            sum.final_max[i].text()
        );
    }
    if let Some((lo, mean, hi)) = drifts.stats() {
        let _ = writeln!(
            out,
            "energy drift max |E - E(0)|: min {lo:.3e}, mean {mean:.3e}, max {hi:.3e} J"
        );
    }
    out
}

/// `text` followed by spaces to `width` characters.
fn padded(text: &str, width: usize) -> String {
    let mut out = text.to_string();
    out.extend(std::iter::repeat_n(
        ' ',
        width.saturating_sub(text.chars().count()),
    ));
    out
}
