//! DOPRI5 in the adaptive driver (`adaptive`): its controller's constants, PI
//! control with β = 0.04 (fac = ‖e‖^0.17 · ‖e_prev‖^−0.04 / 0.9, clamped to
//! [0.1, 5]), and the HINIT estimate for order 5.
//!
//! The stepper is compiled for each n ≤ 8 (and once for any n), so that the stage
//! sums and the error norm over the states unroll.

use super::Options;
use super::adaptive::{self, Control, EmbeddedPair, Tolerances};
use super::dopri5::{Dopri5, Dopri5Options};
use super::rhs::Rhs;
use super::system::System;
use super::trajectory::{Status, Trajectory};

/// [`Dopri5`] for N = n states known at compile time (N = 0: any n).
struct Fixed<const N: usize>(Dopri5);

impl<const N: usize> EmbeddedPair for Fixed<N> {
    const CONTROL: Control = Control {
        safe: 0.9,
        beta: 0.04,
        expo1: 0.2 - 0.04 * 0.75,
        fac_max: 10.0,
        fac_min: 0.2,
        order: 5.0,
    };

    fn first_stage<S: System + ?Sized>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        t: f64,
        x: &[f64],
    ) -> Result<(), Status> {
        self.0.first_stage(|s, y, dy| rhs.eval(s, y, dy), t, x)
    }

    fn first_slope(&self) -> &[f64] {
        &self.0.k[0]
    }

    fn step<S: System + ?Sized>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<(), Status> {
        self.0
            .step_n::<N, _>(|s, y, dy| rhs.eval(s, y, dy), t, x, h)
    }

    fn error_norm(&self, x: &[f64], h: f64, rtol: f64, atol: f64) -> f64 {
        self.0.error_norm_n::<N>(x, h, rtol, atol)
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
        self.0.solution()
    }

    fn take_solution(&mut self, x: &mut Vec<f64>) {
        std::mem::swap(x, &mut self.0.y);
    }

    fn accept(&mut self) {
        self.0.accept();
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
    let dp = Dopri5::new(x0.len());
    let b = breakpoints;
    match x0.len() {
        1 => adaptive::run(Fixed::<1>(dp), rhs, x0, opts, &tol, b),
        2 => adaptive::run(Fixed::<2>(dp), rhs, x0, opts, &tol, b),
        3 => adaptive::run(Fixed::<3>(dp), rhs, x0, opts, &tol, b),
        4 => adaptive::run(Fixed::<4>(dp), rhs, x0, opts, &tol, b),
        5 => adaptive::run(Fixed::<5>(dp), rhs, x0, opts, &tol, b),
        6 => adaptive::run(Fixed::<6>(dp), rhs, x0, opts, &tol, b),
        7 => adaptive::run(Fixed::<7>(dp), rhs, x0, opts, &tol, b),
        8 => adaptive::run(Fixed::<8>(dp), rhs, x0, opts, &tol, b),
        _ => adaptive::run(Fixed::<0>(dp), rhs, x0, opts, &tol, b),
    }
}
