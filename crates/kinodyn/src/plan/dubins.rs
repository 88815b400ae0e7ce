//! Dubins paths: the shortest forward-only paths of curvature at most 1/ρ.
//!
//! Dubins (1957): between two poses the shortest path of a vehicle that only drives
//! forward with turning radius at least ρ is one of six words, CSC (LSL, RSR, LSR,
//! RSL) or CCC (RLR, LRL), with arcs of radius ρ. Each word is solved in closed form
//! from the circles tangent to the start and goal headings; the shortest valid one
//! is returned.
//!
//! Working in the start frame scaled by 1/ρ (start at the origin heading along x,
//! goal at (x, y) with heading φ), the left circle of the start is centred at (0, 1)
//! and that of the goal at (x − sin φ, y + cos φ); the right circles at (0, −1) and
//! (x + sin φ, y − cos φ). RSR, RSL and RLR are LSL, LSR and LRL of the mirrored
//! problem (x, −y, −φ) with L and R swapped.

use super::path::{CurvaturePath, PathSegment, Steer, normalized_goal};
use super::{PlanError, Pose, check_pose, check_positive};
use std::f64::consts::{FRAC_PI_2, PI};

/// a mod 2π in [0, 2π), with values within 1e-12 of 2π taken as 0.
fn mod_two_pi(a: f64) -> f64 {
    let r = a.rem_euclid(2.0 * PI);
    if 2.0 * PI - r < 1e-12 { 0.0 } else { r }
}

/// LSL: along the outer tangent of the two left circles, of length u = |c₂ − c₁| and
/// direction ψ; t = ψ mod 2π, v = (φ − ψ) mod 2π.
fn lsl(x: f64, y: f64, phi: f64) -> Option<[f64; 3]> {
    let (ex, ey) = (x - phi.sin(), y - 1.0 + phi.cos());
    let psi = ey.atan2(ex);
    Some([mod_two_pi(psi), ex.hypot(ey), mod_two_pi(phi - psi)])
}

/// LSR: along the inner tangent from the start's left circle to the goal's right
/// circle, c₂ − c₁ = 2(sin t, −cos t) + u(cos t, sin t), so u = √(|c₂ − c₁|² − 4) and
/// t = ∠(c₂ − c₁) + atan2(2, u); v = (t − φ) mod 2π. Needs |c₂ − c₁| ≥ 2.
fn lsr(x: f64, y: f64, phi: f64) -> Option<[f64; 3]> {
    let (ex, ey) = (x + phi.sin(), y - 1.0 - phi.cos());
    let d2 = ex * ex + ey * ey;
    if d2 < 4.0 {
        return None;
    }
    let u = (d2 - 4.0).sqrt();
    let t = mod_two_pi(ey.atan2(ex) + 2.0_f64.atan2(u));
    Some([t, u, mod_two_pi(t - phi)])
}

/// LRL: a right circle c₃ tangent to both left circles, |c₃ − c₁| = |c₃ − c₂| = 2
/// (two choices; both are tried). With α = ∠(c₃ − c₁) and β = ∠(c₂ − c₃) the
/// headings at the two tangent points are α + π/2 and β − π/2. Needs |c₂ − c₁| ≤ 4.
fn lrl(x: f64, y: f64, phi: f64) -> Vec<[f64; 3]> {
    let (c2x, c2y) = (x - phi.sin(), y + phi.cos());
    let (dx, dy) = (c2x, c2y - 1.0);
    let d = dx.hypot(dy);
    if !(1e-12..=4.0).contains(&d) {
        return Vec::new();
    }
    let (mx, my) = (dx / 2.0, 1.0 + dy / 2.0);
    let h = (4.0 - d * d / 4.0).max(0.0).sqrt();
    let (nx, ny) = (-dy / d, dx / d);
    [1.0, -1.0]
        .iter()
        .map(|side| {
            let (c3x, c3y) = (mx + side * h * nx, my + side * h * ny);
            let h1 = (c3y - 1.0).atan2(c3x) + FRAC_PI_2;
            let h2 = (c2y - c3y).atan2(c2x - c3x) - FRAC_PI_2;
            [mod_two_pi(h1), mod_two_pi(h1 - h2), mod_two_pi(phi - h2)]
        })
        .collect()
}

/// The shortest Dubins path from `start` to `goal` with turning radius `rho` (m).
///
/// Returns the word (with its three segments, zero lengths kept) and lengths in m.
/// Fails on a pose that is not finite or a ρ that is not finite and > 0.
///
/// ```
/// use kinodyn::plan::dubins;
/// // A U-turn to the left: half a circle of radius 1.
/// let p = dubins(&[0.0, 0.0, 0.0], &[0.0, 2.0, std::f64::consts::PI], 1.0).unwrap();
/// assert!((p.length() - std::f64::consts::PI).abs() < 1e-12);
/// assert_eq!(p.word(false), "LSL");
/// ```
pub fn dubins(start: &Pose, goal: &Pose, rho: f64) -> Result<CurvaturePath, PlanError> {
    check_pose(start, "start")?;
    check_pose(goal, "goal")?;
    check_positive(rho, "rho")?;
    let (x, y, phi) = normalized_goal(start, goal, rho);
    let (l, s, r) = (Steer::Left, Steer::Straight, Steer::Right);
    let mut candidates: Vec<([Steer; 3], [f64; 3])> = Vec::new();
    for (mirror, (xx, yy, pp)) in [(false, (x, y, phi)), (true, (x, -y, -phi))] {
        let words: Vec<([Steer; 3], [f64; 3])> = lsl(xx, yy, pp)
            .map(|w| ([l, s, l], w))
            .into_iter()
            .chain(lsr(xx, yy, pp).map(|w| ([l, s, r], w)))
            .chain(lrl(xx, yy, pp).into_iter().map(|w| ([l, r, l], w)))
            .collect();
        for (mut word, lengths) in words {
            if mirror {
                word = word.map(Steer::reflect);
            }
            candidates.push((word, lengths));
        }
    }
    let (word, lengths) = candidates
        .into_iter()
        .min_by(|a, b| a.1.iter().sum::<f64>().total_cmp(&b.1.iter().sum::<f64>()))
        .expect("LSL always exists");
    Ok(CurvaturePath {
        rho,
        segments: word
            .iter()
            .zip(lengths)
            .map(|(&steer, len)| PathSegment {
                steer,
                length: len * rho,
            })
            .collect(),
    })
}
