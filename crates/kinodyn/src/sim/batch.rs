//! Batches: N runs from initial states or parameters drawn uniformly from given
//! ranges (`NAME=LO..HI`), reproducible from a seed, on all cores.
//!
//! The draws are made in order from one [`Xoshiro256StarStar`] generator
//! (`rand_xoshiro`) seeded with the seed (SplitMix64), as the runs are taken: draw i (and so run i) depends only on
//! the seed and i, whatever the number of threads. For each run, the varied names
//! in the order given take one uniform value each in [LO, HI). A name that is a
//! state sets that component of x₀; any other name is a parameter handed to the
//! system's constructor.
//!
//! [`check_draws`] checks every draw before any run (the CLI refuses an initial
//! state off the model's constraints this way).
//!
//! [`run_each`] streams: it hands each run to a consumer in run order as soon as
//! the runs before it are done, and keeps at most two runs per thread alive, so
//! that its memory does not grow with the number of runs; only the [`Summary`]
//! is accumulated. [`run`] collects every run, for small batches.

mod ordered;

use super::xoshiro::{SeedableRng, Uniform, Xoshiro256StarStar};
use super::{Input, Options, SimError, Status, System, Trajectory, simulate};
use ordered::ordered_map;
use serde::Serialize;
use std::collections::BTreeMap;
use std::ops::ControlFlow;
use std::str::FromStr;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A range to draw a state component or parameter from: `NAME=LO..HI`.
#[derive(Clone, Debug, PartialEq)]
pub struct Vary {
    /// A state or parameter name.
    pub name: String,
    /// Lower end.
    pub lo: f64,
    /// Upper end (≥ lo).
    pub hi: f64,
}

/// A range that is not `NAME=LO..HI` with LO ≤ HI finite.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("the range `{text}` to draw from: {message}")]
pub struct VaryError {
    /// The text given.
    pub text: String,
    /// What is wrong.
    pub message: String,
}

impl FromStr for Vary {
    type Err = VaryError;

    /// Parses `NAME=LO..HI`, e.g. `theta=-0.5..0.5`.
    ///
    /// ```
    /// use kinodyn::sim::batch::Vary;
    /// let v: Vary = "theta=-0.5..1e-1".parse().unwrap();
    /// assert_eq!((v.name.as_str(), v.lo, v.hi), ("theta", -0.5, 0.1));
    /// assert!("theta=1..0".parse::<Vary>().is_err());
    /// ```
    fn from_str(s: &str) -> Result<Self, VaryError> {
        let fail = |m: &str| VaryError {
            text: s.to_string(),
            message: m.to_string(),
        };
        let (name, range) = s
            .split_once('=')
            .ok_or_else(|| fail("expected NAME=LO..HI"))?;
        let name = name.trim();
        if name.is_empty() || !name.chars().all(|c| c.is_alphanumeric() || c == '_') {
            return Err(fail("the name must be an identifier"));
        }
        let (lo, hi) = range
            .split_once("..")
            .ok_or_else(|| fail("expected LO..HI"))?;
        let num = |t: &str, which: &str| {
            t.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| fail(&format!("{which} `{}` is not a finite number", t.trim())))
        };
        let (lo, hi) = (num(lo, "LO")?, num(hi, "HI")?);
        if lo > hi {
            return Err(fail("LO must not exceed HI"));
        }
        Ok(Vary {
            name: name.to_string(),
            lo,
            hi,
        })
    }
}

/// How many runs, from which seed, varying what.
#[derive(Clone, Debug, PartialEq)]
pub struct BatchSpec {
    /// Number of runs N.
    pub runs: usize,
    /// Seed of the generator.
    pub seed: u64,
    /// The ranges drawn from.
    pub vary: Vec<Vary>,
}

/// What the draws vary around: the state names and nominal initial state (n
/// each), and the names of the parameters that may be varied.
#[derive(Clone, Debug, PartialEq)]
pub struct Nominal {
    /// State names (n).
    pub states: Vec<String>,
    /// Nominal initial state x₀ (n).
    pub x0: Vec<f64>,
    /// Names of the parameters that may be varied.
    pub params: Vec<String>,
}

