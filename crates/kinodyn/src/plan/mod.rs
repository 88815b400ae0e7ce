//! Steering: open-loop plans that take a vehicle from a start pose to a goal pose.
//!
//! A [`Plan`] is a list of [`Segment`]s, each a duration and the inputs held over it
//! (constants, or expressions in the segment's own time `t`). [`integrate()`] runs a plan
//! through the kinematics of the vehicle it was made for ([`Kinematics`]): in closed
//! form (circular arcs) where the inputs are constant, by RK4 where they vary.
//! [`simulate_plan()`] runs it through a model's own [`crate::sim::System`] instead
//! (the independent route `kinodyn steer` reports).
//!
//! The planners, one file each:
//! - [`rotate_drive_rotate`](mod@rotate_drive_rotate): the unicycle's turn–drive–turn strategy (the lecture's
//!   Example 1);
//! - [`dubins`](mod@dubins): shortest forward paths of bounded curvature, turned into car plans;
//! - [`reeds_shepp`](mod@reeds_shepp): shortest forward-and-reverse paths of bounded curvature;
//! - [`car_plan`](mod@car_plan): the word of a Dubins or Reeds–Shepp path as the car's inputs
//!   (drive velocity v, steering rate ω), for rear- and front-wheel drive;
//! - [`sinusoids`](mod@sinusoids): Murray–Sastry steering of chained form by sinusoids, with the
//!   unicycle and the rear-wheel-drive car brought to chained form ([`chained`]);
//! - [`vehicle_match`](mod@vehicle_match): which of these vehicles a model's
//!   q̇ = G(q)v is, decided on the symbolic G under a renaming of the coordinates and
//!   a constant change of inputs, and [`vehicle_frame`](mod@vehicle_frame): the map
//!   between the planners' canonical poses and inputs and the model's;
//! - [`steer`](mod@steer): a model steered: its vehicle, the planner's plan, the plan
//!   run through the model's own simulation, and whether it reaches the goal.
//! - [`shooting`](mod@shooting): any driftless q̇ = G(q)v steered by Levenberg–Marquardt
//!   on Fourier inputs, and [`steer_shooting`](mod@steer_shooting): a model that is no
//!   vehicle steered between states with it, its report;
//! - [`time_scaling`](mod@time_scaling): input bounds met by running a plan's path at
//!   another speed; [`input_text`](mod@input_text): input expressions printed
//!   simplified.
//!
//! Poses are `[x, y, θ]` (m, m, rad). Angles are compared wrapped to (−π, π]
//! ([`wrap_angle`]).

pub mod car_plan;
pub mod chained;
pub mod dubins;
pub mod error;
pub mod input_text;
pub mod integrate;
pub mod path;
pub mod reeds_shepp;
pub mod rotate_drive_rotate;
pub mod segment;
pub mod shooting;
pub mod simulate_plan;
pub mod simulated_plan;
pub mod sinusoids;
pub mod steer;
pub mod steer_error;
pub mod steer_shooting;
pub mod time_scaling;
pub mod vehicle_frame;
pub mod vehicle_match;

pub use car_plan::{CarDrive, CarLimits, car_plan};
pub use dubins::dubins;
pub use error::PlanError;
pub use integrate::{Kinematics, integrate, sample};
pub use path::{CurvaturePath, PathSegment, Steer};
pub use reeds_shepp::reeds_shepp;
pub use rotate_drive_rotate::{UnicycleBounds, rotate_drive_rotate};
pub use segment::{Plan, Segment, SegmentInputs};
pub use simulate_plan::{PlanSimulation, simulate_plan};
pub use sinusoids::{SinusoidOptions, sinusoids_car, sinusoids_chained, sinusoids_unicycle};
pub use vehicle_frame::VehicleFrame;
pub use vehicle_match::{VehicleMatch, VehicleStructure, match_vehicle};

/// A planar pose `[x, y, θ]`: position (m) and heading (rad, counterclockwise from
/// the x axis).
pub type Pose = [f64; 3];

/// The angle `a` wrapped to (−π, π]: a − 2πk for the integer k that puts it there.
///
/// ```
/// use kinodyn::plan::wrap_angle;
/// use std::f64::consts::PI;
/// assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
/// assert_eq!(wrap_angle(PI), PI);
/// ```
pub fn wrap_angle(a: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let r = a.rem_euclid(two_pi); // [0, 2π)
    if r > std::f64::consts::PI {
        r - two_pi
    } else {
        r
    }
}

/// The steering error of a pose against a goal: max(|Δx|, |Δy|, |wrap(Δθ)|), the
/// `error` of the `steer` output.
pub fn pose_error(reached: &Pose, goal: &Pose) -> f64 {
    (reached[0] - goal[0])
        .abs()
        .max((reached[1] - goal[1]).abs())
        .max(wrap_angle(reached[2] - goal[2]).abs())
}

/// Checks that every coordinate of a pose is finite.
pub(crate) fn check_pose(pose: &Pose, which: &'static str) -> Result<(), PlanError> {
    if pose.iter().all(|c| c.is_finite()) {
        Ok(())
    } else {
        Err(PlanError::NonFinitePose { which })
    }
}

/// Checks that a bound or parameter is finite and positive.
pub(crate) fn check_positive(value: f64, name: &'static str) -> Result<(), PlanError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(PlanError::Parameter {
            name,
            value,
            requirement: "a finite number > 0",
        })
    }
}
