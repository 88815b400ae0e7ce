//! # kinodyn-sym: symbolic expressions for mechanics
//!
//! The expression engine under kinodyn: an immutable, hash-consed expression DAG
//! ([`Expr`]) with exact rational constants, a parser for the model-file expression
//! language, differentiation, substitution, numeric evaluation, a Fourier normal form
//! that decides the identities of mechanics exactly (sin²x + cos²x = 1,
//! sin(a + b) = sin a cos b + cos a sin b, tan φ cos φ = sin φ), printers (text,
//! LaTeX, Rust, C) and a compiler to flat evaluation tapes.
//!
//! ```
//! use kinodyn_sym::{parse, diff, normal, eval, Symbol};
//! let e = parse("sin(q1)^2 + cos(q1)^2 + l*q1").unwrap();
//! assert_eq!(normal(&e), parse("1 + l*q1").unwrap());
//! let d = diff(&e, Symbol::new("q1"));
//! assert_eq!(normal(&d), parse("l").unwrap());
//! assert!((eval(&e, &[("q1", 0.3), ("l", 2.0)]).unwrap() - 1.6).abs() < 1e-12);
//! ```

pub mod compile;
pub mod diff;
pub mod eval;
pub mod expr;
pub mod func;
pub mod limits;
mod nearest_f64;
pub mod normal;

pub mod parse;
pub mod print;
pub mod rational;
pub mod subs;
pub mod symbol;
pub mod trig_kernel;

/// The source text of [`trig_kernel`], self-contained, for generated Rust code to
/// include as a private module (so that it computes what the tapes compute).
pub const TRIG_KERNEL_SOURCE: &str = include_str!("trig_kernel.rs");

pub use compile::{Tape, compile};
pub use diff::{diff, jacobian};
pub use eval::{Bindings, UnboundSymbol, eval};
pub use expr::{Expr, Func, Node};
pub use limits::{Limits, SizeLimit, checked};
pub use normal::{equivalent, normal, try_normal};

pub use parse::{ParseError, parse};
pub use print::{c_function, latex, latex_matrix, rust_function};
pub use rational::Rational;
pub use subs::subs;
pub use symbol::Symbol;
