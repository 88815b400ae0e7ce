//! The instruction set of a tape.
//!
//! Every instruction reads registers and writes registers of one register file
//! `r` (a slice of scalars indexed by `u32`). The first field is always the
//! destination. Operands are read before the destination is written, so a
//! destination may coincide with an operand. An instruction is 20 bytes.

use std::fmt;

/// A register index.
pub type Reg = u32;

/// One tape instruction; `r` is the register file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Instr {
    /// `Add(d, a, b)`: `r[d] = r[a] + r[b]`
    Add(Reg, Reg, Reg),
    /// `Sub(d, a, b)`: `r[d] = r[a] − r[b]`
    Sub(Reg, Reg, Reg),
    /// `Mul(d, a, b)`: `r[d] = r[a] · r[b]`
    Mul(Reg, Reg, Reg),
    /// `Div(d, a, b)`: `r[d] = r[a] / r[b]`
    Div(Reg, Reg, Reg),
    /// `MulAdd(d, a, b, c)`: `r[d] = r[a] · r[b] + r[c]` (two roundings, not a fused FMA)
    MulAdd(Reg, Reg, Reg, Reg),
    /// `MulSub(d, a, b, c)`: `r[d] = r[a] · r[b] − r[c]`
    MulSub(Reg, Reg, Reg, Reg),
    /// `NegMulAdd(d, a, b, c)`: `r[d] = r[c] − r[a] · r[b]`
    NegMulAdd(Reg, Reg, Reg, Reg),
    /// `Neg(d, a)`: `r[d] = −r[a]`
    Neg(Reg, Reg),
    /// `Square(d, a)`: `r[d] = r[a]²`
    Square(Reg, Reg),
    /// `Powi(d, a, n)`: `r[d] = r[a]ⁿ`, for exponents too large to unroll into products.
    Powi(Reg, Reg, i32),
    /// `Pow(d, a, b)`: `r[d] = r[a]^r[b]`, real exponent.
    Pow(Reg, Reg, Reg),
    /// `Sin(d, a)`: `r[d] = sin r[a]`
    Sin(Reg, Reg),
    /// `Cos(d, a)`: `r[d] = cos r[a]`
    Cos(Reg, Reg),
    /// `SinCos(s, c, a)`: `(r[s], r[c]) = (sin r[a], cos r[a])` in one evaluation.
    SinCos(Reg, Reg, Reg),
    /// `SinCos2(d, a, b)`: `(r[d], r[d+1]) = (sin r[a], sin r[b])` and
    /// `(r[d+2], r[d+3]) = (cos r[a], cos r[b])`, both arguments in one two-lane
    /// evaluation ([`Scalar::sin_cos2`](super::Scalar::sin_cos2)); it writes the
    /// four consecutive registers `d..d+4`.
    SinCos2(Reg, Reg, Reg),
    /// `Tan(d, a)`: `r[d] = tan r[a]`
    Tan(Reg, Reg),
    /// `Sqrt(d, a)`: `r[d] = √r[a]`
    Sqrt(Reg, Reg),
    /// `Exp(d, a)`: `r[d] = exp r[a]`
    Exp(Reg, Reg),
    /// `Ln(d, a)`: `r[d] = ln r[a]`
    Ln(Reg, Reg),
    /// `Abs(d, a)`: `r[d] = |r[a]|`
    Abs(Reg, Reg),
    /// `Sign(d, a)`: `r[d] = sign r[a]` ∈ {−1, 0, 1}
    Sign(Reg, Reg),
    /// `Atan2(d, y, x)`: `r[d] = atan2(r[y], r[x])`
    Atan2(Reg, Reg, Reg),
    /// `Tanh(d, a)`: `r[d] = tanh r[a]`
    Tanh(Reg, Reg),
    /// `Asin(d, a)`: `r[d] = asin r[a]`
    Asin(Reg, Reg),
    /// `Acos(d, a)`: `r[d] = acos r[a]`
    Acos(Reg, Reg),
}

