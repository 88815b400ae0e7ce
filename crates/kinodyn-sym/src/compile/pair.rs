//! Pairing of `sin_cos` calls into two-lane ones.
//!
//! Two `SinCos(s₁, c₁, a)` at position i and `SinCos(s₂, c₂, b)` at j > i become one
//! `SinCos2(d, a, b)` at position i when b is available there (an input, a constant,
//! or defined before i): the two-lane kernel
//! ([`trig_kernel::sin_cos2`](crate::trig_kernel::sin_cos2)) costs about one scalar
//! call for both, and each lane is bit for bit the scalar `sin_cos` of its
//! argument, so the tape's values do not change. The 2-link arm's sin_cos(q₁) and
//! sin_cos(q₂) are the typical pair. Calls are paired greedily in order: each
//! unpaired call with the first later unpaired call whose argument is available.
//! The four results get fresh consecutive values d..d+4 = (s₁, s₂, c₁, c₂), which
//! register allocation keeps consecutive.

use super::instr::{Instr, Reg};
use super::lower::{Kind, Ssa};

/// Pairs the `SinCos` instructions of `ssa`, in place.
pub(super) fn pair_sin_cos(ssa: &mut Ssa) {
    let n_values = ssa.kinds.len();
    // Where each value is defined (None: an input or a constant).
    let mut defined_at: Vec<Option<usize>> = vec![None; n_values];
    let mut read = vec![false; n_values];
    let mut calls = Vec::new();
    for (i, ins) in ssa.code.iter().enumerate() {
        let (dsts, nd) = ins.destinations();
        for &d in &dsts[..nd] {
            defined_at[d as usize] = Some(i);
        }
        let (ops, n) = ins.operands();
        for &v in &ops[..n] {
            read[v as usize] = true;
        }
        if let Instr::SinCos(..) = ins {
            calls.push(i);
        }
    }
    for &o in &ssa.outputs {
        read[o as usize] = true;
    }
    // A call none of whose results is read is left to dead-code removal.
    calls.retain(|&i| {
        let (dsts, nd) = ssa.code[i].destinations();
        dsts[..nd].iter().any(|&d| read[d as usize])
    });
    let mut taken = vec![false; calls.len()];
    let mut rename: Vec<Reg> = (0..n_values)
        .map(|v| Reg::try_from(v).expect("more than 2^32 values"))
        .collect();
    let mut removed = vec![false; ssa.code.len()];
    for x in 0..calls.len() {
        if taken[x] {
            continue;
        }
        let i = calls[x];
        let Instr::SinCos(s1, c1, a) = ssa.code[i] else {
            continue;
        };
        let partner = (x + 1..calls.len()).find(|&y| {
            let Instr::SinCos(_, _, b) = ssa.code[calls[y]] else {
                return false;
            };
            !taken[y] && defined_at[b as usize].is_none_or(|k| k < i)
        });
        let Some(y) = partner else { continue };
        let j = calls[y];
        let Instr::SinCos(s2, c2, b) = ssa.code[j] else {
            continue;
        };
        taken[x] = true;
        taken[y] = true;
        let d = Reg::try_from(ssa.kinds.len()).expect("more than 2^32 values");
        ssa.kinds.extend([Kind::Temp; 4]);
        for (old, new) in [(s1, d), (s2, d + 1), (c1, d + 2), (c2, d + 3)] {
            rename[old as usize] = new;
        }
        rename.extend(d..d + 4);
        ssa.code[i] = Instr::SinCos2(d, a, b);
        removed[j] = true;
    }
    if !removed.contains(&true) {
        return;
    }
    let code = std::mem::take(&mut ssa.code);
    ssa.code = code
        .into_iter()
        .zip(removed)
        .filter(|(_, r)| !r)
        .map(|(ins, _)| ins.renamed(|v| rename[v as usize]))
        .collect();
    for o in &mut ssa.outputs {
        *o = rename[*o as usize];
    }
}
