//! Output sampling: at accepted steps, or on a grid t₀ + k·Δ through the
//! integrator's dense output.
//!
//! The recorder also ends runs: a sample with a value that is NaN or infinite
//! (state, input, energy, constraint residual) is not recorded and ends the run
//! with `non_finite` (except the initial sample, which is kept, so that the run
//! shows what it started from); a sample beyond the budget's `max_samples` ends
//! it with `sample_budget`. The integrators ask [`Recorder::stopped`] after
//! each step.

use super::event::Watch;
use super::options::{Method, Options, Output};
use super::rhs::{Rhs, all_finite, check_finite};
use super::system::System;
use super::trajectory::{Status, Trajectory};

/// A guess at the number of samples of a run, to reserve their storage at once
/// rather than grow it step by step: the grid's size, RK4's steps, or 1,024 for
/// the accepted steps of an adaptive method (at most 2²⁰).
fn expected_samples(opts: &Options) -> usize {
    let span = opts.tf - opts.t0;
    let rows = match (opts.output, &opts.method) {
        (Output::Every(d), _) => span / d,
        (Output::Steps, Method::Rk4 { dt }) => span / dt,
        (Output::Steps, _) => 1022.0,
    };
    // `as` saturates (∞ to usize::MAX, NaN to 0)
    (rows.ceil() as usize)
        .saturating_add(2)
        .min(1 << 20)
        .min(opts.budget.max_samples)
}

/// The samples of a run as they are produced.
pub(crate) struct Recorder {
    traj: Trajectory,
    spacing: Option<f64>,
    t0: f64,
    tf: f64,
    /// Index k of the next grid time t₀ + k·Δ.
    next: u64,
    x: Vec<f64>,
    /// The most samples to record.
    max_samples: usize,
    /// Why the run must end, once a sample could not be recorded.
    stop: Option<Status>,
}

impl Recorder {
    /// A recorder with the initial sample (t0, x0).
    pub(crate) fn new<S: System + ?Sized>(
        opts: &Options,
        x0: &[f64],
        rhs: &mut Rhs<'_, S>,
    ) -> Self {
        let (output, t0, tf) = (opts.output, opts.t0, opts.tf);
        let sys = rhs.sys;
        let mut r = Recorder {
            traj: Trajectory::empty(
                sys.energy(x0).is_some(),
                sys.constraint_residual(x0).is_some(),
            ),
            spacing: match output {
                Output::Steps => None,
                Output::Every(d) => Some(d),
            },
            t0,
            tf,
            next: 1,
            x: vec![0.0; x0.len()],
            max_samples: opts.budget.max_samples,
            stop: None,
        };
        r.record(t0, x0, rhs);
        let tr = &r.traj;
        let diagnostics = [&tr.energy, &tr.constraint_residual];
        let finite = all_finite(x0)
            && tr.u.last().is_some_and(all_finite)
            && diagnostics.into_iter().flatten().all(|d| all_finite(d));
        if !finite {
            r.stop = Some(Status::NonFinite);
        }
        r
    }

