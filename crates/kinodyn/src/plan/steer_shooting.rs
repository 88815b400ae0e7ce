//! Steering a kinematic model by shooting ([`shooting`](mod@super::shooting)): for a
//! vehicle under `--method shooting`, and for any other driftless q̇ = G(q)v, from a
//! start state to a goal state (all n coordinates).
//!
//! - **Controllability**: the rank condition (Chow) on span G at generic points,
//!   [`controllable`]; a model that fails it is still shot at (its goal may lie on the
//!   start's orbit), and a miss is reported `not_controllable`.
//! - **Warm start**: where a planner gives a plan (the chained-form sinusoids of the
//!   unicycle and the rear-wheel-drive car), its inputs over the plan's duration are
//!   projected on the Fourier basis (discrete Fourier sums on 64 points per harmonic).
//! - **Refinement**: the coefficients found under RK4 are corrected by Newton steps
//!   with the end state of the model's own simulation ([`simulate_plan()`],
//!   Dormand–Prince 5(4) at rtol = atol = 10⁻¹²).
//! - **Bounds**: input bounds by time-scaling ([`time_scaling`](mod@super::time_scaling)),
//!   coordinate bounds inside the shooting.
//! - **Report** ([`ModelSteerReport`]): the reached state of the model's own
//!   simulation, the error max|Δqᵢ| (angles wrapped to (−π, π]), the status
//!   (`reached` when error ≤ tolerance, `missed`, or `not_controllable`), the
//!   iterations, and the peaks of the inputs.

use super::shooting::{
    BOUND_MARGIN, CoordinateBound, FourierInputs, ShootingOptions, ShootingProblem, refine, shoot,
};
use super::simulate_plan::segment_input;
use super::simulated_plan::SimulatedPlan;
use super::steer_error::{SteerError, SteerMethod};
use super::time_scaling::{InputBounds, speed_factor};
use super::{Plan, PlanSimulation, simulate_plan, wrap_angle};
use crate::compiled::KinematicSystem;
use crate::lie::accessibility::accessibility;
use crate::lie::generic_rank::{SAMPLE_COUNT, SamplePoints};
use crate::model::{CoordinateKind, Model, ModelKind};
use rustc_hash::FxHashMap;
use serde::ser::{Serialize, SerializeMap, Serializer};

/// How often a converged shot that the model's own simulation cannot run is shot
/// again.
pub const SIMULATION_RETRIES: usize = 3;

/// How the shooting went.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ShootingSummary {
    /// Levenberg–Marquardt iterations over all attempts.
    pub iterations: usize,
    /// Attempts made.
    pub attempts: usize,
    /// K of the inputs found.
    pub harmonics: usize,
    /// Whether the shooting met its tolerance under RK4 (and the coordinate bounds).
    pub converged: bool,
    /// max|q(T) − q_goal| under RK4.
    pub residual: f64,
    /// Whether the first attempt started from another planner's plan.
    pub warm_start: bool,
    /// The time-scaling factor s applied for the input bounds (1 without bounds).
    pub speed_factor: f64,
}

/// A plan found by shooting, in the model's inputs, time-scaled to the bounds.
#[derive(Debug, Clone)]
pub struct ShotPlan {
    /// The plan (one segment of Fourier inputs).
    pub plan: Plan,
    /// How the shooting went.
    pub summary: ShootingSummary,
}

/// Whether span G(q) satisfies the rank condition at generic points (the parameters
/// at their values); `None` when the model has no G.
pub fn controllable(model: &Model) -> Option<bool> {
    let k = crate::derive::kinematics(model).ok()?;
    let q = model.coordinate_symbols();
    let params: FxHashMap<_, _> = model.parameter_values().into_iter().collect();
    let m = k.g.first().map_or(0, Vec::len);
    let columns: Vec<Vec<_>> = (0..m)
        .map(|j| k.g.iter().map(|row| row[j].clone()).collect())
        .collect();
    let names: Vec<String> = (1..=m).map(|j| format!("g{j}")).collect();
    let points = SamplePoints::new(&q, &params, SAMPLE_COUNT, crate::analysis::SEED);
    let a = accessibility(&columns, &names, &q, &points, None).ok()?;
    Some(a.full_rank())
}

