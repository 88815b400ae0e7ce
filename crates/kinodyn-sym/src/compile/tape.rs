//! The compiled tape and its evaluator.
//!
//! A [`Tape`] is immutable (`Send + Sync`, share it between threads); the register
//! file is the caller's [`Workspace`], sized once, so evaluation allocates nothing.
//! Evaluation copies the inputs and constants into the first registers, runs the
//! instructions in order (as the executable form of `exec.rs`) and copies the
//! output registers out.

use super::exec::Program;
use super::instr::{Instr, Reg};
use super::native::NativeCode;
use super::scalar::Scalar;
use std::fmt;
use std::sync::Arc;

/// A flat instruction tape computing `n_outputs` values from `n_inputs` inputs.
///
/// Built by [`compile`](super::compile). Register layout: inputs `0..n_inputs`, then
/// the constants, then temporaries.
#[derive(Clone, Debug)]
pub struct Tape {
    /// Identity of this compilation (shared by clones): the workspace that last held
    /// this tape's constants knows it and skips reloading them.
    pub(super) id: u64,
    pub(super) n_inputs: usize,
    pub(super) consts: Vec<f64>,
    pub(super) code: Vec<Instr>,
    /// `code` as it is run (chains of multiply-adds joined).
    pub(super) program: Program,
    pub(super) outputs: Vec<Reg>,
    pub(super) n_registers: usize,
    /// The program as machine code, run by `f64` evaluations in place of `program`
    /// (shared by clones).
    pub(super) native: Option<Arc<dyn NativeCode>>,
}

impl PartialEq for Tape {
    /// Equal code, constants and layout (whatever the compilation).
    fn eq(&self, other: &Tape) -> bool {
        self.n_inputs == other.n_inputs
            && self.consts == other.consts
            && self.code == other.code
            && self.outputs == other.outputs
            && self.n_registers == other.n_registers
    }
}

/// A fresh tape identity (never 0, the "no tape" of an empty workspace).
pub(super) fn next_id() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

/// Scratch registers for evaluating a [`Tape`]: per-call state, owned by the caller.
///
/// Make one with [`Tape::workspace`]; a workspace that is too small for a tape is
/// grown on first use (one allocation), so one workspace may serve several tapes.
/// The constants of the tape evaluated last stay in their registers (the
/// instructions never write there), so evaluating the same tape again does not
/// reload them.
#[derive(Clone, Debug, Default)]
pub struct Workspace<S = f64> {
    registers: Vec<S>,
    /// The tape whose constants the registers hold (0: none).
    loaded: u64,
}

impl<S: Scalar> Workspace<S> {
    /// An empty workspace; it grows to the size of the first tape it evaluates.
    pub fn new() -> Self {
        Workspace {
            registers: Vec::new(),
            loaded: 0,
        }
    }

    /// Number of registers currently held.
    pub fn len(&self) -> usize {
        self.registers.len()
    }

    /// Whether no registers are held yet.
    pub fn is_empty(&self) -> bool {
        self.registers.is_empty()
    }
}

