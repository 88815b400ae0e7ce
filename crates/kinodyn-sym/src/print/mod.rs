//! Printers: plain text (the expression language), LaTeX, and Rust and C code.

pub mod code;
pub mod comment;
pub mod cse;
pub mod latex;
pub mod readable;
mod signed;
pub mod text;

pub use code::{
    CodeError, Statements, c_function, is_function_name, local_name, rust_function, statements,
};
pub use comment::{c_comment, latex_comment, latex_mathrm, rust_comment};
pub use cse::common_subexpressions;
pub use latex::{latex, latex_matrix, latex_symbol, write_latex, write_latex_symbol};
pub use readable::{readable, readable_expr, readable_with};
pub use text::write_text;
