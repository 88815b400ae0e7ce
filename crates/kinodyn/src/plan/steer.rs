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
//!   ([`simulate_plan()`](super::simulate_plan())).
//! - **Status**: error = max(|Δx|, |Δy|, |wrap(Δθ)|) of the reached pose (θ wrapped to
//!   (−π, π]) against the goal; reached when error ≤ tolerance, else missed.
//!
//! The [`Serialize`] layout of a [`SteerReport`] is the object of `steer --json`
//! (docs/cli.md) without its `plot`.

use super::input_text::tidy;
use super::segment::{Segment, SegmentInputs};
use super::shooting::CoordinateBound;
use super::simulated_plan::simulation_json;
use super::sinusoids::sinusoids_car_bounded;
use super::steer_shooting::{PEAK_SLACK, ShootingSummary, sample_peaks, shooting_plan};
use super::time_scaling::{InputBounds, speed_factor, time_scale};
use super::{
    CarDrive, CarLimits, CurvaturePath, Plan, PlanError, Pose, SinusoidOptions, UnicycleBounds,
    VehicleFrame, VehicleMatch, VehicleStructure, car_plan, dubins, pose_error, reeds_shepp,
    rotate_drive_rotate, sinusoids_car, sinusoids_unicycle, wrap_angle,
};
use crate::model::{Model, ModelKind};
use kinodyn_sym::Symbol;
use serde::ser::{Serialize, SerializeMap, Serializer};

pub use super::simulated_plan::SimulatedPlan;
pub use super::steer_error::{SUPPORTED, SteerError, SteerMethod, representable};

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
    /// model's parameter named after its steering coordinate with `_max`. The
    /// unicycle has no steering angle: a value is refused
    /// ([`SteerError::NoSteeringAngle`]).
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
        let phi_max = match (frame.structure, options.phi_max) {
            (VehicleStructure::Unicycle, Some(_)) => {
                return Err(SteerError::NoSteeringAngle {
                    vehicle: frame.structure.name(),
                });
            }
            (VehicleStructure::Unicycle, None) => None,
            (VehicleStructure::Car(_), Some(p)) => Some(p),
            (VehicleStructure::Car(_), None) => Some(steering_limit(model, &self.coordinates)?),
        };
        let bounds = InputBounds {
            rows: frame.input_map.iter().map(|r| r.to_vec()).collect(),
            limits: vec![v_max, omega_max],
        };
        let planned = match (frame.structure, options.method) {
            (_, Some(SteerMethod::Shooting)) => {
                self.plan_shooting(model, start, goal, phi_max, &bounds, tolerance)?
            }
            (VehicleStructure::Unicycle, method) => {
                let mut p = plan_unicycle(method, start, goal, v_max, omega_max)?;
                if p.method == SteerMethod::Sinusoids {
                    p.plan = bounded(&p.plan, &canonical_bounds(v_max, omega_max), 3, p.method)?;
                }
                p
            }
            (VehicleStructure::Car(drive), method) => {
                let wheelbase = frame.wheelbase.ok_or(SteerError::NoVehicle)?;
                let mut limits = CarLimits::new(wheelbase, phi_max.unwrap_or(f64::NAN));
                limits.v_max = v_max;
                limits.omega_max = omega_max;
                let mut p = plan_car(method, drive, &limits, start, goal)?;
                if p.method == SteerMethod::Sinusoids {
                    p.plan = bounded(&p.plan, &canonical_bounds(v_max, omega_max), 4, p.method)?;
                }
                p
            }
        };
        let plan = tidy_plan(&match planned.shooting {
            Some(_) => planned.plan,
            None => frame.model_plan(&planned.plan),
        });
        let simulation = SimulatedPlan::run(model, &plan, &frame.model_state(start, 0.0))?;
        let (_, q) = simulation.trajectory.last().ok_or(SteerError::NoSamples)?;
        let (end, phi) = frame.pose(q);
        // θ is an angle coordinate: reported wrapped to (−π, π].
        let reached = [end[0], end[1], wrap_angle(end[2])];
        let mut error = pose_error(&reached, goal);
        if planned.shooting.is_some() {
            // Shooting aims at the whole state, the wheel straight included.
            error = error.max(phi.map_or(0.0, f64::abs));
        }
        let status = if error <= tolerance {
            SteerStatus::Reached
        } else {
            SteerStatus::Missed
        };
        let [v_peak, omega_peak] = sample_peaks(&simulation, &bounds.rows)[..] else {
            return Err(SteerError::NoSamples);
        };
        let phi_peak = frame.coordinates.get(3).map(|&i| {
            simulation
                .trajectory
                .x
                .iter()
                .fold(0.0_f64, |a, q| a.max(q[i].abs()))
        });
        let peaks = VehiclePeaks {
            v: v_peak,
            omega: omega_peak,
            phi: phi_peak,
        };
        let limits = VehicleLimits {
            v_max,
            omega_max,
            phi_max,
        };
        peaks.check(&limits)?;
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
            shooting: planned.shooting,
            peaks,
            limits,
        })
    }

    /// The plan by shooting, from and to the wheel straight for a car, with |φ| ≤
    /// φ_max along the way, warm-started by the sinusoids where they apply, and
    /// time-scaled to the bounds on (v, ω) = T v.
    fn plan_shooting(
        &self,
        model: &Model,
        start: &Pose,
        goal: &Pose,
        phi_max: Option<f64>,
        bounds: &InputBounds,
        tolerance: f64,
    ) -> Result<Planned, SteerError> {
        let frame = &self.frame;
        let warm = match frame.structure {
            VehicleStructure::Unicycle => {
                sinusoids_unicycle(start, goal, SinusoidOptions::default()).ok()
            }
            VehicleStructure::Car(CarDrive::Rear) => frame
                .wheelbase
                .and_then(|l| sinusoids_car(start, goal, l, SinusoidOptions::default()).ok()),
            VehicleStructure::Car(CarDrive::Front) => None,
        }
        .map(|p| frame.model_plan(&p));
        let coordinate_bounds: Vec<CoordinateBound> = match (frame.coordinates.get(3), phi_max) {
            (Some(&coordinate), Some(limit)) => {
                if !(limit > 0.0 && limit < std::f64::consts::FRAC_PI_2) {
                    return Err(SteerError::Limits(PlanError::Parameter {
                        name: "phi_max",
                        value: limit,
                        requirement: "in (0, π/2)",
                    }));
                }
                vec![CoordinateBound { coordinate, limit }]
            }
            _ => Vec::new(),
        };
        let shot = shooting_plan(
            model,
            &frame.model_state(start, 0.0),
            &frame.model_state(goal, 0.0),
            &coordinate_bounds,
            Some(bounds),
            warm.as_ref(),
            tolerance,
        )?;
        Ok(Planned {
            method: SteerMethod::Shooting,
            plan: shot.plan,
            path: None,
            shooting: Some(shot.summary),
        })
    }
}

