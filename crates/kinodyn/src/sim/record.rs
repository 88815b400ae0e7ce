//! Output sampling: at accepted steps, or on a grid t₀ + k·Δ through the
//! integrator's dense output.

use super::Output;
use super::rhs::Rhs;
use super::system::System;
use super::trajectory::{Status, Trajectory};

/// The samples of a run as they are produced.
pub(crate) struct Recorder {
    traj: Trajectory,
    spacing: Option<f64>,
    t0: f64,
    tf: f64,
    /// Index k of the next grid time t₀ + k·Δ.
    next: u64,
    u: Vec<f64>,
    x: Vec<f64>,
}

impl Recorder {
    /// A recorder with the initial sample (t0, x0).
    pub(crate) fn new<S: System + ?Sized>(
        output: Output,
        t0: f64,
        tf: f64,
        x0: &[f64],
        rhs: &mut Rhs<'_, S>,
    ) -> Self {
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
            u: vec![0.0; sys.n_inputs()],
            x: vec![0.0; x0.len()],
        };
        r.push(t0, x0, rhs);
        r
    }

    /// Whether samples between steps are wanted (so that dense output is needed).
    pub(crate) fn needs_dense(&self) -> bool {
        self.spacing.is_some()
    }

    /// Appends the sample (t, x, u(t, x), diagnostics).
    pub(crate) fn push<S: System + ?Sized>(&mut self, t: f64, x: &[f64], rhs: &mut Rhs<'_, S>) {
        rhs.input_at(t, x, &mut self.u);
        let tr = &mut self.traj;
        tr.t.push(t);
        tr.x.push(x.to_vec());
        tr.u.push(self.u.clone());
        if let Some(e) = tr.energy.as_mut() {
            e.push(rhs.sys.energy(x).unwrap_or(f64::NAN));
        }
        if let Some(r) = tr.constraint_residual.as_mut() {
            r.push(rhs.sys.constraint_residual(x).unwrap_or(f64::NAN));
        }
    }

    /// Records the accepted step (t_old, t_new] ending at x_new; `dense(s, x)`
    /// writes the interpolated state at s inside the step.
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
            if s > t_new + close || s > self.tf - close {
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
    /// last one already), with its status.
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
        self.traj.status = status;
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
}
