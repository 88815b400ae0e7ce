//! The executable form of a tape, and its evaluator.
//!
//! The instructions are translated once into a flat list of operations
//! ([`Op`](super::op::Op), run by [`execute`]): one `match` per operation — one
//! jump through a table — whose arms load their operands, compute and store.
//!
//! **Dot products.** The sums of products of mechanics compile to chains
//! `r = a₁·b₁ + c; r = a₂·b₂ + r; r = r − a₃·b₃; …` over one register `r`, or
//! starting from a product `r = a₁·b₁; r = a₂·b₂ + r; …`. Run one instruction at a
//! time, every link waits for the previous result to be stored and loaded again,
//! besides its dispatch. As one operation `r = ((c + a₁·b₁) + a₂·b₂) − a₃·b₃ …`
//! (or `(a₁·b₁ + a₂·b₂) − …`) the accumulator stays in a machine register and the
//! products, independent of it, overlap: the same operations in the same order, so
//! the same roundings (a + b = b + a exactly, acc + (−1)·p = acc − p exactly), at
//! about the latency of the additions alone. A link joins the chain when it is the
//! next instruction, adds to or subtracts from the register the chain writes, writes
//! that register again, and reads it as its accumulator only: the intermediate
//! values are then read by nothing else. Chains of 2 to 6 products hold their
//! factors in the operation, unrolled (one operation per length, with and without
//! subtractions); longer ones read (a, b, ±1) from a table of terms.
//!
//! **Register indices.** A program whose registers all fit in 256 (every tape of
//! the models up to the 6-link chain) holds them as `u8` and runs on the first 256
//! registers of the workspace as an array `[S; 256]`: an index of type `u8` is in
//! bounds by its type, so no bounds check is emitted, without `unsafe`. An operation
//! is then 16 bytes (four to a cache line). Larger programs hold `u32` indices and
//! index a slice, checked (an operation of 20 bytes; dot products from the table).
//!
//! **Cost**, counted with callgrind (machine instructions per evaluation, the
//! trigonometric kernels included): the 2-link arm's acceleration tape (13
//! instructions, 11 operations, one `SinCos2` of about 100) 323, against 435 for the
//! earlier two-level `match` (an enum of `Instr` or dot product) over checked `u32`
//! indices; the 6-link chain's (522 instructions, 216 operations) 7176 against
//! 11708. Outside the dot products an operation costs about 11 instructions of
//! dispatch (load the tag, jump through the table, advance, test the end) besides
//! its own loads, arithmetic and store; a product inside a dot product about 5.
//! Removing the bounds checks alone had measured no faster in wall-clock time
//! before (the checks are predicted branches): what pays is fewer operations and
//! fewer instructions per operation, together.

use super::instr::{Instr, Reg};
use super::op::{Index, Op, Term, execute};
use super::scalar::Scalar;

/// Registers of the file a `u8` program runs on.
const SMALL: usize = 256;

/// Most terms in one dot-product operation (its length is a `u8`); a longer chain
/// continues in a next operation accumulating into the same register.
const MAX_TERMS: usize = u8::MAX as usize;

/// The operations of a tape, with register indices of type `R`, and the terms of
/// their dot products.
#[derive(Clone, Debug)]
struct Ops<R: Index> {
    ops: Vec<Op<R>>,
    terms: Vec<Term<R>>,
    /// The registers of the outputs, in order.
    outputs: Vec<R>,
}

#[derive(Clone, Debug)]
enum Code {
    /// Registers below 256: run on `[S; 256]`, unchecked by type.
    Small(Ops<u8>),
    /// Any registers: run on a slice, checked.
    Large(Ops<u32>),
}

/// The executable form of a tape.
#[derive(Clone, Debug)]
pub(super) struct Program {
    code: Code,
    /// Length of the register file it runs on.
    file_len: usize,
}

/// (d, a, b, c, sign) of a multiply-add `r[d] = r[c] ± r[a]·r[b]`.
fn link(ins: &Instr) -> Option<(Reg, Reg, Reg, Reg, f64)> {
    match *ins {
        Instr::MulAdd(d, a, b, c) => Some((d, a, b, c, 1.0)),
        Instr::NegMulAdd(d, a, b, c) => Some((d, a, b, c, -1.0)),
        _ => None,
    }
}

/// Where a chain of multiply-adds starts: from register `c`, or from 0 with its
/// first term a plain product.
#[derive(Clone, Copy)]
enum Init {
    Register(Reg),
    Product,
}

