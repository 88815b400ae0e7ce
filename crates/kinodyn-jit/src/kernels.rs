//! The functions the generated code calls: each the interpreter's own
//! ([`Scalar`] for `f64`), so that a call computes what the interpreter's
//! instruction computes, bit for bit.
//!
//! They use the C calling convention, the one Cranelift's imported functions are
//! called with on the host. Two results (sin x, cos x) and four (the two lanes of
//! `sin_cos2`) are written through a reference to an array on the generated
//! function's stack.

use kinodyn_sym::compile::Scalar;

/// A function of the interpreter the generated code calls, by its symbol.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Kernel {
    Sin,
    Cos,
    SinCos,
    SinCos2,
    Tan,
    Exp,
    Ln,
    Sign,
    Atan2,
    Tanh,
    Asin,
    Acos,
    Powi,
    Pow,
}

/// The shape of a kernel's C signature.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Shape {
    /// `fn(f64) -> f64`
    Unary,
    /// `fn(f64, f64) -> f64`
    Binary,
    /// `fn(f64, i64) -> f64`
    Integer,
    /// `fn(f64, &mut [f64; 2])`
    Pair,
    /// `fn(f64, f64, &mut [f64; 4])`
    TwoPairs,
}

impl Kernel {
    /// Every kernel.
    pub(crate) const ALL: [Kernel; 14] = [
        Kernel::Sin,
        Kernel::Cos,
        Kernel::SinCos,
        Kernel::SinCos2,
        Kernel::Tan,
        Kernel::Exp,
        Kernel::Ln,
        Kernel::Sign,
        Kernel::Atan2,
        Kernel::Tanh,
        Kernel::Asin,
        Kernel::Acos,
        Kernel::Powi,
        Kernel::Pow,
    ];

    /// The symbol the generated code imports it by.
    pub(crate) fn symbol(self) -> &'static str {
        match self {
            Kernel::Sin => "kinodyn_sin",
            Kernel::Cos => "kinodyn_cos",
            Kernel::SinCos => "kinodyn_sin_cos",
            Kernel::SinCos2 => "kinodyn_sin_cos2",
            Kernel::Tan => "kinodyn_tan",
            Kernel::Exp => "kinodyn_exp",
            Kernel::Ln => "kinodyn_ln",
            Kernel::Sign => "kinodyn_sign",
            Kernel::Atan2 => "kinodyn_atan2",
            Kernel::Tanh => "kinodyn_tanh",
            Kernel::Asin => "kinodyn_asin",
            Kernel::Acos => "kinodyn_acos",
            Kernel::Powi => "kinodyn_powi",
            Kernel::Pow => "kinodyn_pow",
        }
    }

    /// Its C signature's shape.
    pub(crate) fn shape(self) -> Shape {
        match self {
            Kernel::Atan2 | Kernel::Pow => Shape::Binary,
            Kernel::Powi => Shape::Integer,
            Kernel::SinCos => Shape::Pair,
            Kernel::SinCos2 => Shape::TwoPairs,
            _ => Shape::Unary,
        }
    }

    /// The address of the Rust function, for the JIT's symbol table. Each
    /// function pointer is cast from its own type, which matches [`Kernel::shape`].
    pub(crate) fn address(self) -> *const u8 {
        match self {
            Kernel::Sin => sin as extern "C" fn(f64) -> f64 as *const u8,
            Kernel::Cos => cos as extern "C" fn(f64) -> f64 as *const u8,
            Kernel::SinCos => sin_cos as extern "C" fn(f64, &mut [f64; 2]) as *const u8,
            Kernel::SinCos2 => sin_cos2 as extern "C" fn(f64, f64, &mut [f64; 4]) as *const u8,
            Kernel::Tan => tan as extern "C" fn(f64) -> f64 as *const u8,
            Kernel::Exp => exp as extern "C" fn(f64) -> f64 as *const u8,
            Kernel::Ln => ln as extern "C" fn(f64) -> f64 as *const u8,
            Kernel::Sign => sign as extern "C" fn(f64) -> f64 as *const u8,
            Kernel::Atan2 => atan2 as extern "C" fn(f64, f64) -> f64 as *const u8,
            Kernel::Tanh => tanh as extern "C" fn(f64) -> f64 as *const u8,
            Kernel::Asin => asin as extern "C" fn(f64) -> f64 as *const u8,
            Kernel::Acos => acos as extern "C" fn(f64) -> f64 as *const u8,
            Kernel::Powi => powi as extern "C" fn(f64, i64) -> f64 as *const u8,
            Kernel::Pow => pow as extern "C" fn(f64, f64) -> f64 as *const u8,
        }
    }
}

extern "C" fn sin(x: f64) -> f64 {
    Scalar::sin(x)
}

extern "C" fn cos(x: f64) -> f64 {
    Scalar::cos(x)
}

/// out = (sin x, cos x).
extern "C" fn sin_cos(x: f64, out: &mut [f64; 2]) {
    let (s, c) = Scalar::sin_cos(x);
    *out = [s, c];
}

/// out = (sin a, sin b, cos a, cos b): the registers d..d+4 of `SinCos2`.
extern "C" fn sin_cos2(a: f64, b: f64, out: &mut [f64; 4]) {
    let ([sa, sb], [ca, cb]) = <f64 as Scalar>::sin_cos2([a, b]);
    *out = [sa, sb, ca, cb];
}

extern "C" fn tan(x: f64) -> f64 {
    Scalar::tan(x)
}

extern "C" fn exp(x: f64) -> f64 {
    Scalar::exp(x)
}

extern "C" fn ln(x: f64) -> f64 {
    Scalar::ln(x)
}

extern "C" fn sign(x: f64) -> f64 {
    Scalar::sign(x)
}

extern "C" fn atan2(y: f64, x: f64) -> f64 {
    Scalar::atan2(y, x)
}

extern "C" fn tanh(x: f64) -> f64 {
    Scalar::tanh(x)
}

extern "C" fn asin(x: f64) -> f64 {
    Scalar::asin(x)
}

extern "C" fn acos(x: f64) -> f64 {
    Scalar::acos(x)
}

/// xⁿ, n an `i32` of the tape passed widened (exactly) to 64 bits.
extern "C" fn powi(x: f64, n: i64) -> f64 {
    // The generated code passes the tape's i32 sign-extended: the narrowing is exact.
    Scalar::powi(x, n as i32)
}

extern "C" fn pow(x: f64, e: f64) -> f64 {
    Scalar::powf(x, e)
}
