//! Paths of bounded curvature: words of arcs of radius ρ and straight lines.
//!
//! The common result of the [`dubins`](super::dubins()) and
//! [`reeds_shepp`](super::reeds_shepp()) planners: a sequence of segments, each a left
//! arc (L, turning counterclockwise), a straight line (S) or a right arc (R), with a
//! signed length, negative when driven in reverse.

use super::Pose;

/// The steering of a path segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Steer {
    /// Arc turning left (counterclockwise when driven forward), radius ρ.
    Left,
    /// Straight line.
    Straight,
    /// Arc turning right, radius ρ.
    Right,
}

impl Steer {
    /// The letter of the word: L, S or R.
    pub fn letter(self) -> char {
        match self {
            Steer::Left => 'L',
            Steer::Straight => 'S',
            Steer::Right => 'R',
        }
    }

    /// Curvature sign: +1 left, 0 straight, −1 right.
    pub fn sign(self) -> f64 {
        match self {
            Steer::Left => 1.0,
            Steer::Straight => 0.0,
            Steer::Right => -1.0,
        }
    }

    /// The mirror image (L ↔ R).
    pub fn reflect(self) -> Steer {
        match self {
            Steer::Left => Steer::Right,
            Steer::Straight => Steer::Straight,
            Steer::Right => Steer::Left,
        }
    }
}

/// One segment of a path: its steering and its signed arc length (m; < 0 in reverse).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathSegment {
    /// Left, straight or right.
    pub steer: Steer,
    /// Signed length s (m): the distance along the path, negative when reversing.
    pub length: f64,
}

/// A path of curvature at most 1/ρ: its word and segment lengths.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvaturePath {
    /// The turning radius ρ of the arcs (m).
    pub rho: f64,
    /// The segments in order (zero-length ones kept, so the word shows the family).
    pub segments: Vec<PathSegment>,
}

impl CurvaturePath {
    /// The total length Σ|sᵢ| (m).
    pub fn length(&self) -> f64 {
        self.segments.iter().map(|s| s.length.abs()).sum()
    }

    /// The word, e.g. "LSR" (Dubins) or "L+R-L+" (Reeds–Shepp, with the direction of
    /// each segment when `directions` is true).
    pub fn word(&self, directions: bool) -> String {
        let mut w = String::new();
        for s in &self.segments {
            w.push(s.steer.letter());
            if directions {
                w.push(if s.length < 0.0 { '-' } else { '+' });
            }
        }
        w
    }

    /// The pose reached from `start` along the path, in closed form: on an arc of
    /// signed length s with κ = ±1/ρ, Δθ = κs, Δx = s cos(θ + Δθ/2) sinc(Δθ/2),
    /// Δy = s sin(θ + Δθ/2) sinc(Δθ/2).
    pub fn endpoint(&self, start: &Pose) -> Pose {
        let mut p = *start;
        for s in &self.segments {
            let a = s.steer.sign() * s.length / self.rho;
            let half = a / 2.0;
            let sinc = if half.abs() < 1e-4 {
                1.0 - half * half / 6.0
            } else {
                half.sin() / half
            };
            let d = s.length * sinc;
            p = [
                p[0] + d * (p[2] + half).cos(),
                p[1] + d * (p[2] + half).sin(),
                p[2] + a,
            ];
        }
        p
    }
}

/// The goal seen from the start, in units of ρ: the start at the origin heading
/// along x, the goal at (x, y) with heading φ (not wrapped).
pub(crate) fn normalized_goal(start: &Pose, goal: &Pose, rho: f64) -> (f64, f64, f64) {
    let (dx, dy) = (goal[0] - start[0], goal[1] - start[1]);
    let (s, c) = start[2].sin_cos();
    (
        (c * dx + s * dy) / rho,
        (-s * dx + c * dy) / rho,
        goal[2] - start[2],
    )
}