/// Which of the model's coordinates are angles.
pub fn angle_coordinates(model: &Model) -> Vec<bool> {
    model
        .coordinates()
        .iter()
        .map(|c| c.kind == CoordinateKind::Angle)
        .collect()
}

/// The plan's inputs projected on K harmonics over its duration.
fn projected(plan: &Plan, n: usize, harmonics: usize) -> Option<FourierInputs> {
    let duration = plan.duration();
    let m = plan.segments.first()?.inputs.len();
    if duration.is_nan() || duration <= 0.0 {
        return None;
    }
    let mut inputs = FourierInputs::zero(m, harmonics, duration);
    let mut compiled = Vec::new();
    for (k, seg) in plan.segments.iter().enumerate() {
        compiled.push(segment_input(k, &seg.inputs, n).ok()?);
    }
    let points = 64 * (harmonics + 1);
    let per = inputs.per_input();
    let mut psi = vec![0.0; per];
    let mut u = vec![0.0; m];
    let x = vec![0.0; n];
    for i in 0..points {
        let t = duration * (i as f64 + 0.5) / points as f64;
        // The segment holding t, and t in its own time.
        let mut start = 0.0;
        let mut k = 0;
        while k + 1 < plan.segments.len() && t > start + plan.segments[k].duration {
            start += plan.segments[k].duration;
            k += 1;
        }
        compiled[k].eval(t - start, &x, &mut u);
        inputs.basis(t, &mut psi);
        for j in 0..m {
            for (c, p) in psi.iter().enumerate() {
                let weight = if c == 0 { 1.0 } else { 2.0 };
                inputs.coefficients[j * per + c] += weight * u[j] * p / points as f64;
            }
        }
    }
    inputs
        .coefficients
        .iter()
        .all(|c| c.is_finite())
        .then_some(inputs)
}

/// The plan that shooting finds from `start` to `goal` (model coordinates), with
/// `bounds` on coordinates along the way and `input_bounds` met by time-scaling;
/// `warm` a plan (in the model's inputs) to start from.
pub fn shooting_plan(
    model: &Model,
    start: &[f64],
    goal: &[f64],
    bounds: &[CoordinateBound],
    input_bounds: Option<&InputBounds>,
    warm: Option<&Plan>,
    tolerance: f64,
) -> Result<ShotPlan, SteerError> {
    let system = KinematicSystem::from_model(model).map_err(SteerError::Compile)?;
    let angles = angle_coordinates(model);
    let n = start.len();
    let problem = ShootingProblem {
        system: &system,
        start,
        goal,
        angles: &angles,
        bounds,
    };
    let mut options = ShootingOptions::default();
    let warm = warm.and_then(|p| {
        let harmonics = (3 * p.segments.len()).clamp(3, 6);
        projected(p, n, harmonics)
    });
    let plan_error = |source| SteerError::Plan {
        method: SteerMethod::Shooting,
        source,
    };
    let end_of = |c: &FourierInputs| {
        let t = simulate_plan(&c.plan(), &system, start, PlanSimulation::default()).ok()?;
        if !t.status.is_success() {
            return None;
        }
        t.last().map(|(_, q)| q.to_vec())
    };
    // A plan that RK4 passes but the model's own simulation cannot run (it crosses a
    // singularity of G between steps) is shot again from other pseudo-random inputs.
    let mut shot = shoot(&problem, warm.as_ref(), &options).map_err(plan_error)?;
    let mut inputs = shot.inputs.clone();
    let mut iterations = shot.iterations;
    for retry in 1..=SIMULATION_RETRIES {
        if !shot.converged {
            break;
        }
        let steps = options.steps * inputs.harmonics.max(3) / 3;
        let (refined, error) = refine(&problem, &inputs, steps, tolerance / 100.0, 8, end_of);
        if error.is_finite() {
            inputs = refined;
            break;
        }
        options.seed = options.seed.wrapping_add(retry as u64);
        shot = shoot(&problem, None, &options).map_err(plan_error)?;
        iterations += shot.iterations;
        inputs = shot.inputs.clone();
    }
    let mut speed = 1.0;
    if let Some(b) = input_bounds {
        speed = speed_factor(&inputs.plan(), b, n).map_err(plan_error)?;
        inputs = inputs.time_scaled(speed);
    }
    Ok(ShotPlan {
        plan: inputs.plan(),
        summary: ShootingSummary {
            iterations,
            attempts: shot.attempts,
            harmonics: inputs.harmonics,
            converged: shot.converged,
            residual: shot.residual,
            warm_start: warm.is_some(),
            speed_factor: speed,
        },
    })
}

