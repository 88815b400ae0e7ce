//! The executable operations of a tape and the loop that runs them.
//!
//! One flat enum: every instruction of [`Instr`](super::Instr) with its register
//! operands narrowed to the program's index type `R`, plus the dot products, so that
//! each operation costs one `match` (one jump through a table). With `R = u8` an
//! operation is 8 bytes (eight to a cache line) and the register file is an array
//! of 256 scalars indexed by `u8`: every index is in bounds by its type, and no
//! bounds check is emitted.

use super::scalar::Scalar;
use std::ops::IndexMut;

/// A register index of an executable program: `u8` (a file of 256 registers) or
/// `u32` (any file, indexing checked).
pub(super) trait Index: Copy + std::fmt::Debug + TryFrom<u32> {
    /// The index as a position in the register file.
    fn at(self) -> usize;
    /// The index of the register `k` places after this one (k ≤ 3; in the file
    /// by the construction of the program).
    fn after(self, k: u8) -> usize;
}

impl Index for u8 {
    #[inline(always)]
    fn at(self) -> usize {
        self as usize
    }
    #[inline(always)]
    fn after(self, k: u8) -> usize {
        // Checked at construction not to wrap; wrapping keeps the index a u8, so
        // in bounds of the 256-register file without a check.
        self.wrapping_add(k) as usize
    }
}

impl Index for u32 {
    #[inline(always)]
    fn at(self) -> usize {
        self as usize
    }
    #[inline(always)]
    fn after(self, k: u8) -> usize {
        self as usize + k as usize
    }
}

/// One product of a dot product: ± r[a] · r[b].
#[derive(Clone, Copy, Debug)]
pub(super) struct Term<R> {
    /// −1 where the product is subtracted (`NegMulAdd`), 1 where it is added
    /// (`MulAdd`): acc + (−1)·p is acc − p exactly, and a multiplication off the
    /// accumulator's chain is cheaper than a branch on the sign.
    pub sign: f64,
    pub a: R,
    pub b: R,
}

/// An executable operation over registers indexed by `R`; each instruction of
/// [`Instr`](super::Instr) of the same name computes the same.
#[derive(Clone, Copy, Debug)]
pub(super) enum Op<R> {
    Add(R, R, R),
    Sub(R, R, R),
    Mul(R, R, R),
    Div(R, R, R),
    MulAdd(R, R, R, R),
    MulSub(R, R, R, R),
    NegMulAdd(R, R, R, R),
    Neg(R, R),
    Square(R, R),
    Powi(R, R, i32),
    Pow(R, R, R),
    Sin(R, R),
    Cos(R, R),
    SinCos(R, R, R),
    SinCos2(R, R, R),
    Tan(R, R),
    Sqrt(R, R),
    Exp(R, R),
    Ln(R, R),
    Abs(R, R),
    Sign(R, R),
    Atan2(R, R, R),
    Tanh(R, R),
    Asin(R, R),
    Acos(R, R),
    /// r[d] = r[c] ± r[a]·r[b] for the `len` terms from `start`, accumulated left
    /// to right.
    Dot {
        d: R,
        c: R,
        len: u8,
        start: u32,
    },
    /// r[d] = r[a]·r[b] of the term `start`, then ± r[a]·r[b] of the following
    /// `len − 1` terms, left to right (a product followed by multiply-adds into
    /// its register).
    MulDot {
        d: R,
        len: u8,
        start: u32,
    },
}

/// Runs `ops` on the register file `r` (the terms of their dot products in `terms`).
///
/// Generic over the file: on `[S; 256]` with `R = u8` the indexing is unchecked by
/// construction, on `[S]` it is checked.
#[inline(always)]
pub(super) fn execute<S, R, F>(ops: &[Op<R>], terms: &[Term<R>], r: &mut F)
where
    S: Scalar,
    R: Index,
    F: IndexMut<usize, Output = S> + ?Sized,
{
    for op in ops {
        match *op {
            Op::Add(d, a, b) => r[d.at()] = r[a.at()] + r[b.at()],
            Op::Sub(d, a, b) => r[d.at()] = r[a.at()] - r[b.at()],
            Op::Mul(d, a, b) => r[d.at()] = r[a.at()] * r[b.at()],
            Op::Div(d, a, b) => r[d.at()] = r[a.at()] / r[b.at()],
            Op::MulAdd(d, a, b, c) => r[d.at()] = r[a.at()] * r[b.at()] + r[c.at()],
            Op::MulSub(d, a, b, c) => r[d.at()] = r[a.at()] * r[b.at()] - r[c.at()],
            Op::NegMulAdd(d, a, b, c) => r[d.at()] = r[c.at()] - r[a.at()] * r[b.at()],
            Op::Neg(d, a) => r[d.at()] = -r[a.at()],
            Op::Square(d, a) => {
                let v = r[a.at()];
                r[d.at()] = v * v
            }
            Op::Powi(d, a, n) => r[d.at()] = r[a.at()].powi(n),
            Op::Pow(d, a, b) => r[d.at()] = r[a.at()].powf(r[b.at()]),
            Op::Sin(d, a) => r[d.at()] = r[a.at()].sin(),
            Op::Cos(d, a) => r[d.at()] = r[a.at()].cos(),
            Op::SinCos(s, c, a) => {
                let (sv, cv) = r[a.at()].sin_cos();
                r[s.at()] = sv;
                r[c.at()] = cv;
            }
            Op::SinCos2(d, a, b) => {
                let ([sa, sb], [ca, cb]) = S::sin_cos2([r[a.at()], r[b.at()]]);
                r[d.at()] = sa;
                r[d.after(1)] = sb;
                r[d.after(2)] = ca;
                r[d.after(3)] = cb;
            }
            Op::Tan(d, a) => r[d.at()] = r[a.at()].tan(),
            Op::Sqrt(d, a) => r[d.at()] = r[a.at()].sqrt(),
            Op::Exp(d, a) => r[d.at()] = r[a.at()].exp(),
            Op::Ln(d, a) => r[d.at()] = r[a.at()].ln(),
            Op::Abs(d, a) => r[d.at()] = r[a.at()].abs(),
            Op::Sign(d, a) => r[d.at()] = r[a.at()].sign(),
            Op::Atan2(d, y, x) => r[d.at()] = r[y.at()].atan2(r[x.at()]),
            Op::Tanh(d, a) => r[d.at()] = r[a.at()].tanh(),
            Op::Asin(d, a) => r[d.at()] = r[a.at()].asin(),
            Op::Acos(d, a) => r[d.at()] = r[a.at()].acos(),
            Op::Dot { d, c, len, start } => {
                let start = start as usize;
                let mut acc = r[c.at()];
                for t in &terms[start..start + len as usize] {
                    acc = acc + r[t.a.at()] * r[t.b.at()] * S::from_f64(t.sign);
                }
                r[d.at()] = acc;
            }
            Op::MulDot { d, len, start } => {
                let start = start as usize;
                let first = terms[start];
                let mut acc = r[first.a.at()] * r[first.b.at()];
                for t in &terms[start + 1..start + len as usize] {
                    acc = acc + r[t.a.at()] * r[t.b.at()] * S::from_f64(t.sign);
                }
                r[d.at()] = acc;
            }
        }
    }
}
