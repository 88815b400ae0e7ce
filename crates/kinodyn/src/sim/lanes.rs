//! The storage of an embedded pair's stages, by the number of states n: arrays
//! `[f64; n]` for n ≤ 8, known at compile time so that the loops over the states
//! unroll and need no bounds checks, and vectors above.

use super::adaptive::{self, EmbeddedPair, Tolerances};
use super::options::Options;
use super::rhs::Rhs;
use super::system::System;
use super::trajectory::Trajectory;

/// The n values of one stage, solution or dense-output coefficient: a
/// `Vec<f64>` for any n, or `[f64; N]` where n = N is known at compile time.
pub(super) trait Lanes: AsRef<[f64]> + AsMut<[f64]> + Clone {
    /// n zeros.
    fn zeros(n: usize) -> Self;
    /// Copies the n values into `out[..n]` (a few moves where n is a constant,
    /// rather than a call to `memcpy`).
    fn copy_into(&self, out: &mut [f64]);
}

impl Lanes for Vec<f64> {
    fn zeros(n: usize) -> Self {
        vec![0.0; n]
    }
    fn copy_into(&self, out: &mut [f64]) {
        out[..self.len()].copy_from_slice(self);
    }
}

impl<const N: usize> Lanes for [f64; N] {
    fn zeros(n: usize) -> Self {
        debug_assert_eq!(n, N);
        [0.0; N]
    }
    #[inline]
    fn copy_into(&self, out: &mut [f64]) {
        out[..N].copy_from_slice(self);
    }
}

/// An embedded pair whose stages can be stored in any [`Lanes`].
pub(super) trait SizedPair {
    /// The pair with its stages in `V`.
    type Pair<V: Lanes>: EmbeddedPair;
    /// Work space for n states.
    fn new<V: Lanes>(n: usize) -> Self::Pair<V>;
}

/// Runs the pair `P` in the adaptive driver with its stages in `[f64; n]` for
/// n ≤ 8, in vectors above.
pub(super) fn run<P: SizedPair, S: System + ?Sized>(
    rhs: &mut Rhs<'_, S>,
    x0: &[f64],
    opts: &Options,
    tol: &Tolerances,
    b: &[f64],
) -> Trajectory {
    let n = x0.len();
    match n {
        1 => adaptive::run(P::new::<[f64; 1]>(n), rhs, x0, opts, tol, b),
        2 => adaptive::run(P::new::<[f64; 2]>(n), rhs, x0, opts, tol, b),
        3 => adaptive::run(P::new::<[f64; 3]>(n), rhs, x0, opts, tol, b),
        4 => adaptive::run(P::new::<[f64; 4]>(n), rhs, x0, opts, tol, b),
        5 => adaptive::run(P::new::<[f64; 5]>(n), rhs, x0, opts, tol, b),
        6 => adaptive::run(P::new::<[f64; 6]>(n), rhs, x0, opts, tol, b),
        7 => adaptive::run(P::new::<[f64; 7]>(n), rhs, x0, opts, tol, b),
        8 => adaptive::run(P::new::<[f64; 8]>(n), rhs, x0, opts, tol, b),
        _ => adaptive::run(P::new::<Vec<f64>>(n), rhs, x0, opts, tol, b),
    }
}