    /// The start of a run of `opts` from (t₀, x₀): the recorder with the first
    /// sample, the watch of the event if there is one, and whether the method
    /// must provide dense output (samples between steps or an event to locate).
    /// `Err` with the finished trajectory if the initial sample is not finite.
    pub(crate) fn start<'e, S: System + ?Sized>(
        opts: &'e Options,
        x0: &[f64],
        rhs: &mut Rhs<'_, S>,
    ) -> Result<(Self, Option<Watch<'e>>, bool), Box<Trajectory>> {
        let mut rec = Recorder::new(opts, x0, rhs);
        rec.traj
            .reserve(expected_samples(opts), x0.len(), rhs.n_inputs());
        if let Some(st) = check_finite(x0).or(rec.stop) {
            return Err(Box::new(rec.finish(opts.t0, x0, st, rhs)));
        }
        let watch = opts.event.as_ref().map(|e| Watch::new(e, opts.t0, x0));
        let dense_needed = rec.needs_dense() || watch.is_some();
        Ok((rec, watch, dense_needed))
    }

    /// Whether the state x and its recorded diagnostics (energy, constraint
    /// residual, where the run records them) are finite.
    pub(crate) fn recordable<S: System + ?Sized>(&self, x: &[f64], rhs: &Rhs<'_, S>) -> bool {
        let sys = rhs.sys;
        let energy = self.traj.energy.as_ref().map(|_| sys.energy(x));
        let residual = self
            .traj
            .constraint_residual
            .as_ref()
            .map(|_| sys.constraint_residual(x));
        all_finite(x)
            && [energy, residual]
                .into_iter()
                .flatten()
                .all(|d| d.is_some_and(f64::is_finite))
    }

    /// Records the accepted step [t_old, t_new] ending at x_new, unless the
    /// event's g crosses zero inside it: then the samples up to the located
    /// time tₑ are recorded and (tₑ, x(tₑ)) is returned, where the run ends.
    /// `dense(s, x)` writes the interpolated state at s inside the step.
    #[inline(always)]
    pub(crate) fn step_or_event<S: System + ?Sized>(
        &mut self,
        watch: Option<&mut Watch<'_>>,
        (t_old, t_new): (f64, f64),
        x_new: &[f64],
        dense: impl Fn(f64, &mut [f64]),
        rhs: &mut Rhs<'_, S>,
    ) -> Option<(f64, Vec<f64>)> {
        if let Some(te) = watch.and_then(|w| w.check(t_old, t_new, x_new, &dense)) {
            let mut xe = vec![0.0; x_new.len()];
            dense(te, &mut xe);
            self.step(te, &xe, &dense, rhs);
            return Some((te, xe));
        }
        self.step(t_new, x_new, &dense, rhs);
        None
    }

    /// Whether samples between steps are wanted (so that dense output is needed).
    pub(crate) fn needs_dense(&self) -> bool {
        self.spacing.is_some()
    }

    /// Why the run must end, if a sample could not be recorded
    /// (`non_finite`, `sample_budget`).
    #[inline(always)]
    pub(crate) fn stopped(&self) -> Option<Status> {
        self.stop
    }

    /// Appends the sample (t, x, u(t, x), diagnostics) as it is.
    #[inline(always)]
    fn record<S: System + ?Sized>(&mut self, t: f64, x: &[f64], rhs: &mut Rhs<'_, S>) {
        let tr = &mut self.traj;
        tr.t.push(t);
        tr.x.push(x);
        tr.u.push(rhs.input_at(t, x));
        if let Some(e) = tr.energy.as_mut() {
            e.push(rhs.sys.energy(x).unwrap_or(f64::NAN));
        }
        if let Some(r) = tr.constraint_residual.as_mut() {
            r.push(rhs.sys.constraint_residual(x).unwrap_or(f64::NAN));
        }
    }

    /// Appends the sample (t, x, u(t, x), diagnostics) if the budget has room
    /// and its values are finite; otherwise records nothing and sets the status
    /// that ends the run.
    #[inline(always)]
    pub(crate) fn push<S: System + ?Sized>(&mut self, t: f64, x: &[f64], rhs: &mut Rhs<'_, S>) {
        if self.stop.is_some() {
            return;
        }
        if self.traj.t.len() >= self.max_samples {
            self.stop = Some(Status::SampleBudget);
            return;
        }
        let sys = rhs.sys;
        let energy = match self.traj.energy {
            Some(_) => sys.energy(x).unwrap_or(f64::NAN),
            None => 0.0,
        };
        let residual = match self.traj.constraint_residual {
            Some(_) => sys.constraint_residual(x).unwrap_or(f64::NAN),
            None => 0.0,
        };
        let u = rhs.input_at(t, x);
        let finite = t.is_finite() && all_finite(x) && all_finite(u);
        if !(finite && all_finite(&[energy, residual])) {
            self.stop = Some(Status::NonFinite);
            return;
        }
        let tr = &mut self.traj;
        tr.t.push(t);
        tr.x.push(x);
        tr.u.push(u);
        if let Some(e) = tr.energy.as_mut() {
            e.push(energy);
        }
        if let Some(r) = tr.constraint_residual.as_mut() {
            r.push(residual);
        }
    }

    /// Records the accepted step (t_old, t_new] ending at x_new; `dense(s, x)`
    /// writes the interpolated state at s inside the step.
    #[inline(always)]
    pub(crate) fn step<S: System + ?Sized>(
        &mut self,
        t_new: f64,
        x_new: &[f64],
        mut dense: impl FnMut(f64, &mut [f64]),
        rhs: &mut Rhs<'_, S>,
    ) {
        let Some(d) = self.spacing else {
            self.push(t_new, x_new, rhs);
            return;
        };
        let close = 1e-9 * d;
        loop {
            let s = self.t0 + self.next as f64 * d;
            if s > t_new + close || s > self.tf - close || self.stop.is_some() {
                break;
            }
            self.next += 1;
            if (s - t_new).abs() <= close {
                self.push(t_new, x_new, rhs);
            } else {
                let mut x = std::mem::take(&mut self.x);
                dense(s, &mut x);
                self.push(s, &x, rhs);
                self.x = x;
            }
        }
    }

    /// The trajectory, ending with the sample (t, x) (added unless it is the
    /// last one already), with its status; or, where a sample could not be
    /// recorded, ending with the last sample recorded and the status that
    /// stopped it.
    pub(crate) fn finish<S: System + ?Sized>(
        mut self,
        t: f64,
        x: &[f64],
        status: Status,
        rhs: &mut Rhs<'_, S>,
    ) -> Trajectory {
        if self.traj.t.last() != Some(&t) {
            self.push(t, x, rhs);
        }
        self.traj.status = self.stop.unwrap_or(status);
        self.traj.stats.rhs_evaluations = rhs.evals;
        self.traj
    }

    /// Counts an accepted step.
    pub(crate) fn accepted(&mut self) {
        self.traj.stats.accepted_steps += 1;
    }

    /// Counts a rejected step.
    pub(crate) fn rejected(&mut self) {
        self.traj.stats.rejected_steps += 1;
    }

    /// The steps taken so far, accepted and rejected.
    #[inline(always)]
    pub(crate) fn steps(&self) -> u64 {
        let st = &self.traj.stats;
        (st.accepted_steps + st.rejected_steps) as u64
    }
}
