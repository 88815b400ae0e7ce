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
        if all_finite(dx) {
            Ok(())
        } else {
            Err(Status::NonFinite)
        }
    }

    /// m, the number of inputs.
    pub(crate) fn n_inputs(&self) -> usize {
        self.u.len()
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

/// Whether every value is finite: an exponent field of all ones (∞ or NaN) carries
/// into the sign bit when 2⁵² is added to it, and no other does. The bits are
/// or-ed together, which vectorizes, and tested once: one branch instead of one
/// per value.
#[inline]
pub(crate) fn all_finite(v: &[f64]) -> bool {
    const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
    let carry = v
        .iter()
        .fold(0u64, |acc, x| acc | ((x.to_bits() & EXPONENT) + (1 << 52)));
    carry >> 63 == 0
}

/// `NonFinite` if a component of x is NaN or infinite.
pub(crate) fn check_finite(x: &[f64]) -> Option<Status> {
    (!all_finite(x)).then_some(Status::NonFinite)
}

#[cfg(test)]
mod tests {
    use super::all_finite;

    #[test]
    fn finite_values_are_told_from_infinities_and_nan() {
        assert!(all_finite(&[]));
        assert!(all_finite(&[
            0.0,
            -0.0,
            f64::MAX,
            -f64::MAX,
            f64::MIN_POSITIVE,
            5e-324
        ]));
        for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN, -f64::NAN] {
            assert!(!all_finite(&[1.0, bad, 2.0]));
            assert!(!all_finite(&[bad]));
        }
    }
}
