//! DOP853 in the adaptive driver (`adaptive`): its controller's constants
//! (β = 0, expo₁ = 1/8, fac clamped to [1/6, 1/0.333]) and the HINIT estimate
//! for order 8.
//!
//! The stepper is compiled for each n ≤ 8 with its stages in arrays `[f64; n]`
//! (and once for any n, in vectors), as DOPRI5's.

use super::adaptive::{Control, EmbeddedPair, Tolerances};
use super::dop853::Stages;
use super::lanes::{self, Lanes, SizedPair};
use super::options::Dop853Options;
use super::options::Options;
use super::rhs::Rhs;
use super::system::System;
use super::trajectory::{Status, Trajectory};

/// DOP853's stages stored in `V` (`[f64; N]` for n = N known at compile time).
struct Fixed<V>(Stages<V>);

impl<V: Lanes> EmbeddedPair for Fixed<V> {
    /// β = 0 (no PI stabilisation), expo₁ = 1/8, fac clamped to [1/6, 1/0.333].
    const CONTROL: Control = Control::new((0.9, 0.0, 1.0 / 8.0), (0.333, 6.0), 8.0);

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

    /// The slope at the end (k₁₃), and the dense output's stages where needed.
    fn complete<S: System + ?Sized>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        t: f64,
        x: &[f64],
        h: f64,
        dense_needed: bool,
    ) -> Result<(), Status> {
        self.0.last_stage(|s, y, dy| rhs.eval(s, y, dy), t, h)?;
        if dense_needed {
            self.0
                .prepare_dense(|s, y, dy| rhs.eval(s, y, dy), t, x, h)?;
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

/// DOP853 in any storage: [`Fixed`] of each size.
struct AnySize;

impl SizedPair for AnySize {
    type Pair<V: Lanes> = Fixed<V>;
    fn new<V: Lanes>(n: usize) -> Fixed<V> {
        Fixed(Stages::new(n))
    }
}

/// Runs DOP853 from (t₀, x₀) to t_f.
pub(crate) fn run<S: System + ?Sized>(
    rhs: &mut Rhs<'_, S>,
    x0: &[f64],
    opts: &Options,
    o: &Dop853Options,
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
