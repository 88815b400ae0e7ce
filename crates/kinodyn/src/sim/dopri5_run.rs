//! The DOPRI5 driver: adaptive step-size control around the [`Dopri5`] stepper.
//!
//! - error norm and acceptance as in [`Dopri5::error_norm`]; the next step
//!   h·min(5, max(0.1, 0.9 / (‖e‖^0.17 · ‖e_prev‖^−0.04))) (PI control, β = 0.04,
//!   ‖e_prev‖ not below 1e-4), not larger than the rejected step after a
//!   rejection; the powers from fast base-2 logarithms and exponentials
//!   (`step_factor`);
//! - the initial step from Hairer's HINIT estimate unless given;
//! - failures, step underflow and input breakpoints as the stepper's module says.
//!
//! The loop is compiled for each n ≤ 8 (and once for any n), so that the stage
//! sums and the error norm over the states unroll.

use super::Options;
use super::dopri5::{Dopri5, Dopri5Options};
use super::record::Recorder;
use super::rhs::Rhs;
use super::step_factor;
use super::system::System;
use super::trajectory::{Status, Trajectory};

/// Hairer's initial step estimate for order 5 (HINIT), given f0 = f(t, x).
fn initial_step<S: System + ?Sized>(
    rhs: &mut Rhs<'_, S>,
    t: f64,
    x: &[f64],
    f0: &[f64],
    o: &Dopri5Options,
    h_max: f64,
) -> f64 {
    let n = x.len();
    let sc = |i: usize| o.atol + o.rtol * x[i].abs();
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
        (0.01 / der12).powf(0.2)
    };
    (100.0 * h).min(h1).min(h_max)
}

/// Runs DOPRI5 from (t₀, x₀) to t_f; compiled for each n ≤ 8 so that the
/// loops over the states unroll.
pub(crate) fn run<S: System + ?Sized>(
    rhs: &mut Rhs<'_, S>,
    x0: &[f64],
    opts: &Options,
    o: &Dopri5Options,
    breakpoints: &[f64],
) -> Trajectory {
    match x0.len() {
        1 => run_n::<1, S>(rhs, x0, opts, o, breakpoints),
        2 => run_n::<2, S>(rhs, x0, opts, o, breakpoints),
        3 => run_n::<3, S>(rhs, x0, opts, o, breakpoints),
        4 => run_n::<4, S>(rhs, x0, opts, o, breakpoints),
        5 => run_n::<5, S>(rhs, x0, opts, o, breakpoints),
        6 => run_n::<6, S>(rhs, x0, opts, o, breakpoints),
        7 => run_n::<7, S>(rhs, x0, opts, o, breakpoints),
        8 => run_n::<8, S>(rhs, x0, opts, o, breakpoints),
        _ => run_n::<0, S>(rhs, x0, opts, o, breakpoints),
    }
}

/// [`run`] for N = n states (N = 0: any n).
fn run_n<const N: usize, S: System + ?Sized>(
    rhs: &mut Rhs<'_, S>,
    x0: &[f64],
    opts: &Options,
    o: &Dopri5Options,
    breakpoints: &[f64],
) -> Trajectory {
    const SAFE: f64 = 0.9;
    const BETA: f64 = 0.04;
    const EXPO1: f64 = 0.2 - BETA * 0.75;
    const FAC_MAX: f64 = 10.0;
    const FAC_MIN: f64 = 0.2;
    let n = x0.len();
    let (t0, tf) = (opts.t0, opts.tf);
    let h_max = o.h_max.unwrap_or(tf - t0);
    let h_min = |t: f64| 1e-14 * t.abs().max(tf - t0);
    let (mut rec, mut watch, dense_needed) = match Recorder::start(opts, x0, rhs) {
        Ok(started) => started,
        Err(traj) => return *traj,
    };
    let mut dp = Dopri5::new(n);
    let mut x = x0.to_vec();
    let mut t = t0;
    let mut h = 0.0;
    // log₂ of the last accepted error norm, not below log₂ 1e-4
    const LOG2_1E_MINUS_4: f64 = -13.287_712_379_549_449;
    let mut log_fac_old = LOG2_1E_MINUS_4;
    let mut ends: Vec<f64> = breakpoints.to_vec();
    ends.push(tf);
    for (interval, &b) in ends.iter().enumerate() {
        rhs.interval_end = b;
        if let Err(st) = dp.first_stage(|s, y, dy| rhs.eval(s, y, dy), t, &x) {
            return rec.finish(t, &x, st, rhs);
        }
        if interval == 0 {
            h = match o.h0 {
                Some(h0) => h0,
                None => initial_step(rhs, t, &x, &dp.k[0], o, h_max),
            };
        }
        let mut rejected = false;
        let mut failure: Option<Status> = None;
        while t < b {
            let last = t + 1.01 * h >= b;
            if last {
                h = b - t;
            }
            if h < h_min(t) {
                let st = failure.unwrap_or(Status::StepUnderflow);
                return rec.finish(t, &x, st, rhs);
            }
            if let Err(st) = dp.step_n::<N, _>(|s, y, dy| rhs.eval(s, y, dy), t, &x, h) {
                rec.rejected();
                failure = Some(st);
                rejected = true;
                h *= 0.25;
                continue;
            }
            failure = None;
            let err = dp.error_norm_n::<N>(&x, h, o.rtol, o.atol);
            if !err.is_finite() {
                rec.rejected();
                rejected = true;
                h *= 0.25;
                continue;
            }
            let log_err = step_factor::log2(err);
            if err <= 1.0 {
                let fac = (step_factor::exp2(EXPO1 * log_err - BETA * log_fac_old) / SAFE)
                    .clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
                let mut h_new = (h / fac).min(h_max);
                if rejected {
                    h_new = h_new.min(h);
                }
                log_fac_old = log_err.max(LOG2_1E_MINUS_4);
                rec.accepted();
                let t_new = if last { b } else { t + h };
                if dense_needed {
                    dp.prepare_dense(&x, h);
                }
                let (t_old, h_step) = (t, h);
                let dense = |s: f64, out: &mut [f64]| dp.dense(t_old, h_step, s, out);
                let reached = (t, t_new);
                if let Some((te, xe)) =
                    rec.step_or_event(watch.as_mut(), reached, dp.solution(), dense, rhs)
                {
                    return rec.finish(te, &xe, Status::Event, rhs);
                }
                std::mem::swap(&mut x, &mut dp.y);
                t = t_new;
                dp.accept();
                h = h_new;
                rejected = false;
            } else {
                rec.rejected();
                h /= (step_factor::exp2(EXPO1 * log_err) / SAFE).min(1.0 / FAC_MIN);
                rejected = true;
            }
        }
    }
    rec.finish(t, &x, Status::Finished, rhs)
}
