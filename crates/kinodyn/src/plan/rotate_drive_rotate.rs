//! The unicycle's rotate–drive–rotate strategy (the lecture's Example 1).
//!
//! From q₀ = (x₀, y₀, θ₀) to q_f = (x_f, y_f, θ_f): turn in place to face the goal
//! point, ψ = atan2(y_f − y₀, x_f − x₀); drive straight the distance
//! d = |(x_f − x₀, y_f − y₀)|; turn in place to θ_f. Each turn takes the shorter way,
//! Δ = wrap(target − current) ∈ (−π, π]. Speeds are at their bounds, so the durations
//! are |Δ|/ω_max and d/v_max. When start and goal positions coincide the plan is one
//! turn; turns of zero angle are left out. The path is not the shortest in time (a
//! Reeds–Shepp-like path backing up can be), but it is the simplest.
//!
//! Inputs of each segment: (v, ω), the unicycle's drive speed (m/s) and turning rate
//! (rad/s).

use super::segment::{Plan, Segment};
use super::{PlanError, Pose, check_pose, check_positive, wrap_angle};

/// Speed bounds of the unicycle: |v| ≤ v_max (m/s), |ω| ≤ ω_max (rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnicycleBounds {
    /// Largest drive speed (m/s).
    pub v_max: f64,
    /// Largest turning rate (rad/s).
    pub omega_max: f64,
}

impl Default for UnicycleBounds {
    /// v_max = 1 m/s, ω_max = 1 rad/s.
    fn default() -> Self {
        UnicycleBounds {
            v_max: 1.0,
            omega_max: 1.0,
        }
    }
}

/// The turn-in-place segment for an angle Δ: (0, sign(Δ) ω_max) for |Δ|/ω_max.
fn turn(delta: f64, omega_max: f64) -> Segment {
    Segment::constant(
        vec![0.0, omega_max.copysign(delta)],
        delta.abs() / omega_max,
    )
}

/// The rotate–drive–rotate plan from `start` to `goal`, with inputs (v, ω).
///
/// Fails on a pose that is not finite or bounds that are not finite and > 0.
///
/// ```
/// use kinodyn::plan::{rotate_drive_rotate, integrate, pose_error, Kinematics, UnicycleBounds};
/// let goal = [1.0, 1.0, 0.0];
/// let plan = rotate_drive_rotate(&[0.0, 0.0, 0.0], &goal, UnicycleBounds::default()).unwrap();
/// assert_eq!(plan.segments.len(), 3); // +45°, drive √2, −45°
/// let q = integrate(&plan, &Kinematics::Unicycle, &[0.0, 0.0, 0.0], 0.1).unwrap();
/// assert!(pose_error(&[q[0], q[1], q[2]], &goal) < 1e-12);
/// ```
pub fn rotate_drive_rotate(
    start: &Pose,
    goal: &Pose,
    bounds: UnicycleBounds,
) -> Result<Plan, PlanError> {
    check_pose(start, "start")?;
    check_pose(goal, "goal")?;
    check_positive(bounds.v_max, "v_max")?;
    check_positive(bounds.omega_max, "omega_max")?;
    let (dx, dy) = (goal[0] - start[0], goal[1] - start[1]);
    let d = dx.hypot(dy);
    let mut segments = Vec::with_capacity(3);
    if d == 0.0 {
        let delta = wrap_angle(goal[2] - start[2]);
        if delta != 0.0 {
            segments.push(turn(delta, bounds.omega_max));
        }
        return Ok(Plan { segments });
    }
    let psi = dy.atan2(dx);
    let first = wrap_angle(psi - start[2]);
    if first != 0.0 {
        segments.push(turn(first, bounds.omega_max));
    }
    segments.push(Segment::constant(vec![bounds.v_max, 0.0], d / bounds.v_max));
    // Heading after the first turn, as the integrator will have it.
    let heading = start[2] + first;
    let last = wrap_angle(goal[2] - heading);
    if last != 0.0 {
        segments.push(turn(last, bounds.omega_max));
    }
    Ok(Plan { segments })
}
