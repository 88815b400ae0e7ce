//! Events: stop a simulation where a condition g(t, x) crosses zero.
//!
//! After each accepted step [tₖ, tₖ₊₁] the sign of g at the step's ends is
//! compared; on a crossing, the time is located by Brent's method on the
//! integrator's dense output x̃(t) (the 4th-order continuous extension for
//! DOPRI5, the 7th-order one for DOP853, the cubic Hermite interpolant for RK4),
//! to within the event's tolerance in t. A zero of g at the initial time is not
//! an event. An event between two steps where g touches zero without changing
//! sign is missed.

use super::brent::brent;
use std::fmt;
use std::sync::Arc;

/// g(t, x), shared.
type Condition = Arc<dyn Fn(f64, &[f64]) -> f64 + Send + Sync>;

/// Which crossings of zero count.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// g goes from negative to zero or positive.
    Rising,
    /// g goes from positive to zero or negative.
    Falling,
    /// Either way.
    Either,
}

/// The condition g(t, x) = 0 that ends a run with status `event`.
///
/// ```
/// use kinodyn::sim::{Direction, Event};
/// // a falling body x = (height, vertical velocity) hits the ground
/// let ground = Event::new(|_t, x: &[f64]| x[0], Direction::Falling);
/// assert_eq!(ground.g(0.0, &[2.0, -1.0]), 2.0);
/// ```
#[derive(Clone)]
pub struct Event {
    g: Condition,
    /// Which crossings count.
    pub direction: Direction,
    /// Tolerance of the located time (s) (default 1e-12).
    pub tolerance: f64,
}

impl Event {
    /// The event g(t, x) = 0 crossed in `direction`, located to 1e-12 s.
    pub fn new(
        g: impl Fn(f64, &[f64]) -> f64 + Send + Sync + 'static,
        direction: Direction,
    ) -> Self {
        Event {
            g: Arc::new(g),
            direction,
            tolerance: 1e-12,
        }
    }

    /// The event with another tolerance on the located time (s).
    pub fn with_tolerance(mut self, tol: f64) -> Self {
        self.tolerance = tol;
        self
    }

    /// g(t, x).
    pub fn g(&self, t: f64, x: &[f64]) -> f64 {
        (self.g)(t, x)
    }
}

impl fmt::Debug for Event {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Event")
            .field("direction", &self.direction)
            .field("tolerance", &self.tolerance)
            .finish_non_exhaustive()
    }
}

/// The sign of g watched along a run.
pub(crate) struct Watch<'a> {
    event: &'a Event,
    /// g at the end of the last accepted step.
    g_prev: f64,
    /// The sign (±1) of the last non-zero value of g, 0 before any.
    sign: f64,
    buf: Vec<f64>,
}

impl<'a> Watch<'a> {
    pub(crate) fn new(event: &'a Event, t0: f64, x0: &[f64]) -> Self {
        let g0 = event.g(t0, x0);
        Watch {
            event,
            g_prev: g0,
            sign: sign(g0),
            buf: vec![0.0; x0.len()],
        }
    }

    /// After the step [t_old, t_new] ending at x_new: the event time, if g
    /// crossed zero in the step. `dense(s, x)` writes x̃(s) for s in the step.
    pub(crate) fn check(
        &mut self,
        t_old: f64,
        t_new: f64,
        x_new: &[f64],
        mut dense: impl FnMut(f64, &mut [f64]),
    ) -> Option<f64> {
        let g_new = self.event.g(t_new, x_new);
        let s_new = sign(g_new);
        let crossed = self.sign != 0.0
            && s_new != self.sign
            && match self.event.direction {
                Direction::Rising => self.sign < 0.0,
                Direction::Falling => self.sign > 0.0,
                Direction::Either => true,
            };
        let g_old = self.g_prev;
        self.g_prev = g_new;
        if s_new != 0.0 {
            self.sign = s_new;
        }
        if !crossed {
            return None;
        }
        if g_new == 0.0 || g_old == 0.0 {
            return Some(if g_new == 0.0 { t_new } else { t_old });
        }
        let event = self.event;
        let buf = &mut self.buf;
        let root = brent(
            |s| {
                dense(s, buf);
                event.g(s, buf)
            },
            t_old,
            t_new,
            g_old,
            g_new,
            event.tolerance,
        );
        Some(root.clamp(t_old, t_new))
    }
}

fn sign(g: f64) -> f64 {
    if g > 0.0 {
        1.0
    } else if g < 0.0 {
        -1.0
    } else {
        0.0
    }
}
