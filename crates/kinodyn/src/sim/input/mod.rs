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
mod piecewise;
mod table;

pub use expression::{ExpressionInput, InputError};
pub use piecewise::{Piecewise, Segment};
pub use table::{Interpolation, Table, TableError};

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

/// Which one-sided value of a discontinuous input is meant.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Side {
    /// The limit from below.
    Left,
    /// The value at t (limit from above).
    Right,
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