impl fmt::Display for Instr {
    /// One line of assembly-like text, e.g. `r5 = r0 * r3`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let unary = |f: &mut fmt::Formatter<'_>, d: Reg, name: &str, a: Reg| {
            write!(f, "r{d} = {name}(r{a})")
        };
        match *self {
            Instr::Add(d, a, b) => write!(f, "r{d} = r{a} + r{b}"),
            Instr::Sub(d, a, b) => write!(f, "r{d} = r{a} - r{b}"),
            Instr::Mul(d, a, b) => write!(f, "r{d} = r{a} * r{b}"),
            Instr::Div(d, a, b) => write!(f, "r{d} = r{a} / r{b}"),
            Instr::MulAdd(d, a, b, c) => write!(f, "r{d} = r{a} * r{b} + r{c}"),
            Instr::MulSub(d, a, b, c) => write!(f, "r{d} = r{a} * r{b} - r{c}"),
            Instr::NegMulAdd(d, a, b, c) => write!(f, "r{d} = r{c} - r{a} * r{b}"),
            Instr::Neg(d, a) => write!(f, "r{d} = -r{a}"),
            Instr::Square(d, a) => write!(f, "r{d} = r{a}^2"),
            Instr::Powi(d, a, n) => write!(f, "r{d} = r{a}^{n}"),
            Instr::Pow(d, a, b) => write!(f, "r{d} = r{a}^r{b}"),
            Instr::SinCos(s, c, a) => write!(f, "r{s}, r{c} = sincos(r{a})"),
            Instr::SinCos2(d, a, b) => write!(
                f,
                "(r{d}, r{}), (r{}, r{}) = sincos2(r{a}, r{b})",
                d + 1,
                d + 2,
                d + 3
            ),
            Instr::Atan2(d, y, x) => write!(f, "r{d} = atan2(r{y}, r{x})"),
            Instr::Sin(d, a) => unary(f, d, "sin", a),
            Instr::Cos(d, a) => unary(f, d, "cos", a),
            Instr::Tan(d, a) => unary(f, d, "tan", a),
            Instr::Sqrt(d, a) => unary(f, d, "sqrt", a),
            Instr::Exp(d, a) => unary(f, d, "exp", a),
            Instr::Ln(d, a) => unary(f, d, "ln", a),
            Instr::Abs(d, a) => unary(f, d, "abs", a),
            Instr::Sign(d, a) => unary(f, d, "sign", a),
            Instr::Tanh(d, a) => unary(f, d, "tanh", a),
            Instr::Asin(d, a) => unary(f, d, "asin", a),
            Instr::Acos(d, a) => unary(f, d, "acos", a),
        }
    }
}

impl Instr {
    /// The registers read, in order, and how many there are.
    pub(super) fn operands(&self) -> ([Reg; 3], usize) {
        match *self {
            Instr::MulAdd(_, a, b, c)
            | Instr::MulSub(_, a, b, c)
            | Instr::NegMulAdd(_, a, b, c) => ([a, b, c], 3),
            Instr::Add(_, a, b)
            | Instr::Sub(_, a, b)
            | Instr::Mul(_, a, b)
            | Instr::Div(_, a, b)
            | Instr::Pow(_, a, b)
            | Instr::Atan2(_, a, b)
            | Instr::SinCos2(_, a, b) => ([a, b, b], 2),
            Instr::SinCos(_, _, a) => ([a, a, a], 1),
            Instr::Neg(_, a)
            | Instr::Square(_, a)
            | Instr::Powi(_, a, _)
            | Instr::Sin(_, a)
            | Instr::Cos(_, a)
            | Instr::Tan(_, a)
            | Instr::Sqrt(_, a)
            | Instr::Exp(_, a)
            | Instr::Ln(_, a)
            | Instr::Abs(_, a)
            | Instr::Sign(_, a)
            | Instr::Tanh(_, a)
            | Instr::Asin(_, a)
            | Instr::Acos(_, a) => ([a, a, a], 1),
        }
    }

    /// The registers written, in order, and how many there are.
    pub(super) fn destinations(&self) -> ([Reg; 4], usize) {
        match *self {
            Instr::SinCos(s, c, _) => ([s, c, c, c], 2),
            Instr::SinCos2(d, ..) => ([d, d + 1, d + 2, d + 3], 4),
            Instr::MulAdd(d, ..) | Instr::MulSub(d, ..) | Instr::NegMulAdd(d, ..) => {
                ([d, d, d, d], 1)
            }
            Instr::Add(d, ..)
            | Instr::Sub(d, ..)
            | Instr::Mul(d, ..)
            | Instr::Div(d, ..)
            | Instr::Pow(d, ..)
            | Instr::Atan2(d, ..)
            | Instr::Neg(d, _)
            | Instr::Square(d, _)
            | Instr::Powi(d, ..)
            | Instr::Sin(d, _)
            | Instr::Cos(d, _)
            | Instr::Tan(d, _)
            | Instr::Sqrt(d, _)
            | Instr::Exp(d, _)
            | Instr::Ln(d, _)
            | Instr::Abs(d, _)
            | Instr::Sign(d, _)
            | Instr::Tanh(d, _)
            | Instr::Asin(d, _)
            | Instr::Acos(d, _) => ([d, d, d, d], 1),
        }
    }

