//! Batches: N runs from initial states or parameters drawn uniformly from given
//! ranges (`NAME=LO..HI`), reproducible from a seed, on all cores.
//!
//! The draws are made in order from one [`Xoshiro256StarStar`] generator seeded
//! with the seed, before any run starts: draw i (and so run i) depends only on
//! the seed and i, whatever the number of threads. For each run, the varied names
//! in the order given take one uniform value each in [LO, HI). A name that is a
//! state sets that component of x₀; any other name is a parameter handed to the
//! system's constructor.

use super::xoshiro::Xoshiro256StarStar;
use super::{Input, Options, SimError, Status, System, Trajectory, simulate};
use serde::Serialize;
use std::collections::BTreeMap;
use std::str::FromStr;
use std::sync::Mutex;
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

/// A `--vary` value that is not `NAME=LO..HI` with LO ≤ HI finite.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("--vary `{text}`: {message}")]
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
    #[error("--vary: `{0}` is neither a state nor a parameter")]
    UnknownName(String),
    /// The runs cannot start.
    #[error(transparent)]
    Sim(#[from] SimError),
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

/// The N draws of `spec` around the nominal state; names not among the states
/// must be among the parameters.
pub fn draws(spec: &BatchSpec, nominal: &Nominal) -> Result<Vec<Draw>, BatchError> {
    let (states, x0, params) = (&nominal.states, &nominal.x0, &nominal.params);
    enum Target {
        State(usize),
        Param,
    }
    let targets = spec
        .vary
        .iter()
        .map(|v| {
            if let Some(i) = states.iter().position(|s| *s == v.name) {
                Ok(Target::State(i))
            } else if params.contains(&v.name) {
                Ok(Target::Param)
            } else {
                Err(BatchError::UnknownName(v.name.clone()))
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut rng = Xoshiro256StarStar::seed_from_u64(spec.seed);
    Ok((0..spec.runs)
        .map(|_| {
            let mut d = Draw {
                x0: x0.to_vec(),
                params: Vec::new(),
            };
            for (v, target) in spec.vary.iter().zip(&targets) {
                let value = rng.uniform(v.lo, v.hi);
                match target {
                    Target::State(i) => d.x0[*i] = value,
                    Target::Param => d.params.push((v.name.clone(), value)),
                }
            }
            d
        })
        .collect())
}

/// Runs the batch: N simulations with `opts` and a clone of `input` each, the
/// system of run i built by `make(params of draw i)`, spread over the available
/// cores. `progress(done, N)` is called after each run (from worker threads).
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
    let draws = draws(spec, nominal)?;
    let n_runs = draws.len();
    let slots: Mutex<Vec<Option<Trajectory>>> = Mutex::new(vec![None; n_runs]);
    let error: Mutex<Option<SimError>> = Mutex::new(None);
    let (next, done) = (AtomicUsize::new(0), AtomicUsize::new(0));
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(n_runs.max(1));
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= n_runs {
                        break;
                    }
                    let sys = make(&draws[i].params);
                    let mut inp = input.clone();
                    match simulate(&sys, &mut inp, &draws[i].x0, opts) {
                        Ok(tr) => lock(&slots)[i] = Some(tr),
                        Err(e) => {
                            lock(&error).get_or_insert(e);
                            next.store(n_runs, Ordering::Relaxed);
                        }
                    }
                    progress(done.fetch_add(1, Ordering::Relaxed) + 1, n_runs);
                }
            });
        }
    });
    if let Some(e) = error.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(e.into());
    }
    let runs: Vec<Trajectory> = slots
        .into_inner()
        .unwrap_or_else(|p| p.into_inner())
        .into_iter()
        .map(|t| t.expect("every run stores its trajectory"))
        .collect();
    let summary = summarize(&runs, nominal.x0.len());
    Ok(BatchResult {
        draws,
        runs,
        summary,
    })
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// The summary of runs with n states each.
pub fn summarize(runs: &[Trajectory], n: usize) -> Summary {
    let mut status = BTreeMap::new();
    let mut lo = vec![f64::INFINITY; n];
    let mut hi = vec![f64::NEG_INFINITY; n];
    let mut sum = vec![0.0; n];
    let mut count = 0usize;
    for r in runs {
        *status.entry(r.status).or_insert(0) += 1;
        if let Some((_, x)) = r.last() {
            count += 1;
            for i in 0..n {
                lo[i] = lo[i].min(x[i]);
                hi[i] = hi[i].max(x[i]);
                sum[i] += x[i];
            }
        }
    }
    Summary {
        runs: runs.len(),
        status,
        final_min: lo,
        final_max: hi,
        final_mean: sum.iter().map(|s| s / count.max(1) as f64).collect(),
    }
}
