//! DOPRI5 in the adaptive driver (`adaptive`): its controller's constants, PI
//! control with β = 0.04 (fac = ‖e‖^0.17 · ‖e_prev‖^−0.04 / 0.9, clamped to
//! [0.1, 5]), and the HINIT estimate for order 5.
//!
//! The stepper is compiled for each n ≤ 8 with its stages in arrays `[f64; n]`
//! (and once for any n, in vectors), so that the stage sums and the error norm
//! over the states unroll and need no bounds checks.

use super::adaptive::{Control, EmbeddedPair, Tolerances};
use super::dopri5::Stages;
use super::lanes::{self, Lanes, SizedPair};
use super::options::Dopri5Options;
use super::options::Options;
use super::rhs::Rhs;
use super::system::System;
use super::trajectory::{Status, Trajectory};

/// DOPRI5's stages stored in `V` (`[f64; N]` for n = N known at compile time).
struct Fixed<V>(Stages<V>);

impl<V: Lanes> EmbeddedPair for Fixed<V> {
    const CONTROL: Control = Control::new((0.9, 0.04, 0.2 - 0.04 * 0.75), (0.2, 10.0), 5.0);

    fn first_stage<S: System + ?Sized>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        t: f64,
        x: &[f64],
    ) -> Result<(), Status> {
        self.0.first_stage(|s, y, dy| rhs.eval(s, y, dy), t, x)
    }

    fn first_slope(&self) -> &[f64] {
        self.0.first_slope()
    }

    fn step<S: System + ?Sized>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<(), Status> {
        self.0.step(|s, y, dy| rhs.eval(s, y, dy), t, x, h)
    }

    fn error_norm_squared(&self, x: &[f64], h: f64, rtol: f64, atol: f64) -> f64 {
        self.0.error_norm_squared(x, h, rtol, atol)
    }

    /// k₇ is already the slope at the end (FSAL): only the dense output's
    /// coefficients, where needed.
    fn complete<S: System + ?Sized>(
        &mut self,
        _rhs: &mut Rhs<'_, S>,
        _t: f64,
        x: &[f64],
        h: f64,
        dense_needed: bool,
    ) -> Result<(), Status> {
        if dense_needed {
            self.0.prepare_dense(x, h);
        }
        Ok(())
    }

    fn dense(&self, t: f64, h: f64, s: f64, out: &mut [f64]) {
        self.0.dense(t, h, s, out);
    }

    fn solution(&self) -> &[f64] {
        self.0.y.as_ref()
    }

    fn take_solution(&mut self, x: &mut Vec<f64>) {
        self.0.y.copy_into(x);
    }

    fn accept(&mut self) {
        self.0.accept();
    }
}

/// DOPRI5 in any storage: [`Fixed`] of each size.
struct AnySize;

impl SizedPair for AnySize {
    type Pair<V: Lanes> = Fixed<V>;
    fn new<V: Lanes>(n: usize) -> Fixed<V> {
        Fixed(Stages::new(n))
    }
}

/// Runs DOPRI5 from (t₀, x₀) to t_f.
pub(crate) fn run<S: System + ?Sized>(
    rhs: &mut Rhs<'_, S>,
    x0: &[f64],
    opts: &Options,
    o: &Dopri5Options,
    breakpoints: &[f64],
) -> Trajectory {
    let tol = Tolerances {
        rtol: o.rtol,
        atol: o.atol,
        h0: o.h0,
        h_max: o.h_max,
    };
    lanes::run::<AnySize, S>(rhs, x0, opts, &tol, breakpoints)
}
