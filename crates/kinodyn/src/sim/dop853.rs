//! DOP853: Dormand & Prince's explicit Runge–Kutta method of order 8 with
//! adaptive step, as in Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.5–6, and
//! Hairer's code DOP853 (coefficients in `dop853_tableau`).
//!
//! - Twelve stages k₁ … k₁₂ make the step; the eighth-order solution
//!   x̂ = x + h Σ bⱼkⱼ is propagated. k₁₃ = f(t + h, x̂) is evaluated once the step
//!   is accepted and is the next step's k₁ (FSAL): 11 evaluations per step
//!   attempted, 1 more per step accepted.
//! - Error: two embedded estimates, e₅ = h Σ ERⱼkⱼ (fifth order) and
//!   e₃ = h (Σ bⱼkⱼ − b̂₁k₁ − b̂₉k₉ − b̂₁₂k₁₂) (third order), combined as
//!   ‖e‖ = |h| · E₅ / √(n (E₅ + 0.01 E₃)), with E₅ = Σᵢ (e₅ᵢ/(h scᵢ))²,
//!   E₃ = Σᵢ (e₃ᵢ/(h scᵢ))², scᵢ = atol + rtol·max(|xᵢ|, |x̂ᵢ|) (the denominator
//!   taken as n where it is 0). Where e₃ dominates, ‖e‖ ≈ 10‖e₅‖²/‖e₃‖ = O(h⁸).
//! - A step is accepted where ‖e‖ ≤ 1. The next step is h / fac with
//!   fac = clamp(‖e‖^expo₁ / ‖e_prev‖^β / 0.9, 1/6, 1/0.333), expo₁ = 1/8 − 0.2β,
//!   β = 0 (DOP853's default: no PI stabilisation, so expo₁ = 1/8); not larger
//!   than the rejected step after a rejection. A rejected step is retried with
//!   h / min(1/0.333, ‖e‖^expo₁/0.9). The powers come from fast base-2
//!   logarithms and exponentials (`step_factor`), as in DOPRI5.
//! - The initial step from Hairer's HINIT estimate for order 8 unless given.
//! - Dense output: the seventh-order continuous extension of DOP853 (CONTD8),
//!   which costs three more evaluations (stages 14–16) at each accepted step where
//!   it is needed (output on a grid, event location), none otherwise.
//!
//! Failures as in [`dopri5`](super::dopri5): the run ends with `step_underflow`
//! where h < 10⁻¹⁴·max(|t|, |t_f − t₀|). A stage that is NaN or infinite, or
//! where the system fails (a singular mass matrix), rejects the step (h /= 4),
//! the FSAL stage k₁₃ and the dense output's stages included; if the step then
//! underflows, the run ends with that stage's status (`non_finite`,
//! `singular_mass_matrix`). The run stops at each input breakpoint and restarts
//! there (a new first stage).

use super::Options;
use super::adaptive::{self, Control, EmbeddedPair, Tolerances};
use super::dop853_tableau::{A, B, BHH, C, D, ER};
use super::rhs::Rhs;
use super::system::System;
use super::trajectory::{Status, Trajectory};

/// Tolerances and step limits of DOP853 (the fields of
/// [`Dopri5Options`](super::Dopri5Options), in a type of its own so that a
/// method's options name the method).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dop853Options {
    /// Relative tolerance (> 0).
    pub rtol: f64,
    /// Absolute tolerance (> 0), in the units of each state.
    pub atol: f64,
    /// Initial step (s); estimated (HINIT) when `None`.
    pub h0: Option<f64>,
    /// Largest step (s); t_f − t₀ when `None`.
    pub h_max: Option<f64>,
}

impl Default for Dop853Options {
    /// rtol = 1e-6, atol = 1e-9 (as DOPRI5's).
    fn default() -> Self {
        Dop853Options {
            rtol: 1e-6,
            atol: 1e-9,
            h0: None,
            h_max: None,
        }
    }
}

/// The stages of one DOP853 step for n states, with the step's solution, error
/// estimate and dense output (allocated once per run).
#[derive(Clone, Debug)]
pub struct Dop853 {
    /// k₁ … k₁₆ (index s − 1).
    k: [Vec<f64>; 16],
    tmp: Vec<f64>,
    /// Σ bⱼkⱼ, the step's mean slope.
    incr: Vec<f64>,
    y: Vec<f64>,
    cont: [Vec<f64>; 8],
}

