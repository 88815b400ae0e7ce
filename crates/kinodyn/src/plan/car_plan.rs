//! A path of bounded curvature as the inputs of the kinematic car.
//!
//! The car (the lecture's Example 5) has state (x, y, θ, φ), with (x, y) the midpoint
//! of the rear axle, and inputs (v, ω): drive velocity and steering rate, φ̇ = ω.
//! - Rear-wheel drive: ẋ = v cos θ, ẏ = v sin θ, θ̇ = v tan φ / ℓ. The point (x, y)
//!   moves at speed |v| on a circle of radius ℓ / tan φ.
//! - Front-wheel drive: ẋ = v cos θ cos φ, ẏ = v sin θ cos φ, θ̇ = v sin φ / ℓ. The
//!   front wheel moves at |v| on a circle of radius ℓ / sin φ; the point (x, y) moves
//!   at |v| cos φ on a circle of radius (v cos φ)/(v sin φ / ℓ) = ℓ / tan φ.
//!
//! So for either drive the path of (x, y) at steering angle φ has radius ℓ / tan φ:
//! an arc of radius ρ needs φ_ρ = atan(ℓ/ρ), the smallest radius is
//! ρ_min = ℓ / tan φ_max, and the drive changes only the time an arc takes
//! (|s| / v_max, or |s| / (v_max cos φ_ρ) for front-wheel drive).
//!
//! The plan starts with φ = 0. Before each segment of the path whose steering differs
//! from the current angle it inserts a segment where the car stands still (v = 0) and
//! turns the wheel at the steering rate ±ω_max to +φ_ρ (L), 0 (S) or −φ_ρ (R); then the
//! car drives the segment at |v| = v_max, forward or in reverse, with ω = 0. The plan
//! ends by turning the wheel back to φ = 0. The steering angle stays within ±φ_ρ ⊆
//! [−φ_max, φ_max], and the path (x, y, θ) is exactly the planned one, since the car
//! does not move while it steers.

use super::path::{CurvaturePath, Steer};
use super::segment::{Plan, Segment};
use super::{PlanError, check_positive};
use std::f64::consts::FRAC_PI_2;

/// Which wheels drive the car.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CarDrive {
    /// Rear-wheel drive: ẋ = v cos θ, ẏ = v sin θ, θ̇ = v tan φ / ℓ.
    Rear,
    /// Front-wheel drive: ẋ = v cos θ cos φ, ẏ = v sin θ cos φ, θ̇ = v sin φ / ℓ.
    Front,
}

/// The car's geometry and input bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarLimits {
    /// Wheelbase ℓ (m).
    pub wheelbase: f64,
    /// Largest steering angle φ_max (rad), in (0, π/2).
    pub phi_max: f64,
    /// Drive speed |v| used, v_max (m/s).
    pub v_max: f64,
    /// Steering rate |ω| used, ω_max (rad/s).
    pub omega_max: f64,
}

impl CarLimits {
    /// Limits with the given wheelbase and φ_max, and v_max = ω_max = 1.
    pub fn new(wheelbase: f64, phi_max: f64) -> CarLimits {
        CarLimits {
            wheelbase,
            phi_max,
            v_max: 1.0,
            omega_max: 1.0,
        }
    }

    /// Checks ℓ, v_max, ω_max finite and > 0, and 0 < φ_max < π/2.
    pub fn validate(&self) -> Result<(), PlanError> {
        check_positive(self.wheelbase, "wheelbase")?;
        check_positive(self.v_max, "v_max")?;
        check_positive(self.omega_max, "omega_max")?;
        if !(self.phi_max > 0.0 && self.phi_max < FRAC_PI_2) {
            return Err(PlanError::Parameter {
                name: "phi_max",
                value: self.phi_max,
                requirement: "in (0, π/2)",
            });
        }
        Ok(())
    }

    /// The smallest turning radius of the rear-axle midpoint, ρ_min = ℓ / tan φ_max
    /// (m), for either drive.
    pub fn turning_radius(&self) -> f64 {
        self.wheelbase / self.phi_max.tan()
    }

    /// The smallest turning radius of the front wheel, ℓ / sin φ_max (m).
    pub fn front_wheel_turning_radius(&self) -> f64 {
        self.wheelbase / self.phi_max.sin()
    }
}

/// The car's input plan (v, ω) that drives `path`, steering only while standing still.
///
/// Fails on bad limits, or a path whose radius is below ρ_min (its steering angle
/// would exceed φ_max).
///
/// The plan's segments alternate between steering in place, inputs (0, ±ω_max), and
/// driving with the wheel held, inputs (±v_max, 0).
///
/// ```
/// use kinodyn::plan::{car_plan, integrate, reeds_shepp, CarDrive, CarLimits, Kinematics};
/// let limits = CarLimits::new(2.5, 0.6);
/// let rho = limits.turning_radius();
/// let path = reeds_shepp(&[0.0, 0.0, 0.0], &[3.0, 4.0, 1.0], rho).unwrap();
/// let plan = car_plan(&path, CarDrive::Rear, &limits).unwrap();
/// let q = integrate(&plan, &Kinematics::CarRearDrive { wheelbase: 2.5 },
///                   &[0.0, 0.0, 0.0, 0.0], 0.1).unwrap();
/// assert!((q[0] - 3.0).abs() < 1e-9 && (q[1] - 4.0).abs() < 1e-9 && q[3].abs() < 1e-12);
/// ```
pub fn car_plan(
    path: &CurvaturePath,
    drive: CarDrive,
    limits: &CarLimits,
) -> Result<Plan, PlanError> {
    limits.validate()?;
    check_positive(path.rho, "rho")?;
    if path.rho < limits.turning_radius() * (1.0 - 1e-12) {
        return Err(PlanError::Parameter {
            name: "rho",
            value: path.rho,
            requirement: "at least the car's smallest turning radius ℓ / tan φ_max",
        });
    }
    let phi_arc = (limits.wheelbase / path.rho).atan().min(limits.phi_max);
    let mut segments = Vec::new();
    let mut phi = 0.0;
    let steer_to = |segments: &mut Vec<Segment>, from: f64, to: f64| {
        if to != from {
            segments.push(Segment::constant(
                vec![0.0, limits.omega_max.copysign(to - from)],
                (to - from).abs() / limits.omega_max,
            ));
        }
    };
    for seg in &path.segments {
        if seg.length == 0.0 {
            continue;
        }
        let target = match seg.steer {
            Steer::Left => phi_arc,
            Steer::Straight => 0.0,
            Steer::Right => -phi_arc,
        };
        steer_to(&mut segments, phi, target);
        phi = target;
        // Speed of the rear axle along the path: v (rear drive) or v cos φ (front).
        let path_speed = match drive {
            CarDrive::Rear => limits.v_max,
            CarDrive::Front => limits.v_max * phi.cos(),
        };
        segments.push(Segment::constant(
            vec![limits.v_max.copysign(seg.length), 0.0],
            seg.length.abs() / path_speed,
        ));
    }
    steer_to(&mut segments, phi, 0.0);
    Ok(Plan { segments })
}
