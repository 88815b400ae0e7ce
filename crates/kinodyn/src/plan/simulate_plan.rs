//! A plan run through a model's own simulation.
//!
//! The planners integrate their plans through the vehicle's kinematics in closed form
//! ([`integrate()`](super::integrate())); this is the independent route: the segments
//! become [`Input`]s of [`crate::sim`] and the model's [`System`] (for a model file,
//! [`KinematicSystem`](crate::compiled::KinematicSystem): q̇ = G(q)v compiled from
//! its G) is integrated by Dormand–Prince 5(4) at rtol = atol = 10⁻¹² (default),
//! segment by segment, so that every switch of the inputs falls on a step boundary.
//!
//! The trajectory has a sample at both ends of every segment (the one at the end of a
//! segment with that segment's inputs, the one at the start of the next with the
//! next's), so that piecewise-constant inputs plot as steps, and samples about
//! `samples` evenly spaced over the whole plan in between (dense output).
//!
//! At the default tolerance the reached pose of the plans of every planner, for the
//! unicycle and for both cars, is within 10⁻⁶ of the goal (the tolerance `kinodyn
//! steer` states; in practice about 10⁻¹²), checked from seeded random poses in
//! `tests/steer_simulated.rs`, with the Pfaffian constraints holding along the path.

use super::PlanError;
use super::segment::{Plan, SegmentInputs};
use crate::sim::{
    self, Dopri5Options, ExpressionInput, Input, InputError, Method, Options, Output, Status,
    System, Trajectory,
};
use kinodyn_sym::compile::CompileError;

/// How a plan is simulated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanSimulation {
    /// Relative and absolute tolerance of Dormand–Prince 5(4) (default 10⁻¹²).
    pub tolerance: f64,
    /// About how many samples the whole plan gets (default 400), ≥ 1.
    pub samples: usize,
}

impl Default for PlanSimulation {
    fn default() -> Self {
        PlanSimulation {
            tolerance: 1e-12,
            samples: 400,
        }
    }
}

/// The trajectory of `system` from `start` under the plan's inputs, segment after
/// segment (times in s from 0 at the start of the plan).
///
/// Segments of zero duration are skipped. Fails when the sizes do not match (the
/// start state against n, a segment's inputs against m), a duration is negative or
/// not finite, or an input expression does not parse or names a symbol other than the
/// segment's time `t`. How the run itself ended is the trajectory's
/// [`Status`]; a run that fails (non-finite values, step underflow) stops at the
/// segment where it failed.
///
/// ```
/// use kinodyn::compiled::KinematicSystem;
/// use kinodyn::model::Model;
/// use kinodyn::plan::{rotate_drive_rotate, simulate_plan, PlanSimulation, UnicycleBounds};
/// let uni = KinematicSystem::from_model(&Model::load("unicycle").unwrap()).unwrap();
/// let bounds = UnicycleBounds { v_max: 1.0, omega_max: 1.0 };
/// let plan = rotate_drive_rotate(&[0.0, 0.0, 0.0], &[1.0, 2.0, 1.5], bounds).unwrap();
/// let traj = simulate_plan(&plan, &uni, &[0.0, 0.0, 0.0], PlanSimulation::default()).unwrap();
/// let (_, q) = traj.last().unwrap();
/// assert!((q[0] - 1.0).abs() < 1e-9 && (q[1] - 2.0).abs() < 1e-9 && (q[2] - 1.5).abs() < 1e-9);
/// ```
pub fn simulate_plan<S: System + ?Sized>(
    plan: &Plan,
    system: &S,
    start: &[f64],
    how: PlanSimulation,
) -> Result<Trajectory, PlanError> {
    let (n, m) = (system.dim(), system.n_inputs());
    if start.len() != n {
        return Err(PlanError::StateSize {
            expected: n,
            found: start.len(),
        });
    }
    if !(how.tolerance.is_finite() && how.tolerance > 0.0) {
        return Err(PlanError::Parameter {
            name: "tolerance",
            value: how.tolerance,
            requirement: "a finite number > 0",
        });
    }
    let mut inputs = Vec::with_capacity(plan.segments.len());
    for (k, seg) in plan.segments.iter().enumerate() {
        if !(seg.duration.is_finite() && seg.duration >= 0.0) {
            return Err(PlanError::Duration {
                segment: k,
                duration: seg.duration,
            });
        }
        if seg.inputs.len() != m {
            return Err(PlanError::InputCount {
                segment: k,
                expected: m,
                found: seg.inputs.len(),
            });
        }
        inputs.push(segment_input(k, &seg.inputs, n)?);
    }
    let spacing = plan.duration() / how.samples.max(1) as f64;
    let method = Method::Dopri5(Dopri5Options {
        rtol: how.tolerance,
        atol: how.tolerance,
        ..Default::default()
    });
    let mut traj: Option<Trajectory> = None;
    let mut t0 = 0.0;
    let mut x0 = start.to_vec();
    for (seg, mut input) in plan.segments.iter().zip(inputs) {
        if seg.duration == 0.0 {
            continue;
        }
        let mut opts = Options::new(0.0, seg.duration, method);
        if spacing > 0.0 {
            opts = opts.with_output(Output::Every(spacing));
        }
        let piece = sim::simulate(system, &mut input, &x0, &opts).map_err(PlanError::Simulation)?;
        let status = piece.status;
        if let Some((_, x)) = piece.last() {
            x0 = x.to_vec();
        }
        traj = Some(match traj {
            None => shifted(piece, t0),
            Some(mut all) => {
                append(&mut all, piece, t0);
                all
            }
        });
        t0 += seg.duration;
        if !status.is_success() {
            break;
        }
    }
    Ok(traj.unwrap_or_else(|| standing(system, start)))
}

