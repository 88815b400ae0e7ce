//! Machine code standing in for a tape's interpreter.
//!
//! A [`Tape`](super::Tape) may carry a [`NativeCode`]: the same program compiled to
//! machine code (by a JIT outside this crate, which sees the tape through
//! [`Tape::instructions`](super::Tape::instructions),
//! [`Tape::constants`](super::Tape::constants) and
//! [`Tape::output_registers`](super::Tape::output_registers)). An `f64` evaluation
//! of such a tape calls it instead of running the interpreter; evaluation in any
//! other [`Scalar`](super::Scalar) (f32, dual numbers) runs the interpreter as
//! before. The code must compute what the interpreter computes, bit for bit: the
//! same operations in the same order, the same kernels for the functions.

use std::fmt;

/// A tape's program as machine code: out = f(x, y) in `f64`.
pub trait NativeCode: Send + Sync + fmt::Debug {
    /// out = f(x, y): the tape's outputs with its inputs given in two parts, `x`
    /// the first `x.len()` of them and `y` the rest, as
    /// [`Tape::eval_split`](super::Tape::eval_split).
    ///
    /// # Panics
    /// If `x.len() + y.len()` is not the tape's number of inputs or `out` does not
    /// have one slot per output (the caller checks; an implementation checks again).
    fn eval_split(&self, x: &[f64], y: &[f64], out: &mut [f64]);
}