/// The outcome of steering a model to a state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelSteerStatus {
    /// error ≤ tolerance.
    Reached,
    /// error > tolerance, the model controllable.
    Missed,
    /// error > tolerance, and span G fails the rank condition.
    NotControllable,
}

impl ModelSteerStatus {
    /// "reached", "missed" or "not_controllable".
    pub fn as_str(self) -> &'static str {
        match self {
            ModelSteerStatus::Reached => "reached",
            ModelSteerStatus::Missed => "missed",
            ModelSteerStatus::NotControllable => "not_controllable",
        }
    }
}

/// The request of [`steer_model`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelSteerOptions {
    /// Bounds |vⱼ| ≤ βⱼ on the model's inputs (one per input, infinite for none);
    /// `None` leaves the plan's speed as found.
    pub input_max: Option<Vec<f64>>,
    /// The largest error that counts as the goal reached (`None`: 10⁻⁶).
    pub tolerance: Option<f64>,
    /// Bounds |q_b(t)| ≤ β_b on coordinates along the way (a steering angle kept away
    /// from the singularity of tan φ at ±π/2).
    pub coordinate_max: Vec<CoordinateBound>,
}

/// A model steered to a state by shooting.
#[derive(Debug, Clone)]
pub struct ModelSteerReport {
    /// The plan in the model's inputs.
    pub plan: Plan,
    /// How the shooting went.
    pub shooting: ShootingSummary,
    /// The plan run through the model's kinematics.
    pub simulation: SimulatedPlan,
    /// The model's coordinates.
    pub coordinates: Vec<String>,
    /// The start state.
    pub start: Vec<f64>,
    /// The goal state.
    pub goal: Vec<f64>,
    /// The state at the end of the simulated plan (angles wrapped to (−π, π]).
    pub reached: Vec<f64>,
    /// max|Δqᵢ| of `reached` against `goal`, angles wrapped.
    pub error: f64,
    /// The outcome.
    pub status: ModelSteerStatus,
    /// The rank condition on span G.
    pub controllable: Option<bool>,
    /// The tolerance.
    pub tolerance: f64,
    /// The input bounds, if any (one per input).
    pub input_max: Option<Vec<f64>>,
    /// max_t |vⱼ(t)| over the samples of the simulation, per input.
    pub peaks: Vec<f64>,
}