/// The initial state and parameters of one run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Draw {
    /// x₀ (n values): the nominal state with the varied components drawn.
    pub x0: Vec<f64>,
    /// The varied parameters (name, value), in the order of the spec.
    pub params: Vec<(String, f64)>,
}

/// A batch that cannot start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BatchError {
    /// A varied name is neither a state nor a parameter.
    #[error("the varied quantity `{0}` is neither a state nor a parameter")]
    UnknownName(String),
    /// The runs cannot start.
    #[error(transparent)]
    Sim(#[from] SimError),
}

/// The first draw of a batch that a check refuses, found before any run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("run {run}: {error}")]
pub struct RefusedDraw<E> {
    /// The run, from 0.
    pub run: usize,
    /// Its draw.
    pub draw: Draw,
    /// Why the check refused it.
    pub error: E,
}

/// Checks every draw of `spec` around `nominal` in run order, before any run (an
/// initial state off the model's constraints, say), and returns the first that
/// `check` refuses, or `None` when every draw passes. The draws are made as
/// [`run_each`] makes them, so run i of the batch starts from the draw checked
/// as run i.
pub fn check_draws<E>(
    spec: &BatchSpec,
    nominal: &Nominal,
    mut check: impl FnMut(&Draw) -> Result<(), E>,
) -> Result<Option<RefusedDraw<E>>, BatchError> {
    for (run, draw) in Draws::new(spec, nominal)?.enumerate() {
        if let Err(error) = check(&draw) {
            return Ok(Some(RefusedDraw { run, draw, error }));
        }
    }
    Ok(None)
}

/// Counts per status and the spread of the final states.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Number of runs.
    pub runs: usize,
    /// Runs per status.
    pub status: BTreeMap<Status, usize>,
    /// Componentwise minimum of the last states reached (n values).
    pub final_min: Vec<f64>,
    /// Componentwise maximum of the last states.
    pub final_max: Vec<f64>,
    /// Componentwise mean of the last states.
    pub final_mean: Vec<f64>,
}

/// Every run of a batch with its draw, and the summary.
#[derive(Clone, Debug)]
pub struct BatchResult {
    /// The draws, in run order.
    pub draws: Vec<Draw>,
    /// The trajectories, in run order.
    pub runs: Vec<Trajectory>,
    /// Their summary.
    pub summary: Summary,
}

/// The N draws of `spec` around the nominal state, in run order, made as they
/// are taken (an iterator over [`Draw`]s; [`draws`] collects them).
pub struct Draws {
    x0: Vec<f64>,
    vary: Vec<(Vary, Option<usize>)>,
    rng: Xoshiro256StarStar,
    left: usize,
}

impl Draws {
    /// The draws of `spec` around `nominal`; names not among the states must be
    /// among the parameters.
    pub fn new(spec: &BatchSpec, nominal: &Nominal) -> Result<Draws, BatchError> {
        let vary = spec
            .vary
            .iter()
            .map(|v| {
                if let Some(i) = nominal.states.iter().position(|s| *s == v.name) {
                    Ok((v.clone(), Some(i)))
                } else if nominal.params.contains(&v.name) {
                    Ok((v.clone(), None))
                } else {
                    Err(BatchError::UnknownName(v.name.clone()))
                }
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Draws {
            x0: nominal.x0.clone(),
            vary,
            rng: Xoshiro256StarStar::seed_from_u64(spec.seed),
            left: spec.runs,
        })
    }
}

impl Iterator for Draws {
    type Item = Draw;

