//! Simulation: integrate ẋ = f(t, x, u(t, x)) from an initial state.
//!
//! - [`System`]: the dynamics (compiled models and hand-written Rust alike;
//!   [`FnSystem`] adapts a closure).
//! - [`Input`]: u(t, x), constant, piecewise, tabulated, expressions, closures.
//! - Methods ([`Method`]): [`rk4`] at a fixed step, [`dopri5`] adaptive with
//!   dense output and event location ([`Event`]), [`dop853`] likewise at order 8.
//! - [`simulate`] returns a [`Trajectory`] whose [`Status`] tells how the run
//!   ended; failures (step underflow, non-finite values, a singular mass matrix)
//!   end the run with the trajectory so far, never a panic.
//! - Every run has a [`Budget`] of steps and samples: a run that would exceed it
//!   ends with `step_budget` or `sample_budget`, so that its time and memory are
//!   bounded whatever the system.
//! - [`batch`]: many runs from sampled initial states or parameters, on all cores.
//!
//! ```
//! use kinodyn::sim::{simulate, Dopri5Options, FnSystem, Input, Method, Options, Status};
//! // the kinematic unicycle ẋ = v cos θ, ẏ = v sin θ, θ̇ = ω
//! let unicycle = FnSystem::new(3, 2, |_t, x: &[f64], u: &[f64], dx: &mut [f64]| {
//!     dx[0] = u[0] * x[2].cos();
//!     dx[1] = u[0] * x[2].sin();
//!     dx[2] = u[1];
//! });
//! let opts = Options::new(0.0, 2.0, Method::Dopri5(Dopri5Options { rtol: 1e-10, atol: 1e-10, ..Default::default() }));
//! let traj = simulate(&unicycle, &mut Input::constant(&[1.0, 0.5]), &[0.0, 0.0, 0.0], &opts).unwrap();
//! assert_eq!(traj.status, Status::Finished);
//! let (t, x) = traj.last().unwrap();
//! assert_eq!(t, 2.0);
//! assert!((x[0] - 2.0 * 1.0f64.sin()).abs() < 1e-8); // (v/ω) sin ωt
//! ```

mod adaptive;
pub mod batch;
mod brent;
pub mod dop853;
mod dop853_run;
mod dop853_tableau;
pub mod dopri5;
mod dopri5_run;
mod event;
mod input;
mod lanes;
mod options;
mod record;
mod rhs;
pub mod rk4;
mod samples;
mod step_factor;
mod system;
mod trajectory;
pub mod xoshiro;

pub use brent::brent;
pub use dop853::Dop853;
pub use dopri5::Dopri5;
pub use event::{Direction, Event};
pub use input::{
    ExpressionInput, Input, InputError, InputFn, Interpolation, Piecewise, Segment, Table,
    TableError,
};
pub use options::{Budget, Dop853Options, Dopri5Options, Method, Options, Output};
pub use rk4::Rk4;
pub use samples::{Rows, Samples};
pub use system::{FnSystem, Infallible, RhsFn, System, SystemError};
pub use trajectory::{Stats, Status, Trajectory};

/// A simulation that cannot start: the options or sizes are wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The initial state does not have n values.
    #[error("initial state: expected {expected} values, got {got}")]
    StateLength {
        /// n.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// The input does not have m values.
    #[error("input: expected {expected} values, got {got}")]
    InputLength {
        /// m.
        expected: usize,
        /// The number given.
        got: usize,
    },
    /// The input's expressions are written in a different number of state names
    /// than the system's n.
    #[error("input expressions: written in {got} state names, the system has {expected}")]
    InputStateLength {
        /// n.
        expected: usize,
        /// The number of state names of the expressions.
        got: usize,
    },
    /// An option is out of its range: the name of its field of [`Options`] (`tf`,
    /// `rtol`, `atol`, `h0`, `h_max`, `dt` for the step of RK4 or the spacing of the
    /// output, `max_steps`, `max_samples`) and the reason.
    #[error("the option `{0}`: {1}")]
    Option(&'static str, String),
}

fn check(opts: &Options) -> Result<(), SimError> {
    let bad = |name, why: &str| Err(SimError::Option(name, why.to_string()));
    if !opts.t0.is_finite() || !opts.tf.is_finite() || opts.tf < opts.t0 {
        return bad(
            "tf",
            "the final time must be finite and not before the initial time",
        );
    }
    match opts.method {
        Method::Rk4 { dt } if !(dt.is_finite() && dt > 0.0) => {
            return bad("dt", "the step must be positive");
        }
        Method::Dopri5(Dopri5Options {
            rtol,
            atol,
            h0,
            h_max,
        })
        | Method::Dop853(Dop853Options {
            rtol,
            atol,
            h0,
            h_max,
        }) => {
            let o = Dopri5Options {
                rtol,
                atol,
                h0,
                h_max,
            };
            if !(o.rtol.is_finite() && o.rtol > 0.0) {
                return bad("rtol", "must be positive");
            }
            if !(o.atol.is_finite() && o.atol > 0.0) {
                return bad("atol", "must be positive");
            }
            if o.h0.is_some_and(|h| !(h.is_finite() && h > 0.0)) {
                return bad("h0", "must be positive");
            }
            if o.h_max.is_some_and(|h| h.is_nan() || h <= 0.0) {
                return bad("h_max", "must be positive");
            }
        }
        Method::Rk4 { .. } => {}
    }
    if let Output::Every(d) = opts.output {
        if !(d.is_finite() && d > 0.0) {
            return bad("dt", "the output spacing must be positive");
        }
    }
    if opts.budget.max_steps == 0 {
        return bad("max_steps", "the step budget must be at least 1");
    }
    if opts.budget.max_samples == 0 {
        return bad("max_samples", "the sample budget must be at least 1");
    }
    Ok(())
}

/// The trajectory of ẋ = f(t, x, u(t, x)) from x(t₀) = `x0` (n values) under
/// `input` (m values) over [t₀, t_f], as `opts` says.
///
/// Fails only if the setup is wrong ([`SimError`]); how the run itself ended is
/// the trajectory's [`Status`].
pub fn simulate<S: System + ?Sized>(
    sys: &S,
    input: &mut Input,
    x0: &[f64],
    opts: &Options,
) -> Result<Trajectory, SimError> {
    if x0.len() != sys.dim() {
        return Err(SimError::StateLength {
            expected: sys.dim(),
            got: x0.len(),
        });
    }
    if input.len() != sys.n_inputs() {
        return Err(SimError::InputLength {
            expected: sys.n_inputs(),
            got: input.len(),
        });
    }
    if let Some(&got) = input
        .expression_state_counts()
        .iter()
        .find(|&&k| k != sys.dim())
    {
        return Err(SimError::InputStateLength {
            expected: sys.dim(),
            got,
        });
    }
    check(opts)?;
    let breakpoints = input.breakpoints(opts.t0, opts.tf);
    let mut rhs = rhs::Rhs::new(sys, input);
    Ok(match opts.method {
        Method::Rk4 { dt } => rk4::run(&mut rhs, x0, opts, dt, &breakpoints),
        Method::Dopri5(o) => dopri5_run::run(&mut rhs, x0, opts, &o, &breakpoints),
        Method::Dop853(o) => dop853_run::run(&mut rhs, x0, opts, &o, &breakpoints),
    })
}