/// Steers a kinematic model from the state `start` to `goal` (n coordinates each,
/// in the model's order) by shooting.
///
/// Fails on a model that is not kinematic, sizes that differ, states that are not
/// finite, bounds or a tolerance that are not > 0, or a simulation that fails; a
/// plan that misses is a report with status `missed` or `not_controllable`.
///
/// ```
/// use kinodyn::model::Model;
/// use kinodyn::plan::steer_shooting::{ModelSteerOptions, ModelSteerStatus, steer_model};
/// let m = Model::load("unicycle").unwrap();
/// let r = steer_model(&m, &[0.0; 3], &[0.5, 0.3, 0.2], &ModelSteerOptions::default()).unwrap();
/// assert_eq!(r.status, ModelSteerStatus::Reached);
/// assert!(r.error < 1e-6);
/// ```
pub fn steer_model(
    model: &Model,
    start: &[f64],
    goal: &[f64],
    options: &ModelSteerOptions,
) -> Result<ModelSteerReport, SteerError> {
    if model.kind() != ModelKind::Kinematic {
        return Err(SteerError::NotKinematic {
            kind: model.kind().as_str(),
        });
    }
    crate::derive::kinematics(model).map_err(SteerError::Kinematics)?;
    let n = model.coordinates().len();
    let tolerance = options.tolerance.unwrap_or(1e-6);
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(SteerError::NotPositive {
            name: "tolerance",
            value: tolerance,
        });
    }
    for (which, q) in [("start", start), ("goal", goal)] {
        if q.len() != n {
            return Err(SteerError::StateSize {
                which,
                expected: n,
                found: q.len(),
            });
        }
        if !q.iter().all(|x| x.is_finite()) {
            return Err(SteerError::Plan {
                method: SteerMethod::Shooting,
                source: super::PlanError::NonFinitePose { which },
            });
        }
    }
    let system = KinematicSystem::from_model(model).map_err(SteerError::Compile)?;
    let m = crate::sim::System::n_inputs(&system);
    let input_bounds = match &options.input_max {
        Some(b) => {
            if b.len() != m {
                return Err(SteerError::InputBoundCount {
                    expected: m,
                    found: b.len(),
                });
            }
            if let Some(&value) = b.iter().find(|x| x.is_nan() || **x <= 0.0) {
                return Err(SteerError::NotPositive {
                    name: "input_max",
                    value,
                });
            }
            Some(InputBounds {
                rows: (0..m)
                    .map(|j| (0..m).map(|k| f64::from(u8::from(j == k))).collect())
                    .collect(),
                limits: b.clone(),
            })
        }
        None => None,
    };
    for b in &options.coordinate_max {
        if b.coordinate >= n {
            return Err(SteerError::StateSize {
                which: "bounds",
                expected: n,
                found: b.coordinate + 1,
            });
        }
        if b.limit.is_nan() || b.limit <= 0.0 {
            return Err(SteerError::NotPositive {
                name: "coordinate_max",
                value: b.limit,
            });
        }
        for (which, q) in [("start", start), ("goal", goal)] {
            if q[b.coordinate].abs() > BOUND_MARGIN * b.limit {
                return Err(SteerError::Unbounded {
                    quantity: format!("{} of the {which}", model.coordinates()[b.coordinate].name),
                    peak: q[b.coordinate].abs(),
                    limit: BOUND_MARGIN * b.limit,
                });
            }
        }
    }
    let controllable = controllable(model);
    let shot = shooting_plan(
        model,
        start,
        goal,
        &options.coordinate_max,
        input_bounds.as_ref(),
        None,
        tolerance,
    )?;
    let simulation = SimulatedPlan::run(model, &shot.plan, start)?;
    let (_, q) = simulation.trajectory.last().ok_or(SteerError::NoSamples)?;
    let angles = angle_coordinates(model);
    let reached: Vec<f64> = q
        .iter()
        .zip(&angles)
        .map(|(x, &a)| if a { wrap_angle(*x) } else { *x })
        .collect();
    let error = reached
        .iter()
        .zip(goal)
        .zip(&angles)
        .map(|((r, g), &a)| if a { wrap_angle(r - g) } else { r - g }.abs())
        .fold(0.0_f64, f64::max);
    let status = if error <= tolerance {
        ModelSteerStatus::Reached
    } else if controllable == Some(false) {
        ModelSteerStatus::NotControllable
    } else {
        ModelSteerStatus::Missed
    };
    let identity: Vec<Vec<f64>> = (0..m)
        .map(|j| (0..m).map(|k| f64::from(u8::from(j == k))).collect())
        .collect();
    let peaks = sample_peaks(&simulation, &identity);
    if let Some(b) = &options.input_max {
        check_peaks(&peaks, b, &simulation.inputs)?;
    }
    for b in &options.coordinate_max {
        let i = b.coordinate;
        let peak = simulation
            .trajectory
            .x
            .iter()
            .fold(0.0_f64, |a, q| a.max(q[i].abs()));
        check_peaks(&[peak], &[b.limit], &[simulation.states[i].clone()])?;
    }
    Ok(ModelSteerReport {
        plan: shot.plan,
        shooting: shot.summary,
        coordinates: simulation.states.clone(),
        simulation,
        start: start.to_vec(),
        goal: goal.to_vec(),
        reached,
        error,
        status,
        controllable,
        tolerance,
        input_max: options.input_max.clone(),
        peaks,
    })
}

