//! The executable operations of a tape and the loop that runs them.
//!
//! One flat enum: every instruction of [`Instr`](super::Instr) with its register
//! operands narrowed to the program's index type `R`, plus the dot products, so that
//! each operation costs one `match` (one jump through a table). With `R = u8` an
//! operation is 16 bytes (four to a cache line), a dot product of up to 6 products
//! holding its 12 factors, and the register file is an array of 256 scalars indexed
//! by `u8`: every index is in bounds by its type, and no bounds check is emitted.

use super::scalar::Scalar;
use std::ops::IndexMut;

/// A register index of an executable program: `u8` (a file of 256 registers) or
/// `u32` (any file, indexing checked).
pub(super) trait Index: Copy + std::fmt::Debug + TryFrom<u32> {
    /// The operands of a dot product held in its operation: the factors
    /// (a₁, b₁, a₂, b₂, …) of up to [`INLINE`](Index::INLINE) products.
    type Pairs: Copy + std::fmt::Debug + AsRef<[Self]>;
    /// Most products of a dot product held in its operation (0: none, every dot
    /// product reads its terms from the table).
    const INLINE: usize;
    /// The factors `ab` (at most 2·[`INLINE`](Index::INLINE)), padded.
    fn pack(ab: &[Self]) -> Self::Pairs;
    /// The index as a position in the register file.
    fn at(self) -> usize;
    /// The index of the register `k` places after this one (k ≤ 3; in the file
    /// by the construction of the program).
    fn after(self, k: u8) -> usize;
}

