//! The adaptive driver shared by the embedded Runge–Kutta pairs (DOPRI5, DOP853):
//! step-size control, breakpoints, failures and recording around a stepper.
//!
//! - A step is accepted where its error norm ‖e‖ ≤ 1. The next step is h·g
//!   with g = clamp(safety · ‖e‖^−expo₁ · ‖e_prev‖^β, fac_min, fac_max)
//!   (PI control; ‖e_prev‖, of the last accepted step, not below 1e-4), not
//!   larger than the rejected step after a rejection; a rejected step is retried
//!   with h·max(fac_min, safety · ‖e‖^−expo₁). The powers are taken of ‖e‖²,
//!   without a square root, by tables for the pair's fixed exponents
//!   (`step_factor::Power`). Each pair gives its constants ([`Control`]).
//! - The controller's arithmetic is on the run's critical path: the next step's
//!   first stage waits for h_new, which waits for ‖e‖, which waits for the last
//!   stage. So it multiplies where it could divide, takes no square root, no
//!   logarithm and no exponential, and computes safety·‖e_prev‖^β and the bounds
//!   of h_new before ‖e‖ is known.
//! - The initial step from Hairer's HINIT estimate for the pair's order unless
//!   given.
//! - A stage that is NaN or infinite, or where the system fails (a singular mass
//!   matrix), rejects the step (h /= 4); so does a non-finite error norm. The run
//!   ends where h < h_min = 10⁻¹⁴·max(|t|, |t_f − t₀|): with the failing stage's
//!   status if the last attempt failed in a stage, with `non_finite` if its error
//!   norm was not finite or if one step of h_min would carry a recorded value
//!   (state, energy, constraint residual) beyond the doubles (the solution leaves
//!   them faster than any step can follow: u = 10³⁰⁰·tan t), else with
//!   `step_underflow`.
//! - The run stops at each input breakpoint and restarts there (a new first
//!   stage).
//! - Before each step the budget is checked: once accepted and rejected steps
//!   reach `max_steps`, the run ends with `step_budget`; once a sample cannot be
//!   recorded (non-finite, or over `max_samples`) it ends with the recorder's
//!   status.

use super::options::Options;
use super::record::Recorder;
use super::rhs::Rhs;
use super::step_factor::Power;
use super::system::System;
use super::trajectory::{Status, Trajectory};

/// The step-size controller's constants of a pair.
pub(crate) struct Control {
    /// Safety factor.
    pub(crate) safe: f64,
    /// β of the PI controller.
    pub(crate) beta: f64,
    /// Largest growth of the step.
    pub(crate) fac_max: f64,
    /// Smallest factor of the step: h_new ≥ fac_min·h after an accepted step,
    /// and a rejected step shrinks at most to fac_min·h.
    pub(crate) fac_min: f64,
    /// The order q of the initial step estimate: h^q·max(‖f0‖, ‖f″‖) = 0.01.
    pub(crate) order: f64,
    /// x ↦ x^(−expo₁/2): ‖e‖^−expo₁ from ‖e‖².
    pub(crate) error_power: Power,
    /// x ↦ x^(β/2): ‖e_prev‖^β from ‖e_prev‖².
    pub(crate) prev_power: Power,
}

impl Control {
    /// The constants of a pair whose step factor is
    /// safe · ‖e‖^−expo₁ · ‖e_prev‖^β, clamped to [fac_min, fac_max].
    pub(crate) const fn new(
        (safe, beta, expo1): (f64, f64, f64),
        (fac_min, fac_max): (f64, f64),
        order: f64,
    ) -> Control {
        Control {
            safe,
            beta,
            fac_max,
            fac_min,
            order,
            error_power: Power::new(-0.5 * expo1),
            prev_power: Power::new(0.5 * beta),
        }
    }

    /// safe · ‖e_prev‖^β from ‖e_prev‖² (taken as at least 1e-8: ‖e_prev‖ is
    /// not below 1e-4), the factor of the next step that does not wait for it.
    #[inline(always)]
    fn history_factor(&self, err2_prev: f64) -> f64 {
        if self.beta == 0.0 {
            self.safe
        } else {
            self.safe * self.prev_power.of(err2_prev.max(1e-8))
        }
    }
}

