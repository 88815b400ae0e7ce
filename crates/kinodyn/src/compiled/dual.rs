//! Dual numbers a + a′ε with ε² = 0, as a tape [`Scalar`]: forward-mode
//! differentiation of a compiled tape.
//!
//! Evaluating a tape f at the inputs x + εeⱼ gives f(x) + ε ∂f/∂xⱼ(x): each
//! operation carries its derivative by the chain rule, (ab)′ = a′b + ab′,
//! (sin a)′ = cos a · a′, …, so the derivative is exact up to the rounding of the
//! operations themselves, with no expression differentiated and no step to choose
//! (unlike a difference quotient). The values are those of the `f64` standard
//! library functions, which agree with the tape's own `f64` kernels to a few ulps.

use kinodyn_sym::compile::Scalar;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// a + a′ε: a value and its derivative along one direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Dual {
    /// a, the value.
    pub re: f64,
    /// a′, the derivative.
    pub eps: f64,
}

impl Dual {
    /// a + a′ε.
    pub fn new(re: f64, eps: f64) -> Dual {
        Dual { re, eps }
    }

    /// f(a) + f′(a)a′ε for a function of value `value` and derivative `slope` at a.
    fn chain(self, value: f64, slope: f64) -> Dual {
        Dual::new(value, slope * self.eps)
    }
}

impl Add for Dual {
    type Output = Dual;
    fn add(self, b: Dual) -> Dual {
        Dual::new(self.re + b.re, self.eps + b.eps)
    }
}

impl Sub for Dual {
    type Output = Dual;
    fn sub(self, b: Dual) -> Dual {
        Dual::new(self.re - b.re, self.eps - b.eps)
    }
}

impl Mul for Dual {
    type Output = Dual;
    fn mul(self, b: Dual) -> Dual {
        Dual::new(self.re * b.re, self.eps * b.re + self.re * b.eps)
    }
}

impl Div for Dual {
    type Output = Dual;
    /// (a/b)′ = (a′ − (a/b) b′)/b.
    fn div(self, b: Dual) -> Dual {
        let q = self.re / b.re;
        Dual::new(q, (self.eps - q * b.eps) / b.re)
    }
}

impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        Dual::new(-self.re, -self.eps)
    }
}

impl Scalar for Dual {
    fn from_f64(c: f64) -> Dual {
        Dual::new(c, 0.0)
    }
    fn sin(self) -> Dual {
        let (s, c) = self.re.sin_cos();
        self.chain(s, c)
    }
    fn cos(self) -> Dual {
        let (s, c) = self.re.sin_cos();
        self.chain(c, -s)
    }
    fn sin_cos(self) -> (Dual, Dual) {
        let (s, c) = self.re.sin_cos();
        (self.chain(s, c), self.chain(c, -s))
    }
    fn tan(self) -> Dual {
        let t = self.re.tan();
        self.chain(t, 1.0 + t * t)
    }
    fn exp(self) -> Dual {
        let e = self.re.exp();
        self.chain(e, e)
    }
    fn ln(self) -> Dual {
        self.chain(self.re.ln(), 1.0 / self.re)
    }
    fn sqrt(self) -> Dual {
        let r = self.re.sqrt();
        self.chain(r, 0.5 / r)
    }
    fn abs(self) -> Dual {
        self.chain(self.re.abs(), <f64 as Scalar>::sign(self.re))
    }
    /// sign is constant where it is differentiable (a ≠ 0): derivative 0.
    fn sign(self) -> Dual {
        Dual::new(<f64 as Scalar>::sign(self.re), 0.0)
    }
    /// atan2(y, x)′ = (x y′ − y x′)/(x² + y²).
    fn atan2(self, x: Dual) -> Dual {
        let y = self;
        let r2 = x.re * x.re + y.re * y.re;
        Dual::new(y.re.atan2(x.re), (x.re * y.eps - y.re * x.eps) / r2)
    }
    fn tanh(self) -> Dual {
        let t = self.re.tanh();
        self.chain(t, 1.0 - t * t)
    }
    fn asin(self) -> Dual {
        self.chain(self.re.asin(), 1.0 / (1.0 - self.re * self.re).sqrt())
    }
    fn acos(self) -> Dual {
        self.chain(self.re.acos(), -1.0 / (1.0 - self.re * self.re).sqrt())
    }
    /// (aⁿ)′ = n aⁿ⁻¹ a′ (0 for n = 0, also at a = 0).
    fn powi(self, n: i32) -> Dual {
        let slope = if n == 0 {
            0.0
        } else {
            f64::from(n) * self.re.powi(n - 1)
        };
        self.chain(self.re.powi(n), slope)
    }
    /// (aᵉ)′ = e aᵉ⁻¹ a′ + aᵉ ln a · e′; the second term only where e′ ≠ 0, so that
    /// a constant exponent of a ≤ 0 has a finite derivative.
    fn powf(self, e: Dual) -> Dual {
        let value = self.re.powf(e.re);
        let mut slope = e.re * self.re.powf(e.re - 1.0) * self.eps;
        if e.eps != 0.0 {
            slope += value * self.re.ln() * e.eps;
        }
        Dual::new(value, slope)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use kinodyn_sym::{Symbol, compile, parse};

    /// The tape's derivative in dual numbers against central differences of its
    /// f64 values, for an expression using every function.
    #[test]
    fn a_tape_in_dual_numbers_differentiates_it() {
        let text = "sin(x)*cos(y) + tan(x/3) + exp(-x*y) + ln(2 + x^2) + sqrt(3 + y) \
                    + abs(x - 2) + atan2(y, x) + tanh(x*y) + asin(x/4) + acos(y/5) \
                    + x^3/y + (1 + x^2)^(y/2)";
        let (x, y) = (Symbol::new("x"), Symbol::new("y"));
        let tape = compile(&[parse(text).unwrap()], &[x, y]).unwrap();
        let at = [0.7, 1.3];
        for j in 0..2 {
            let input: Vec<Dual> = (0..2)
                .map(|i| Dual::new(at[i], if i == j { 1.0 } else { 0.0 }))
                .collect();
            let mut out = [Dual::new(0.0, 0.0)];
            tape.eval(&input, &mut out, &mut tape.workspace());
            let h = 1e-6;
            let (mut p, mut m) = (at, at);
            p[j] += h;
            m[j] -= h;
            let fd = (tape.eval_vec(&p)[0] - tape.eval_vec(&m)[0]) / (2.0 * h);
            assert!((out[0].re - tape.eval_vec(&at)[0]).abs() < 1e-13, "value");
            assert!(
                (out[0].eps - fd).abs() < 1e-8,
                "d/d{j}: {} vs {fd}",
                out[0].eps
            );
        }
    }
}