/// (d, init, a, b, sign) of an instruction that may start a chain.
fn chain_start(ins: &Instr) -> Option<(Reg, Init, Reg, Reg, f64)> {
    match *ins {
        Instr::Mul(d, a, b) => Some((d, Init::Product, a, b, 1.0)),
        _ => link(ins).map(|(d, a, b, c, sign)| (d, Init::Register(c), a, b, sign)),
    }
}

/// `r` as an index of type `R`, if it fits.
fn idx<R: Index>(r: Reg) -> Option<R> {
    R::try_from(r).ok()
}

/// `ins` as an operation over indices `R` (None: an index does not fit).
fn single<R: Index>(ins: &Instr) -> Option<Op<R>> {
    let i = idx::<R>;
    Some(match *ins {
        Instr::Add(d, a, b) => Op::Add(i(d)?, i(a)?, i(b)?),
        Instr::Sub(d, a, b) => Op::Sub(i(d)?, i(a)?, i(b)?),
        Instr::Mul(d, a, b) => Op::Mul(i(d)?, i(a)?, i(b)?),
        Instr::Div(d, a, b) => Op::Div(i(d)?, i(a)?, i(b)?),
        Instr::MulAdd(d, a, b, c) => Op::MulAdd(i(d)?, i(a)?, i(b)?, i(c)?),
        Instr::MulSub(d, a, b, c) => Op::MulSub(i(d)?, i(a)?, i(b)?, i(c)?),
        Instr::NegMulAdd(d, a, b, c) => Op::NegMulAdd(i(d)?, i(a)?, i(b)?, i(c)?),
        Instr::Neg(d, a) => Op::Neg(i(d)?, i(a)?),
        Instr::Square(d, a) => Op::Square(i(d)?, i(a)?),
        Instr::Powi(d, a, n) => Op::Powi(i(d)?, i(a)?, n),
        Instr::Pow(d, a, b) => Op::Pow(i(d)?, i(a)?, i(b)?),
        Instr::Sin(d, a) => Op::Sin(i(d)?, i(a)?),
        Instr::Cos(d, a) => Op::Cos(i(d)?, i(a)?),
        Instr::SinCos(s, c, a) => Op::SinCos(i(s)?, i(c)?, i(a)?),
        Instr::SinCos2(d, a, b) => {
            // All four destinations d..d+4 must fit (`Index::after`).
            i(d.checked_add(3)?)?;
            Op::SinCos2(i(d)?, i(a)?, i(b)?)
        }
        Instr::Tan(d, a) => Op::Tan(i(d)?, i(a)?),
        Instr::Sqrt(d, a) => Op::Sqrt(i(d)?, i(a)?),
        Instr::Exp(d, a) => Op::Exp(i(d)?, i(a)?),
        Instr::Ln(d, a) => Op::Ln(i(d)?, i(a)?),
        Instr::Abs(d, a) => Op::Abs(i(d)?, i(a)?),
        Instr::Sign(d, a) => Op::Sign(i(d)?, i(a)?),
        Instr::Atan2(d, y, x) => Op::Atan2(i(d)?, i(y)?, i(x)?),
        Instr::Tanh(d, a) => Op::Tanh(i(d)?, i(a)?),
        Instr::Asin(d, a) => Op::Asin(i(d)?, i(a)?),
        Instr::Acos(d, a) => Op::Acos(i(d)?, i(a)?),
    })
}

/// The dot product of the chain `terms` (2 to [`Index::INLINE`] products) into
/// `d`, its factors (and signs, where one is subtracted) held in the operation.
fn inline<R: Index>(d: Reg, init: Init, terms: &[(Reg, Reg, f64)]) -> Option<Op<R>> {
    let mut ab = Vec::with_capacity(2 * terms.len());
    for &(a, b, _) in terms {
        ab.push(idx(a)?);
        ab.push(idx(b)?);
    }
    let (d, ab) = (idx(d)?, R::pack(&ab));
    let m = (terms.iter().enumerate())
        .filter(|(_, t)| t.2 < 0.0)
        .fold(0u8, |m, (k, _)| m | 1 << k);
    Some(match (init, m) {
        (Init::Register(c), 0) => {
            let c = idx(c)?;
            match terms.len() {
                2 => Op::Dot2(d, c, ab),
                3 => Op::Dot3(d, c, ab),
                4 => Op::Dot4(d, c, ab),
                5 => Op::Dot5(d, c, ab),
                _ => Op::Dot6(d, c, ab),
            }
        }
        (Init::Register(c), m) => {
            let c = idx(c)?;
            match terms.len() {
                2 => Op::SDot2(d, c, m, ab),
                3 => Op::SDot3(d, c, m, ab),
                4 => Op::SDot4(d, c, m, ab),
                5 => Op::SDot5(d, c, m, ab),
                _ => Op::SDot6(d, c, m, ab),
            }
        }
        (Init::Product, 0) => match terms.len() {
            2 => Op::MulDot2(d, ab),
            3 => Op::MulDot3(d, ab),
            4 => Op::MulDot4(d, ab),
            5 => Op::MulDot5(d, ab),
            _ => Op::MulDot6(d, ab),
        },
        (Init::Product, m) => match terms.len() {
            2 => Op::SMulDot2(d, m, ab),
            3 => Op::SMulDot3(d, m, ab),
            4 => Op::SMulDot4(d, m, ab),
            5 => Op::SMulDot5(d, m, ab),
            _ => Op::SMulDot6(d, m, ab),
        },
    })
}

