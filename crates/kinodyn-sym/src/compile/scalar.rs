//! The number type a tape evaluates in.
//!
//! A [`Tape`](super::Tape) is evaluated in any type that implements [`Scalar`]: the
//! field operations and the functions of the expression language. `f64` is the
//! reference; `f32` is provided for speed where the precision suffices. Constants of
//! the tape are stored as `f64` and converted with [`Scalar::from_f64`].

use super::native::NativeCode;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A number type with the operations of the expression language.
///
/// Every function has the meaning of the `f64` method of the same name; `sign` is
/// −1, 0 or 1 (NaN for NaN), as [`Func::Sign`](crate::Func::Sign).
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The nearest value to the constant `c`.
    fn from_f64(c: f64) -> Self;
    /// sin x
    fn sin(self) -> Self;
    /// cos x
    fn cos(self) -> Self;
    /// (sin x, cos x) in one evaluation.
    fn sin_cos(self) -> (Self, Self);
    /// ((sin a, sin b), (cos a, cos b)) for x = (a, b), each lane equal to
    /// [`Scalar::sin_cos`] of its argument; a type may evaluate both lanes at once
    /// (`f64`: [`crate::trig_kernel::sin_cos2`]). By default, two `sin_cos`.
    #[inline]
    fn sin_cos2(x: [Self; 2]) -> ([Self; 2], [Self; 2]) {
        let (p, q) = (x[0].sin_cos(), x[1].sin_cos());
        ([p.0, q.0], [p.1, q.1])
    }
    /// tan x
    fn tan(self) -> Self;
    /// eˣ
    fn exp(self) -> Self;
    /// ln x
    fn ln(self) -> Self;
    /// √x
    fn sqrt(self) -> Self;
    /// |x|
    fn abs(self) -> Self;
    /// sign x ∈ {−1, 0, 1}
    fn sign(self) -> Self;
    /// atan2(self, x): the angle of the point (x, self).
    fn atan2(self, x: Self) -> Self;
    /// tanh x
    fn tanh(self) -> Self;
    /// asin x
    fn asin(self) -> Self;
    /// acos x
    fn acos(self) -> Self;
    /// xⁿ for an integer n.
    fn powi(self, n: i32) -> Self;
    /// xᵉ for a real e.
    fn powf(self, e: Self) -> Self;
    /// Runs a tape's machine code on (x, y) into `out` if it computes in this type
    /// (`f64`), returning whether it ran; every other type returns `false` and is
    /// evaluated by the interpreter.
    #[inline(always)]
    fn run_native(code: &dyn NativeCode, x: &[Self], y: &[Self], out: &mut [Self]) -> bool {
        let _ = (code, x, y, out);
        false
    }
}

/// The methods of [`Scalar`] for a float type, its sine and cosine given.
macro_rules! float_methods {
    ($t:ty, $sin:path, $cos:path, $sin_cos:path, $sin_cos2:path) => {
        #[inline]
        fn from_f64(c: f64) -> Self {
            c as $t
        }
        #[inline]
        fn sin(self) -> Self {
            $sin(self)
        }
        #[inline]
        fn cos(self) -> Self {
            $cos(self)
        }
        #[inline]
        fn sin_cos(self) -> (Self, Self) {
            $sin_cos(self)
        }
        #[inline(always)]
        fn sin_cos2(x: [Self; 2]) -> ([Self; 2], [Self; 2]) {
            $sin_cos2(x)
        }
        #[inline]
        fn tan(self) -> Self {
            <$t>::tan(self)
        }
        #[inline]
        fn exp(self) -> Self {
            <$t>::exp(self)
        }
        #[inline]
        fn ln(self) -> Self {
            <$t>::ln(self)
        }
        #[inline]
        fn sqrt(self) -> Self {
            <$t>::sqrt(self)
        }
        #[inline]
        fn abs(self) -> Self {
            <$t>::abs(self)
        }
        #[inline]
        fn sign(self) -> Self {
            if self > 0.0 {
                1.0
            } else if self < 0.0 {
                -1.0
            } else if self == 0.0 {
                0.0
            } else {
                <$t>::NAN
            }
        }
        #[inline]
        fn atan2(self, x: Self) -> Self {
            <$t>::atan2(self, x)
        }
        #[inline]
        fn tanh(self) -> Self {
            <$t>::tanh(self)
        }
        #[inline]
        fn asin(self) -> Self {
            <$t>::asin(self)
        }
        #[inline]
        fn acos(self) -> Self {
            <$t>::acos(self)
        }
        #[inline]
        fn powi(self, n: i32) -> Self {
            <$t>::powi(self, n)
        }
        #[inline]
        fn powf(self, e: Self) -> Self {
            <$t>::powf(self, e)
        }
    };
}

/// Two f32 `sin_cos` calls, lane by lane.
#[inline]
fn f32_sin_cos2(x: [f32; 2]) -> ([f32; 2], [f32; 2]) {
    let (p, q) = (x[0].sin_cos(), x[1].sin_cos());
    ([p.0, q.0], [p.1, q.1])
}

// f64: the tapes' own sine and cosine (crate::trig_kernel), about half the standard
// library's time, and two of them in two lanes; machine code attached to a tape runs
// in f64.
impl Scalar for f64 {
    #[inline(always)]
    fn run_native(code: &dyn NativeCode, x: &[f64], y: &[f64], out: &mut [f64]) -> bool {
        code.eval_split(x, y, out);
        true
    }
    float_methods!(
        f64,
        crate::trig_kernel::sin,
        crate::trig_kernel::cos,
        crate::trig_kernel::sin_cos,
        crate::trig_kernel::sin_cos2
    );
}

impl Scalar for f32 {
    float_methods!(f32, f32::sin, f32::cos, f32::sin_cos, f32_sin_cos2);
}
