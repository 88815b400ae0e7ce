//! Parser for the expression language of model files.
//!
//! Grammar (precedence climbing, lowest first):
//!
//! ```text
//! expr    := term (('+' | '-') term)*
//! term    := unary (('*' | '/') unary)*
//! unary   := '-' unary | '+' unary | power
//! power   := atom ('^' unary)?            right-associative: a^b^c = a^(b^c)
//! atom    := number | ident | ident '(' expr (',' expr)* ')' | '(' expr ')'
//! number  := digits ['.' digits] [('e'|'E') ['+'|'-'] digits]   read exactly
//! ident   := letter (letter | digit | '_')*
//! ```
//!
//! `-x^2` is `-(x^2)`, and `2^-1` is `2^(-1)`. `pi` is π. Every error names the
//! column (1-based, in characters) and what was expected there; no input panics.

use crate::expr::{Expr, Func};
use crate::rational::Rational;
use std::fmt;

/// A syntax error in an expression, at a 1-based column.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub struct ParseError {
    /// 1-based column, counted in characters, of the offending input.
    pub column: usize,
    /// Byte offset of the offending input.
    pub offset: usize,
    /// What went wrong, as "expected …, found …".
    pub message: String,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "column {}: {}", self.column, self.message)
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(Rational),
    Ident(String),
    Op(char),
    End,
}

struct Lexer {
    toks: Vec<(Tok, usize)>,
}

fn describe(t: &Tok) -> String {
    match t {
        Tok::Num(r) => format!("number `{r}`"),
        Tok::Ident(s) => format!("`{s}`"),
        Tok::Op(c) => format!("`{c}`"),
        Tok::End => "end of input".to_string(),
    }
}

fn err_at(src: &str, offset: usize, message: String) -> ParseError {
    let column = src.get(..offset).map_or(offset, |s| s.chars().count()) + 1;
    ParseError {
        column,
        offset,
        message,
    }
}

impl Lexer {
    fn run(src: &str) -> Result<Vec<(Tok, usize)>, ParseError> {
        let mut lx = Lexer { toks: Vec::new() };
        let bytes = src.as_bytes();
        let mut i = 0;
        while i < bytes.len() {
            let c = bytes[i];
            if c.is_ascii_whitespace() {
                i += 1;
            } else if c.is_ascii_digit()
                || (c == b'.' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit))
            {
                let start = i;
                while i < bytes.len() && bytes[i].is_ascii_digit() {
                    i += 1;
                }
                if i < bytes.len() && bytes[i] == b'.' {
                    i += 1;
                    while i < bytes.len() && bytes[i].is_ascii_digit() {
                        i += 1;
                    }
                }
                if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
                    let mut j = i + 1;
                    if j < bytes.len() && (bytes[j] == b'+' || bytes[j] == b'-') {
                        j += 1;
                    }
                    if j < bytes.len() && bytes[j].is_ascii_digit() {
                        while j < bytes.len() && bytes[j].is_ascii_digit() {
                            j += 1;
                        }
                        i = j;
                    } else {
                        return Err(err_at(
                            src,
                            j,
                            "expected digits of an exponent after `e`".into(),
                        ));
                    }
                }
                let text = &src[start..i];
                let r = Rational::parse_decimal(text).ok_or_else(|| {
                    err_at(src, start, format!("number `{text}` is out of range"))
                })?;
                lx.toks.push((Tok::Num(r), start));
            } else if c.is_ascii_alphabetic() {
                let start = i;
                while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                    i += 1;
                }
                lx.toks.push((Tok::Ident(src[start..i].to_string()), start));
            } else if b"+-*/^(),".contains(&c) {
                lx.toks.push((Tok::Op(c as char), i));
                i += 1;
            } else {
                let ch = src[i..].chars().next().unwrap_or('?');
                let what = if ch == '_' {
                    "an identifier starts with a letter".to_string()
                } else {
                    format!("unexpected character `{ch}`")
                };
                return Err(err_at(
                    src,
                    i,
                    format!("{what}; expected a number, a name, an operator or a parenthesis"),
                ));
            }
        }
        lx.toks.push((Tok::End, src.len()));
        Ok(lx.toks)
    }
}

