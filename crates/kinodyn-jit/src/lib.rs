//! Machine code for evaluation tapes, compiled at run time with Cranelift.
//!
//! [`compile`] translates a [`Tape`]'s instructions (the program its interpreter
//! runs, after all of the compiler's passes) into one native function; [`attach`]
//! compiles a tape and attaches the code to it ([`Tape::set_native`]), so that
//! every `f64` evaluation of the tape and of its clones calls the machine code
//! instead of the interpreter. The results are the interpreter's bit for bit: each
//! instruction is the same IEEE operation in the same order (no fused
//! multiply-add), and sin, cos, sin_cos, the two-lane sin_cos2, tan, exp, ln,
//! powers, atan2, tanh, asin, acos and sign are calls of the interpreter's own
//! kernels, registered with the JIT by symbol (see `codegen.rs` and `kernels.rs`).
//!
//! The JIT is available on x86_64 and aarch64 ([`AVAILABLE`]); elsewhere, and
//! whenever code generation fails, [`compile`] returns an error and the tape keeps
//! its interpreter.
//!
//! Cost: compilation takes tens of microseconds for the tapes of the small models
//! and a few milliseconds for the Jacobian tapes of the 6-link chain (BENCHMARKS.md),
//! below the time of the derivation that produced the tape.
//!
//! ```
//! use kinodyn_sym::{compile, parse, Symbol};
//! let e = [parse("sin(q)*l + cos(q)^2").unwrap()];
//! let mut tape = compile(&e, &[Symbol::new("q"), Symbol::new("l")]).unwrap();
//! let interpreted = tape.eval_vec(&[0.5, 2.0]);
//! if kinodyn_jit::AVAILABLE {
//!     kinodyn_jit::attach(&mut tape).unwrap();
//!     assert!(tape.is_native());
//! }
//! assert_eq!(tape.eval_vec(&[0.5, 2.0])[0].to_bits(), interpreted[0].to_bits());
//! ```
//!
//! # Safety
//!
//! This crate is the only one of the workspace that allows `unsafe` code; it has
//! three `unsafe` blocks and two `unsafe impl`s, in this file:
//!
//! 1. **Taking the function pointer** (`transmute` of the finalized code's address
//!    to `unsafe extern "C" fn(*const f64, usize, *const f64, *mut f64)`): the function
//!    was generated with exactly these four parameters, all of pointer width, no
//!    result, in the host's default C calling convention (the ISA's
//!    `make_signature`), and the address is that of its first instruction, made
//!    executable by `finalize_definitions` before the transmute.
//! 2. **Calling it** ([`JitTape::eval_split`]): the generated code reads
//!    `x[0..nx]` for inputs i < nx and `y[0..n_inputs − nx]` for the others, and
//!    writes `out[0..n_outputs]`, nothing else of the caller's memory (its own
//!    stack slot of 32 bytes aside). The call is made only after checking
//!    `x.len() + y.len() == n_inputs` and `out.len() == n_outputs`, with `nx =
//!    x.len()` and pointers taken from the slices themselves: every read is in
//!    bounds of `x` or `y` and every write in bounds of `out`, aligned (`f64`
//!    slices), and `out` is borrowed mutably, so it aliases neither input. The
//!    callees are safe Rust functions (`kernels.rs`) whose reference arguments
//!    point into that stack slot, valid and exclusive for the call. The code
//!    touches no other state, so concurrent calls from several threads are sound.
//! 3. **Freeing the code** (`free_memory` in `Drop for Owner`): the module is
//!    owned by the [`JitTape`] together with the function pointer and is freed only
//!    when the `JitTape` is dropped, i.e. when no reference to it remains (it is
//!    shared by `Arc` with the tapes it is attached to), so no call can be running
//!    or follow.
//! 4. **`Send` and `Sync` for `Owner`**: the `JITModule` inside is touched only by
//!    `Drop` (exclusive access); the code and its memory are immutable after
//!    finalisation, and the pointer to them is plain data. No thread-local or
//!    thread-affine state is kept.

#![deny(unsafe_op_in_unsafe_fn)]

#[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
mod codegen;
mod error;
#[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
mod kernels;

pub use error::JitError;
use kinodyn_sym::Tape;
use kinodyn_sym::compile::NativeCode;
use std::fmt;
use std::sync::Arc;

/// Whether this build has the JIT (x86_64 and aarch64).
pub const AVAILABLE: bool = cfg!(any(target_arch = "x86_64", target_arch = "aarch64"));

