//! Steering a model from one pose to another: the vehicle its G(q) is, a plan made
//! by the planner for that vehicle, and the plan run through the model's own
//! simulation to report the pose it reaches and whether that is the goal (what
//! `kinodyn steer` reports).
//!
//! - **Vehicle** ([`SteerVehicle::of`]): decided by the structure of the model's
//!   kinematic G(q), never by its name ([`VehicleMatch`]): a unicycle, a
//!   rear-wheel-drive car or a front-wheel-drive car under any naming and order of the
//!   coordinates and a constant invertible change of inputs w = T v, at the model's
//!   parameter values. The planners run in the canonical (x, y, θ, φ) and (v, ω); the
//!   plan reported is in the model's inputs, v = T⁻¹w.
//! - **Planner** ([`SteerMethod`]): the unicycle offers rotate-drive-rotate (default)
//!   and sinusoids; the rear-wheel-drive car Reeds–Shepp (default), Dubins and
//!   sinusoids; the front-wheel-drive car Reeds–Shepp (default) and Dubins. A car
//!   starts and ends with the wheel straight, φ = 0; its wheelbase ℓ (m) is the
//!   matched one, its largest steering angle φ_max (rad) given or else the parameter
//!   named after the steering coordinate with `_max`.
//! - **Simulation**: q̇ = G(q)v compiled from the model ([`crate::compiled::system`]),
//!   integrated by Dormand–Prince 5(4) at rtol = atol = 10⁻¹² segment by segment
//!   ([`simulate_plan()`]).
//! - **Status**: error = max(|Δx|, |Δy|, |wrap(Δθ)|) of the reached pose (θ wrapped to
//!   (−π, π]) against the goal; reached when error ≤ tolerance, else missed.
//!
//! The [`Serialize`] layout of a [`SteerReport`] is the object of `steer --json`
//! (docs/cli.md) without its `plot`.

use super::{
    CarDrive, CarLimits, CurvaturePath, Plan, PlanError, PlanSimulation, Pose, SinusoidOptions,
    UnicycleBounds, VehicleFrame, VehicleMatch, VehicleStructure, car_plan, dubins, pose_error,
    reeds_shepp, rotate_drive_rotate, simulate_plan, sinusoids_car, sinusoids_unicycle, wrap_angle,
};
use crate::compiled::{self, CompiledSystemError, Form, SystemSpec};
use crate::derive::DeriveError;
use crate::model::{Model, ModelKind};
use crate::sim::{Status, System, Trajectory};
use kinodyn_sym::Symbol;
use serde::ser::{Serialize, SerializeMap, Serializer};

/// What steering plans for, as its refusals say.
pub const SUPPORTED: &str = "steer plans for kinematic models whose q̇ = G(q)v is, under \
any naming and order of the coordinates and a constant invertible change of the inputs, \
the unicycle (x, y, θ): G = [[cos θ, 0], [sin θ, 0], [0, 1]]; the rear-wheel-drive car \
(x, y, θ, φ): G = [[cos θ, 0], [sin θ, 0], [tan φ / l, 0], [0, 1]]; or the \
front-wheel-drive car: G = [[cos θ cos φ, 0], [sin θ cos φ, 0], [sin φ / l, 0], [0, 1]]";

/// The planners.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SteerMethod {
    /// The unicycle's turn in place, drive straight, turn in place.
    RotateDriveRotate,
    /// Shortest forward path of bounded curvature (car).
    Dubins,
    /// Shortest forward-and-reverse path of bounded curvature (car).
    ReedsShepp,
    /// Murray–Sastry sinusoids in chained form (unicycle, rear-wheel-drive car).
    Sinusoids,
}

impl SteerMethod {
    /// Every planner.
    pub const ALL: [SteerMethod; 4] = [
        SteerMethod::RotateDriveRotate,
        SteerMethod::Dubins,
        SteerMethod::ReedsShepp,
        SteerMethod::Sinusoids,
    ];

