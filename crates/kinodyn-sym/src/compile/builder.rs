//! Tapes from straight-line code built by the caller: for programs that come from
//! another expression graph than [`Expr`](crate::Expr) (a recorded trace of a
//! numerical algorithm, say), which would lose their sharing if rebuilt as
//! expressions.
//!
//! The caller emits instructions over SSA values (each written once, operands
//! defined before use) with [`TapeBuilder::push`] and [`TapeBuilder::sin_cos`];
//! [`TapeBuilder::finish`] runs the compiler's last passes on them, as [`compile`]
//! does after lowering: fusion of products into sums, pairing of `sin_cos` into
//! two-lane calls, dead-code removal and register allocation. Equal instructions are
//! computed once (value numbering), as in lowering.
//!
//! ```
//! use kinodyn_sym::compile::{Instr, TapeBuilder};
//! let mut b = TapeBuilder::new(2);
//! let (x, y) = (b.input(0), b.input(1));
//! let two = b.constant(2.0);
//! let xy = b.push(Instr::Mul(0, x, y));
//! let (s, _) = b.sin_cos(x);
//! let out = b.push(Instr::MulAdd(0, two, xy, s));
//! let tape = b.finish(&[out]);
//! let v = tape.eval_vec(&[0.5, 3.0]);
//! assert!((v[0] - (2.0 * 1.5 + 0.5f64.sin())).abs() < 1e-15);
//! ```
//!
//! [`compile`]: super::compile

use super::exec::Program;
use super::instr::{Instr, Reg};
use super::lower::{Kind, Ssa};
use super::tape::{Tape, next_id};
use rustc_hash::FxHashMap;

/// Straight-line code under construction: inputs, constants and instructions over
/// SSA values.
#[derive(Debug, Clone)]
pub struct TapeBuilder {
    n_inputs: usize,
    kinds: Vec<Kind>,
    consts: Vec<f64>,
    const_of: FxHashMap<u64, Reg>,
    code: Vec<Instr>,
    numbering: FxHashMap<Instr, Reg>,
    sin_cos_of: FxHashMap<Reg, (Reg, Reg)>,
}

impl TapeBuilder {
    /// A program of `n_inputs` inputs (values `0..n_inputs`).
    pub fn new(n_inputs: usize) -> Self {
        TapeBuilder {
            n_inputs,
            kinds: vec![Kind::Input; n_inputs],
            consts: Vec::new(),
            const_of: FxHashMap::default(),
            code: Vec::new(),
            numbering: FxHashMap::default(),
            sin_cos_of: FxHashMap::default(),
        }
    }

    /// The value of input `i`.
    ///
    /// # Panics
    /// If `i` is not below the number of inputs (programmer misuse).
    pub fn input(&self, i: usize) -> Reg {
        assert!(i < self.n_inputs, "input {i} of {}", self.n_inputs);
        Reg::try_from(i).expect("more than 2^32 inputs")
    }

    /// The value of the constant `c` (equal constants are one value).
    pub fn constant(&mut self, c: f64) -> Reg {
        if let Some(&v) = self.const_of.get(&c.to_bits()) {
            return v;
        }
        let k = u32::try_from(self.consts.len()).expect("more than 2^32 constants");
        let v = self.fresh(Kind::Const(k));
        self.consts.push(c);
        self.const_of.insert(c.to_bits(), v);
        v
    }

    fn fresh(&mut self, kind: Kind) -> Reg {
        let v = Reg::try_from(self.kinds.len()).expect("more than 2^32 values");
        self.kinds.push(kind);
        v
    }

    /// The value of `ins`, an instruction with one destination (its destination
    /// field is ignored) over values made before; computed once if pushed twice.
    ///
    /// # Panics
    /// If `ins` is a `SinCos` or `SinCos2` (use [`TapeBuilder::sin_cos`]) or reads a
    /// value not yet made (programmer misuse).
    pub fn push(&mut self, ins: Instr) -> Reg {
        assert!(
            !matches!(ins, Instr::SinCos(..) | Instr::SinCos2(..)),
            "push takes one-destination instructions"
        );
        let key = match ins.with_destination(0) {
            Instr::Add(d, a, b) => Instr::Add(d, a.min(b), a.max(b)),
            Instr::Mul(d, a, b) => Instr::Mul(d, a.min(b), a.max(b)),
            other => other,
        };
        let (ops, n) = key.operands();
        assert!(
            ops[..n].iter().all(|&v| (v as usize) < self.kinds.len()),
            "operand not yet defined in {key}"
        );
        if let Some(&v) = self.numbering.get(&key) {
            return v;
        }
        let v = self.fresh(Kind::Temp);
        self.code.push(key.with_destination(v));
        self.numbering.insert(key, v);
        v
    }

    /// The values (sin a, cos a), in one evaluation.
    ///
    /// # Panics
    /// If `a` is not yet made (programmer misuse).
    pub fn sin_cos(&mut self, a: Reg) -> (Reg, Reg) {
        assert!(
            (a as usize) < self.kinds.len(),
            "operand {a} not yet defined"
        );
        if let Some(&sc) = self.sin_cos_of.get(&a) {
            return sc;
        }
        let (s, c) = (self.fresh(Kind::Temp), self.fresh(Kind::Temp));
        self.code.push(Instr::SinCos(s, c, a));
        self.sin_cos_of.insert(a, (s, c));
        (s, c)
    }

    /// The tape computing `outputs` (values made before), in order.
    ///
    /// # Panics
    /// If an output is not yet made (programmer misuse).
    pub fn finish(self, outputs: &[Reg]) -> Tape {
        assert!(
            outputs.iter().all(|&v| (v as usize) < self.kinds.len()),
            "output not yet defined"
        );
        let mut ssa = Ssa {
            n_inputs: self.n_inputs,
            kinds: self.kinds,
            consts: self.consts,
            code: self.code,
            outputs: outputs.to_vec(),
        };
        super::fuse::fuse_products(&mut ssa);
        super::pair::pair_sin_cos(&mut ssa);
        let alloc = super::regalloc::allocate(&ssa);
        Tape {
            id: next_id(),
            n_inputs: ssa.n_inputs,
            consts: ssa.consts,
            program: Program::new(&alloc.code, alloc.n_registers, &alloc.outputs),
            code: alloc.code,
            outputs: alloc.outputs,
            n_registers: alloc.n_registers,
            native: None,
        }
    }
}
