//! The compiled tape and its evaluator.
//!
//! A [`Tape`] is immutable (`Send + Sync`, share it between threads); the register
//! file is the caller's [`Workspace`], sized once, so evaluation allocates nothing.
//! Evaluation copies the inputs and constants into the first registers, runs the
//! instructions in order and copies the output registers out.

use super::instr::{Instr, Reg};
use super::scalar::Scalar;
use std::fmt;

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
    pub(super) outputs: Vec<Reg>,
    pub(super) n_registers: usize,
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

    /// A workspace of the right size for this tape.
    pub fn workspace<S: Scalar>(&self) -> Workspace<S> {
        Workspace {
            registers: vec![S::from_f64(0.0); self.n_registers],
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
        assert_eq!(
            x.len(),
            self.n_inputs,
            "tape input: expected {} values, got {}",
            self.n_inputs,
            x.len()
        );
        assert_eq!(
            out.len(),
            self.outputs.len(),
            "tape output: expected {} slots, got {}",
            self.outputs.len(),
            out.len()
        );
        if ws.registers.len() < self.n_registers {
            ws.registers.resize(self.n_registers, S::from_f64(0.0));
        }
        let r = &mut ws.registers[..self.n_registers];
        let (fixed, _) = r.split_at_mut(self.n_inputs + self.consts.len());
        let (ins, cs) = fixed.split_at_mut(self.n_inputs);
        ins.copy_from_slice(x);
        if ws.loaded != self.id {
            for (slot, &c) in cs.iter_mut().zip(&self.consts) {
                *slot = S::from_f64(c);
            }
            ws.loaded = self.id;
        }
        run(&self.code, r);
        for (o, &k) in out.iter_mut().zip(&self.outputs) {
            *o = r[k as usize];
        }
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

/// Runs `code` on the register file `r`.
///
/// Indexing is bounds-checked; the checks are predicted branches, and removing them
/// (a fixed-size register array indexed modulo its power-of-two length) measured no
/// faster: the cost is the dispatch and the store-to-load latency between
/// dependent instructions.
fn run<S: Scalar>(code: &[Instr], r: &mut [S]) {
    for ins in code {
        match *ins {
            Instr::Add(d, a, b) => r[d as usize] = r[a as usize] + r[b as usize],
            Instr::Sub(d, a, b) => r[d as usize] = r[a as usize] - r[b as usize],
            Instr::Mul(d, a, b) => r[d as usize] = r[a as usize] * r[b as usize],
            Instr::Div(d, a, b) => r[d as usize] = r[a as usize] / r[b as usize],
            Instr::MulAdd(d, a, b, c) => {
                r[d as usize] = r[a as usize] * r[b as usize] + r[c as usize]
            }
            Instr::MulSub(d, a, b, c) => {
                r[d as usize] = r[a as usize] * r[b as usize] - r[c as usize]
            }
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
