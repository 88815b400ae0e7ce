//! Reeds–Shepp paths: the shortest paths of curvature at most 1/ρ driving forward and
//! in reverse.
//!
//! Reeds & Shepp (1990) showed that the shortest path is one of 48 words of at most
//! five segments and two cusps, in the families CSC, CCC, CCCC, CCSC and CCSCC
//! (a "|" in the paper marks a change of direction). Each family is solved in closed
//! form for a few base words (the paper's formulas 8.1–8.11, with the corrections
//! known since: 8.4 and 8.11 as printed are wrong), and the other words follow from
//! symmetries of the problem, written for a goal (x, y, φ) in the start frame scaled
//! by 1/ρ:
//! - timeflip: the path to (−x, y, −φ), driven with every length negated;
//! - reflection: the path to (x, −y, −φ), with L and R swapped;
//! - backwards: the path to (x cos φ + y sin φ, x sin φ − y cos φ, φ), its segments
//!   taken in reverse order.
//!
//! All eight combinations are applied to every base word, and the shortest candidate
//! whose closed-form endpoint reaches the goal is returned.

use super::path::{CurvaturePath, PathSegment, Steer, normalized_goal};
use super::{PlanError, Pose, check_pose, check_positive, wrap_angle};
use std::f64::consts::{FRAC_PI_2, PI};

/// Slack for the sign conditions t ≥ 0, u ≤ 0, … of the formulas.
const ZERO: f64 = 10.0 * f64::EPSILON;

/// A candidate word in units of ρ: steering and signed length of each segment.
type Word = Vec<(Steer, f64)>;

fn polar(x: f64, y: f64) -> (f64, f64) {
    (x.hypot(y), y.atan2(x))
}

/// The paper's τ and ω of the CCCC formulas, from the middle lengths u, v and
/// ξ = x + sin φ, η = y − 1 − cos φ.
fn tau_omega(u: f64, v: f64, xi: f64, eta: f64, phi: f64) -> (f64, f64) {
    let delta = wrap_angle(u - v);
    let a = u.sin() - delta.sin();
    let b = u.cos() - delta.cos() - 1.0;
    let t1 = (eta * a - xi * b).atan2(xi * a + eta * b);
    let t2 = 2.0 * (delta.cos() - v.cos() - u.cos()) + 3.0;
    let tau = if t2 < 0.0 {
        wrap_angle(t1 + PI)
    } else {
        wrap_angle(t1)
    };
    (tau, wrap_angle(tau - u + v - phi))
}

use Steer::{Left as L, Right as R, Straight as S};

/// 8.1, L⁺S⁺L⁺: (u, t) = polar(x − sin φ, y − 1 + cos φ), v = φ − t.
fn lp_sp_lp(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (u, t) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    let v = wrap_angle(phi - t);
    (t >= -ZERO && v >= -ZERO).then(|| vec![(L, t), (S, u), (L, v)])
}

/// 8.2, L⁺S⁺R⁺: (r, θ) = polar(x + sin φ, y − 1 − cos φ), u = √(r² − 4),
/// t = θ + atan2(2, u), v = t − φ.
fn lp_sp_rp(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (r, theta) = polar(x + phi.sin(), y - 1.0 - phi.cos());
    if r * r < 4.0 {
        return None;
    }
    let u = (r * r - 4.0).sqrt();
    let t = wrap_angle(theta + 2.0_f64.atan2(u));
    let v = wrap_angle(t - phi);
    (t >= -ZERO && v >= -ZERO).then(|| vec![(L, t), (S, u), (R, v)])
}

/// 8.3/8.4, L⁺R⁻L: (ρ, θ) = polar(x − sin φ, y − 1 + cos φ), u = −2 asin(ρ/4),
/// t = θ + u/2 + π, v = φ − t + u.
fn lp_rm_l(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (r, theta) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if r > 4.0 {
        return None;
    }
    let u = -2.0 * (0.25 * r).asin();
    let t = wrap_angle(theta + 0.5 * u + PI);
    let v = wrap_angle(phi - t + u);
    (t >= -ZERO && u <= ZERO).then(|| vec![(L, t), (R, u), (L, v)])
}

/// 8.7, L⁺R⁺L⁻R⁻: ρ = (2 + |(ξ, η)|)/4, u = acos ρ, (t, v) = τω(u, −u).
fn lp_rup_lum_rm(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let rho = 0.25 * (2.0 + xi.hypot(eta));
    if rho > 1.0 {
        return None;
    }
    let u = rho.acos();
    let (t, v) = tau_omega(u, -u, xi, eta, phi);
    (t >= -ZERO && v <= ZERO).then(|| vec![(L, t), (R, u), (L, -u), (R, v)])
}

/// 8.8, L⁺R⁻L⁻R⁺: ρ = (20 − ξ² − η²)/16, u = −acos ρ ≥ −π/2, (t, v) = τω(u, u).
fn lp_rum_lum_rp(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let rho = (20.0 - xi * xi - eta * eta) / 16.0;
    if !(0.0..=1.0).contains(&rho) {
        return None;
    }
    let u = -rho.acos();
    if u < -FRAC_PI_2 {
        return None;
    }
    let (t, v) = tau_omega(u, u, xi, eta, phi);
    (t >= -ZERO && v >= -ZERO).then(|| vec![(L, t), (R, u), (L, u), (R, v)])
}

