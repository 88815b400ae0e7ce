//! The progress bar of long simulations, on stderr.
//!
//! It appears only when stderr is a terminal, and only once a run has lasted
//! [`DELAY`]: short runs, pipes and tests never see it.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use kinodyn::sim::{System, SystemError};
use std::cell::Cell;
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// How long a run lasts before its bar is drawn.
const DELAY: Duration = Duration::from_millis(500);

/// A bar of `len` units, hidden until [`DELAY`] has passed; absent when stderr is
/// not a terminal.
pub struct Progress {
    bar: Option<ProgressBar>,
    start: Instant,
    shown: AtomicBool,
}

impl Progress {
    /// A bar counting to `len`, its message `what` (`"t"`, `"runs"`).
    pub fn new(len: u64, what: &str) -> Progress {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::hidden());
            let style = ProgressStyle::with_template(
                "{msg} [{elapsed_precise}] {wide_bar} {percent:>3}% (eta {eta})",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar());
            bar.set_style(style);
            bar.set_message(what.to_string());
            bar
        });
        Progress {
            bar,
            start: Instant::now(),
            shown: AtomicBool::new(false),
        }
    }

    /// Moves the bar to `pos` (drawing it from [`DELAY`] on). Callable from any
    /// thread.
    pub fn set(&self, pos: u64) {
        let Some(bar) = &self.bar else { return };
        if !self.shown.load(Ordering::Relaxed) && self.start.elapsed() >= DELAY {
            self.shown.store(true, Ordering::Relaxed);
            bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        bar.set_position(pos);
    }

    /// Removes the bar.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// Units of the bar of one run: per mille of [t₀, t_f].
pub const PER_MILLE: u64 = 1000;

/// A system that moves a progress bar with the time its right-hand side is asked
/// at: (t − t₀)/(t_f − t₀) in per mille.
pub struct Tracked<'a, S> {
    /// The system integrated.
    pub system: &'a S,
    /// The bar.
    pub progress: &'a Progress,
    /// t₀ (s).
    pub t0: f64,
    /// t_f (s).
    pub tf: f64,
    /// The last per mille reported.
    pub last: Cell<u64>,
}

impl<S: System> System for Tracked<'_, S> {
    fn dim(&self) -> usize {
        self.system.dim()
    }
    fn n_inputs(&self) -> usize {
        self.system.n_inputs()
    }
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), SystemError> {
        let span = self.tf - self.t0;
        if span > 0.0 {
            let done = ((t - self.t0) / span * PER_MILLE as f64).clamp(0.0, PER_MILLE as f64);
            let done = done as u64;
            if done > self.last.get() {
                self.last.set(done);
                self.progress.set(done);
            }
        }
        self.system.rhs(t, x, u, dx)
    }
    fn energy(&self, x: &[f64]) -> Option<f64> {
        self.system.energy(x)
    }
    fn constraint_residual(&self, x: &[f64]) -> Option<f64> {
        self.system.constraint_residual(x)
    }
    fn state_names(&self) -> Vec<String> {
        self.system.state_names()
    }
    fn input_names(&self) -> Vec<String> {
        self.system.input_names()
    }
}
