//! Inputs u(t, x) of a simulation (m values at each time and state).
//!
//! An [`Input`] is one of: a constant; piecewise segments of given durations,
//! each with its own input evaluated in the segment's own time; a table of
//! samples (from CSV) interpolated linearly or held (zero-order hold);
//! expressions of `t` and the state names compiled into a tape; a Rust closure.
//!
//! Inputs are right-continuous: at a segment boundary or a held table time, u is
//! the value that starts there. The integrators stop at such discontinuities
//! ([`Input::breakpoints`]) and restart, so that no step straddles one; the
//! stages of a step that ends at a boundary see the value from the left
//! ([`Input::eval_left`]).

mod expression;
mod side;
mod table;

pub use expression::{ExpressionInput, InputError};
pub use table::{Interpolation, Table, TableError};

pub(crate) use side::Side;
use std::fmt;
use std::sync::Arc;

/// A closure u = f(t, x) writing m values into its third argument.
pub type InputFn = Arc<dyn Fn(f64, &[f64], &mut [f64]) + Send + Sync>;

/// An input signal u(t, x) ∈ ℝᵐ.
///
/// `Clone` is cheap (closures and tapes are shared); each clone has its own
/// scratch space, so a batch clones the input once per run.
///
/// ```
/// use kinodyn::sim::Input;
/// let mut u = Input::closure(1, |t, x: &[f64], u: &mut [f64]| u[0] = t * x[0]);
/// let mut out = [0.0];
/// u.eval(2.0, &[3.0], &mut out);
/// assert_eq!(out, [6.0]);
/// ```
#[derive(Clone)]
pub enum Input {
    /// u(t, x) = c.
    Constant(Vec<f64>),
    /// Segments of given durations, each evaluated in its own time.
    Piecewise(Piecewise),
    /// Samples u(tᵢ) = uᵢ, interpolated.
    Table(Table),
    /// Expressions of t and the state names.
    Expression(ExpressionInput),
    /// A Rust closure and its number of outputs m.
    Closure(InputFn, usize),
}

impl Input {
    /// The input u = f(t, x) of a closure with m outputs.
    pub fn closure(m: usize, f: impl Fn(f64, &[f64], &mut [f64]) + Send + Sync + 'static) -> Self {
        Input::Closure(Arc::new(f), m)
    }

    /// The constant input u = c.
    pub fn constant(c: &[f64]) -> Self {
        Input::Constant(c.to_vec())
    }

    /// m, the number of values.
    pub fn len(&self) -> usize {
        match self {
            Input::Constant(c) => c.len(),
            Input::Piecewise(p) => p.len(),
            Input::Table(tab) => tab.len(),
            Input::Expression(e) => e.len(),
            Input::Closure(_, m) => *m,
        }
    }

    /// Whether the input has no values (m = 0, a system without inputs).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The numbers of state values the expressions of this input read (one
    /// entry per [`ExpressionInput`], also inside piecewise segments); a
    /// simulation requires each to be the system's n.
    pub fn expression_state_counts(&self) -> Vec<usize> {
        match self {
            Input::Expression(e) => vec![e.n_states()],
            Input::Piecewise(p) => p
                .segments()
                .iter()
                .flat_map(|s| s.input.expression_state_counts())
                .collect(),
            Input::Constant(_) | Input::Table(_) | Input::Closure(..) => Vec::new(),
        }
    }

    /// u = u(t, x), the right-continuous value at t (`u` has length m).
    ///
    /// # Panics
    /// If `u` does not have m values, or an expression input is evaluated at an
    /// `x` whose length differs from its number of state names
    /// ([`expression_state_counts`](Input::expression_state_counts)):
    /// programmer misuse, which [`simulate`](super::simulate) rules out with a
    /// [`SimError`](super::SimError) before a run.
    pub fn eval(&mut self, t: f64, x: &[f64], u: &mut [f64]) {
        self.eval_side(t, x, u, Side::Right);
    }

    /// u = lim u(s, x) as s → t from below: the value of the segment or table
    /// interval that ends at t (equal to [`eval`](Input::eval) where u is
    /// continuous in t).
    ///
    /// # Panics
    /// As [`eval`](Input::eval).
    pub fn eval_left(&mut self, t: f64, x: &[f64], u: &mut [f64]) {
        self.eval_side(t, x, u, Side::Left);
    }

    pub(crate) fn eval_side(&mut self, t: f64, x: &[f64], u: &mut [f64], side: Side) {
        match self {
            Input::Constant(c) => u.copy_from_slice(c),
            Input::Piecewise(p) => p.eval(t, x, u, side),
            Input::Table(tab) => tab.eval(t, u, side),
            Input::Expression(e) => e.eval(t, x, u),
            Input::Closure(f, _) => f(t, x, u),
        }
    }

