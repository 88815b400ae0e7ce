//! Turning raw command-line strings into validated expressions, symbols and bindings.
//!
//! Every failure is a [`BadInput`] that shows the offending argument with a caret
//! under the column where it went wrong.

use kinodyn_sym::{Expr, Symbol, parse};
use std::fmt;

/// Bad user input on the command line: the message says what and where.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BadInput(pub String);

impl fmt::Display for BadInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

/// `arg` on one line, then a caret under its 1-based character column `column`.
///
/// Whitespace that would break the alignment (tabs, newlines) is shown as a space.
fn caret(arg: &str, column: usize) -> String {
    let shown: String = arg
        .chars()
        .map(|c| if c.is_whitespace() { ' ' } else { c })
        .collect();
    let pad = " ".repeat(column.saturating_sub(1));
    format!("  {shown}\n  {pad}^")
}

/// Parses `src`, which sits at character offset `skip` of the argument `arg`, as an
/// expression; `what` names it in the error ("EXPR", "the value of `x`").
fn parse_within(what: &str, arg: &str, skip: usize, src: &str) -> Result<Expr, BadInput> {
    parse(src).map_err(|e| {
        let column = skip + e.column;
        BadInput(format!(
            "cannot parse {what}: column {column}: {}\n{}",
            e.message,
            caret(arg, column)
        ))
    })
}

/// Parses the expression argument `src`.
pub fn expression(src: &str) -> Result<Expr, BadInput> {
    parse_within("EXPR", src, 0, src)
}

/// Whether `s` is a name of the expression language: a letter, then letters, digits
/// or `_`; `pi` is a constant, not a name.
fn is_name(s: &str) -> bool {
    let mut cs = s.chars();
    cs.next().is_some_and(|c| c.is_ascii_alphabetic())
        && cs.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && s != "pi"
}

/// Parses a variable name (the VAR of `expr diff`).
pub fn symbol(s: &str) -> Result<Symbol, BadInput> {
    if is_name(s) {
        Ok(Symbol::new(s))
    } else {
        Err(BadInput(format!(
            "`{s}` is not a variable name: a name starts with a letter, followed by letters, digits or `_`"
        )))
    }
}

/// A binding `name=value` given on the command line, `value` an expression.
#[derive(Debug, Clone)]
pub struct Binding {
    /// The bound symbol.
    pub name: Symbol,
    /// Its value, as an expression.
    pub value: Expr,
}

/// Parses `name=value` arguments, rejecting a name bound twice.
pub fn bindings(args: &[String]) -> Result<Vec<Binding>, BadInput> {
    let mut out: Vec<Binding> = Vec::with_capacity(args.len());
    for arg in args {
        let Some((name, value)) = arg.split_once('=') else {
            return Err(BadInput(format!(
                "`{arg}` is not a binding: expected NAME=VALUE, such as `q1=0.3`"
            )));
        };
        let name = name.trim();
        let sym = symbol(name).map_err(|e| BadInput(format!("in the binding `{arg}`: {e}")))?;
        if out.iter().any(|b| b.name == sym) {
            return Err(BadInput(format!("`{name}` is bound more than once")));
        }
        let skip = arg
            .split_once('=')
            .map_or(0, |(n, _)| n.chars().count() + 1);
        let value = parse_within(&format!("the value of `{name}`"), arg, skip, value)?;
        out.push(Binding { name: sym, value });
    }
    Ok(out)
}

/// The number a binding's value stands for: it must be a constant expression
/// (`-1.5`, `pi/2`, `sqrt(2)`).
pub fn constant(b: &Binding) -> Result<f64, BadInput> {
    kinodyn_sym::eval(&b.value, &[]).map_err(|e| {
        BadInput(format!(
            "the value of `{}` must be a number or an expression of numbers, but it has the symbol `{}`",
            b.name, e.0
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn caret_sits_under_the_column() {
        let e = expression("2*(x + ").unwrap_err();
        let lines: Vec<&str> = e.0.lines().collect();
        assert!(lines[0].contains("column 8"), "{}", e.0);
        assert_eq!(lines[2].find('^'), Some(2 + 7));
    }

    #[test]
    fn binding_value_errors_point_into_the_argument() {
        let e = bindings(&["x=2*(".to_string()]).unwrap_err();
        assert!(e.0.contains("column 6"), "{}", e.0);
        assert_eq!(e.0.lines().nth(2).and_then(|l| l.find('^')), Some(2 + 5));
    }

    #[test]
    fn names_and_constants() {
        assert!(symbol("q1_dot").is_ok());
        assert!(symbol("pi").is_err());
        assert!(symbol("1x").is_err());
        assert!(symbol("").is_err());
        let b = bindings(&["a=-pi/2".to_string()]).unwrap();
        assert_eq!(constant(&b[0]), Ok(-std::f64::consts::FRAC_PI_2));
        let b = bindings(&["a=y+1".to_string()]).unwrap();
        assert!(constant(&b[0]).unwrap_err().0.contains("`y`"));
        assert!(bindings(&["a=1".to_string(), "a=2".to_string()]).is_err());
        assert!(bindings(&["a".to_string()]).is_err());
    }
}