    /// The planner's name: "rotate-drive-rotate", "dubins", "reeds-shepp",
    /// "sinusoids" (the `method` of the report).
    pub fn name(self) -> &'static str {
        match self {
            SteerMethod::RotateDriveRotate => "rotate-drive-rotate",
            SteerMethod::Dubins => "dubins",
            SteerMethod::ReedsShepp => "reeds-shepp",
            SteerMethod::Sinusoids => "sinusoids",
        }
    }

    /// The planner of a name ([`SteerMethod::name`]).
    pub fn from_name(name: &str) -> Option<SteerMethod> {
        SteerMethod::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// The bounds of a steering request.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteerOptions {
    /// The planner; `None` is the vehicle's default.
    pub method: Option<SteerMethod>,
    /// The drive speed bound v_max (m/s, default 1).
    pub v_max: f64,
    /// The turning rate (unicycle) or steering rate (car) bound ω_max (rad/s,
    /// default 1).
    pub omega_max: f64,
    /// The car's largest steering angle φ_max (rad, in (0, π/2)); `None` is the
    /// model's parameter named after its steering coordinate with `_max`.
    pub phi_max: Option<f64>,
    /// The largest error of the simulated end that counts as the goal reached
    /// (default 10⁻⁶).
    pub tolerance: f64,
}

impl Default for SteerOptions {
    fn default() -> Self {
        SteerOptions {
            method: None,
            v_max: 1.0,
            omega_max: 1.0,
            phi_max: None,
            tolerance: 1e-6,
        }
    }
}

/// Whether the simulated plan ends at the goal.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SteerStatus {
    /// error ≤ tolerance.
    Reached,
    /// error > tolerance.
    Missed,
}

impl SteerStatus {
    /// "reached" or "missed".
    pub fn as_str(self) -> &'static str {
        match self {
            SteerStatus::Reached => "reached",
            SteerStatus::Missed => "missed",
        }
    }
}

/// Why a model could not be steered.
#[derive(Debug, Clone, thiserror::Error)]
pub enum SteerError {
    /// The model is not kinematic.
    #[error("the model is a {kind} model; {SUPPORTED}")]
    NotKinematic {
        /// The model's kind.
        kind: &'static str,
    },
    /// The model's kinematics q̇ = G(q)v could not be derived.
    #[error("{0}; {SUPPORTED}")]
    Kinematics(DeriveError),
    /// The model's G(q) is none of the vehicles.
    #[error("its G(q) is none of the vehicles steer plans for; {SUPPORTED}")]
    NoVehicle,
    /// The structure matches, but not at the model's parameter values.
    #[error("the model is a {structure} at other parameter values: {source}")]
    Parameters {
        /// The vehicle the structure is.
        structure: &'static str,
        /// Why the values do not fit.
        source: PlanError,
    },
    /// A bound that must be positive is not.
    #[error("`{name}` = {value} must be a finite number > 0")]
    NotPositive {
        /// v_max, omega_max or tolerance.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A pose so far from the origin that its doubles are too coarse for the
    /// tolerance.
    #[error(
        "the {which} pose at |x|, |y| = {far:e} m: doubles are {:e} m apart there, too coarse \
         for the tolerance {tolerance:e}; poses within {:e} m of the origin can be reached",
        far * f64::EPSILON,
        representable(*tolerance)
    )]
    TooFar {
        /// "start" or "goal".
        which: &'static str,
        /// max(|x|, |y|) of the pose (m).
        far: f64,
        /// The tolerance (m).
        tolerance: f64,
    },
    /// The vehicle does not offer the planner.
    #[error("{}: not for the {vehicle}; it offers {offered}", method.name())]
    NotOffered {
        /// The planner asked for.
        method: SteerMethod,
        /// The vehicle.
        vehicle: &'static str,
        /// The planners it offers.
        offered: &'static str,
    },
    /// The car has no largest steering angle.
    #[error(
        "the car's largest steering angle: no parameter `{name}` (its steering coordinate \
         `{steering}` with `_max`)"
    )]
    NoSteeringLimit {
        /// The steering coordinate.
        steering: String,
        /// The parameter looked for.
        name: String,
    },
    /// The car's wheelbase, largest steering angle or rate bounds are out of range.
    #[error("the car's limits: {0}")]
    Limits(PlanError),
    /// The planner refused the request or found no path.
    #[error("{}: {source}", method.name())]
    Plan {
        /// The planner.
        method: SteerMethod,
        /// Its error.
        source: PlanError,
    },
    /// The model's kinematics could not be compiled.
    #[error("compiling the model's kinematics: {0}")]
    Compile(CompiledSystemError),
    /// The plan could not be run through the model's kinematics.
    #[error("simulating the plan: {0}")]
    Simulation(PlanError),
    /// The run of the plan did not end successfully.
    #[error("simulating the plan: the run ended with status `{0}`")]
    RunStatus(Status),
    /// The run has no samples.
    #[error("simulating the plan: no samples")]
    NoSamples,
}

