//! The renderers of a report (`kinodyn::derive::report`: the typed keys, values and
//! sizes of a model's objects, symbolic or numeric): text for a person, LaTeX, JSON,
//! and Rust and C functions. The keys are those of `kinodyn eval`, in their order.

mod code;
mod factored;
mod json;
mod latex;
mod text;

pub use code::{Language, c_file, c_header, code};
pub use factored::Factored;
pub use json::json;
pub use latex::latex;
pub use text::text;

pub use kinodyn::derive::report::{Depends, Report, Value};
#[cfg(test)]
pub use kinodyn::derive::report::{Entry, Key};
use kinodyn_sym::Expr;

/// The element of a report: an expression or a number, each printed its own way.
pub trait Element {
    /// Whether text lays it out right-aligned (numbers) or left-aligned (expressions).
    const RIGHT_ALIGNED: bool;
    /// Plain text, for a person (numbers rounded to 6 decimals).
    fn text(&self) -> String;
    /// LaTeX, for math mode.
    fn latex(&self) -> String;
    /// JSON: an expression string in the expression language, or a number (`null` if
    /// not finite).
    fn json(&self) -> serde_json::Value;
}

impl Element for Expr {
    const RIGHT_ALIGNED: bool = false;
    fn text(&self) -> String {
        self.to_string()
    }
    fn latex(&self) -> String {
        kinodyn_sym::latex(self)
    }
    fn json(&self) -> serde_json::Value {
        serde_json::Value::from(self.to_string())
    }
}

impl Element for f64 {
    const RIGHT_ALIGNED: bool = true;
    fn text(&self) -> String {
        number_text(*self)
    }
    fn latex(&self) -> String {
        number_text(*self)
    }
    fn json(&self) -> serde_json::Value {
        // serde_json writes a non-finite f64 as null.
        serde_json::Value::from(*self)
    }
}

/// `x` rounded to 6 decimals, trailing zeros dropped (`0.5`, `-1.25`, `0`); from
/// 10¹⁵ on in Rust's shortest exponent form (`1e308`, not its 309 digits); `NaN`,
/// `inf`, `-inf` as Rust prints them.
fn number_text(x: f64) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    if x.abs() >= 1e15 {
        return format!("{x:e}");
    }
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    match s {
        "-0" | "" => "0".to_string(),
        s => s.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_for_a_person() {
        assert_eq!(number_text(0.5), "0.5");
        assert_eq!(number_text(-1.25), "-1.25");
        assert_eq!(number_text(6.123e-17), "0");
        assert_eq!(number_text(-1e-9), "0");
        assert_eq!(number_text(2.0), "2");
        assert_eq!(number_text(1.0 / 3.0), "0.333333");
        assert_eq!(number_text(f64::NAN), "NaN");
        assert_eq!(number_text(1e308), "1e308");
        assert_eq!(number_text(-6532495741278148.0), "-6.532495741278148e15");
        assert_eq!(number_text(999999999999999.0), "999999999999999");
    }
}