/// 8.9, L⁺R⁻(π/2) S⁻ L⁻: (ρ, θ) = polar(x − sin φ, y − 1 + cos φ), r = √(ρ² − 4),
/// u = 2 − r, t = θ + atan2(r, −2), v = φ − π/2 − t.
fn lp_rm_sm_lm(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (rho, theta) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if rho < 2.0 {
        return None;
    }
    let r = (rho * rho - 4.0).sqrt();
    let u = 2.0 - r;
    let t = wrap_angle(theta + r.atan2(-2.0));
    let v = wrap_angle(phi - FRAC_PI_2 - t);
    (t >= -ZERO && u <= ZERO && v <= ZERO).then(|| vec![(L, t), (R, -FRAC_PI_2), (S, u), (L, v)])
}

/// 8.10, L⁺R⁻(π/2) S⁻ R⁻: (ρ, θ) = polar(−η, ξ), t = θ, u = 2 − ρ, v = t + π/2 − φ.
fn lp_rm_sm_rm(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let (rho, theta) = polar(-eta, xi);
    if rho < 2.0 {
        return None;
    }
    let t = theta;
    let u = 2.0 - rho;
    let v = wrap_angle(t + FRAC_PI_2 - phi);
    (t >= -ZERO && u <= ZERO && v <= ZERO).then(|| vec![(L, t), (R, -FRAC_PI_2), (S, u), (R, v)])
}

/// 8.11, L⁺R⁻(π/2) S⁻ L⁻(π/2) R⁺: (ρ, θ) = polar(ξ, η), u = 4 − √(ρ² − 4) ≤ 0,
/// t = atan2((4 − u)ξ − 2η, −2ξ + (u − 4)η), v = t − φ.
fn lp_rm_s_lm_rp(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let rho = xi.hypot(eta);
    if rho < 2.0 {
        return None;
    }
    let u = 4.0 - (rho * rho - 4.0).sqrt();
    if u > ZERO {
        return None;
    }
    let t = wrap_angle(((4.0 - u) * xi - 2.0 * eta).atan2(-2.0 * xi + (u - 4.0) * eta));
    let v = wrap_angle(t - phi);
    (t >= -ZERO && v >= -ZERO)
        .then(|| vec![(L, t), (R, -FRAC_PI_2), (S, u), (L, -FRAC_PI_2), (R, v)])
}

type BaseWord = fn(f64, f64, f64) -> Option<Word>;

/// The base words, one per formula of the paper.
const BASE_WORDS: [BaseWord; 8] = [
    lp_sp_lp,
    lp_sp_rp,
    lp_rm_l,
    lp_rup_lum_rm,
    lp_rum_lum_rp,
    lp_rm_sm_lm,
    lp_rm_sm_rm,
    lp_rm_s_lm_rp,
];

/// Every candidate word for the normalized goal (x, y, φ): each base word under the
/// eight combinations of timeflip, reflection and backwards.
fn candidates(x: f64, y: f64, phi: f64) -> Vec<Word> {
    let (xb, yb) = (x * phi.cos() + y * phi.sin(), x * phi.sin() - y * phi.cos());
    let mut out = Vec::new();
    for f in BASE_WORDS {
        for backwards in [false, true] {
            let (gx, gy) = if backwards { (xb, yb) } else { (x, y) };
            for (flip, reflect) in [(false, false), (true, false), (false, true), (true, true)] {
                let (sx, sy, sp) = (
                    if flip { -gx } else { gx },
                    if reflect { -gy } else { gy },
                    if flip != reflect { -phi } else { phi },
                );
                if let Some(mut word) = f(sx, sy, sp) {
                    for seg in &mut word {
                        if flip {
                            seg.1 = -seg.1;
                        }
                        if reflect {
                            seg.0 = seg.0.reflect();
                        }
                    }
                    if backwards {
                        word.reverse();
                    }
                    out.push(word);
                }
            }
        }
    }
    out
}

/// The shortest Reeds–Shepp path from `start` to `goal` with turning radius `rho` (m).
///
/// Returns the word (segments in order, signed lengths in m, negative in reverse).
/// Fails on a pose that is not finite or a ρ that is not finite and > 0.
///
/// ```
/// use kinodyn::plan::{reeds_shepp, dubins};
/// // Straight back by 2 m: reverse, where Dubins must loop around.
/// let rs = reeds_shepp(&[0.0, 0.0, 0.0], &[-2.0, 0.0, 0.0], 1.0).unwrap();
/// assert!((rs.length() - 2.0).abs() < 1e-12);
/// assert!(dubins(&[0.0, 0.0, 0.0], &[-2.0, 0.0, 0.0], 1.0).unwrap().length() > 2.0);
/// ```
pub fn reeds_shepp(start: &Pose, goal: &Pose, rho: f64) -> Result<CurvaturePath, PlanError> {
    check_pose(start, "start")?;
    check_pose(goal, "goal")?;
    check_positive(rho, "rho")?;
    let (x, y, phi) = normalized_goal(start, goal, rho);
    let unit_goal = [x, y, phi];
    let to_path = |word: &Word, scale: f64| CurvaturePath {
        rho: scale,
        segments: word
            .iter()
            .map(|&(steer, len)| PathSegment {
                steer,
                length: len * scale,
            })
            .collect(),
    };
    let best = candidates(x, y, phi)
        .into_iter()
        .filter(|w| {
            // Keep only words whose endpoint is the goal (guards the formulas' edge cases).
            let end = to_path(w, 1.0).endpoint(&[0.0, 0.0, 0.0]);
            super::pose_error(&end, &unit_goal) < 1e-6
        })
        .min_by(|a, b| length(a).total_cmp(&length(b)))
        .ok_or(PlanError::NoPath {
            method: "reeds-shepp",
        })?;
    Ok(to_path(&best, rho))
}

fn length(w: &Word) -> f64 {
    w.iter().map(|s| s.1.abs()).sum()
}
