//! Input bounds met by time-scaling: a driftless system q̇ = G(q)v follows the same
//! path under v(t) over [0, T] and under s·v(st) over [0, T/s] (s > 0), at s times
//! the speed. With bounds |wᵢ| ≤ βᵢ on linear combinations w = M v of the inputs
//! (a vehicle's speed and turning rate, w = T v), the plan's peaks pᵢ = max_t |wᵢ(t)|
//! are measured on a grid of [`GRID`] points per segment, and
//! s = minᵢ βᵢ/pᵢ / (1 + [`GRID_MARGIN`]): the plan then runs as fast as the bounds
//! allow, and the margin covers the peaks between grid points (the relative error of a
//! grid maximum of a smooth input is about (πk/GRID)²/2 for k oscillations in the
//! segment). Coordinate bounds (a car's steering angle) are unchanged by
//! time-scaling: the path is the same.

use super::PlanError;
use super::input_text::time_scaled;
use super::segment::{Plan, Segment, SegmentInputs};
use super::simulate_plan::segment_input;

/// Grid points per segment where the peaks are measured.
pub const GRID: usize = 4096;

/// The relative margin kept below the bounds.
pub const GRID_MARGIN: f64 = 1e-4;

/// Bounds |wᵢ| ≤ βᵢ on w = M v.
#[derive(Debug, Clone, PartialEq)]
pub struct InputBounds {
    /// The rows of M (each m entries).
    pub rows: Vec<Vec<f64>>,
    /// βᵢ > 0, one per row (infinite: unbounded).
    pub limits: Vec<f64>,
}

/// The peaks max_t |(M v(t))ᵢ| of the plan on the grid, one per row of M; `n` is the
/// number of coordinates of the system (the expressions read none).
pub fn peaks(plan: &Plan, rows: &[Vec<f64>], n: usize) -> Result<Vec<f64>, PlanError> {
    let mut peak = vec![0.0_f64; rows.len()];
    let x = vec![0.0; n];
    for (k, seg) in plan.segments.iter().enumerate() {
        let m = seg.inputs.len();
        let mut input = segment_input(k, &seg.inputs, n)?;
        let mut u = vec![0.0; m];
        let points = match seg.inputs {
            SegmentInputs::Constant(_) => 1,
            SegmentInputs::Expressions(_) => GRID,
        };
        for i in 0..=points {
            input.eval(seg.duration * i as f64 / points as f64, &x, &mut u);
            for (p, row) in peak.iter_mut().zip(rows) {
                let w: f64 = row.iter().zip(&u).map(|(a, b)| a * b).sum();
                *p = p.max(w.abs());
            }
        }
    }
    Ok(peak)
}

/// The plan at s times the speed: constants times s, expressions u(t) as s·u(st),
/// durations divided by s.
pub fn time_scale(plan: &Plan, s: f64) -> Result<Plan, PlanError> {
    let mut segments = Vec::with_capacity(plan.segments.len());
    for (k, seg) in plan.segments.iter().enumerate() {
        let inputs = match &seg.inputs {
            SegmentInputs::Constant(u) => {
                SegmentInputs::Constant(u.iter().map(|x| x * s).collect())
            }
            SegmentInputs::Expressions(u) => SegmentInputs::Expressions(
                u.iter()
                    .enumerate()
                    .map(|(i, e)| {
                        time_scaled(e, s).map_err(|source| PlanError::Expression {
                            segment: k,
                            input: i,
                            source,
                        })
                    })
                    .collect::<Result<_, _>>()?,
            ),
        };
        segments.push(Segment {
            inputs,
            duration: seg.duration / s,
        });
    }
    Ok(Plan { segments })
}

/// The speed factor s that brings the plan's peaks within the bounds (module docs);
/// 1 for a plan without motion or without finite bounds.
pub fn speed_factor(plan: &Plan, bounds: &InputBounds, n: usize) -> Result<f64, PlanError> {
    let peak = peaks(plan, &bounds.rows, n)?;
    let s = peak
        .iter()
        .zip(&bounds.limits)
        .filter(|(p, b)| **p > 0.0 && b.is_finite())
        .map(|(p, b)| b / p)
        .fold(f64::INFINITY, f64::min);
    Ok(if s.is_finite() {
        s / (1.0 + GRID_MARGIN)
    } else {
        1.0
    })
}