/// The sim input of one segment: constants, or the expressions in the segment's own
/// time `t` (the state is not among their symbols).
pub(crate) fn segment_input(
    segment: usize,
    inputs: &SegmentInputs,
    n: usize,
) -> Result<Input, PlanError> {
    match inputs {
        SegmentInputs::Constant(u) => Ok(Input::constant(u)),
        SegmentInputs::Expressions(u) => {
            // Names no expression can spell, so that only `t` is bound.
            let hidden: Vec<String> = (0..n).map(|i| format!("#state{i}")).collect();
            let srcs: Vec<&str> = u.iter().map(String::as_str).collect();
            let e = ExpressionInput::parse(&srcs, &hidden, &[]).map_err(|e| match e {
                InputError::Parse { index, error } => PlanError::Expression {
                    segment,
                    input: index,
                    source: error,
                },
                InputError::Compile(CompileError::UnboundSymbol { symbol, index }) => {
                    PlanError::Symbol {
                        segment,
                        input: index,
                        symbol,
                    }
                }
                other => PlanError::Symbol {
                    segment,
                    input: 0,
                    symbol: other.to_string(),
                },
            })?;
            Ok(Input::Expression(e))
        }
    }
}

/// The trajectory with every time moved by `dt`.
fn shifted(mut traj: Trajectory, dt: f64) -> Trajectory {
    traj.t.iter_mut().for_each(|t| *t += dt);
    traj
}

/// Appends the samples of `piece` (its times moved by `dt`) to `all`.
fn append(all: &mut Trajectory, piece: Trajectory, dt: f64) {
    all.t.extend(piece.t.iter().map(|t| t + dt));
    all.x.append(&piece.x);
    all.u.append(&piece.u);
    if let (Some(a), Some(b)) = (&mut all.energy, piece.energy) {
        a.extend(b);
    }
    if let (Some(a), Some(b)) = (&mut all.constraint_residual, piece.constraint_residual) {
        a.extend(b);
    }
    all.status = piece.status;
    all.stats.rhs_evaluations += piece.stats.rhs_evaluations;
    all.stats.accepted_steps += piece.stats.accepted_steps;
    all.stats.rejected_steps += piece.stats.rejected_steps;
}

/// The one-sample trajectory of a plan without motion: the start, inputs zero.
fn standing<S: System + ?Sized>(system: &S, start: &[f64]) -> Trajectory {
    let mut t = Trajectory::empty(
        system.energy(start).is_some(),
        system.constraint_residual(start).is_some(),
    );
    t.t.push(0.0);
    t.x.push(start);
    t.u.push(&vec![0.0; system.n_inputs()]);
    if let Some(e) = &mut t.energy {
        e.extend(system.energy(start));
    }
    if let Some(r) = &mut t.constraint_residual {
        r.extend(system.constraint_residual(start));
    }
    t.status = Status::Finished;
    t
}