/// The tolerances and step limits of a run (the fields common to the pairs'
/// options).
#[derive(Clone, Copy)]
pub(crate) struct Tolerances {
    pub(crate) rtol: f64,
    pub(crate) atol: f64,
    pub(crate) h0: Option<f64>,
    pub(crate) h_max: Option<f64>,
}

/// What the driver needs of an embedded pair's stepper; `f` is always the run's
/// right-hand side.
pub(crate) trait EmbeddedPair {
    /// The controller's constants.
    const CONTROL: Control;
    /// k₁ = f(t, x).
    fn first_stage<S: System + ?Sized>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        t: f64,
        x: &[f64],
    ) -> Result<(), Status>;
    /// k₁ of the current step.
    fn first_slope(&self) -> &[f64];
    /// The stages of the step h from (t, x) and its solution.
    fn step<S: System + ?Sized>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<(), Status>;
    /// ‖e‖² of the last step (the square, so that no square root stands between
    /// the last stage and the next step: the controller takes powers of ‖e‖²).
    fn error_norm_squared(&self, x: &[f64], h: f64, rtol: f64, atol: f64) -> f64;
    /// The work after ‖e‖ ≤ 1 before the step is taken (stages at its end, dense
    /// output where `dense_needed`); a failure rejects the step.
    fn complete<S: System + ?Sized>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        t: f64,
        x: &[f64],
        h: f64,
        dense_needed: bool,
    ) -> Result<(), Status>;
    /// The dense output of the step h from t at s.
    fn dense(&self, t: f64, h: f64, s: f64, out: &mut [f64]);
    /// The solution of the last step.
    fn solution(&self) -> &[f64];
    /// Moves the solution into `x` (the old x may be left in its place).
    fn take_solution(&mut self, x: &mut Vec<f64>);
    /// Makes the last slope the next step's k₁ (first same as last).
    fn accept(&mut self);
}

/// Hairer's initial step estimate (HINIT) for order q, given f0 = f(t, x): h
/// with h^q·max(‖f0‖, ‖f″‖) = 0.01 in the scaled norm, ‖f″‖ from an Euler step.
fn initial_step<S: System + ?Sized>(
    rhs: &mut Rhs<'_, S>,
    (t, x, f0): (f64, &[f64], &[f64]),
    tol: &Tolerances,
    h_max: f64,
    order: f64,
) -> f64 {
    let n = x.len();
    let sc = |i: usize| tol.atol + tol.rtol * x[i].abs();
    let dnf: f64 = (0..n).map(|i| (f0[i] / sc(i)).powi(2)).sum();
    let dny: f64 = (0..n).map(|i| (x[i] / sc(i)).powi(2)).sum();
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_max);
    let y1: Vec<f64> = (0..n).map(|i| x[i] + h * f0[i]).collect();
    let mut f1 = vec![0.0; n];
    if rhs.eval(t + h, &y1, &mut f1).is_err() {
        return h * 1e-3;
    }
    let der2 = (0..n)
        .map(|i| ((f1[i] - f0[i]) / sc(i)).powi(2))
        .sum::<f64>()
        .sqrt()
        / h;
    let der12 = der2.max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / order)
    };
    (100.0 * h).min(h1).min(h_max)
}

/// How a run ends whose step fell below `h_min` with no failed stage: the status
/// of a stage of the step h_min from (t, x) if one fails, `non_finite` if the
/// step's solution is not recordable (a value beyond the doubles), else
/// `step_underflow`.
fn underflow_status<P: EmbeddedPair, S: System + ?Sized>(
    dp: &mut P,
    rhs: &mut Rhs<'_, S>,
    rec: &Recorder,
    (t, x): (f64, &[f64]),
    h_min: f64,
) -> Status {
    if let Err(st) = dp.step(rhs, t, x, h_min) {
        return st;
    }
    if rec.recordable(dp.solution(), rhs) {
        Status::StepUnderflow
    } else {
        Status::NonFinite
    }
}

