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
//!   h / min(1/0.333, ‖e‖^expo₁/0.9). The powers come from tables for the
//!   fixed exponent (`step_factor`), as in DOPRI5.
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
//! `singular_mass_matrix`), or `non_finite` where a step of the smallest length
//! would carry the recorded values beyond the doubles. The run stops at each input breakpoint and restarts
//! there (a new first stage).

use super::dop853_tableau::{A, B, BHH, C, D, ER};
use super::lanes::Lanes;

/// The stages of one DOP853 step for n states, with the step's solution, error
/// estimate and dense output (allocated once per run).
#[derive(Clone, Debug)]
pub struct Dop853(Stages<Vec<f64>>);

impl Dop853 {
    /// Work space for n states.
    pub fn new(n: usize) -> Self {
        Dop853(Stages::new(n))
    }

    /// k₁ = f(t, x), the first stage (needed before the first [`step`](Dop853::step)
    /// and after a restart).
    pub fn first_stage<E>(
        &mut self,
        f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        x: &[f64],
    ) -> Result<(), E> {
        self.0.first_stage(f, t, x)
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
        f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<(), E> {
        self.0.step(f, t, x, h)
    }

    /// k₁₃ = f(t + h, x̂), the slope at the end of the accepted step h from t:
    /// needed by [`prepare_dense`](Dop853::prepare_dense) and
    /// [`accept`](Dop853::accept). Fails with f's error.
    pub fn last_stage<E>(
        &mut self,
        f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        h: f64,
    ) -> Result<(), E> {
        self.0.last_stage(f, t, h)
    }

    /// The eighth-order solution x̂ of the last step.
    pub fn solution(&self) -> &[f64] {
        self.0.y.as_ref()
    }

    /// ‖e‖ = |h| E₅ / √(n (E₅ + 0.01 E₃)) of the last step h from x (dimensionless;
    /// the step is accepted where ‖e‖ ≤ 1), with E₅ = Σᵢ (Σⱼ ERⱼkⱼᵢ / scᵢ)²,
    /// E₃ = Σᵢ ((Σⱼ bⱼkⱼᵢ − b̂₁k₁ᵢ − b̂₉k₉ᵢ − b̂₁₂k₁₂ᵢ) / scᵢ)² and
    /// scᵢ = atol + rtol·max(|xᵢ|, |x̂ᵢ|); the denominator is n where
    /// E₅ + 0.01 E₃ = 0. Non-finite if a value overflowed.
    pub fn error_norm(&self, x: &[f64], h: f64, rtol: f64, atol: f64) -> f64 {
        self.0.error_norm_squared(x, h, rtol, atol).sqrt()
    }

    /// Prepares the dense output of the accepted step h from (t, x), after
    /// [`last_stage`](Dop853::last_stage) and before [`accept`](Dop853::accept):
    /// the stages k₁₄, k₁₅, k₁₆ (three evaluations of f) and the coefficients
    /// c₀ … c₇ of [`dense`](Dop853::dense). Fails with f's first error.
    pub fn prepare_dense<E>(
        &mut self,
        f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<(), E> {
        self.0.prepare_dense(f, t, x, h)
    }

    /// out = x̃(t + θh), the seventh-order continuous extension of the step at
    /// θ = (s − t)/h ∈ [0, 1] (DOP853's CONTD8):
    /// x̃ = c₀ + θ(c₁ + (1−θ)(c₂ + θ(c₃ + (1−θ)(c₄ + θ(c₅ + (1−θ)(c₆ + θc₇)))))).
    pub fn dense(&self, t: f64, h: f64, s: f64, out: &mut [f64]) {
        self.0.dense(t, h, s, out);
    }

    /// Makes k₁₃ the next step's k₁ (first same as last).
    pub fn accept(&mut self) {
        self.0.accept();
    }
}

/// The work space of [`Dop853`] in the storage `V` (see
/// [`Lanes`]).
#[derive(Clone, Debug)]
pub(super) struct Stages<V> {
    /// k₁ … k₁₆ (index s − 1).
    k: [V; 16],
    tmp: V,
    /// Σ bⱼkⱼ, the step's mean slope.
    incr: V,
    pub(super) y: V,
    cont: [V; 8],
}

/// out = x + h Σⱼ aⱼ kⱼ over the (j, aⱼ) of `row` (n = out.len() values).
#[inline(always)]
fn combine<V: Lanes>(x: &[f64], h: f64, row: &[(usize, f64)], k: &[V; 16], out: &mut [f64]) {
    out.copy_from_slice(&x[..out.len()]);
    for &(j, a) in row {
        let ha = h * a;
        for (o, kj) in out.iter_mut().zip(k[j].as_ref()) {
            *o += ha * kj;
        }
    }
}

impl<V: Lanes> Stages<V> {
    /// Work space for n states.
    pub(super) fn new(n: usize) -> Self {
        Stages {
            k: std::array::from_fn(|_| V::zeros(n)),
            tmp: V::zeros(n),
            incr: V::zeros(n),
            y: V::zeros(n),
            cont: std::array::from_fn(|_| V::zeros(n)),
        }
    }

    /// k₁ = f(t, x).
    #[inline]
    pub(super) fn first_stage<E>(
        &mut self,
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        x: &[f64],
    ) -> Result<(), E> {
        f(t, x, self.k[0].as_mut())
    }

    /// k₁ of the current step.
    pub(super) fn first_slope(&self) -> &[f64] {
        self.k[0].as_ref()
    }

    /// kₛ = f(t + cₛh, x + h Σⱼ aₛⱼkⱼ) for the stages s of `range` (index s − 1), in
    /// order; fails with f's first error.
    #[inline(always)]
    fn stages<E>(
        &mut self,
        f: &mut impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        (t, x, h): (f64, &[f64], f64),
        range: std::ops::Range<usize>,
    ) -> Result<(), E> {
        for s in range {
            combine(x, h, A[s], &self.k, self.tmp.as_mut());
            f(t + C[s] * h, self.tmp.as_ref(), self.k[s].as_mut())?;
        }
        Ok(())
    }

    /// The stages k₂ … k₁₂ and x̂ (see [`Dop853::step`]).
    #[inline]
    pub(super) fn step<E>(
        &mut self,
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<(), E> {
        self.stages(&mut f, (t, x, h), 1..12)?;
        let incr = self.incr.as_mut();
        incr.fill(0.0);
        for &(j, b) in B {
            for (o, kj) in incr.iter_mut().zip(self.k[j].as_ref()) {
                *o += b * kj;
            }
        }
        for (yi, (xi, di)) in self.y.as_mut().iter_mut().zip(x.iter().zip(&*incr)) {
            *yi = xi + h * di;
        }
        Ok(())
    }

    /// k₁₃ = f(t + h, x̂) (see [`Dop853::last_stage`]).
    #[inline]
    pub(super) fn last_stage<E>(
        &mut self,
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        h: f64,
    ) -> Result<(), E> {
        f(t + h, self.y.as_ref(), self.k[12].as_mut())
    }

    /// ‖e‖² = h² E₅² / (n (E₅ + 0.01 E₃)) of the last step (see
    /// [`Dop853::error_norm`]); 1/scᵢ does not wait for the stages.
    #[inline]
    pub(super) fn error_norm_squared(&self, x: &[f64], h: f64, rtol: f64, atol: f64) -> f64 {
        let k: [&[f64]; 13] = std::array::from_fn(|j| self.k[j].as_ref());
        let (y, incr) = (self.y.as_ref(), self.incr.as_ref());
        let n = y.len();
        let (mut err5, mut err3) = (0.0, 0.0);
        for i in 0..n {
            let inv_sc = 1.0 / (atol + rtol * x[i].abs().max(y[i].abs()));
            let e3 = (incr[i] - BHH.iter().map(|&(j, b)| b * k[j][i]).sum::<f64>()) * inv_sc;
            let e5 = ER.iter().map(|&(j, e)| e * k[j][i]).sum::<f64>() * inv_sc;
            err3 += e3 * e3;
            err5 += e5 * e5;
        }
        let deno = err5 + 0.01 * err3;
        let deno = if deno > 0.0 { deno } else { 1.0 };
        (h * h) * err5 * (err5 / (n.max(1) as f64 * deno))
    }

    /// The dense output's stages and coefficients (see [`Dop853::prepare_dense`]).
    pub(super) fn prepare_dense<E>(
        &mut self,
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<(), E> {
        self.stages(&mut f, (t, x, h), 13..16)?;
        let k: [&[f64]; 16] = std::array::from_fn(|j| self.k[j].as_ref());
        let y = self.y.as_ref();
        let [c0, c1, c2, c3, rest @ ..] = &mut self.cont;
        let (c0, c1, c2, c3) = (c0.as_mut(), c1.as_mut(), c2.as_mut(), c3.as_mut());
        for i in 0..y.len() {
            let dy = y[i] - x[i];
            let bspl = h * k[0][i] - dy;
            c0[i] = x[i];
            c1[i] = dy;
            c2[i] = bspl;
            c3[i] = dy - h * k[12][i] - bspl;
        }
        for (c, row) in rest.iter_mut().zip(D) {
            let c = c.as_mut();
            c.fill(0.0);
            for &(j, d) in row {
                let hd = h * d;
                for (o, kj) in c.iter_mut().zip(k[j]) {
                    *o += hd * kj;
                }
            }
        }
        Ok(())
    }

    /// x̃(t + θh) (see [`Dop853::dense`]).
    pub(super) fn dense(&self, t: f64, h: f64, s: f64, out: &mut [f64]) {
        let th = (s - t) / h;
        let th1 = 1.0 - th;
        let c: [&[f64]; 8] = std::array::from_fn(|j| self.cont[j].as_ref());
        let [c0, c1, c2, c3, c4, c5, c6, c7] = c;
        for i in 0..out.len() {
            let conv = c4[i] + th * (c5[i] + th1 * (c6[i] + th * c7[i]));
            out[i] = c0[i] + th * (c1[i] + th1 * (c2[i] + th * (c3[i] + th1 * conv)));
        }
    }

    /// Makes k₁₃ the next step's k₁ (first same as last).
    #[inline]
    pub(super) fn accept(&mut self) {
        self.k.swap(0, 12);
    }
}