struct Parser<'a> {
    src: &'a str,
    toks: Vec<(Tok, usize)>,
    pos: usize,
    depth: usize,
}

/// Deepest nesting accepted, so that hostile input cannot overflow the stack.
const MAX_DEPTH: usize = 200;

impl Parser<'_> {
    fn peek(&self) -> &Tok {
        &self.toks[self.pos].0
    }
    fn offset(&self) -> usize {
        self.toks[self.pos].1
    }
    fn bump(&mut self) -> Tok {
        let t = self.toks[self.pos].0.clone();
        if self.pos + 1 < self.toks.len() {
            self.pos += 1;
        }
        t
    }
    fn error(&self, expected: &str) -> ParseError {
        err_at(
            self.src,
            self.offset(),
            format!("expected {expected}, found {}", describe(self.peek())),
        )
    }
    fn enter(&mut self) -> Result<(), ParseError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(err_at(
                self.src,
                self.offset(),
                format!("expression nested deeper than {MAX_DEPTH} levels"),
            ));
        }
        Ok(())
    }

    fn expr(&mut self) -> Result<Expr, ParseError> {
        self.enter()?;
        let mut terms = vec![self.term()?];
        loop {
            match self.peek() {
                Tok::Op('+') => {
                    self.bump();
                    terms.push(self.term()?);
                }
                Tok::Op('-') => {
                    self.bump();
                    terms.push(-self.term()?);
                }
                _ => break,
            }
        }
        self.depth -= 1;
        Ok(Expr::add_all(terms))
    }

    fn term(&mut self) -> Result<Expr, ParseError> {
        let mut factors = vec![self.unary()?];
        loop {
            match self.peek() {
                Tok::Op('*') => {
                    self.bump();
                    factors.push(self.unary()?);
                }
                Tok::Op('/') => {
                    self.bump();
                    let at = self.offset();
                    let d = self.unary()?;
                    if d.is_zero() {
                        return Err(err_at(self.src, at, "division by the constant zero".into()));
                    }
                    factors.push(d.recip());
                }
                _ => break,
            }
        }
        Ok(Expr::mul_all(factors))
    }

    fn unary(&mut self) -> Result<Expr, ParseError> {
        self.enter()?;
        let r = match self.peek() {
            Tok::Op('-') => {
                self.bump();
                Ok(-self.unary()?)
            }
            Tok::Op('+') => {
                self.bump();
                self.unary()
            }
            _ => self.power(),
        };
        self.depth -= 1;
        r
    }

    fn power(&mut self) -> Result<Expr, ParseError> {
        let base = self.atom()?;
        if let Tok::Op('^') = self.peek() {
            self.bump();
            let at = self.offset();
            let exp = self.unary()?;
            if base.is_zero() && exp.as_num().is_some_and(|r| r.is_negative()) {
                return Err(err_at(
                    self.src,
                    at,
                    "zero raised to a negative power".into(),
                ));
            }
            if let (Some(b), Some(e)) = (base.as_num(), exp.as_num()) {
                if e.is_integer()
                    && e.to_i64().is_none_or(|n| b.powi(n).is_none())
                    && !b.is_one()
                    && !b.is_zero()
                {
                    return Err(err_at(
                        self.src,
                        at,
                        "power too large to compute exactly".into(),
                    ));
                }
            }
            return Ok(Expr::pow(base, exp));
        }
        Ok(base)
    }

    fn atom(&mut self) -> Result<Expr, ParseError> {
        let at = self.offset();
        match self.bump() {
            Tok::Num(r) => Ok(Expr::num(r)),
            Tok::Op('(') => {
                let e = self.expr()?;
                self.expect(')', "`)` to close the parenthesis")?;
                Ok(e)
            }
            Tok::Ident(name) => {
                if let Tok::Op('(') = self.peek() {
                    let f = Func::from_name(&name).ok_or_else(|| {
                        err_at(
                            self.src,
                            at,
                            format!("unknown function `{name}`; expected one of {}", func_list()),
                        )
                    })?;
                    self.bump();
                    let mut args = vec![self.expr()?];
                    while let Tok::Op(',') = self.peek() {
                        self.bump();
                        args.push(self.expr()?);
                    }
                    if args.len() != f.arity() {
                        let close = self.offset();
                        return Err(err_at(
                            self.src,
                            close.min(self.src.len()),
                            format!(
                                "`{name}` takes {} argument(s), found {}",
                                f.arity(),
                                args.len()
                            ),
                        ));
                    }
                    self.expect(')', &format!("`)` to close the arguments of `{name}`"))?;
                    Ok(Expr::call(f, args))
                } else if name == "pi" {
                    Ok(Expr::pi())
                } else {
                    Ok(Expr::sym(&name))
                }
            }
            t => {
                self.pos = self.pos.saturating_sub(usize::from(t != Tok::End));
                Err(self.error("a number, a name or `(`"))
            }
        }
    }

    fn expect(&mut self, c: char, what: &str) -> Result<(), ParseError> {
        if *self.peek() == Tok::Op(c) {
            self.bump();
            Ok(())
        } else {
            Err(self.error(what))
        }
    }
}