/// The operations of `code` over indices `R` (None: an index does not fit).
fn build<R: Index>(code: &[Instr], outputs: &[Reg]) -> Option<Ops<R>> {
    let mut p = Ops {
        ops: Vec::new(),
        terms: Vec::new(),
        outputs: outputs.iter().map(|&o| idx(o)).collect::<Option<_>>()?,
    };
    let mut i = 0;
    while i < code.len() {
        let Some((d, init, a, b, sign)) = chain_start(&code[i]) else {
            p.ops.push(single(&code[i])?);
            i += 1;
            continue;
        };
        let mut chain = vec![(a, b, sign)];
        let mut j = i + 1;
        while let Some((d2, a2, b2, c2, sign)) = code.get(j).and_then(link) {
            if d2 != d || c2 != d || a2 == d || b2 == d {
                break;
            }
            chain.push((a2, b2, sign));
            j += 1;
        }
        if chain.len() == 1 {
            p.ops.push(single(&code[i])?);
        } else if chain.len() <= R::INLINE {
            p.ops.push(inline(d, init, &chain)?);
        } else {
            let dr: R = idx(d)?;
            for (k, part) in chain.chunks(MAX_TERMS).enumerate() {
                let start = u32::try_from(p.terms.len()).ok()?;
                for &(a, b, sign) in part {
                    p.terms.push(Term {
                        sign,
                        a: idx(a)?,
                        b: idx(b)?,
                    });
                }
                let len = part.len() as u8;
                p.ops.push(match (k, init) {
                    (0, Init::Product) => Op::MulDot { d: dr, len, start },
                    (0, Init::Register(c)) => Op::Dot {
                        d: dr,
                        c: idx(c)?,
                        len,
                        start,
                    },
                    _ => Op::Dot {
                        d: dr,
                        c: dr,
                        len,
                        start,
                    },
                });
            }
        }
        i = j;
    }
    Some(p)
}

impl Program {
    /// The executable form of `code` (instructions over `n_registers` registers)
    /// with its results in the registers `outputs`.
    pub fn new(code: &[Instr], n_registers: usize, outputs: &[Reg]) -> Program {
        if let Some(ops) = build::<u8>(code, outputs) {
            return Program {
                code: Code::Small(ops),
                file_len: n_registers.max(SMALL),
            };
        }
        let ops =
            build::<u32>(code, outputs).expect("a tape has fewer than 2^32 dot-product terms");
        Program {
            code: Code::Large(ops),
            file_len: n_registers,
        }
    }

    /// Length of the register file [`run`](Program::run) needs: at least the tape's
    /// registers, 256 for a program with `u8` indices.
    pub fn file_len(&self) -> usize {
        self.file_len
    }

    /// Runs the program on the register file `r` and copies its outputs into
    /// `out` (as many as both hold): for a `u8` program from the array of 256
    /// registers, so that neither the operations nor the copy check bounds.
    ///
    /// # Panics
    /// If `r` is shorter than [`file_len`](Program::file_len).
    #[inline(never)]
    pub fn run<S: Scalar>(&self, r: &mut [S], out: &mut [S]) {
        match &self.code {
            Code::Small(p) => {
                let file: &mut [S; SMALL] = r
                    .first_chunk_mut()
                    .expect("register file of at least 256 registers");
                execute(&p.ops, &p.terms, file);
                for (o, &k) in out.iter_mut().zip(&p.outputs) {
                    *o = file[usize::from(k)];
                }
            }
            Code::Large(p) => {
                execute(&p.ops, &p.terms, r);
                for (o, &k) in out.iter_mut().zip(&p.outputs) {
                    *o = r[k as usize];
                }
            }
        }
    }

    /// Number of operations (for tests of the construction).
    #[cfg(test)]
    fn len(&self) -> usize {
        match &self.code {
            Code::Small(p) => p.ops.len(),
            Code::Large(p) => p.ops.len(),
        }
    }
}

#[cfg(test)]
mod tests;