/// The largest |coordinate| of a pose at which the doubles are spaced by at most a
/// quarter of `tolerance` (m): tolerance / (4 ε); farther goals cannot be reached
/// within it.
pub fn representable(tolerance: f64) -> f64 {
    tolerance / 4.0 / f64::EPSILON
}

/// The vehicle a model's G(q) is, at its parameter values.
#[derive(Debug, Clone)]
pub struct SteerVehicle {
    /// The map between the canonical poses and inputs and the model's.
    pub frame: VehicleFrame,
    /// The model's coordinates playing x, y, θ (and φ for a car), by name.
    pub coordinates: Vec<String>,
}

impl SteerVehicle {
    /// The vehicle `model` is: a kinematic model whose G(q) matches one of the
    /// vehicles at the model's parameter values.
    pub fn of(model: &Model) -> Result<SteerVehicle, SteerError> {
        if model.kind() != ModelKind::Kinematic {
            return Err(SteerError::NotKinematic {
                kind: model.kind().as_str(),
            });
        }
        crate::derive::kinematics(model).map_err(SteerError::Kinematics)?;
        let found = VehicleMatch::of_kinematics(model).ok_or(SteerError::NoVehicle)?;
        let frame =
            found
                .bind(&model.parameter_values())
                .map_err(|source| SteerError::Parameters {
                    structure: found.structure.name(),
                    source,
                })?;
        let coordinates = frame
            .coordinates
            .iter()
            .map(|&i| model.coordinates()[i].name.clone())
            .collect();
        Ok(SteerVehicle { frame, coordinates })
    }

    /// Steers `model` (whose vehicle this is) from `start` to `goal`.
    pub fn steer(
        &self,
        model: &Model,
        start: &Pose,
        goal: &Pose,
        options: &SteerOptions,
    ) -> Result<SteerReport, SteerError> {
        let positive = |value: f64, name| {
            if value.is_finite() && value > 0.0 {
                Ok(value)
            } else {
                Err(SteerError::NotPositive { name, value })
            }
        };
        let v_max = positive(options.v_max, "v_max")?;
        let omega_max = positive(options.omega_max, "omega_max")?;
        let tolerance = positive(options.tolerance, "tolerance")?;
        for (which, p) in [("start", start), ("goal", goal)] {
            let far = p[0].abs().max(p[1].abs());
            if far > representable(tolerance) {
                return Err(SteerError::TooFar {
                    which,
                    far,
                    tolerance,
                });
            }
        }
        let frame = &self.frame;
        let planned = match frame.structure {
            VehicleStructure::Unicycle => {
                plan_unicycle(options.method, start, goal, v_max, omega_max)?
            }
            VehicleStructure::Car(drive) => {
                let wheelbase = frame.wheelbase.ok_or(SteerError::NoVehicle)?;
                let phi_max = match options.phi_max {
                    Some(p) => p,
                    None => steering_limit(model, &self.coordinates)?,
                };
                let mut limits = CarLimits::new(wheelbase, phi_max);
                limits.v_max = v_max;
                limits.omega_max = omega_max;
                plan_car(options.method, drive, &limits, start, goal)?
            }
        };
        let plan = frame.model_plan(&planned.plan);
        let simulation = SimulatedPlan::run(model, &plan, &frame.model_state(start, 0.0))?;
        let (_, q) = simulation.trajectory.last().ok_or(SteerError::NoSamples)?;
        let (end, phi) = frame.pose(q);
        // θ is an angle coordinate: reported wrapped to (−π, π].
        let reached = [end[0], end[1], wrap_angle(end[2])];
        let error = pose_error(&reached, goal);
        let status = if error <= tolerance {
            SteerStatus::Reached
        } else {
            SteerStatus::Missed
        };
        Ok(SteerReport {
            method: planned.method,
            path: planned.path,
            plan,
            vehicle: self.clone(),
            simulation,
            goal: *goal,
            reached,
            phi,
            error,
            status,
            tolerance,
        })
    }
}