impl Tape {
    /// Number of inputs: the length of `x` in [`Tape::eval`].
    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }

    /// Number of outputs: the length of `out` in [`Tape::eval`].
    pub fn n_outputs(&self) -> usize {
        self.outputs.len()
    }

    /// Size of the register file (inputs + constants + temporaries).
    pub fn n_registers(&self) -> usize {
        self.n_registers
    }

    /// The instructions, in execution order.
    pub fn instructions(&self) -> &[Instr] {
        &self.code
    }

    /// The constants, held in registers `n_inputs..n_inputs + constants().len()`.
    pub fn constants(&self) -> &[f64] {
        &self.consts
    }

    /// The registers holding the outputs, in order (output k is `r[output_registers()[k]]`).
    pub fn output_registers(&self) -> &[Reg] {
        &self.outputs
    }

    /// Attaches machine code computing this tape's program, run by every `f64`
    /// evaluation from now on (clones made afterwards share it); `None` returns to
    /// the interpreter.
    ///
    /// The code must compute what the interpreter computes, bit for bit
    /// ([`NativeCode`]).
    pub fn set_native(&mut self, code: Option<Arc<dyn NativeCode>>) {
        self.native = code;
    }

    /// Whether `f64` evaluations run attached machine code ([`Tape::set_native`]).
    pub fn is_native(&self) -> bool {
        self.native.is_some()
    }

    /// out = f(x, y) by the interpreter, whatever machine code is attached: the
    /// reference the machine code is checked against.
    ///
    /// # Panics
    /// As [`Tape::eval_split`].
    pub fn interpret_split<S: Scalar>(
        &self,
        x: &[S],
        y: &[S],
        out: &mut [S],
        ws: &mut Workspace<S>,
    ) {
        self.check_lengths(x.len() + y.len(), out.len());
        self.interpret(x, y, out, ws);
    }

    /// A workspace of the right size for this tape.
    pub fn workspace<S: Scalar>(&self) -> Workspace<S> {
        Workspace {
            registers: vec![S::from_f64(0.0); self.program.file_len()],
            loaded: 0,
        }
    }

    /// out = f(x): the outputs at the point `x`.
    ///
    /// `x` has length [`n_inputs`](Tape::n_inputs) (in the order of the `inputs`
    /// given to [`compile`](super::compile)), `out` length
    /// [`n_outputs`](Tape::n_outputs). Allocates nothing once `ws` is large enough.
    ///
    /// # Panics
    /// If `x` or `out` has the wrong length (programmer misuse).
    pub fn eval<S: Scalar>(&self, x: &[S], out: &mut [S], ws: &mut Workspace<S>) {
        self.eval_split(x, &[], out, ws);
    }

    /// out = f(x, y): the outputs with the inputs given in two parts, `x` the first
    /// `x.len()` of them and `y` the rest (a state and the parameters, say), so that
    /// the caller need not join them into one buffer first.
    ///
    /// # Panics
    /// If `x.len() + y.len()` is not [`n_inputs`](Tape::n_inputs) or `out` has the
    /// wrong length (programmer misuse).
    pub fn eval_split<S: Scalar>(&self, x: &[S], y: &[S], out: &mut [S], ws: &mut Workspace<S>) {
        self.check_lengths(x.len() + y.len(), out.len());
        if let Some(code) = &self.native {
            if S::run_native(code.as_ref(), x, y, out) {
                return;
            }
        }
        self.interpret(x, y, out, ws);
    }

    /// Panics unless `n_in` inputs and `n_out` output slots fit the tape.
    #[inline(always)]
    fn check_lengths(&self, n_in: usize, n_out: usize) {
        assert_eq!(
            n_in, self.n_inputs,
            "tape input: expected {} values, got {n_in}",
            self.n_inputs,
        );
        assert_eq!(
            n_out,
            self.outputs.len(),
            "tape output: expected {} slots, got {n_out}",
            self.outputs.len(),
        );
    }

    /// The interpreter: inputs and constants into the registers, then the program.
    #[inline(always)]
    fn interpret<S: Scalar>(&self, x: &[S], y: &[S], out: &mut [S], ws: &mut Workspace<S>) {
        let file_len = self.program.file_len();
        if ws.registers.len() < file_len {
            ws.registers.resize(file_len, S::from_f64(0.0));
        }
        let r = &mut ws.registers[..file_len];
        let (fixed, _) = r.split_at_mut(self.n_inputs + self.consts.len());
        let (ins, cs) = fixed.split_at_mut(self.n_inputs);
        let (first, rest) = ins.split_at_mut(x.len());
        copy_small(first, x);
        copy_small(rest, y);
        if ws.loaded != self.id {
            for (slot, &c) in cs.iter_mut().zip(&self.consts) {
                *slot = S::from_f64(c);
            }
            ws.loaded = self.id;
        }
        self.program.run(r, out);
    }

    /// The outputs at `x`, in a new vector (allocates; for convenience and tests).
    pub fn eval_vec(&self, x: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.n_outputs()];
        self.eval(x, &mut out, &mut self.workspace());
        out
    }

    /// The outputs at many points: `xs` is row-major `n_points × n_inputs`, `outs`
    /// row-major `n_points × n_outputs`; row i of `outs` is f(row i of `xs`).
    ///
    /// # Panics
    /// If the lengths do not describe the same number of points (programmer misuse).
    pub fn eval_batch<S: Scalar>(&self, xs: &[S], outs: &mut [S], ws: &mut Workspace<S>) {
        let (ni, no) = (self.n_inputs, self.n_outputs());
        let n_points = xs
            .len()
            .checked_div(ni)
            .or(outs.len().checked_div(no))
            .unwrap_or(0);
        assert!(
            xs.len() == n_points * ni && outs.len() == n_points * no,
            "tape batch: {} inputs and {} output slots are not n × {ni} and n × {no}",
            xs.len(),
            outs.len()
        );
        for p in 0..n_points {
            self.eval(
                &xs[p * ni..(p + 1) * ni],
                &mut outs[p * no..(p + 1) * no],
                ws,
            );
        }
    }
}

/// `dst = src` (equal lengths) without a call to `memcpy`, which for the few inputs of
/// a tape (4 for the 2-link arm) costs more than the copy: blocks of four, then the
/// last 0 to 3 one by one.
#[inline(always)]
fn copy_small<S: Copy>(dst: &mut [S], src: &[S]) {
    let mut d = dst.chunks_exact_mut(4);
    let mut s = src.chunks_exact(4);
    for (d, s) in (&mut d).zip(&mut s) {
        d.copy_from_slice(s);
    }
    match (d.into_remainder(), s.remainder()) {
        ([d0], [s0]) => *d0 = *s0,
        ([d0, d1], [s0, s1]) => (*d0, *d1) = (*s0, *s1),
        ([d0, d1, d2], [s0, s1, s2]) => (*d0, *d1, *d2) = (*s0, *s1, *s2),
        _ => {}
    }
}

impl fmt::Display for Tape {
    /// A listing: the constants, one instruction a line, then the output registers.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "inputs r0..r{}", self.n_inputs)?;
        for (i, c) in self.consts.iter().enumerate() {
            writeln!(f, "r{} = {c:?}", self.n_inputs + i)?;
        }
        for ins in &self.code {
            writeln!(f, "{ins}")?;
        }
        let outs: Vec<String> = self.outputs.iter().map(|o| format!("r{o}")).collect();
        write!(f, "out {}", outs.join(", "))
    }
}
