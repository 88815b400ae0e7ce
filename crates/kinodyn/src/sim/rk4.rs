//! The classical fourth-order Runge–Kutta method at a fixed step.
//!
//! x_{k+1} = x_k + h/6 (k₁ + 2k₂ + 2k₃ + k₄), with k₁ = f(t, x),
//! k₂ = f(t + h/2, x + h/2 k₁), k₃ = f(t + h/2, x + h/2 k₂), k₄ = f(t + h, x + h k₃):
//! global error O(h⁴), four evaluations per step. The run steps on the grid
//! t₀ + k·h; a step that would cross an input breakpoint or t_f is split there.
//! Between steps (output spacing, events) the state is the cubic Hermite
//! interpolant of the step's ends and slopes (one more evaluation per step, made
//! only where needed). The run ends with `step_budget` once it has taken the
//! budget's `max_steps` steps.

use super::options::Options;
use super::record::Recorder;
use super::rhs::{Rhs, check_finite};
use super::system::System;
use super::trajectory::{Status, Trajectory};

/// Work space of the RK4 step for n states (allocated once per run).
#[derive(Clone, Debug)]
pub struct Rk4 {
    k: [Vec<f64>; 4],
    tmp: Vec<f64>,
}

impl Rk4 {
    /// Work space for n states.
    pub fn new(n: usize) -> Self {
        Rk4 {
            k: std::array::from_fn(|_| vec![0.0; n]),
            tmp: vec![0.0; n],
        }
    }

    /// x_new = x + h/6 (k₁ + 2k₂ + 2k₃ + k₄), one RK4 step of ẋ = f(t, x) from
    /// (t, x); `f(t, x, dx)` writes ẋ. Fails with f's first error.
    ///
    /// ```
    /// use kinodyn::sim::Rk4;
    /// // ẋ = x from x(0) = 1: one step of h = 0.1 gives the Taylor polynomial of e^0.1 to h⁴
    /// let mut rk = Rk4::new(1);
    /// let mut x1 = [0.0];
    /// rk.step(|_t, x: &[f64], dx: &mut [f64]| { dx[0] = x[0]; Ok::<(), ()>(()) }, 0.0, &[1.0], 0.1, &mut x1).unwrap();
    /// let taylor = 1.0 + 0.1 + 0.01 / 2.0 + 0.001 / 6.0 + 0.0001 / 24.0;
    /// assert!((x1[0] - taylor).abs() < 1e-15);
    /// ```
    pub fn step<E>(
        &mut self,
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        x: &[f64],
        h: f64,
        x_new: &mut [f64],
    ) -> Result<(), E> {
        let n = x.len();
        let [k1, k2, k3, k4] = &mut self.k;
        let tmp = &mut self.tmp[..n];
        f(t, x, k1)?;
        for ((o, &xi), &k) in tmp.iter_mut().zip(x).zip(&k1[..n]) {
            *o = xi + 0.5 * h * k;
        }
        f(t + 0.5 * h, tmp, k2)?;
        for ((o, &xi), &k) in tmp.iter_mut().zip(x).zip(&k2[..n]) {
            *o = xi + 0.5 * h * k;
        }
        f(t + 0.5 * h, tmp, k3)?;
        for ((o, &xi), &k) in tmp.iter_mut().zip(x).zip(&k3[..n]) {
            *o = xi + h * k;
        }
        f(t + h, tmp, k4)?;
        let (k1, k2, k3, k4) = (&k1[..n], &k2[..n], &k3[..n], &k4[..n]);
        let x_new = &mut x_new[..n];
        for i in 0..n {
            x_new[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        Ok(())
    }

    /// k₁ = f(t, x) of the last step.
    pub fn slope_at_start(&self) -> &[f64] {
        &self.k[0]
    }
}

/// The cubic Hermite interpolant of a step [t, t + h] from its ends (x0, f0)
/// and (x1, f1): exact for cubics, error O(h⁴).
struct Hermite<'a> {
    t: f64,
    h: f64,
    x0: &'a [f64],
    f0: &'a [f64],
    x1: &'a [f64],
    f1: &'a [f64],
}

impl Hermite<'_> {
    /// out = p(s), s ∈ [t, t + h].
    fn eval(&self, s: f64, out: &mut [f64]) {
        let (h, th) = (self.h, (s - self.t) / self.h);
        let h00 = (1.0 + 2.0 * th) * (1.0 - th) * (1.0 - th);
        let h10 = th * (1.0 - th) * (1.0 - th);
        let h01 = th * th * (3.0 - 2.0 * th);
        let h11 = th * th * (th - 1.0);
        for i in 0..out.len() {
            out[i] =
                h00 * self.x0[i] + h10 * h * self.f0[i] + h01 * self.x1[i] + h11 * h * self.f1[i];
        }
    }
}

/// Runs RK4 at the step `dt` from (t₀, x₀) to t_f.
pub(crate) fn run<S: System + ?Sized>(
    rhs: &mut Rhs<'_, S>,
    x0: &[f64],
    opts: &Options,
    dt: f64,
    breakpoints: &[f64],
) -> Trajectory {
    let n = x0.len();
    let (t0, tf) = (opts.t0, opts.tf);
    let (mut rec, mut watch, dense_needed) = match Recorder::start(opts, x0, rhs) {
        Ok(started) => started,
        Err(traj) => return *traj,
    };
    let mut rk = Rk4::new(n);
    let (mut x, mut x_new) = (x0.to_vec(), vec![0.0; n]);
    let mut f_end = vec![0.0; n];
    let mut t = t0;
    let mut k: u64 = 0;
    let mut bp = breakpoints.iter().copied().peekable();
    while t < tf {
        if rec.steps() >= opts.budget.max_steps {
            return rec.finish(t, &x, Status::StepBudget, rhs);
        }
        let grid = t0 + (k + 1) as f64 * dt;
        let grid = if grid > tf - 1e-9 * dt { tf } else { grid };
        while bp.peek().is_some_and(|&b| b <= t) {
            bp.next();
        }
        let next_bp = bp.peek().copied().unwrap_or(tf);
        let target = grid.min(next_bp);
        if target == grid {
            k += 1;
        }
        rhs.interval_end = next_bp;
        let h = target - t;
        if let Err(st) = rk.step(|s, y, dy| rhs.eval(s, y, dy), t, &x, h, &mut x_new) {
            return rec.finish(t, &x, st, rhs);
        }
        if let Some(st) = check_finite(&x_new) {
            return rec.finish(t, &x, st, rhs);
        }
        rec.accepted();
        if dense_needed {
            if let Err(st) = rhs.eval(target, &x_new, &mut f_end) {
                return rec.finish(t, &x, st, rhs);
            }
        }
        let herm = Hermite {
            t,
            h,
            x0: &x,
            f0: rk.slope_at_start(),
            x1: &x_new,
            f1: &f_end,
        };
        let dense = |s: f64, out: &mut [f64]| herm.eval(s, out);
        if let Some((te, xe)) = rec.step_or_event(watch.as_mut(), (t, target), &x_new, dense, rhs) {
            return rec.finish(te, &xe, Status::Event, rhs);
        }
        if let Some(st) = rec.stopped() {
            return rec.finish(t, &x, st, rhs);
        }
        t = target;
        std::mem::swap(&mut x, &mut x_new);
    }
    rec.finish(t, &x, Status::Finished, rhs)
}
