//! The closed-loop right-hand side ẋ = f(t, x, u(t, x)) that the integrators
//! step: the system with its input, counting evaluations.

use super::input::{Input, Side};
use super::system::{System, SystemError};
use super::trajectory::Status;

/// f(t, x, u(t, x)) for one run.
pub(crate) struct Rhs<'a, S: ?Sized> {
    pub(crate) sys: &'a S,
    input: &'a mut Input,
    u: Vec<f64>,
    /// Whether u is constant (then `u` holds it and is not evaluated again).
    constant: bool,
    /// u at the last recorded sample.
    u_sample: Vec<f64>,
    /// Number of evaluations of f.
    pub(crate) evals: usize,
    /// End of the current interval between input breakpoints: at and beyond it
    /// the input's left limit is used, so that a step ending at a jump of u
    /// sees the value of its own interval.
    pub(crate) interval_end: f64,
}

impl<'a, S: System + ?Sized> Rhs<'a, S> {
    pub(crate) fn new(sys: &'a S, input: &'a mut Input) -> Self {
        let (u, constant) = match input {
            Input::Constant(c) => (c.clone(), true),
            _ => (vec![0.0; input.len()], false),
        };
        Rhs {
            sys,
            input,
            u_sample: u.clone(),
            u,
            constant,
            evals: 0,
            interval_end: f64::INFINITY,
        }
    }

    /// dx = f(t, x, u(t, x)). Fails with the status that ends the run: the
    /// system's error, or `NonFinite` if a component of dx is NaN or infinite.
    #[inline]
    pub(crate) fn eval(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), Status> {
        if !self.constant {
            let side = if t >= self.interval_end {
                Side::Left
            } else {
                Side::Right
            };
            self.input.eval_side(t, x, &mut self.u, side);
        }
        self.evals += 1;
        self.sys.rhs(t, x, &self.u, dx).map_err(|e| match e {
            SystemError::SingularMassMatrix => Status::SingularMassMatrix,
            SystemError::NonFinite(_) => Status::NonFinite,
        })?;
        // Σ 0·dxᵢ is ±0 exactly where every dxᵢ is finite (0·∞ and 0·NaN are
        // NaN): one branch instead of one per component.
        if dx.iter().fold(0.0, |s, &v| s + 0.0 * v) == 0.0 {
            Ok(())
        } else {
            Err(Status::NonFinite)
        }
    }

    /// u(t, x), the right-continuous input value recorded with a sample.
    pub(crate) fn input_at(&mut self, t: f64, x: &[f64]) -> &[f64] {
        if self.constant {
            return &self.u;
        }
        self.input.eval(t, x, &mut self.u_sample);
        &self.u_sample
    }
}