    fn next(&mut self) -> Option<Draw> {
        self.left = self.left.checked_sub(1)?;
        let mut d = Draw {
            x0: self.x0.clone(),
            params: Vec::new(),
        };
        for (v, state) in &self.vary {
            let value = self.rng.uniform(v.lo, v.hi);
            match state {
                Some(i) => d.x0[*i] = value,
                None => d.params.push((v.name.clone(), value)),
            }
        }
        Some(d)
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        (self.left, Some(self.left))
    }
}

/// The N draws of `spec` around the nominal state; names not among the states
/// must be among the parameters.
pub fn draws(spec: &BatchSpec, nominal: &Nominal) -> Result<Vec<Draw>, BatchError> {
    Ok(Draws::new(spec, nominal)?.collect())
}

/// Runs the batch and collects every run: N simulations with `opts` and a clone
/// of `input` each, the system of run i built by `make(params of draw i)`,
/// spread over the available cores. `progress(done, N)` is called after each
/// run (from worker threads). Its memory grows with N; [`run_each`] streams.
pub fn run<S, F>(
    spec: &BatchSpec,
    nominal: &Nominal,
    opts: &Options,
    input: &Input,
    make: F,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<BatchResult, BatchError>
where
    S: System,
    F: Fn(&[(String, f64)]) -> S + Sync,
{
    let (mut draws, mut runs) = (Vec::new(), Vec::new());
    let summary = run_each(
        spec,
        nominal,
        opts,
        input,
        make,
        progress,
        &mut |_, d, tr| {
            draws.push(d.clone());
            runs.push(tr.clone());
            ControlFlow::Continue(())
        },
    )?;
    Ok(BatchResult {
        draws,
        runs,
        summary,
    })
}

/// Runs the batch as [`run`] does, handing each run with its draw to `sink` in
/// run order (from one thread at a time) instead of keeping it: at most two runs
/// per thread are alive at once, whatever N. Returns the summary of the runs
/// handed on; `sink` returning `Break` stops the batch after the run it was
/// given (the summary then counts fewer than N runs).
pub fn run_each<S, F>(
    spec: &BatchSpec,
    nominal: &Nominal,
    opts: &Options,
    input: &Input,
    make: F,
    progress: &(dyn Fn(usize, usize) + Sync),
    sink: &mut (dyn FnMut(usize, &Draw, &Trajectory) -> ControlFlow<()> + Send),
) -> Result<Summary, BatchError>
where
    S: System,
    F: Fn(&[(String, f64)]) -> S + Sync,
{
    let draws = Draws::new(spec, nominal)?;
    let n_runs = spec.runs;
    let done = AtomicUsize::new(0);
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(n_runs.max(1));
    let mut tally = Tally::new(nominal.x0.len());
    ordered_map(
        draws,
        threads,
        2 * threads,
        |_, d: &Draw| {
            let sys = make(&d.params);
            let mut inp = input.clone();
            let traj = simulate(&sys, &mut inp, &d.x0, opts)?;
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, n_runs);
            Ok::<_, SimError>(traj)
        },
        |i, d, traj| {
            tally.add(&traj);
            sink(i, &d, &traj)
        },
    )?;
    Ok(tally.summary())
}

/// The summary of runs with n states each.
pub fn summarize(runs: &[Trajectory], n: usize) -> Summary {
    let mut tally = Tally::new(n);
    for r in runs {
        tally.add(r);
    }
    tally.summary()
}

/// The sums a [`Summary`] is made of, run by run.
struct Tally {
    runs: usize,
    status: BTreeMap<Status, usize>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    sum: Vec<f64>,
    /// Runs with a last state.
    count: usize,
}

impl Tally {
    fn new(n: usize) -> Tally {
        Tally {
            runs: 0,
            status: BTreeMap::new(),
            lo: vec![f64::INFINITY; n],
            hi: vec![f64::NEG_INFINITY; n],
            sum: vec![0.0; n],
            count: 0,
        }
    }

    fn add(&mut self, r: &Trajectory) {
        self.runs += 1;
        *self.status.entry(r.status).or_insert(0) += 1;
        if let Some((_, x)) = r.last() {
            self.count += 1;
            for (i, &v) in x.iter().enumerate().take(self.sum.len()) {
                self.lo[i] = self.lo[i].min(v);
                self.hi[i] = self.hi[i].max(v);
                self.sum[i] += v;
            }
        }
    }

    fn summary(self) -> Summary {
        let count = self.count.max(1) as f64;
        Summary {
            runs: self.runs,
            status: self.status,
            final_min: self.lo,
            final_max: self.hi,
            final_mean: self.sum.iter().map(|s| s / count).collect(),
        }
    }
}