    /// The times in the open interval (t0, tf) at which u may jump or kink
    /// (segment boundaries, table times), sorted.
    pub fn breakpoints(&self, t0: f64, tf: f64) -> Vec<f64> {
        let mut b = match self {
            Input::Piecewise(p) => p.breakpoints(t0, tf),
            Input::Table(tab) => tab.times().to_vec(),
            _ => Vec::new(),
        };
        b.retain(|&s| s > t0 && s < tf);
        b.sort_by(f64::total_cmp);
        b.dedup();
        b
    }
}

impl fmt::Debug for Input {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Input::Constant(c) => f.debug_tuple("Constant").field(c).finish(),
            Input::Piecewise(p) => f.debug_tuple("Piecewise").field(p).finish(),
            Input::Table(t) => f.debug_tuple("Table").field(t).finish(),
            Input::Expression(e) => f.debug_tuple("Expression").field(e).finish(),
            Input::Closure(_, m) => write!(f, "Closure(m = {m})"),
        }
    }
}

// Piecewise inputs: segments of given durations, each with its own input evaluated
// in the segment's own time τ = t − (start of the segment). A segment holds an
// [`Input`], so the two types live together.

/// One segment: `input` is applied for `duration` seconds, at local time τ.
#[derive(Clone, Debug)]
pub struct Segment {
    /// Length of the segment (s), > 0.
    pub duration: f64,
    /// The input during the segment, evaluated at τ ∈ [0, duration).
    pub input: Input,
}

/// Segments one after another from a start time.
///
/// Segment k covers [sₖ, sₖ + durationₖ) with s₀ = `start`. Before `start` the first
/// segment applies (at τ < 0); past the end the last segment continues (τ beyond
/// its duration).
///
/// ```
/// use kinodyn::sim::{Input, Piecewise, Segment};
/// let p = Piecewise::new(0.0, vec![
///     Segment { duration: 1.0, input: Input::constant(&[1.0]) },
///     Segment { duration: 2.0, input: Input::closure(1, |tau, _x: &[f64], u: &mut [f64]| u[0] = tau) },
/// ]);
/// let mut u = Input::Piecewise(p);
/// let mut out = [0.0];
/// u.eval(0.5, &[], &mut out);
/// assert_eq!(out, [1.0]);
/// u.eval(2.5, &[], &mut out); // τ = 1.5 in the second segment
/// assert_eq!(out, [1.5]);
/// assert_eq!(u.breakpoints(0.0, 10.0), vec![1.0]);
/// ```
#[derive(Clone, Debug)]
pub struct Piecewise {
    start: f64,
    segments: Vec<Segment>,
    /// Start time of each segment.
    starts: Vec<f64>,
}

impl Piecewise {
    /// The segments in order, the first starting at `start` (s).
    ///
    /// # Panics
    /// If there are no segments, a duration is not positive and finite, or the
    /// segments have different numbers of values (programmer misuse: check user
    /// input before).
    pub fn new(start: f64, segments: Vec<Segment>) -> Self {
        assert!(!segments.is_empty(), "piecewise input without segments");
        let m = segments[0].input.len();
        let mut starts = Vec::with_capacity(segments.len());
        let mut s = start;
        for seg in &segments {
            assert!(
                seg.duration.is_finite() && seg.duration > 0.0,
                "segment duration must be positive, got {}",
                seg.duration
            );
            assert_eq!(seg.input.len(), m, "segments of different input counts");
            starts.push(s);
            s += seg.duration;
        }
        Piecewise {
            start,
            segments,
            starts,
        }
    }

    /// m, the number of values.
    pub fn len(&self) -> usize {
        self.segments[0].input.len()
    }

    /// Whether m = 0.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The time at which the first segment starts (s).
    pub fn start(&self) -> f64 {
        self.start
    }

    /// The segments.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The time at which the last segment ends (s).
    pub fn end(&self) -> f64 {
        self.starts[self.starts.len() - 1] + self.segments[self.segments.len() - 1].duration
    }

    /// Index of the segment at t: the k with sₖ ≤ t < sₖ₊₁ (Right) or
    /// sₖ < t ≤ sₖ₊₁ (Left).
    fn locate(&self, t: f64, side: Side) -> usize {
        let n = match side {
            Side::Right => self.starts.partition_point(|&s| s <= t),
            Side::Left => self.starts.partition_point(|&s| s < t),
        };
        n.saturating_sub(1)
    }

    pub(super) fn eval(&mut self, t: f64, x: &[f64], u: &mut [f64], side: Side) {
        let k = self.locate(t, side);
        let tau = t - self.starts[k];
        self.segments[k].input.eval_side(tau, x, u, side);
    }

    pub(super) fn breakpoints(&self, t0: f64, tf: f64) -> Vec<f64> {
        let mut b: Vec<f64> = self.starts[1..].to_vec();
        let last = self.segments.len() - 1;
        for (k, (seg, &s)) in self.segments.iter().zip(&self.starts).enumerate() {
            // the last segment continues past its duration
            let end = if k == last {
                f64::INFINITY
            } else {
                s + seg.duration
            };
            b.extend(
                seg.input
                    .breakpoints(t0 - s, tf - s)
                    .into_iter()
                    .map(|tau| tau + s)
                    .filter(|&t| t < end),
            );
        }
        b
    }
}
