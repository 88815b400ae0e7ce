//! Fusion of products into the sums and differences that read them.
//!
//! `t = a·b; d = t + c` becomes `d = a·b + c` (`MulAdd`), `d = c − t` becomes
//! `NegMulAdd` and `d = t − c` becomes `MulSub`, whether or not something else reads `t`
//! (then `t` stays computed for that reader, and a fused sum costs one dispatch as
//! the plain sum did; when every reader is fused, `t` is dropped). This
//! halves the dispatches of the sums of products that mechanics is made of; the
//! arithmetic, and so the rounding, is unchanged (no fused multiply-add).

use super::instr::{Instr, Reg};
use super::lower::Ssa;

/// Fuses products into their sums, in place.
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
    // The factors of `v` if it is a product, with its remaining uses.
    let product = |v: Reg, code: &[Instr], uses: &[u32]| -> Option<(Reg, Reg, u32)> {
        let j = product_at[v as usize]?;
        match code[j] {
            Instr::Mul(_, a, b) => Some((a, b, uses[v as usize])),
            _ => None,
        }
    };
    for i in 0..code.len() {
        let (x, y, is_add) = match code[i] {
            Instr::Add(_, x, y) => (x, y, true),
            Instr::Sub(_, x, y) => (x, y, false),
            _ => continue,
        };
        let (px, py) = (product(x, code, &uses), product(y, code, &uses));
        // Prefer the operand whose product then goes unread; for a difference,
        // the subtrahend (x − a·b is one instruction either way).
        let take_x = match (&px, &py) {
            (Some(_), None) => true,
            (Some((.., ux)), Some((.., uy))) => is_add && *ux == 1 && *uy != 1,
            _ => false,
        };
        let d = code[i].destinations().0[0];
        let (ins, used) = match (take_x, px, py) {
            (true, Some((a, b, _)), _) if is_add => (Instr::MulAdd(d, a, b, y), x),
            (true, Some((a, b, _)), _) => (Instr::MulSub(d, a, b, y), x),
            (false, _, Some((a, b, _))) if is_add => (Instr::MulAdd(d, a, b, x), y),
            (false, _, Some((a, b, _))) => (Instr::NegMulAdd(d, a, b, x), y),
            _ => continue,
        };
        code[i] = ins;
        uses[used as usize] -= 1;
        let (ab, _) = ins.operands();
        for &v in &ab[..2] {
            uses[v as usize] += 1;
        }
    }
    // Products whose every reader now multiplies for itself.
    code.retain(|ins| match ins {
        Instr::Mul(d, ..) => uses[*d as usize] > 0,
        _ => true,
    });
}