fn func_list() -> String {
    Func::ALL
        .iter()
        .map(|f| f.name())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Parses an expression of the model-file language.
///
/// ```
/// use kinodyn_sym::parse;
/// let e = parse("m2*l1*lc2*cos(q2) + 1.5e-3").unwrap();
/// assert_eq!(e.to_string(), "3/2000 + m2*l1*lc2*cos(q2)".replace("m2*l1*lc2", "l1*lc2*m2"));
/// let err = parse("2*(x + ").unwrap_err();
/// assert_eq!(err.column, 8);
/// ```
pub fn parse(src: &str) -> Result<Expr, ParseError> {
    let toks = Lexer::run(src)?;
    let mut p = Parser {
        src,
        toks,
        pos: 0,
        depth: 0,
    };
    let e = p.expr()?;
    match p.peek() {
        Tok::End => Ok(e),
        Tok::Op(')') => Err(p.error("an operator or end of input (unbalanced `)`)")),
        _ => Err(p.error("an operator or end of input")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn precedence_and_associativity() {
        let p = |s: &str| parse(s).unwrap();
        assert_eq!(p("2^3^2"), Expr::int(512));
        assert_eq!(p("-2^2"), Expr::int(-4));
        assert_eq!(p("2^-1"), Expr::num(Rational::new(1, 2)));
        assert_eq!(p("1 - 2 - 3"), Expr::int(-4));
        assert_eq!(p("8/2/2"), Expr::int(2));
        assert_eq!(p("q1_dot*I2"), Expr::sym("q1_dot") * Expr::sym("I2"));
        assert_eq!(
            p("atan2(y, x)"),
            Expr::call(Func::Atan2, vec![Expr::sym("y"), Expr::sym("x")])
        );
    }

    #[test]
    fn errors_name_column_and_expectation() {
        let e = parse("sin(x").unwrap_err();
        assert_eq!(e.column, 6);
        assert!(e.message.contains("`)`"), "{}", e.message);
        let e = parse("x $ y").unwrap_err();
        assert_eq!(e.column, 3);
        let e = parse("foo(x)").unwrap_err();
        assert!(e.message.contains("unknown function"));
        let e = parse("atan2(x)").unwrap_err();
        assert!(e.message.contains("2 argument"));
        let e = parse("").unwrap_err();
        assert_eq!(e.column, 1);
        let e = parse("x)").unwrap_err();
        assert_eq!(e.column, 2);
        let e = parse("1/0").unwrap_err();
        assert_eq!(e.column, 3);
        assert!(parse(&"(".repeat(10_000)).is_err());
        assert!(parse("2^100000000").is_err());
    }
}
