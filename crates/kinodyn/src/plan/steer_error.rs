//! The planners steering chooses from ([`SteerMethod`]) and why a model could not be
//! steered ([`SteerError`]), shared by the vehicle planners ([`super::steer`]) and
//! shooting between states ([`super::steer_shooting`]).

use super::PlanError;
use crate::compiled::CompiledSystemError;
use crate::derive::DeriveError;
use crate::sim::Status;

/// What steering plans for, as its refusals say.
pub const SUPPORTED: &str = "steer plans for kinematic models whose q̇ = G(q)v is, under \
any naming and order of the coordinates and a constant invertible change of the inputs, \
the unicycle (x, y, θ): G = [[cos θ, 0], [sin θ, 0], [0, 1]]; the rear-wheel-drive car \
(x, y, θ, φ): G = [[cos θ, 0], [sin θ, 0], [tan φ / l, 0], [0, 1]]; or the \
front-wheel-drive car: G = [[cos θ cos φ, 0], [sin θ cos φ, 0], [sin φ / l, 0], [0, 1]]; \
any other kinematic model is steered by shooting between states";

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
    /// Levenberg–Marquardt shooting on Fourier inputs (any controllable driftless
    /// model; [`shooting`](mod@super::shooting)).
    Shooting,
}

impl SteerMethod {
    /// Every planner.
    pub const ALL: [SteerMethod; 5] = [
        SteerMethod::RotateDriveRotate,
        SteerMethod::Dubins,
        SteerMethod::ReedsShepp,
        SteerMethod::Sinusoids,
        SteerMethod::Shooting,
    ];

    /// The planner's name: "rotate-drive-rotate", "dubins", "reeds-shepp",
    /// "sinusoids", "shooting" (the `method` of the report).
    pub fn name(self) -> &'static str {
        match self {
            SteerMethod::RotateDriveRotate => "rotate-drive-rotate",
            SteerMethod::Dubins => "dubins",
            SteerMethod::ReedsShepp => "reeds-shepp",
            SteerMethod::Sinusoids => "sinusoids",
            SteerMethod::Shooting => "shooting",
        }
    }

    /// The planner of a name ([`SteerMethod::name`]).
    pub fn from_name(name: &str) -> Option<SteerMethod> {
        SteerMethod::ALL.into_iter().find(|m| m.name() == name)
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
    /// A largest steering angle given for a vehicle without one.
    #[error("the {vehicle} has no steering angle: a largest steering angle does not apply")]
    NoSteeringAngle {
        /// The vehicle.
        vehicle: &'static str,
    },
    /// A start or goal state with the wrong number of coordinates.
    #[error("the {which} state has {found} coordinates, the model has {expected}")]
    StateSize {
        /// "start" or "goal".
        which: &'static str,
        /// n.
        expected: usize,
        /// The number given.
        found: usize,
    },
    /// Input bounds of the wrong number.
    #[error("{found} input bounds for a model of {expected} inputs")]
    InputBoundCount {
        /// m.
        expected: usize,
        /// The number given.
        found: usize,
    },
    /// The simulated plan exceeds a bound (a planner that cannot bound its plan).
    #[error(
        "the plan reaches |{quantity}| = {peak} against the bound {limit}; it cannot be \
         bounded"
    )]
    Unbounded {
        /// The input or coordinate.
        quantity: String,
        /// Its largest absolute value along the simulated plan.
        peak: f64,
        /// The bound.
        limit: f64,
    },
}

/// The largest |coordinate| of a pose at which the doubles are spaced by at most a
/// quarter of `tolerance` (m): tolerance / (4 ε); farther goals cannot be reached
/// within it.
pub fn representable(tolerance: f64) -> f64 {
    tolerance / 4.0 / f64::EPSILON
}