impl Index for u8 {
    type Pairs = [u8; 12];
    const INLINE: usize = 6;
    fn pack(ab: &[u8]) -> [u8; 12] {
        let mut p = [0; 12];
        p[..ab.len()].copy_from_slice(ab);
        p
    }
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
    // An operation of u32 indices stays 20 bytes: its dot products use the table.
    type Pairs = [u32; 0];
    const INLINE: usize = 0;
    fn pack(_: &[u32]) -> [u32; 0] {
        []
    }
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
pub(super) enum Op<R: Index> {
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
    /// `DotN(d, c, ab)`: r[d] = r[c] + r[a₁]·r[b₁] + … + r[a_N]·r[b_N], left to right,
    /// the factors (a₁, b₁, …) held in `ab`.
    Dot2(R, R, R::Pairs),
    Dot3(R, R, R::Pairs),
    Dot4(R, R, R::Pairs),
    Dot5(R, R, R::Pairs),
    Dot6(R, R, R::Pairs),
    /// `MulDotN(d, ab)`: r[d] = r[a₁]·r[b₁] + … + r[a_N]·r[b_N], left to right.
    MulDot2(R, R::Pairs),
    MulDot3(R, R::Pairs),
    MulDot4(R, R::Pairs),
    MulDot5(R, R::Pairs),
    MulDot6(R, R::Pairs),
    /// `SDotN(d, c, signs, ab)`: as `DotN` with product k subtracted where bit k of
    /// `signs` is set.
    SDot2(R, R, u8, R::Pairs),
    SDot3(R, R, u8, R::Pairs),
    SDot4(R, R, u8, R::Pairs),
    SDot5(R, R, u8, R::Pairs),
    SDot6(R, R, u8, R::Pairs),
    /// `SMulDotN(d, signs, ab)`: as `MulDotN` with product k subtracted where bit k
    /// of `signs` is set (bit 0 is clear).
    SMulDot2(R, u8, R::Pairs),
    SMulDot3(R, u8, R::Pairs),
    SMulDot4(R, u8, R::Pairs),
    SMulDot5(R, u8, R::Pairs),
    SMulDot6(R, u8, R::Pairs),
}

/// acc + r[a_k]·r[b_k] for the pairs k = FROM..TO of `ab`, left to right (unrolled).
#[inline(always)]
fn sum<S, R, F, const FROM: usize, const TO: usize>(r: &F, mut acc: S, ab: &R::Pairs) -> S
where
    S: Scalar,
    R: Index,
    F: IndexMut<usize, Output = S> + ?Sized,
{
    let ab = ab.as_ref();
    for k in FROM..TO {
        acc = acc + r[ab[2 * k].at()] * r[ab[2 * k + 1].at()];
    }
    acc
}

/// ±1 by a bit of a sign mask.
const SIGNS: [f64; 2] = [1.0, -1.0];

/// acc ± r[a_k]·r[b_k] for the pairs k = FROM..TO of `ab`, left to right (unrolled),
/// subtracted where bit k of `signs` is set: acc + (−1)·p is acc − p exactly, and a
/// multiplication off the accumulator's chain is cheaper than a branch on the sign.
#[inline(always)]
fn signed_sum<S, R, F, const FROM: usize, const TO: usize>(
    r: &F,
    mut acc: S,
    signs: u8,
    ab: &R::Pairs,
) -> S
where
    S: Scalar,
    R: Index,
    F: IndexMut<usize, Output = S> + ?Sized,
{
    let ab = ab.as_ref();
    for k in FROM..TO {
        let sign = S::from_f64(SIGNS[usize::from((signs >> k) & 1)]);
        acc = acc + r[ab[2 * k].at()] * r[ab[2 * k + 1].at()] * sign;
    }
    acc
}

/// r[a₁]·r[b₁] + … + r[a_N]·r[b_N], left to right.
#[inline(always)]
fn products<S, R, F, const N: usize>(r: &F, ab: &R::Pairs) -> S
where
    S: Scalar,
    R: Index,
    F: IndexMut<usize, Output = S> + ?Sized,
{
    let p = ab.as_ref();
    let first = r[p[0].at()] * r[p[1].at()];
    sum::<S, R, F, 1, N>(r, first, ab)
}

/// Σₖ ±r[a_k]·r[b_k] over the N pairs of `ab`, the signs by the bits of `signs`,
/// from the first product (the sign of the first is +).
#[inline(always)]
fn signed_products<S, R, F, const N: usize>(r: &F, signs: u8, ab: &R::Pairs) -> S
where
    S: Scalar,
    R: Index,
    F: IndexMut<usize, Output = S> + ?Sized,
{
    let p = ab.as_ref();
    let first = r[p[0].at()] * r[p[1].at()];
    signed_sum::<S, R, F, 1, N>(r, first, signs, ab)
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
            Op::Dot2(d, c, ab) => r[d.at()] = sum::<S, R, F, 0, 2>(r, r[c.at()], &ab),
            Op::Dot3(d, c, ab) => r[d.at()] = sum::<S, R, F, 0, 3>(r, r[c.at()], &ab),
            Op::Dot4(d, c, ab) => r[d.at()] = sum::<S, R, F, 0, 4>(r, r[c.at()], &ab),
            Op::Dot5(d, c, ab) => r[d.at()] = sum::<S, R, F, 0, 5>(r, r[c.at()], &ab),
            Op::Dot6(d, c, ab) => r[d.at()] = sum::<S, R, F, 0, 6>(r, r[c.at()], &ab),
            Op::MulDot2(d, ab) => r[d.at()] = products::<S, R, F, 2>(r, &ab),
            Op::MulDot3(d, ab) => r[d.at()] = products::<S, R, F, 3>(r, &ab),
            Op::MulDot4(d, ab) => r[d.at()] = products::<S, R, F, 4>(r, &ab),
            Op::MulDot5(d, ab) => r[d.at()] = products::<S, R, F, 5>(r, &ab),
            Op::MulDot6(d, ab) => r[d.at()] = products::<S, R, F, 6>(r, &ab),
            Op::SDot2(d, c, m, ab) => r[d.at()] = signed_sum::<S, R, F, 0, 2>(r, r[c.at()], m, &ab),
            Op::SDot3(d, c, m, ab) => r[d.at()] = signed_sum::<S, R, F, 0, 3>(r, r[c.at()], m, &ab),
            Op::SDot4(d, c, m, ab) => r[d.at()] = signed_sum::<S, R, F, 0, 4>(r, r[c.at()], m, &ab),
            Op::SDot5(d, c, m, ab) => r[d.at()] = signed_sum::<S, R, F, 0, 5>(r, r[c.at()], m, &ab),
            Op::SDot6(d, c, m, ab) => r[d.at()] = signed_sum::<S, R, F, 0, 6>(r, r[c.at()], m, &ab),
            Op::SMulDot2(d, m, ab) => r[d.at()] = signed_products::<S, R, F, 2>(r, m, &ab),
            Op::SMulDot3(d, m, ab) => r[d.at()] = signed_products::<S, R, F, 3>(r, m, &ab),
            Op::SMulDot4(d, m, ab) => r[d.at()] = signed_products::<S, R, F, 4>(r, m, &ab),
            Op::SMulDot5(d, m, ab) => r[d.at()] = signed_products::<S, R, F, 5>(r, m, &ab),
            Op::SMulDot6(d, m, ab) => r[d.at()] = signed_products::<S, R, F, 6>(r, m, &ab),
        }
    }
}