/// Steers `model` from `start` to `goal` (poses [x, y, θ] in m, m, rad):
/// [`SteerVehicle::of`] then [`SteerVehicle::steer`].
///
/// ```
/// use kinodyn::model::Model;
/// use kinodyn::plan::steer::{SteerOptions, SteerStatus, steer};
/// let m = Model::load("unicycle").unwrap();
/// let r = steer(&m, &[0.0, 0.0, 0.0], &[1.0, 2.0, 1.5], &SteerOptions::default()).unwrap();
/// assert_eq!(r.method.name(), "rotate-drive-rotate");
/// assert_eq!(r.status, SteerStatus::Reached);
/// assert!((r.reached[0] - 1.0).abs() < 1e-9 && (r.reached[1] - 2.0).abs() < 1e-9);
/// assert!(steer(&Model::load("pendulum").unwrap(), &[0.0; 3], &[1.0, 0.0, 0.0],
///     &SteerOptions::default()).is_err());
/// ```
pub fn steer(
    model: &Model,
    start: &Pose,
    goal: &Pose,
    options: &SteerOptions,
) -> Result<SteerReport, SteerError> {
    SteerVehicle::of(model)?.steer(model, start, goal, options)
}

/// The car's largest steering angle: the model's parameter named after the steering
/// coordinate with `_max`.
fn steering_limit(model: &Model, coordinates: &[String]) -> Result<f64, SteerError> {
    let steering = coordinates.get(3).cloned().unwrap_or_default();
    let name = format!("{steering}_max");
    model
        .parameter_values()
        .get(&Symbol::new(&name))
        .copied()
        .ok_or(SteerError::NoSteeringLimit { steering, name })
}

/// A plan in the canonical inputs with its planner and, for a car, its path.
struct Planned {
    method: SteerMethod,
    plan: Plan,
    path: Option<CurvaturePath>,
}

/// The unicycle's plan.
fn plan_unicycle(
    method: Option<SteerMethod>,
    from: &Pose,
    to: &Pose,
    v_max: f64,
    omega_max: f64,
) -> Result<Planned, SteerError> {
    let method = method.unwrap_or(SteerMethod::RotateDriveRotate);
    let plan = match method {
        SteerMethod::RotateDriveRotate => {
            rotate_drive_rotate(from, to, UnicycleBounds { v_max, omega_max })
        }
        SteerMethod::Sinusoids => sinusoids_unicycle(from, to, SinusoidOptions::default()),
        _ => {
            return Err(SteerError::NotOffered {
                method,
                vehicle: "unicycle",
                offered: "rotate-drive-rotate and sinusoids",
            });
        }
    }
    .map_err(|source| SteerError::Plan { method, source })?;
    Ok(Planned {
        method,
        plan,
        path: None,
    })
}

/// The car's plan, from and to φ = 0.
fn plan_car(
    method: Option<SteerMethod>,
    drive: CarDrive,
    limits: &CarLimits,
    from: &Pose,
    to: &Pose,
) -> Result<Planned, SteerError> {
    let method = method.unwrap_or(SteerMethod::ReedsShepp);
    let (vehicle, offered) = match drive {
        CarDrive::Rear => ("rear-wheel-drive car", "reeds-shepp, dubins and sinusoids"),
        CarDrive::Front => ("front-wheel-drive car", "reeds-shepp and dubins"),
    };
    let err = |source| SteerError::Plan { method, source };
    limits.validate().map_err(SteerError::Limits)?;
    let rho = limits.turning_radius();
    let (plan, path) = match method {
        SteerMethod::ReedsShepp | SteerMethod::Dubins => {
            let path = if method == SteerMethod::Dubins {
                dubins(from, to, rho)
            } else {
                reeds_shepp(from, to, rho)
            }
            .map_err(err)?;
            let plan = car_plan(&path, drive, limits).map_err(err)?;
            (plan, Some(path))
        }
        SteerMethod::Sinusoids if matches!(drive, CarDrive::Rear) => {
            let plan = sinusoids_car(from, to, limits.wheelbase, SinusoidOptions::default())
                .map_err(err)?;
            (plan, None)
        }
        _ => {
            return Err(SteerError::NotOffered {
                method,
                vehicle,
                offered,
            });
        }
    };
    Ok(Planned { method, plan, path })
}

/// A plan run through the model's own kinematics, with the names of its states and
/// inputs.
#[derive(Debug, Clone)]
pub struct SimulatedPlan {
    /// The samples, from the start to the end of the plan.
    pub trajectory: Trajectory,
    /// The model's coordinates.
    pub states: Vec<String>,
    /// The model's pseudo-velocities.
    pub inputs: Vec<String>,
    /// How it was integrated.
    pub how: PlanSimulation,
}

