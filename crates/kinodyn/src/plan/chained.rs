//! Changes of coordinates that bring the unicycle and the car to chained form
//! ż₁ = u₁, ż₂ = u₂, ż₃ = z₂u₁ (, ż₄ = z₃u₁).
//!
//! **Unicycle** (ẋ = v cos θ, ẏ = v sin θ, θ̇ = ω), defined everywhere:
//! z₁ = θ, z₂ = x cos θ + y sin θ, z₃ = x sin θ − y cos θ. Differentiating,
//! ż₁ = ω; ż₂ = v − ω(x sin θ − y cos θ) = v − ω z₃; ż₃ = ω(x cos θ + y sin θ) = z₂ ω,
//! since ẋ sin θ − ẏ cos θ = 0. So with u₁ = ω and u₂ = v − z₃ω the system is in
//! chained form, and the inputs are recovered by ω = u₁, v = u₂ + z₃u₁. The inverse:
//! θ = z₁, x = z₂ cos z₁ + z₃ sin z₁, y = z₂ sin z₁ − z₃ cos z₁.
//!
//! **Rear-wheel-drive car** (ẋ = v cos θ, ẏ = v sin θ, θ̇ = v tan φ / ℓ, φ̇ = ω), on the
//! chart |θ| < π/2: z₁ = x, z₂ = tan φ / (ℓ cos³θ), z₃ = tan θ, z₄ = y. With u₁ = ẋ =
//! v cos θ: ż₃ = θ̇ / cos²θ = u₁ tan φ /(ℓ cos³θ) = z₂u₁ and ż₄ = v sin θ = z₃u₁; and
//! ż₂ = ω/(ℓ cos²φ cos³θ) + 3 tan φ sin θ θ̇ /(ℓ cos⁴θ) =: u₂. The inputs are recovered
//! by v = u₁ / cos θ and ω = ℓ cos²φ cos³θ u₂ − 3 sin²φ sin θ u₁ /(ℓ cos²θ). In chained
//! coordinates, with P = 1 + z₃²: cos θ = P^(−1/2), sin θ = z₃P^(−1/2),
//! tan φ = ℓ z₂ P^(−3/2). The chart is singular at θ = ±π/2 (cos θ = 0).

use super::{PlanError, Pose, wrap_angle};

/// Unicycle pose (x, y, θ) → chained coordinates (z₁, z₂, z₃).
pub fn unicycle_to_chained(pose: &Pose) -> [f64; 3] {
    let (s, c) = pose[2].sin_cos();
    [
        pose[2],
        pose[0] * c + pose[1] * s,
        pose[0] * s - pose[1] * c,
    ]
}

/// Chained coordinates (z₁, z₂, z₃) → unicycle pose (x, y, θ).
pub fn chained_to_unicycle(z: &[f64; 3]) -> Pose {
    let (s, c) = z[0].sin_cos();
    [z[1] * c + z[2] * s, z[1] * s - z[2] * c, z[0]]
}

/// Unicycle inputs from chained ones, as expressions: ω = u₁, v = u₂ + z₃u₁.
/// Each argument is an expression string; returns [v, ω].
pub fn unicycle_inputs(u1: &str, u2: &str, z3: &str) -> [String; 2] {
    [format!("({u2}) + ({z3})*({u1})"), u1.to_string()]
}

/// Car state (x, y, θ, φ) with wheelbase ℓ → chained coordinates (z₁, z₂, z₃, z₄).
///
/// Fails with [`PlanError::ChainedFormSingular`] unless |wrap(θ)| < π/2 (with cos θ
/// above 1e-9); `which` names the pose in the error.
pub fn car_to_chained(
    state: &[f64; 4],
    wheelbase: f64,
    which: &'static str,
) -> Result<[f64; 4], PlanError> {
    let theta = wrap_angle(state[2]);
    let c = theta.cos();
    if c <= 1e-9 {
        return Err(PlanError::ChainedFormSingular { which, theta });
    }
    Ok([
        state[0],
        state[3].tan() / (wheelbase * c * c * c),
        theta.tan(),
        state[1],
    ])
}

/// Chained coordinates (z₁, z₂, z₃, z₄) → car state (x, y, θ, φ), θ ∈ (−π/2, π/2).
pub fn chained_to_car(z: &[f64; 4], wheelbase: f64) -> [f64; 4] {
    let theta = z[2].atan();
    let tan_phi = wheelbase * z[1] * theta.cos().powi(3);
    [z[0], z[3], theta, tan_phi.atan()]
}

/// Rear-wheel car inputs from chained ones, as expressions: with P = 1 + z₃² and
/// T = tan φ = ℓ z₂ P^(−3/2), v = u₁ √P and ω = (ℓ u₂ P^(−3/2) − 3T² z₃ √P u₁ / ℓ)/(1 + T²).
/// Each argument is an expression string; returns [v, ω].
pub fn car_inputs(u1: &str, u2: &str, z2: &str, z3: &str, wheelbase: f64) -> [String; 2] {
    let l = wheelbase;
    let p = format!("(1 + ({z3})^2)");
    let tan_phi = format!("({l}*({z2})*{p}^(-3/2))");
    let v = format!("({u1})*sqrt{p}");
    let omega = format!(
        "({l}*({u2})*{p}^(-3/2) - 3*{tan_phi}^2*({z3})*sqrt{p}*({u1})/{l})/(1 + {tan_phi}^2)"
    );
    [v, omega]
}