/// The signature of the generated code: (x, x.len(), y, out).
type Entry = unsafe extern "C" fn(*const f64, usize, *const f64, *mut f64);

/// A tape's program as machine code ([`NativeCode`]).
pub struct JitTape {
    entry: Entry,
    n_inputs: usize,
    n_outputs: usize,
    /// The memory of the code `entry` points into.
    owner: Owner,
}

/// The memory holding the code, freed on drop.
struct Owner {
    #[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
    module: Option<cranelift_jit::JITModule>,
}

// SAFETY: see 4. in the crate docs.
#[allow(unsafe_code)]
unsafe impl Send for Owner {}
// SAFETY: see 4. in the crate docs.
#[allow(unsafe_code)]
unsafe impl Sync for Owner {}

impl Drop for Owner {
    fn drop(&mut self) {
        #[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
        if let Some(module) = self.module.take() {
            // SAFETY: see 3. in the crate docs: the owner is dropped with its
            // JitTape, after the last call.
            #[allow(unsafe_code)]
            unsafe {
                module.free_memory()
            };
        }
    }
}

impl fmt::Debug for JitTape {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("JitTape")
            .field("n_inputs", &self.n_inputs)
            .field("n_outputs", &self.n_outputs)
            .finish_non_exhaustive()
    }
}

/// The machine code of `tape`'s program.
///
/// Fails with [`JitError::Unavailable`] on other architectures than x86_64 and
/// aarch64, and with [`JitError::Codegen`] where Cranelift refuses the host or the
/// function; the tape itself is untouched.
pub fn compile(tape: &Tape) -> Result<JitTape, JitError> {
    #[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
    {
        let compiled = codegen::compile(tape)?;
        // SAFETY: see 1. in the crate docs: the function was generated with the
        // signature `Entry` and finalized.
        #[allow(unsafe_code)]
        let entry = unsafe { std::mem::transmute::<*const u8, Entry>(compiled.entry) };
        Ok(JitTape {
            entry,
            n_inputs: tape.n_inputs(),
            n_outputs: tape.n_outputs(),
            owner: Owner {
                module: Some(compiled.module),
            },
        })
    }
    #[cfg(not(any(target_arch = "x86_64", target_arch = "aarch64")))]
    {
        let _ = tape;
        Err(JitError::Unavailable)
    }
}

/// Compiles `tape` ([`compile`]) and attaches the code to it, so that its `f64`
/// evaluations (and its clones' made afterwards) run the machine code. On an
/// error the tape keeps its interpreter.
pub fn attach(tape: &mut Tape) -> Result<(), JitError> {
    let code = compile(tape)?;
    tape.set_native(Some(Arc::new(code)));
    Ok(())
}

impl JitTape {
    /// Number of inputs: `x.len() + y.len()` in [`JitTape::eval_split`].
    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }

    /// Number of outputs: `out.len()` in [`JitTape::eval_split`].
    pub fn n_outputs(&self) -> usize {
        self.n_outputs
    }

    /// out = f(x, y), `x` the first inputs and `y` the rest.
    ///
    /// # Panics
    /// If `x.len() + y.len()` is not [`n_inputs`](JitTape::n_inputs) or `out.len()`
    /// is not [`n_outputs`](JitTape::n_outputs) (programmer misuse).
    #[inline]
    pub fn eval_split(&self, x: &[f64], y: &[f64], out: &mut [f64]) {
        assert_eq!(
            x.len() + y.len(),
            self.n_inputs,
            "machine code input: expected {} values, got {}",
            self.n_inputs,
            x.len() + y.len()
        );
        assert_eq!(
            out.len(),
            self.n_outputs,
            "machine code output: expected {} slots, got {}",
            self.n_outputs,
            out.len()
        );
        let _ = &self.owner;
        // SAFETY: see 2. in the crate docs: the lengths are checked above, the
        // pointers are the slices' own, and the code stays allocated while `self`
        // (its owner) is borrowed.
        #[allow(unsafe_code)]
        unsafe {
            (self.entry)(x.as_ptr(), x.len(), y.as_ptr(), out.as_mut_ptr())
        };
    }
}

impl NativeCode for JitTape {
    fn eval_split(&self, x: &[f64], y: &[f64], out: &mut [f64]) {
        JitTape::eval_split(self, x, y, out);
    }
}
