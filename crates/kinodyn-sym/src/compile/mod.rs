//! Compilation of expressions to flat evaluation tapes.
//!
//! [`compile`] turns a list of expressions and an ordered list of input symbols into a
//! [`Tape`]: straight-line code over a register file, evaluated into the caller's
//! buffer with no allocation per call. The tape computes the expressions *as given*
//! (the compiler does not take a normal form first: hand it the cheapest equivalent
//! form you have, e.g. a factored one), with these passes:
//!
//! 0. **Horner factoring** (`factor.rs`): in every sum, the factor common to the
//!    most terms is taken out, recursively (Σ c·sin(…)·q̇ⱼ·q̇ₖ becomes
//!    Σⱼ q̇ⱼ·(Σₖ q̇ₖ·(Σ c·sin(…)))): a multiply-add per term.
//! 1. **Rewriting** (`rewrite.rs`): a numeric coefficient of a product is moved into
//!    a sum factor whose terms all carry coefficients, where it folds
//!    (`2·(3x + 4y + 1) → 6x + 8y + 2`). With angle addition (below) this is the
//!    only algebraic rewrite.
//! 2. **Lowering** (`lower.rs`): each distinct node of the hash-consed DAG is computed
//!    once across all expressions, plus value numbering of the emitted operations;
//!    constant folding of symbol-free subtrees (π and functions of constants
//!    included); `a + (−1)·b → a − b`, `(−1)·a → −a`, `a·b⁻¹ → a / b`; integer powers
//!    by squaring; one `sin_cos` where sin and cos (or tan) of the same argument occur,
//!    and sin(a + b) by angle addition where the sines and cosines of a and b are
//!    computed anyway (`trig.rs`).
//! 3. **Fusion** (`fuse.rs`): a product read by a sum or difference joins it
//!    (`a·b + c` is one instruction); a product no longer read is dropped.
//! 4. **Pairing** (`pair.rs`): two `sin_cos` whose arguments are both available at the
//!    first one's position run as one two-lane `SinCos2`
//!    ([`crate::trig_kernel::sin_cos2`]), each lane bit for bit the scalar call.
//! 5. **Register allocation** (`regalloc.rs`): unread results dropped, then linear
//!    scan by liveness, so that registers are reused and the working set stays in
//!    cache.
//! 6. **Dot products** (`exec.rs`): in the executable form, a chain of multiply-adds
//!    into one register (possibly starting from a product) runs as one operation
//!    with its accumulator held in a machine register (same operations, same
//!    roundings); operations are one flat enum, with `u8` register indices (no
//!    bounds checks) where the tape has at most 256 registers.
//!
//! Otherwise the operation count is that of the given (factored) form with shared
//! subtrees computed once. The value equals the tree's ([`crate::eval()`]) up to rounding: sums
//! and products are associated differently, and angle addition is accurate to a few
//! ulps of 1 in absolute terms, not relative to a sine near its zero.
//!
//! Cost: the interpreter spends a few nanoseconds per instruction on dispatch, so a
//! tape is within about 2× of hand-written code when transcendental calls dominate
//! (the 2-link arm's M and b with parameters folded: see `benches/tape.rs`). Bind
//! parameters by substitution before compiling where they are known: as inputs,
//! products of parameters are recomputed at every call.
//!
//! [`compile_jacobian`] differentiates with [`crate::jacobian`] and compiles the
//! result; since derivatives share subtrees with the expressions (sin q and cos q,
//! products of parameters), [`compile_with_jacobian`] computes values and Jacobian
//! together with the common parts once.
//!
//! [`TapeBuilder`] makes a tape from straight-line code the caller builds itself (a
//! recorded trace), through the passes from fusion on.
//!
//! Evaluation is generic over the number type ([`Scalar`]: `f64`, `f32`).
//!
//! A tape may carry machine code for its program ([`NativeCode`], attached with
//! [`Tape::set_native`] by a JIT outside this crate): an `f64` evaluation then calls
//! it instead of the interpreter, with the same results bit for bit.
//!
//! ```
//! use kinodyn_sym::{compile, parse, Symbol};
//! let e = [parse("sin(q)*l + cos(q)^2").unwrap(), parse("l*cos(q)").unwrap()];
//! let tape = compile(&e, &[Symbol::new("q"), Symbol::new("l")]).unwrap();
//! let mut ws = tape.workspace();
//! let mut out = [0.0; 2];
//! tape.eval(&[0.5, 2.0], &mut out, &mut ws);
//! assert!((out[0] - (0.5f64.sin() * 2.0 + 0.5f64.cos().powi(2))).abs() < 1e-15);
//! assert!((out[1] - 2.0 * 0.5f64.cos()).abs() < 1e-15);
//! ```

