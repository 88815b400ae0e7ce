//! What every run of `kinodyn simulate` shares, and how a setup the simulator
//! refuses is reported.

use crate::input::BadInput;
use clap::ValueEnum;
use kinodyn::compiled::{CompiledSystem, SystemFamily};
use kinodyn::constraints::InitialStateCheck;
use kinodyn::model::Model;
use kinodyn::sim::{Input, Options, SimError};

/// The integrators `simulate` offers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum MethodArg {
    /// Classical Runge–Kutta of order 4 at the fixed step `--dt`.
    Rk4,
    /// Dormand–Prince 5(4), adaptive (`--rtol`, `--atol`).
    Dopri5,
    /// Dormand–Prince 8(5,3) (Hairer's DOP853), adaptive (`--rtol`, `--atol`):
    /// order 8, fewer evaluations than dopri5 at tight tolerances.
    Dop853,
}

impl MethodArg {
    pub(super) fn name(self) -> &'static str {
        match self {
            MethodArg::Rk4 => "rk4",
            MethodArg::Dopri5 => "dopri5",
            MethodArg::Dop853 => "dop853",
        }
    }
}

/// What every run of the command shares: the systems, names, initial state, input
/// and options.
pub(super) struct Setup {
    pub(super) model: Model,
    pub(super) family: SystemFamily,
    /// The constraints every initial state is checked against.
    pub(super) check: InitialStateCheck,
    pub(super) states: Vec<String>,
    pub(super) inputs: Vec<String>,
    pub(super) x0: Vec<f64>,
    pub(super) input: Input,
    pub(super) opts: Options,
    pub(super) method: MethodArg,
}

/// The names a run's JSON lists: its states, inputs and method.
#[derive(Clone, Copy, Debug)]
pub struct Names<'a> {
    /// The state names (n).
    pub states: &'a [String],
    /// The input names (m).
    pub inputs: &'a [String],
    /// The method's name.
    pub method: &'static str,
}

impl Setup {
    /// The names a run's JSON lists.
    pub(super) fn names(&self) -> Names<'_> {
        Names {
            states: &self.states,
            inputs: &self.inputs,
            method: self.method.name(),
        }
    }
}

/// A setup the simulator rejects: its options are user input, named by flag (the
/// option's field of `Options` in kebab case: `max_steps` is `--max-steps`).
pub(super) fn sim_error(e: SimError) -> anyhow::Error {
    match e {
        SimError::Option(field, why) => {
            BadInput(format!("--{}: {why}", field.replace('_', "-"))).into()
        }
        _ => anyhow::anyhow!("{e}"),
    }
}

/// The configuration q (the coordinates among the states of `x`) and, where the
/// system's state is (q, q̇), the velocities q̇ of its second half; `None` when the
/// coordinates are not all among the states.
pub(super) fn split_state<'a>(
    model: &Model,
    states: &[String],
    system: &CompiledSystem,
    x: &'a [f64],
) -> Option<(Vec<f64>, Option<&'a [f64]>)> {
    let q: Vec<f64> = model
        .coordinate_names()
        .iter()
        .map(|c| states.iter().position(|s| s == c).map(|i| x[i]))
        .collect::<Option<_>>()?;
    let n = q.len();
    let qdot = (system.holds_coordinate_velocities() && x.len() == 2 * n).then(|| &x[n..]);
    Some((q, qdot))
}
