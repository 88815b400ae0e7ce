//! How the tapes of a compiled system are evaluated: by machine code compiled at
//! run time ([`kinodyn_jit`], Cranelift), or by the tape interpreter.
//!
//! [`Backend::Jit`] is the default: each tape is compiled to machine code as it is
//! built, and its `f64` evaluations call the code, with the interpreter's results
//! bit for bit. Where the JIT is not available (architectures other than x86_64
//! and aarch64) or fails on a tape, that tape keeps the interpreter.
//! [`Backend::Interpreter`] skips the compilation (its cost is a fraction of a
//! derivation's, but a single evaluation does not repay it).
//!
//! The backend is chosen per build: [`super::SystemSpec::backend`] for
//! [`super::system`] and [`super::family`], or [`with_backend`] around any other
//! constructor ([`super::CompiledDynamics::from_model`], …). Tapes built later on
//! demand (the Jacobians, on their first call) use the backend their system was
//! built with.
//!
//! ```
//! use kinodyn::compiled::{self, Backend, SystemSpec};
//! use kinodyn::model::Model;
//! use kinodyn::sim::System;
//! let arm = Model::load("planar_2link").unwrap();
//! let spec = SystemSpec { backend: Backend::Interpreter, ..SystemSpec::default() };
//! let interpreted = compiled::system(&arm, &spec).unwrap();
//! let jit = compiled::system(&arm, &SystemSpec::default()).unwrap();
//! let (x, u) = ([0.3, -0.2, 0.1, 0.4], [0.5, -0.5]);
//! let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
//! interpreted.rhs(0.0, &x, &u, &mut a).unwrap();
//! jit.rhs(0.0, &x, &u, &mut b).unwrap();
//! assert_eq!(a, b); // bit for bit
//! ```

use kinodyn_sym::compile::CompileError;
use kinodyn_sym::{Expr, Symbol, Tape};
use std::cell::Cell;
use std::fmt;

/// How tapes are evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Backend {
    /// Machine code compiled at run time, where available (else the interpreter).
    #[default]
    Jit,
    /// The tape interpreter.
    Interpreter,
}

impl Backend {
    /// `jit` or `interpreter`.
    pub fn name(self) -> &'static str {
        match self {
            Backend::Jit => "jit",
            Backend::Interpreter => "interpreter",
        }
    }

    /// Whether this backend compiles machine code in this build: [`Backend::Jit`]
    /// on x86_64 and aarch64.
    pub fn compiles_machine_code(self) -> bool {
        self == Backend::Jit && kinodyn_jit::AVAILABLE
    }
}

impl fmt::Display for Backend {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

thread_local! {
    static CURRENT: Cell<Backend> = const { Cell::new(Backend::Jit) };
}

/// Runs `build` with the tapes it compiles on this thread evaluated by `backend`
/// (the previous backend is restored afterwards, also on a panic).
///
/// ```
/// use kinodyn::compiled::{Backend, CompiledDynamics, with_backend};
/// use kinodyn::model::Model;
/// let arm = Model::load("planar_2link").unwrap();
/// let d = with_backend(Backend::Interpreter, || CompiledDynamics::from_model(&arm)).unwrap();
/// assert!(!d.values_tape().is_native());
/// ```
pub fn with_backend<R>(backend: Backend, build: impl FnOnce() -> R) -> R {
    struct Restore(Backend);
    impl Drop for Restore {
        fn drop(&mut self) {
            CURRENT.with(|c| c.set(self.0));
        }
    }
    let _restore = Restore(CURRENT.with(|c| c.replace(backend)));
    build()
}

/// The backend tapes compiled now on this thread get ([`with_backend`]; by default
/// [`Backend::Jit`]).
pub fn current_backend() -> Backend {
    CURRENT.with(Cell::get)
}

/// `tape` with machine code attached if `backend` compiles it; a failure of the
/// JIT leaves the interpreter.
pub(crate) fn prepare(mut tape: Tape, backend: Backend) -> Tape {
    if backend.compiles_machine_code() {
        // On an error the tape keeps its interpreter, which computes the same.
        let _ = kinodyn_jit::attach(&mut tape);
    }
    tape
}

/// [`kinodyn_sym::compile`] with the [`current_backend`].
pub(crate) fn compile(exprs: &[Expr], inputs: &[Symbol]) -> Result<Tape, CompileError> {
    Ok(prepare(
        kinodyn_sym::compile(exprs, inputs)?,
        current_backend(),
    ))
}

/// [`kinodyn_sym::compile::compile_with_jacobian`] with `backend`.
pub(crate) fn compile_with_jacobian(
    exprs: &[Expr],
    inputs: &[Symbol],
    wrt: &[Symbol],
    backend: Backend,
) -> Result<Tape, CompileError> {
    Ok(prepare(
        kinodyn_sym::compile::compile_with_jacobian(exprs, inputs, wrt)?,
        backend,
    ))
}
