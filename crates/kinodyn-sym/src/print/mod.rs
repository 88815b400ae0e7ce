//! Printers: plain text (the expression language), LaTeX, and Rust and C code.

pub mod text;

pub use text::write_text;
