//! Fusion of a product into the sum or difference that is its only use.
//!
//! `t = a·b; d = t + c` becomes `d = a·b + c` (`MulAdd`), `d = c − t` becomes
//! `NegMulAdd` and `d = t − c` becomes `MulSub`, when nothing else reads `t`. This
//! halves the dispatches of the sums of products that mechanics is made of; the
//! arithmetic, and so the rounding, is unchanged (no fused multiply-add).

use super::instr::{Instr, Reg};
use super::lower::Ssa;

/// Fuses single-use products into their sums, in place.
pub(super) fn fuse_products(ssa: &mut Ssa) {
    let n = ssa.kinds.len();
    let mut uses = vec![0u32; n];
    for ins in &ssa.code {
        let (ops, k) = ins.operands();
        for &v in &ops[..k] {
            uses[v as usize] += 1;
        }
    }
    for &o in &ssa.outputs {
        uses[o as usize] += 1;
    }
    let mut product_at: Vec<Option<usize>> = vec![None; n];
    for (i, ins) in ssa.code.iter().enumerate() {
        if let Instr::Mul(d, ..) = ins {
            product_at[*d as usize] = Some(i);
        }
    }
    let code = &mut ssa.code;
    let mut dead = vec![false; code.len()];
    // The factors of `v` if it is a product read only once, and where it is.
    let single = |v: Reg, code: &[Instr], dead: &[bool]| -> Option<(Reg, Reg, usize)> {
        let j = product_at[v as usize].filter(|&j| uses[v as usize] == 1 && !dead[j])?;
        match code[j] {
            Instr::Mul(_, a, b) => Some((a, b, j)),
            _ => None,
        }
    };
    for i in 0..code.len() {
        let fused = match code[i] {
            Instr::Add(d, x, y) => single(x, code, &dead)
                .map(|(a, b, j)| (Instr::MulAdd(d, a, b, y), j))
                .or_else(|| single(y, code, &dead).map(|(a, b, j)| (Instr::MulAdd(d, a, b, x), j))),
            Instr::Sub(d, x, y) => single(y, code, &dead)
                .map(|(a, b, j)| (Instr::NegMulAdd(d, a, b, x), j))
                .or_else(|| single(x, code, &dead).map(|(a, b, j)| (Instr::MulSub(d, a, b, y), j))),
            _ => None,
        };
        if let Some((ins, j)) = fused {
            code[i] = ins;
            dead[j] = true;
        }
    }
    let mut k = 0;
    code.retain(|_| {
        k += 1;
        !dead[k - 1]
    });
}
