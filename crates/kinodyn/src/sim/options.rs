//! What a simulation is asked to do: the method and its tolerances, the output
//! times, the budget of steps and samples, the interval and an event.

use super::event::Event;

/// The integration method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// Classical RK4 at the fixed step `dt` (s).
    Rk4 {
        /// The step (s), > 0.
        dt: f64,
    },
    /// Dormand–Prince 5(4), adaptive.
    Dopri5(Dopri5Options),
    /// Dormand–Prince 8(5,3) (Hairer's DOP853), adaptive, order 8.
    Dop853(Dop853Options),
}

/// When samples are recorded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Output {
    /// At t₀ and at the end of every step.
    Steps,
    /// At t₀ + kΔ (k = 0, 1, …) up to t_f, and at the last time reached; between
    /// steps from the method's dense output.
    Every(f64),
}

/// The most work one run may do: steps taken and samples recorded.
///
/// A run that would exceed either ends with the status
/// [`StepBudget`](super::Status::StepBudget) or [`SampleBudget`](super::Status::SampleBudget)
/// and the trajectory so far, so that no input (a stiff system, a tiny output
/// spacing) can make a run take unbounded time or memory. The defaults allow
/// 10⁷ of each: a few seconds of work for a compiled model, and at most
/// 10⁷ · (1 + n + m + 2) · 8 bytes of samples.
///
/// ```
/// use kinodyn::sim::{Budget, FnSystem, Input, Method, Options, Status, simulate};
/// // ẋ = 1 at the step 0.01 to t = 1 takes 100 steps; a budget of 10 ends it at t = 0.1
/// let sys = FnSystem::new(1, 0, |_t, _x: &[f64], _u: &[f64], dx: &mut [f64]| dx[0] = 1.0);
/// let opts = Options::new(0.0, 1.0, Method::Rk4 { dt: 0.01 })
///     .with_budget(Budget { max_steps: 10, ..Budget::default() });
/// let traj = simulate(&sys, &mut Input::constant(&[]), &[0.0], &opts).unwrap();
/// assert_eq!(traj.status, Status::StepBudget);
/// assert_eq!(traj.stats.accepted_steps, 10);
/// assert!((traj.last().unwrap().0 - 0.1).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// The most steps, accepted and rejected together (≥ 1).
    pub max_steps: u64,
    /// The most samples recorded, the initial one included (≥ 1).
    pub max_samples: usize,
}

impl Budget {
    /// The default of both bounds, 10⁷.
    pub const DEFAULT_LIMIT: usize = 10_000_000;
}

impl Default for Budget {
    /// 10⁷ steps and 10⁷ samples.
    fn default() -> Self {
        Budget {
            max_steps: Budget::DEFAULT_LIMIT as u64,
            max_samples: Budget::DEFAULT_LIMIT,
        }
    }
}

/// What a simulation does: the time span, method, output, an optional event and
/// the budget.
#[derive(Clone, Debug)]
pub struct Options {
    /// Initial time t₀ (s).
    pub t0: f64,
    /// Final time t_f ≥ t₀ (s).
    pub tf: f64,
    /// The integrator.
    pub method: Method,
    /// The output times.
    pub output: Output,
    /// Stop where this condition crosses zero.
    pub event: Option<Event>,
    /// The most steps and samples of the run.
    pub budget: Budget,
}

impl Options {
    /// From t0 to tf with `method`, samples at the steps, no event, the default
    /// [`Budget`].
    pub fn new(t0: f64, tf: f64, method: Method) -> Self {
        Options {
            t0,
            tf,
            method,
            output: Output::Steps,
            event: None,
            budget: Budget::default(),
        }
    }

    /// These options with the budget `budget`.
    pub fn with_budget(mut self, budget: Budget) -> Self {
        self.budget = budget;
        self
    }

    /// These options with the output `output`.
    pub fn with_output(mut self, output: Output) -> Self {
        self.output = output;
        self
    }

    /// These options with the event `event`.
    pub fn with_event(mut self, event: Event) -> Self {
        self.event = Some(event);
        self
    }
}

/// Tolerances and step limits of DOPRI5.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dopri5Options {
    /// Relative tolerance (> 0).
    pub rtol: f64,
    /// Absolute tolerance (> 0), in the units of each state.
    pub atol: f64,
    /// Initial step (s); estimated (HINIT) when `None`.
    pub h0: Option<f64>,
    /// Largest step (s); t_f − t₀ when `None`.
    pub h_max: Option<f64>,
}

impl Default for Dopri5Options {
    /// rtol = 1e-6, atol = 1e-9.
    fn default() -> Self {
        Dopri5Options {
            rtol: 1e-6,
            atol: 1e-9,
            h0: None,
            h_max: None,
        }
    }
}

/// Tolerances and step limits of DOP853 (the fields of
/// [`Dopri5Options`], in a type of its own so that a
/// method's options name the method).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dop853Options {
    /// Relative tolerance (> 0).
    pub rtol: f64,
    /// Absolute tolerance (> 0), in the units of each state.
    pub atol: f64,
    /// Initial step (s); estimated (HINIT) when `None`.
    pub h0: Option<f64>,
    /// Largest step (s); t_f − t₀ when `None`.
    pub h_max: Option<f64>,
}

impl Default for Dop853Options {
    /// rtol = 1e-6, atol = 1e-9 (as DOPRI5's).
    fn default() -> Self {
        Dop853Options {
            rtol: 1e-6,
            atol: 1e-9,
            h0: None,
            h_max: None,
        }
    }
}
