//! Register allocation by liveness: linear scan over straight-line code.
//!
//! Instructions whose results are never read are dropped first (dead code).
//! Inputs occupy registers `0..n_inputs` and constants the next `n_consts`; they are
//! never overwritten. Every instruction result gets a register from a free list
//! (last freed first, which keeps the working set small and hot in cache); a
//! register returns to the list after the last instruction that reads its value.
//! Expression outputs stay live to the end. Operands are freed before the result is
//! allocated, so an instruction may write over its own operand (the evaluator reads
//! operands first). The four results of a `SinCos2` get consecutive registers: a
//! run of free ones if there is one, else fresh ones.

use super::instr::{Instr, Reg};
use super::lower::{Kind, Ssa};

/// Code over physical registers.
pub(super) struct Allocation {
    /// The instructions, with registers.
    pub code: Vec<Instr>,
    /// The register of each output.
    pub outputs: Vec<Reg>,
    /// Size of the register file.
    pub n_registers: usize,
}

/// Assigns registers to the values of `ssa`.
pub(super) fn allocate(ssa: &Ssa) -> Allocation {
    let n_values = ssa.kinds.len();
    let to_reg = |i: usize| Reg::try_from(i).expect("more than 2^32 registers");
    let mut reg = vec![Reg::MAX; n_values];
    for (v, k) in ssa.kinds.iter().enumerate() {
        match k {
            Kind::Input => reg[v] = to_reg(v),
            Kind::Const(k) => reg[v] = to_reg(ssa.n_inputs + *k as usize),
            Kind::Temp => {}
        }
    }
    // Dead code: an instruction none of whose results is read (by a live
    // instruction or as an output) is dropped, scanning backwards.
    let mut read = vec![false; n_values];
    for &o in &ssa.outputs {
        read[o as usize] = true;
    }
    let mut live_code = Vec::with_capacity(ssa.code.len());
    for ins in ssa.code.iter().rev() {
        let (dsts, nd) = ins.destinations();
        if dsts[..nd].iter().any(|&d| read[d as usize]) {
            let (ops, n) = ins.operands();
            for &v in &ops[..n] {
                read[v as usize] = true;
            }
            live_code.push(*ins);
        }
    }
    live_code.reverse();
    // Index of the last instruction reading each value; outputs are read at the end.
    let mut last: Vec<Option<usize>> = vec![None; n_values];
    for (i, ins) in live_code.iter().enumerate() {
        let (ops, n) = ins.operands();
        for &v in &ops[..n] {
            last[v as usize] = Some(i);
        }
    }
    for &o in &ssa.outputs {
        last[o as usize] = Some(usize::MAX);
    }
    let mut next = to_reg(ssa.n_inputs + ssa.consts.len());
    let mut free: Vec<Reg> = Vec::new();
    let mut code = Vec::with_capacity(live_code.len());
    for (i, ins) in live_code.iter().enumerate() {
        let (ops, n) = ins.operands();
        for (j, &v) in ops[..n].iter().enumerate() {
            let repeated = ops[..j].contains(&v);
            if ssa.kinds[v as usize] == Kind::Temp && last[v as usize] == Some(i) && !repeated {
                free.push(reg[v as usize]);
            }
        }
        let (dsts, nd) = ins.destinations();
        if let Instr::SinCos2(..) = ins {
            let base = consecutive(&mut free, &mut next, nd as Reg);
            for (k, &d) in dsts[..nd].iter().enumerate() {
                reg[d as usize] = base + k as Reg;
            }
        } else {
            for &d in &dsts[..nd] {
                reg[d as usize] = free.pop().unwrap_or_else(|| {
                    next += 1;
                    next - 1
                });
            }
        }
        for &d in &dsts[..nd] {
            if last[d as usize].is_none() {
                free.push(reg[d as usize]);
            }
        }
        code.push(ins.renamed(|v| reg[v as usize]));
    }
    Allocation {
        code,
        outputs: ssa.outputs.iter().map(|&o| reg[o as usize]).collect(),
        n_registers: next as usize,
    }
}

/// The first of `n` consecutive registers taken from `free` where it holds such a
/// run, else `n` fresh ones from `next`.
fn consecutive(free: &mut Vec<Reg>, next: &mut Reg, n: Reg) -> Reg {
    let mut sorted = free.clone();
    sorted.sort_unstable();
    let run = sorted
        .windows(n as usize)
        .find(|w| w[n as usize - 1] - w[0] == n - 1)
        .map(|w| w[0]);
    if let Some(base) = run {
        free.retain(|r| !(base..base + n).contains(r));
        return base;
    }
    *next += n;
    *next - n
}