/// out = x + h Σⱼ aⱼ kⱼ over the (j, aⱼ) of `row`.
#[inline]
fn combine(x: &[f64], h: f64, row: &[(usize, f64)], k: &[Vec<f64>], out: &mut [f64]) {
    out.copy_from_slice(x);
    for &(j, a) in row {
        let ha = h * a;
        for (o, kj) in out.iter_mut().zip(&k[j]) {
            *o += ha * kj;
        }
    }
}

impl Dop853 {
    /// Work space for n states.
    pub fn new(n: usize) -> Self {
        Dop853 {
            k: std::array::from_fn(|_| vec![0.0; n]),
            tmp: vec![0.0; n],
            incr: vec![0.0; n],
            y: vec![0.0; n],
            cont: std::array::from_fn(|_| vec![0.0; n]),
        }
    }

    /// k₁ = f(t, x), the first stage (needed before the first [`step`](Dop853::step)
    /// and after a restart).
    pub fn first_stage<E>(
        &mut self,
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        x: &[f64],
    ) -> Result<(), E> {
        f(t, x, &mut self.k[0])
    }

    /// The stages k₂ … k₁₂ of the step h from (t, x), given k₁ = f(t, x), and the
    /// eighth-order solution x̂ = x + h Σ bⱼkⱼ ([`solution`](Dop853::solution)).
    /// Fails with f's first error.
    ///
    /// ```
    /// use kinodyn::sim::Dop853;
    /// // ẋ = x from x(0) = 1: the step's error against e^h is O(h⁹)
    /// let f = |_t: f64, x: &[f64], dx: &mut [f64]| { dx[0] = x[0]; Ok::<(), ()>(()) };
    /// let mut dp = Dop853::new(1);
    /// dp.first_stage(f, 0.0, &[1.0]).unwrap();
    /// dp.step(f, 0.0, &[1.0], 0.1).unwrap();
    /// assert!((dp.solution()[0] - 0.1f64.exp()).abs() < 1e-14);
    /// ```
    pub fn step<E>(
        &mut self,
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<(), E> {
        for s in 1..12 {
            combine(x, h, A[s], &self.k, &mut self.tmp);
            f(t + C[s] * h, &self.tmp, &mut self.k[s])?;
        }
        self.incr.fill(0.0);
        for &(j, b) in B {
            for (o, kj) in self.incr.iter_mut().zip(&self.k[j]) {
                *o += b * kj;
            }
        }
        for i in 0..x.len() {
            self.y[i] = x[i] + h * self.incr[i];
        }
        Ok(())
    }

    /// k₁₃ = f(t + h, x̂), the slope at the end of the accepted step h from t:
    /// needed by [`prepare_dense`](Dop853::prepare_dense) and
    /// [`accept`](Dop853::accept). Fails with f's error.
    pub fn last_stage<E>(
        &mut self,
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        h: f64,
    ) -> Result<(), E> {
        f(t + h, &self.y, &mut self.k[12])
    }

    /// The eighth-order solution x̂ of the last step.
    pub fn solution(&self) -> &[f64] {
        &self.y
    }

    /// ‖e‖ = |h| E₅ / √(n (E₅ + 0.01 E₃)) of the last step h from x (dimensionless;
    /// the step is accepted where ‖e‖ ≤ 1), with E₅ = Σᵢ (Σⱼ ERⱼkⱼᵢ / scᵢ)²,
    /// E₃ = Σᵢ ((Σⱼ bⱼkⱼᵢ − b̂₁k₁ᵢ − b̂₉k₉ᵢ − b̂₁₂k₁₂ᵢ) / scᵢ)² and
    /// scᵢ = atol + rtol·max(|xᵢ|, |x̂ᵢ|); the denominator is n where
    /// E₅ + 0.01 E₃ = 0. Non-finite if a value overflowed.
    pub fn error_norm(&self, x: &[f64], h: f64, rtol: f64, atol: f64) -> f64 {
        let k = &self.k;
        let (mut err5, mut err3) = (0.0, 0.0);
        for i in 0..x.len() {
            let sc = atol + rtol * x[i].abs().max(self.y[i].abs());
            let e3 = self.incr[i] - BHH.iter().map(|&(j, b)| b * k[j][i]).sum::<f64>();
            let e5: f64 = ER.iter().map(|&(j, e)| e * k[j][i]).sum();
            err3 += (e3 / sc) * (e3 / sc);
            err5 += (e5 / sc) * (e5 / sc);
        }
        let deno = err5 + 0.01 * err3;
        let deno = if deno > 0.0 { deno } else { 1.0 };
        h.abs() * err5 * (1.0 / (x.len().max(1) as f64 * deno)).sqrt()
    }

    /// Prepares the dense output of the accepted step h from (t, x), after
    /// [`last_stage`](Dop853::last_stage) and before [`accept`](Dop853::accept):
    /// the stages k₁₄, k₁₅, k₁₆ (three evaluations of f) and the coefficients
    /// c₀ … c₇ of [`dense`](Dop853::dense). Fails with f's first error.
    pub fn prepare_dense<E>(
        &mut self,
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<(), E> {
        for s in 13..16 {
            combine(x, h, A[s], &self.k, &mut self.tmp);
            f(t + C[s] * h, &self.tmp, &mut self.k[s])?;
        }
        let k = &self.k;
        let [c0, c1, c2, c3, rest @ ..] = &mut self.cont;
        for i in 0..x.len() {
            let dy = self.y[i] - x[i];
            let bspl = h * k[0][i] - dy;
            c0[i] = x[i];
            c1[i] = dy;
            c2[i] = bspl;
            c3[i] = dy - h * k[12][i] - bspl;
        }
        for (c, row) in rest.iter_mut().zip(D) {
            c.fill(0.0);
            for &(j, d) in row {
                let hd = h * d;
                for (o, kj) in c.iter_mut().zip(&k[j]) {
                    *o += hd * kj;
                }
            }
        }
        Ok(())
    }

    /// out = x̃(t + θh), the seventh-order continuous extension of the step at
    /// θ = (s − t)/h ∈ [0, 1] (DOP853's CONTD8):
    /// x̃ = c₀ + θ(c₁ + (1−θ)(c₂ + θ(c₃ + (1−θ)(c₄ + θ(c₅ + (1−θ)(c₆ + θc₇)))))).
    pub fn dense(&self, t: f64, h: f64, s: f64, out: &mut [f64]) {
        let th = (s - t) / h;
        let th1 = 1.0 - th;
        let [c0, c1, c2, c3, c4, c5, c6, c7] = &self.cont;
        for i in 0..out.len() {
            let conv = c4[i] + th * (c5[i] + th1 * (c6[i] + th * c7[i]));
            out[i] = c0[i] + th * (c1[i] + th1 * (c2[i] + th * (c3[i] + th1 * conv)));
        }
    }

    /// Makes k₁₃ the next step's k₁ (first same as last).
    pub fn accept(&mut self) {
        self.k.swap(0, 12);
    }
}

impl EmbeddedPair for Dop853 {
    /// β = 0 (no PI stabilisation), expo₁ = 1/8, fac clamped to [1/6, 1/0.333].
    const CONTROL: Control = Control {
        safe: 0.9,
        beta: 0.0,
        expo1: 1.0 / 8.0,
        fac_max: 6.0,
        fac_min: 0.333,
        order: 8.0,
    };

    fn first_stage<S: System + ?Sized>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        t: f64,
        x: &[f64],
    ) -> Result<(), Status> {
        Dop853::first_stage(self, |s, y, dy| rhs.eval(s, y, dy), t, x)
    }

    fn first_slope(&self) -> &[f64] {
        &self.k[0]
    }

    fn step<S: System + ?Sized>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<(), Status> {
        Dop853::step(self, |s, y, dy| rhs.eval(s, y, dy), t, x, h)
    }

    fn error_norm(&self, x: &[f64], h: f64, rtol: f64, atol: f64) -> f64 {
        Dop853::error_norm(self, x, h, rtol, atol)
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
        self.last_stage(|s, y, dy| rhs.eval(s, y, dy), t, h)?;
        if dense_needed {
            self.prepare_dense(|s, y, dy| rhs.eval(s, y, dy), t, x, h)?;
        }
        Ok(())
    }

    fn dense(&self, t: f64, h: f64, s: f64, out: &mut [f64]) {
        Dop853::dense(self, t, h, s, out);
    }

    fn solution(&self) -> &[f64] {
        Dop853::solution(self)
    }

    fn take_solution(&mut self, x: &mut Vec<f64>) {
        std::mem::swap(x, &mut self.y);
    }

    fn accept(&mut self) {
        Dop853::accept(self);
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
    adaptive::run(Dop853::new(x0.len()), rhs, x0, opts, &tol, breakpoints)
}
