//! The executable form of a tape: its instructions with chains of multiply-adds
//! into one accumulator joined into one dot-product operation, and the evaluator.
//!
//! The sums of products of mechanics compile to chains
//! `r = a₁·b₁ + c; r = a₂·b₂ + r; r = r − a₃·b₃; …` over one register `r`. Run one
//! instruction at a time, every link waits for the previous result to be stored and
//! loaded again, besides its dispatch. As one operation
//! `r = ((c + a₁·b₁) + a₂·b₂) − a₃·b₃ …` the accumulator stays in a machine register
//! and the products, independent of it, overlap: the same operations in the same
//! order, so the same roundings (a + b = b + a exactly), at about the latency of the
//! additions alone.
//!
//! A link joins the chain when it is the next instruction, adds to or subtracts
//! from the register the chain writes, writes that register again, and reads it as
//! its accumulator only: the intermediate values are then read by nothing else.

use super::instr::{Instr, Reg};
use super::scalar::Scalar;

/// One product of a dot-product chain: ± r[a] · r[b].
#[derive(Clone, Copy, Debug)]
struct Term {
    a: Reg,
    b: Reg,
    /// −1 where the product is subtracted (`NegMulAdd`), 1 where it is added
    /// (`MulAdd`): acc + (−1)·p is acc − p exactly, and a multiplication off the
    /// accumulator's chain is cheaper than a branch on the sign.
    sign: f64,
}

/// An executable operation.
#[derive(Clone, Copy, Debug)]
enum Op {
    /// An instruction of the tape as it is.
    Single(Instr),
    /// `Dot(d, c, start, end)`: r[d] = r[c] ± r[a]·r[b] for the terms
    /// `start..end` in order, accumulated left to right.
    Dot(Reg, Reg, u32, u32),
}

/// The operations of a tape and the terms of its dot products.
#[derive(Clone, Debug, Default)]
pub(super) struct Program {
    ops: Vec<Op>,
    terms: Vec<Term>,
}

/// (d, a, b, c, negative) of a multiply-add `r[d] = r[c] ± r[a]·r[b]`.
fn link(ins: &Instr) -> Option<(Reg, Reg, Reg, Reg, f64)> {
    match *ins {
        Instr::MulAdd(d, a, b, c) => Some((d, a, b, c, 1.0)),
        Instr::NegMulAdd(d, a, b, c) => Some((d, a, b, c, -1.0)),
        _ => None,
    }
}

impl Program {
    /// The executable form of `code` (instructions over registers).
    pub fn new(code: &[Instr]) -> Program {
        let mut p = Program::default();
        let mut i = 0;
        while i < code.len() {
            let Some((d, a, b, c, sign)) = link(&code[i]) else {
                p.ops.push(Op::Single(code[i]));
                i += 1;
                continue;
            };
            let start = p.terms.len();
            p.terms.push(Term { a, b, sign });
            let mut j = i + 1;
            while let Some((d2, a2, b2, c2, sign)) = code.get(j).and_then(link) {
                if d2 != d || c2 != d || a2 == d || b2 == d {
                    break;
                }
                p.terms.push(Term { a: a2, b: b2, sign });
                j += 1;
            }
            if j == i + 1 {
                p.terms.pop();
                p.ops.push(Op::Single(code[i]));
            } else {
                let index = |k: usize| u32::try_from(k).expect("more than 2^32 terms");
                p.ops
                    .push(Op::Dot(d, c, index(start), index(p.terms.len())));
            }
            i = j;
        }
        p
    }

    /// Runs the program on the register file `r`.
    ///
    /// Indexing is bounds-checked; the checks are predicted branches, and removing them
    /// (a fixed-size register array indexed modulo its power-of-two length) measured no
    /// faster: the cost is the dispatch and the store-to-load latency between
    /// dependent instructions, which the dot products cut.
    pub fn run<S: Scalar>(&self, r: &mut [S]) {
        for op in &self.ops {
            match *op {
                Op::Single(ins) => single(ins, r),
                Op::Dot(d, c, start, end) => {
                    let mut acc = r[c as usize];
                    for t in &self.terms[start as usize..end as usize] {
                        acc = acc + r[t.a as usize] * r[t.b as usize] * S::from_f64(t.sign);
                    }
                    r[d as usize] = acc;
                }
            }
        }
    }
}