impl SimulatedPlan {
    /// Simulates `plan` (in the model's inputs) from `start` through the model's
    /// q̇ = G(q)v at rtol = atol = 10⁻¹²; a run that does not end successfully is an
    /// error.
    pub fn run(model: &Model, plan: &Plan, start: &[f64]) -> Result<SimulatedPlan, SteerError> {
        let system = compiled::system(model, &SystemSpec::in_form(Form::Kinematic))
            .map_err(SteerError::Compile)?;
        let how = PlanSimulation::default();
        let trajectory =
            simulate_plan(plan, &system, start, how).map_err(SteerError::Simulation)?;
        if !trajectory.status.is_success() {
            return Err(SteerError::RunStatus(trajectory.status));
        }
        Ok(SimulatedPlan {
            trajectory,
            states: system.state_names(),
            inputs: system.input_names(),
            how,
        })
    }
}

/// A model steered from a start to a goal.
#[derive(Debug, Clone)]
pub struct SteerReport {
    /// The planner.
    pub method: SteerMethod,
    /// The car's Dubins or Reeds–Shepp path (canonical frame).
    pub path: Option<CurvaturePath>,
    /// The plan in the model's inputs.
    pub plan: Plan,
    /// The vehicle.
    pub vehicle: SteerVehicle,
    /// The plan run through the model's kinematics.
    pub simulation: SimulatedPlan,
    /// The goal pose.
    pub goal: Pose,
    /// The pose at the end of the simulated plan, θ wrapped to (−π, π].
    pub reached: Pose,
    /// The car's steering angle there (rad).
    pub phi: Option<f64>,
    /// max(|Δx|, |Δy|, |wrap(Δθ)|) of `reached` against `goal`.
    pub error: f64,
    /// Reached when `error` ≤ `tolerance`.
    pub status: SteerStatus,
    /// The tolerance.
    pub tolerance: f64,
}

/// How the plan was simulated.
#[derive(serde::Serialize)]
struct SimulationJson {
    method: &'static str,
    rtol: f64,
    atol: f64,
    status: &'static str,
    samples: usize,
}

/// The vehicle: its structure, the model's coordinate playing each canonical one, T,
/// and a car's wheelbase.
struct VehicleJson<'a>(&'a SteerVehicle);

impl Serialize for VehicleJson<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let f = &self.0.frame;
        let mut o = serializer.serialize_map(None)?;
        o.serialize_entry("structure", f.structure.key())?;
        let coordinates: Vec<(&str, &str)> = f
            .structure
            .coordinate_names()
            .iter()
            .copied()
            .zip(self.0.coordinates.iter().map(String::as_str))
            .collect();
        o.serialize_entry("coordinates", &MapJson(&coordinates))?;
        o.serialize_entry("input_map", &f.input_map)?;
        if let Some(l) = f.wheelbase {
            o.serialize_entry("wheelbase", &l)?;
        }
        o.end()
    }
}

/// Pairs as an object, in order.
struct MapJson<'a>(&'a [(&'a str, &'a str)]);

impl Serialize for MapJson<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut o = serializer.serialize_map(Some(self.0.len()))?;
        for (k, v) in self.0 {
            o.serialize_entry(k, v)?;
        }
        o.end()
    }
}

/// The object of `kinodyn steer --json` without `plot`: `method`, for car paths
/// `word` and `length`, `segments`, `goal`, `reached`, for cars `phi`, `error`,
/// `simulation` (`method`, `rtol`, `atol`, `status`, `samples`), `status`,
/// `tolerance`, `vehicle` (`structure`, `coordinates`, `input_map`, for a car
/// `wheelbase`).
impl Serialize for SteerReport {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut o = serializer.serialize_map(None)?;
        o.serialize_entry("method", self.method.name())?;
        if let Some(p) = &self.path {
            o.serialize_entry("word", &p.word(true))?;
            o.serialize_entry("length", &p.length())?;
        }
        o.serialize_entry("segments", &self.plan.segments)?;
        o.serialize_entry("goal", &self.goal)?;
        o.serialize_entry("reached", &self.reached)?;
        if let Some(phi) = self.phi {
            o.serialize_entry("phi", &phi)?;
        }
        o.serialize_entry("error", &self.error)?;
        let s = &self.simulation;
        o.serialize_entry(
            "simulation",
            &SimulationJson {
                method: "dopri5",
                rtol: s.how.tolerance,
                atol: s.how.tolerance,
                status: s.trajectory.status.as_str(),
                samples: s.trajectory.len(),
            },
        )?;
        o.serialize_entry("status", self.status.as_str())?;
        o.serialize_entry("tolerance", &self.tolerance)?;
        o.serialize_entry("vehicle", &VehicleJson(&self.vehicle))?;
        o.end()
    }
}