/// The bounds |v| ≤ v_max, |ω| ≤ ω_max on the canonical inputs.
fn canonical_bounds(v_max: f64, omega_max: f64) -> InputBounds {
    InputBounds {
        rows: vec![vec![1.0, 0.0], vec![0.0, 1.0]],
        limits: vec![v_max, omega_max],
    }
}

/// The plan time-scaled to the bounds ([`time_scaling`](mod@super::time_scaling)).
fn bounded(
    plan: &Plan,
    bounds: &InputBounds,
    n: usize,
    method: SteerMethod,
) -> Result<Plan, SteerError> {
    let err = |source| SteerError::Plan { method, source };
    let s = speed_factor(plan, bounds, n).map_err(err)?;
    time_scale(plan, s).map_err(err)
}

/// The plan with every input expression printed by [`tidy`].
fn tidy_plan(plan: &Plan) -> Plan {
    let segments = plan
        .segments
        .iter()
        .map(|seg| match &seg.inputs {
            SegmentInputs::Expressions(u) => Segment::expressions(
                u.iter()
                    .map(|e| tidy(e).unwrap_or_else(|_| e.clone()))
                    .collect(),
                seg.duration,
            ),
            SegmentInputs::Constant(_) => seg.clone(),
        })
        .collect();
    Plan { segments }
}

/// The largest |v|, |ω| (the vehicle's, w = T v) and |φ| over the samples of the
/// simulated plan.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct VehiclePeaks {
    /// max |v| (m/s).
    pub v: f64,
    /// max |ω| (rad/s).
    pub omega: f64,
    /// max |φ| (rad), for a car.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub phi: Option<f64>,
}

/// The bounds a plan was made for.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct VehicleLimits {
    /// v_max (m/s).
    pub v_max: f64,
    /// ω_max (rad/s).
    pub omega_max: f64,
    /// φ_max (rad), for a car.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub phi_max: Option<f64>,
}

impl VehiclePeaks {
    /// Refuses peaks over their bounds (beyond a relative [`PEAK_SLACK`]).
    pub fn check(&self, limits: &VehicleLimits) -> Result<(), SteerError> {
        let over = |peak: f64, limit: f64| peak > limit * (1.0 + PEAK_SLACK);
        for (quantity, peak, limit) in [
            ("v", self.v, limits.v_max),
            ("omega", self.omega, limits.omega_max),
            (
                "phi",
                self.phi.unwrap_or(0.0),
                limits.phi_max.unwrap_or(f64::INFINITY),
            ),
        ] {
            if over(peak, limit) {
                return Err(SteerError::Unbounded {
                    quantity: quantity.to_string(),
                    peak,
                    limit,
                });
            }
        }
        Ok(())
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
    /// How the shooting went (its plan is in the model's inputs already).
    shooting: Option<ShootingSummary>,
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
        shooting: None,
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
            let plan = sinusoids_car_bounded(
                from,
                to,
                limits.wheelbase,
                limits.phi_max,
                SinusoidOptions::default(),
            )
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
    Ok(Planned {
        method,
        plan,
        path,
        shooting: None,
    })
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
    /// How the shooting went (method `shooting`).
    pub shooting: Option<ShootingSummary>,
    /// The largest |v|, |ω|, |φ| along the simulated plan.
    pub peaks: VehiclePeaks,
    /// The bounds they are within.
    pub limits: VehicleLimits,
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
/// `tolerance`, for shooting `shooting` ([`ShootingSummary`]), `peaks` (`v`, `omega`,
/// for a car `phi`: the largest absolute values along the simulated plan), `limits`
/// (`v_max`, `omega_max`, for a car `phi_max`), `vehicle` (`structure`,
/// `coordinates`, `input_map`, for a car `wheelbase`).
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
        o.serialize_entry("simulation", &simulation_json(&self.simulation))?;
        o.serialize_entry("status", self.status.as_str())?;
        o.serialize_entry("tolerance", &self.tolerance)?;
        if let Some(shooting) = &self.shooting {
            o.serialize_entry("shooting", shooting)?;
        }
        o.serialize_entry("peaks", &self.peaks)?;
        o.serialize_entry("limits", &self.limits)?;
        o.serialize_entry("vehicle", &VehicleJson(&self.vehicle))?;
        o.end()
    }
}