    /// The same instruction writing to `d` (the sine's register for `SinCos`, the
    /// first of the four for `SinCos2`).
    pub(super) fn with_destination(self, d: Reg) -> Instr {
        use Instr::*;
        match self {
            Add(_, a, b) => Add(d, a, b),
            MulAdd(_, a, b, c) => MulAdd(d, a, b, c),
            MulSub(_, a, b, c) => MulSub(d, a, b, c),
            NegMulAdd(_, a, b, c) => NegMulAdd(d, a, b, c),
            Sub(_, a, b) => Sub(d, a, b),
            Mul(_, a, b) => Mul(d, a, b),
            Div(_, a, b) => Div(d, a, b),
            Pow(_, a, b) => Pow(d, a, b),
            Atan2(_, a, b) => Atan2(d, a, b),
            SinCos(_, c, a) => SinCos(d, c, a),
            SinCos2(_, a, b) => SinCos2(d, a, b),
            Powi(_, a, n) => Powi(d, a, n),
            Neg(_, a) => Neg(d, a),
            Square(_, a) => Square(d, a),
            Sin(_, a) => Sin(d, a),
            Cos(_, a) => Cos(d, a),
            Tan(_, a) => Tan(d, a),
            Sqrt(_, a) => Sqrt(d, a),
            Exp(_, a) => Exp(d, a),
            Ln(_, a) => Ln(d, a),
            Abs(_, a) => Abs(d, a),
            Sign(_, a) => Sign(d, a),
            Tanh(_, a) => Tanh(d, a),
            Asin(_, a) => Asin(d, a),
            Acos(_, a) => Acos(d, a),
        }
    }

    /// The same instruction with every register (destinations and operands) renamed;
    /// for `SinCos2` the renaming must keep its four destinations consecutive.
    pub(super) fn renamed(self, f: impl Fn(Reg) -> Reg) -> Instr {
        use Instr::*;
        match self {
            Add(d, a, b) => Add(f(d), f(a), f(b)),
            MulAdd(d, a, b, c) => MulAdd(f(d), f(a), f(b), f(c)),
            MulSub(d, a, b, c) => MulSub(f(d), f(a), f(b), f(c)),
            NegMulAdd(d, a, b, c) => NegMulAdd(f(d), f(a), f(b), f(c)),
            Sub(d, a, b) => Sub(f(d), f(a), f(b)),
            Mul(d, a, b) => Mul(f(d), f(a), f(b)),
            Div(d, a, b) => Div(f(d), f(a), f(b)),
            Pow(d, a, b) => Pow(f(d), f(a), f(b)),
            Atan2(d, a, b) => Atan2(f(d), f(a), f(b)),
            SinCos(s, c, a) => SinCos(f(s), f(c), f(a)),
            SinCos2(d, a, b) => SinCos2(f(d), f(a), f(b)),
            Powi(d, a, n) => Powi(f(d), f(a), n),
            Neg(d, a) => Neg(f(d), f(a)),
            Square(d, a) => Square(f(d), f(a)),
            Sin(d, a) => Sin(f(d), f(a)),
            Cos(d, a) => Cos(f(d), f(a)),
            Tan(d, a) => Tan(f(d), f(a)),
            Sqrt(d, a) => Sqrt(f(d), f(a)),
            Exp(d, a) => Exp(f(d), f(a)),
            Ln(d, a) => Ln(f(d), f(a)),
            Abs(d, a) => Abs(f(d), f(a)),
            Sign(d, a) => Sign(f(d), f(a)),
            Tanh(d, a) => Tanh(f(d), f(a)),
            Asin(d, a) => Asin(f(d), f(a)),
            Acos(d, a) => Acos(f(d), f(a)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_instruction_is_twenty_bytes() {
        assert_eq!(std::mem::size_of::<Instr>(), 20);
    }
}