/// Runs the pair `dp` (work space for n = x0.len() states) from (t₀, x₀) to t_f.
pub(crate) fn run<P: EmbeddedPair, S: System + ?Sized>(
    mut dp: P,
    rhs: &mut Rhs<'_, S>,
    x0: &[f64],
    opts: &Options,
    tol: &Tolerances,
    breakpoints: &[f64],
) -> Trajectory {
    let c = &P::CONTROL;
    let (t0, tf) = (opts.t0, opts.tf);
    let h_max = tol.h_max.unwrap_or(tf - t0);
    let h_min = |t: f64| 1e-14 * t.abs().max(tf - t0);
    let (mut rec, mut watch, dense_needed) = match Recorder::start(opts, x0, rhs) {
        Ok(started) => started,
        Err(traj) => return *traj,
    };
    let mut x = x0.to_vec();
    let mut t = t0;
    let mut h = 0.0;
    // safe · ‖e_prev‖^β of the last accepted step (‖e_prev‖ = 1e-4 before one)
    let mut history = c.history_factor(1e-8);
    let mut ends: Vec<f64> = breakpoints.to_vec();
    ends.push(tf);
    for (interval, &b) in ends.iter().enumerate() {
        rhs.interval_end = b;
        if let Err(st) = dp.first_stage(rhs, t, &x) {
            return rec.finish(t, &x, st, rhs);
        }
        if interval == 0 {
            h = match tol.h0 {
                Some(h0) => h0,
                None => initial_step(rhs, (t, &x, dp.first_slope()), tol, h_max, c.order),
            };
        }
        let mut rejected = false;
        let mut failure: Option<Status> = None;
        while t < b {
            if rec.steps() >= opts.budget.max_steps {
                return rec.finish(t, &x, Status::StepBudget, rhs);
            }
            let last = t + 1.01 * h >= b;
            if last {
                h = b - t;
            }
            if h < h_min(t) {
                let st = match failure {
                    Some(st) => st,
                    None => underflow_status(&mut dp, rhs, &rec, (t, &x), h_min(t)),
                };
                return rec.finish(t, &x, st, rhs);
            }
            if let Err(st) = dp.step(rhs, t, &x, h) {
                rec.rejected();
                failure = Some(st);
                rejected = true;
                h *= 0.25;
                continue;
            }
            let err2 = dp.error_norm_squared(&x, h, tol.rtol, tol.atol);
            if !err2.is_finite() {
                // the stages are finite but their differences overflow: the
                // solution's scale is beyond the doubles, as a non-finite stage's is
                rec.rejected();
                failure = Some(Status::NonFinite);
                rejected = true;
                h *= 0.25;
                continue;
            }
            failure = None;
            if err2 <= 1.0 {
                if let Err(st) = dp.complete(rhs, t, &x, h, dense_needed) {
                    rec.rejected();
                    failure = Some(st);
                    rejected = true;
                    h *= 0.25;
                    continue;
                }
                // h·g with g = safety · ‖e_prev‖^β · ‖e‖^−expo₁, where h and the first
                // two factors are known before ‖e‖; h_new = h·g clamped to
                // [h·fac_min, min(h·fac_max, h_max)] (and to h after a rejection), the
                // bounds also known before ‖e‖
                let mut upper = (h * c.fac_max).min(h_max);
                if rejected {
                    upper = upper.min(h);
                }
                let h_grown = c.error_power.scaled(err2, h * history);
                let h_new = h_grown.max(h * c.fac_min).min(upper);
                history = c.history_factor(err2);
                rec.accepted();
                let t_new = if last { b } else { t + h };
                let (t_old, h_step) = (t, h);
                let dense = |s: f64, out: &mut [f64]| dp.dense(t_old, h_step, s, out);
                let reached = (t, t_new);
                if let Some((te, xe)) =
                    rec.step_or_event(watch.as_mut(), reached, dp.solution(), dense, rhs)
                {
                    return rec.finish(te, &xe, Status::Event, rhs);
                }
                if let Some(st) = rec.stopped() {
                    return rec.finish(t, &x, st, rhs);
                }
                dp.take_solution(&mut x);
                t = t_new;
                dp.accept();
                h = h_new;
                rejected = false;
            } else {
                rec.rejected();
                h *= c.error_power.scaled(err2, c.safe).max(c.fac_min);
                rejected = true;
            }
        }
    }
    rec.finish(t, &x, Status::Finished, rhs)
}