mod builder;
mod error;
mod exec;
mod factor;
mod fuse;
mod instr;
mod lower;
mod native;
mod op;
mod pair;
mod regalloc;
mod rewrite;
mod scalar;
mod tape;
mod trig;

pub use builder::TapeBuilder;
pub use error::CompileError;
pub use instr::{Instr, Reg};
pub use native::NativeCode;
pub use scalar::Scalar;
pub use tape::{Tape, Workspace};

use crate::expr::Expr;
use crate::symbol::Symbol;

/// The tape computing `exprs` (outputs, in order) from `inputs` (in order).
///
/// Fails if an expression contains a symbol not in `inputs`, or if `inputs` lists a
/// symbol twice. Bind parameters either as inputs or by substituting numbers for
/// them first ([`crate::subs()`]), which lets the compiler fold them.
pub fn compile(exprs: &[Expr], inputs: &[Symbol]) -> Result<Tape, CompileError> {
    let mut memo = rustc_hash::FxHashMap::default();
    let factored: Vec<Expr> = exprs
        .iter()
        .map(|e| factor::factor_sums(e, &mut memo))
        .collect();
    let mut memo = rustc_hash::FxHashMap::default();
    let rewritten: Vec<Expr> = factored
        .iter()
        .map(|e| rewrite::distribute_coefficients(e, &mut memo))
        .collect();
    let mut ssa = lower::lower(&rewritten, inputs)?;
    fuse::fuse_products(&mut ssa);
    pair::pair_sin_cos(&mut ssa);
    let alloc = regalloc::allocate(&ssa);
    Ok(Tape {
        id: tape::next_id(),
        n_inputs: ssa.n_inputs,
        consts: ssa.consts,
        program: exec::Program::new(&alloc.code, alloc.n_registers, &alloc.outputs),
        code: alloc.code,
        outputs: alloc.outputs,
        n_registers: alloc.n_registers,
        native: None,
    })
}

/// The tape computing the Jacobian J = ∂exprs/∂wrt, `len(exprs) × len(wrt)`,
/// row-major: output `i·len(wrt) + j` is ∂exprsᵢ/∂wrtⱼ.
///
/// Fails as [`compile`] does.
pub fn compile_jacobian(
    exprs: &[Expr],
    inputs: &[Symbol],
    wrt: &[Symbol],
) -> Result<Tape, CompileError> {
    let jac: Vec<Expr> = crate::jacobian(exprs, wrt).into_iter().flatten().collect();
    compile(&jac, inputs)
}

/// The tape computing the values and the Jacobian together: outputs
/// `0..len(exprs)` are the expressions, then `len(exprs) + i·len(wrt) + j` is
/// ∂exprsᵢ/∂wrtⱼ. Subexpressions common to values and derivatives are computed once.
///
/// Fails as [`compile`] does.
pub fn compile_with_jacobian(
    exprs: &[Expr],
    inputs: &[Symbol],
    wrt: &[Symbol],
) -> Result<Tape, CompileError> {
    let mut all = exprs.to_vec();
    all.extend(crate::jacobian(exprs, wrt).into_iter().flatten());
    compile(&all, inputs)
}