/// max over the simulation's samples of |(M u)ᵢ| for each row of M.
pub fn sample_peaks(simulation: &SimulatedPlan, rows: &[Vec<f64>]) -> Vec<f64> {
    let traj = &simulation.trajectory;
    let mut peak = vec![0.0_f64; rows.len()];
    for u in traj.u.iter() {
        for (p, row) in peak.iter_mut().zip(rows) {
            let w: f64 = row.iter().zip(u).map(|(a, b)| a * b).sum();
            *p = p.max(w.abs());
        }
    }
    peak
}

/// The relative slack of a peak over its bound that still counts as within it.
pub const PEAK_SLACK: f64 = 1e-9;

/// Refuses peaks over their bounds.
pub fn check_peaks(peaks: &[f64], limits: &[f64], names: &[String]) -> Result<(), SteerError> {
    for ((p, b), name) in peaks.iter().zip(limits).zip(names) {
        if *p > b * (1.0 + PEAK_SLACK) {
            return Err(SteerError::Unbounded {
                quantity: name.clone(),
                peak: *p,
                limit: *b,
            });
        }
    }
    Ok(())
}

/// The object of `kinodyn steer --json` for a model that is no vehicle: `method`
/// (`shooting`), `segments`, `coordinates`, `start`, `goal`, `reached`, `error`,
/// `simulation` (`method`, `rtol`, `atol`, `status`, `samples`), `status`, `tolerance`,
/// `controllable`, `shooting` (`iterations`, `attempts`, `harmonics`, `converged`,
/// `residual`, `warm_start`, `speed_factor`), `peaks` (max |vⱼ| per input, by name)
/// and with bounds `input_max` (by name).
impl Serialize for ModelSteerReport {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut o = serializer.serialize_map(None)?;
        o.serialize_entry("method", SteerMethod::Shooting.name())?;
        o.serialize_entry("segments", &self.plan.segments)?;
        o.serialize_entry("coordinates", &self.coordinates)?;
        o.serialize_entry("start", &self.start)?;
        o.serialize_entry("goal", &self.goal)?;
        o.serialize_entry("reached", &self.reached)?;
        o.serialize_entry("error", &self.error)?;
        o.serialize_entry(
            "simulation",
            &super::simulated_plan::simulation_json(&self.simulation),
        )?;
        o.serialize_entry("status", self.status.as_str())?;
        o.serialize_entry("tolerance", &self.tolerance)?;
        o.serialize_entry("controllable", &self.controllable)?;
        o.serialize_entry("shooting", &self.shooting)?;
        let by_name = |values: &[f64]| -> serde_json::Map<String, serde_json::Value> {
            self.simulation
                .inputs
                .iter()
                .zip(values)
                .map(|(k, v)| (k.clone(), serde_json::json!(v)))
                .collect()
        };
        o.serialize_entry("peaks", &by_name(&self.peaks))?;
        if let Some(b) = &self.input_max {
            o.serialize_entry("input_max", &by_name(b))?;
        }
        o.end()
    }
}