/// Runs one instruction on `r`.
#[inline(always)]
fn single<S: Scalar>(ins: Instr, r: &mut [S]) {
    match ins {
        Instr::Add(d, a, b) => r[d as usize] = r[a as usize] + r[b as usize],
        Instr::Sub(d, a, b) => r[d as usize] = r[a as usize] - r[b as usize],
        Instr::Mul(d, a, b) => r[d as usize] = r[a as usize] * r[b as usize],
        Instr::Div(d, a, b) => r[d as usize] = r[a as usize] / r[b as usize],
        Instr::MulAdd(d, a, b, c) => r[d as usize] = r[a as usize] * r[b as usize] + r[c as usize],
        Instr::MulSub(d, a, b, c) => r[d as usize] = r[a as usize] * r[b as usize] - r[c as usize],
        Instr::NegMulAdd(d, a, b, c) => {
            r[d as usize] = r[c as usize] - r[a as usize] * r[b as usize]
        }
        Instr::Neg(d, a) => r[d as usize] = -r[a as usize],
        Instr::Square(d, a) => {
            let v = r[a as usize];
            r[d as usize] = v * v
        }
        Instr::Powi(d, a, n) => r[d as usize] = r[a as usize].powi(n),
        Instr::Pow(d, a, b) => r[d as usize] = r[a as usize].powf(r[b as usize]),
        Instr::Sin(d, a) => r[d as usize] = r[a as usize].sin(),
        Instr::Cos(d, a) => r[d as usize] = r[a as usize].cos(),
        Instr::SinCos(s, c, a) => {
            let (sv, cv) = r[a as usize].sin_cos();
            r[s as usize] = sv;
            r[c as usize] = cv;
        }
        Instr::SinCos2(d, a, b) => {
            let ([sa, sb], [ca, cb]) = S::sin_cos2([r[a as usize], r[b as usize]]);
            let d = d as usize;
            r[d..d + 4].copy_from_slice(&[sa, sb, ca, cb]);
        }
        Instr::Tan(d, a) => r[d as usize] = r[a as usize].tan(),
        Instr::Sqrt(d, a) => r[d as usize] = r[a as usize].sqrt(),
        Instr::Exp(d, a) => r[d as usize] = r[a as usize].exp(),
        Instr::Ln(d, a) => r[d as usize] = r[a as usize].ln(),
        Instr::Abs(d, a) => r[d as usize] = r[a as usize].abs(),
        Instr::Sign(d, a) => r[d as usize] = r[a as usize].sign(),
        Instr::Atan2(d, y, x) => r[d as usize] = r[y as usize].atan2(r[x as usize]),
        Instr::Tanh(d, a) => r[d as usize] = r[a as usize].tanh(),
        Instr::Asin(d, a) => r[d as usize] = r[a as usize].asin(),
        Instr::Acos(d, a) => r[d as usize] = r[a as usize].acos(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chain_into_one_register_is_one_dot_product_with_the_same_roundings() {
        // r5 = r0·r1 + r4; r5 = r5 − r2·r3; r5 = r0·r3 + r5; then r6 = r5·r5.
        let code = [
            Instr::MulAdd(5, 0, 1, 4),
            Instr::NegMulAdd(5, 2, 3, 5),
            Instr::MulAdd(5, 0, 3, 5),
            Instr::Mul(6, 5, 5),
        ];
        let p = Program::new(&code);
        assert_eq!(p.ops.len(), 2);
        assert_eq!(p.terms.len(), 3);
        let x: [f64; 5] = [0.1, 0.7, 1.3, -2.9, 1e-17];
        let mut r: [f64; 7] = [x[0], x[1], x[2], x[3], x[4], 0.0, 0.0];
        p.run(&mut r);
        let s = ((x[0] * x[1] + x[4]) - x[2] * x[3]) + x[0] * x[3];
        assert_eq!(r[5].to_bits(), s.to_bits());
        assert_eq!(r[6].to_bits(), (s * s).to_bits());
    }

    #[test]
    fn a_link_reading_the_accumulator_as_a_factor_ends_the_chain() {
        // r3 = r0·r1 + r2; r3 = r3·r0 + r3 reads r3 as a factor: two operations.
        let code = [Instr::MulAdd(3, 0, 1, 2), Instr::MulAdd(3, 3, 0, 3)];
        assert_eq!(Program::new(&code).ops.len(), 2);
        // A link into another register: the intermediate may be read later.
        let code = [Instr::MulAdd(3, 0, 1, 2), Instr::MulAdd(4, 0, 1, 3)];
        assert_eq!(Program::new(&code).ops.len(), 2);
    }
}
