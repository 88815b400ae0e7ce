//! Rust and C code printers: one straight-line function per set of outputs.
//!
//! The generated function reads its inputs from `x` (in the order given, each named in
//! a comment) and writes the outputs, concatenated in order, to `out`. Subexpressions
//! shared in the DAG become temporaries (`let t0 = …;`, `const double t0 = …;`), see
//! [`common_subexpressions`](super::common_subexpressions).
//!
//! Numbers print as the nearest `f64` (`0.5`, `0.3333333333333333`). Integer powers up
//! to 4 become products (`x * x`), with a compound base bound to a temporary first;
//! higher integer powers use `f64::powi` or `pow`; `x^(1/2)` is a square root.
//! `sign(x)` is 1, −1, or x itself at ±0 and NaN, as [`eval()`](crate::eval()) has it
//! (`f64::signum` would give ±1 at ±0).

use super::comment::{c_comment, rust_comment};
use super::cse::bound_subexpressions;
use crate::expr::{Expr, Func, Node};
use crate::rational::Rational;
use crate::symbol::Symbol;
use rustc_hash::{FxHashMap, FxHashSet};
use std::fmt::Write;

/// Why code could not be generated.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CodeError {
    /// The function name is not an identifier of the target language.
    #[error("`{0}` is not a valid function name")]
    FunctionName(String),
    /// An output uses a symbol that is not among the inputs.
    #[error("output `{output}` uses `{symbol}`, which is not an input")]
    UnboundSymbol {
        /// The output block's name.
        output: String,
        /// The symbol.
        symbol: String,
    },
    /// The same symbol is given twice as an input.
    #[error("input `{0}` is given twice")]
    DuplicateInput(String),
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Lang {
    Rust,
    C,
}

const RUST_KEYWORDS: &[&str] = &[
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern",
    "false", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut",
    "pub", "ref", "return", "self", "Self", "static", "struct", "super", "trait", "true", "try",
    "type", "unsafe", "use", "where", "while", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "typeof", "unsized", "virtual", "yield", "union", "f64",
];

const C_RESERVED: &[&str] = &[
    "auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else",
    "enum", "extern", "float", "for", "goto", "if", "inline", "int", "long", "register",
    "restrict", "return", "short", "signed", "sizeof", "static", "struct", "switch", "typedef",
    "union", "unsigned", "void", "volatile", "while", "bool", "true", "false", "sin", "cos", "tan",
    "exp", "log", "sqrt", "fabs", "atan2", "tanh", "asin", "acos", "pow", "copysign", "INFINITY",
    "NAN", "main", "math",
];

/// Largest integer power written out as a product.
const MAX_PRODUCT_POWER: i64 = 4;

fn is_identifier(s: &str) -> bool {
    let mut cs = s.chars();
    cs.next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && cs.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Is `s` a temporary's name, `t` and digits?
fn is_temporary_name(s: &str) -> bool {
    s.strip_prefix('t')
        .is_some_and(|d| !d.is_empty() && d.chars().all(|c| c.is_ascii_digit()))
}

impl Lang {
    fn reserved(self, s: &str) -> bool {
        let list = match self {
            Lang::Rust => RUST_KEYWORDS,
            Lang::C => C_RESERVED,
        };
        list.contains(&s) || s == "x" || s == "out" || is_temporary_name(s)
    }
}

/// The small integer power of a `Pow` node written as a product, if it is one.
fn product_power(e: &Expr) -> Option<(Expr, i64)> {
    match e.node() {
        Node::Pow(b, x) => x
            .as_num()
            .and_then(Rational::to_i64)
            .filter(|n| n.abs() >= 2 && n.abs() <= MAX_PRODUCT_POWER)
            .map(|n| (b.clone(), n)),
        _ => None,
    }
}

/// Operands a printer writes twice, so must be atoms or temporaries.
fn repeated_operands(e: &Expr) -> Vec<Expr> {
    if let Some((b, _)) = product_power(e) {
        return vec![b];
    }
    match e.node() {
        Node::Call(Func::Sign, xs) => vec![xs[0].clone()],
        _ => Vec::new(),
    }
}

/// Writes expressions over named inputs and temporaries.
struct Writer {
    lang: Lang,
    names: FxHashMap<usize, String>,
}

/// Precedence: 1 sum, 2 product, 3 unary minus, 5 atom or call.
impl Writer {
    fn literal(&self, v: f64) -> String {
        match (self.lang, v.is_finite()) {
            (_, true) => format!("{v:?}"),
            (Lang::Rust, false) => "f64::INFINITY".to_string(),
            (Lang::C, false) => "INFINITY".to_string(),
        }
    }

    fn paren(out: &mut String, prec: u8, min: u8, body: impl FnOnce(&mut String)) {
        if prec < min {
            out.push('(');
            body(out);
            out.push(')');
        } else {
            body(out);
        }
    }

    fn func(&self, f: Func) -> String {
        let c = match f {
            Func::Abs => "fabs",
            Func::Ln => "log",
            _ => f.name(),
        };
        match self.lang {
            Lang::Rust => match f {
                Func::Abs => "f64::abs".to_string(),
                Func::Ln => "f64::ln".to_string(),
                _ => format!("f64::{}", f.name()),
            },
            Lang::C => c.to_string(),
        }
    }

    /// Writes `e`, parenthesised if its precedence is below `min`.
    fn expr(&self, out: &mut String, e: &Expr, min: u8) {
        if let Some(n) = self.names.get(&e.addr()) {
            out.push_str(n);
            return;
        }
        match e.node() {
            Node::Num(r) => {
                let v = r.to_f64();
                Self::paren(out, if v < 0.0 { 3 } else { 5 }, min, |o| {
                    o.push_str(&self.literal(v))
                });
            }
            Node::Pi => out.push_str(match self.lang {
                Lang::Rust => "std::f64::consts::PI",
                Lang::C => "3.141592653589793",
            }),
            Node::Sym(s) => unreachable!("symbol `{s}` has a name"),
            Node::Add(xs) => Self::paren(out, 1, min, |o| {
                for (i, x) in xs.iter().enumerate() {
                    let neg = self.is_negative(x);
                    o.push_str(match (i, neg) {
                        (0, false) => "",
                        (0, true) => "-",
                        (_, false) => " + ",
                        (_, true) => " - ",
                    });
                    if neg {
                        self.magnitude(o, x, 2);
                    } else {
                        self.expr(o, x, 2);
                    }
                }
            }),
            Node::Mul(_) => {
                if self.is_negative(e) {
                    Self::paren(out, 3, min, |o| {
                        o.push('-');
                        self.magnitude(o, e, 2);
                    });
                } else {
                    self.magnitude(out, e, min);
                }
            }
            Node::Pow(b, x) => match x.as_num() {
                Some(r) if r.is_negative() => Self::paren(out, 2, min, |o| {
                    o.push_str("1.0 / ");
                    self.power(o, b, &-r, 3);
                }),
                Some(r) => self.power(out, b, r, min),
                None => {
                    out.push_str(match self.lang {
                        Lang::Rust => "f64::powf(",
                        Lang::C => "pow(",
                    });
                    self.expr(out, b, 0);
                    out.push_str(", ");
                    self.expr(out, x, 0);
                    out.push(')');
                }
            },
            Node::Call(Func::Sign, xs) => self.sign(out, &xs[0], min),
            Node::Call(f, xs) => {
                out.push_str(&self.func(*f));
                out.push('(');
                for (i, x) in xs.iter().enumerate() {
                    if i > 0 {
                        out.push_str(", ");
                    }
                    self.expr(out, x, 0);
                }
                out.push(')');
            }
        }
    }

    /// Is `e`, as written here, a negated term?
    fn is_negative(&self, e: &Expr) -> bool {
        if self.names.contains_key(&e.addr()) {
            return false;
        }
        match e.node() {
            Node::Num(r) => r.is_negative(),
            Node::Mul(xs) => xs[0].as_num().is_some_and(Rational::is_negative),
            _ => false,
        }
    }

    /// Writes |e| for a number or a product (its coefficient's sign dropped).
    fn magnitude(&self, out: &mut String, e: &Expr, min: u8) {
        let xs = match e.node() {
            Node::Num(r) => return self.expr(out, &Expr::num(r.abs()), min),
            Node::Mul(xs) => xs,
            _ => return self.expr(out, e, min),
        };
        let mut numer: Vec<String> = Vec::new();
        let mut denom: Vec<String> = Vec::new();
        for x in xs.iter() {
            if let (Some(r), false) = (x.as_num(), self.names.contains_key(&x.addr())) {
                if !r.abs().is_one() {
                    numer.push(self.literal(r.abs().to_f64()));
                }
                continue;
            }
            let mut s = String::new();
            match (x.node(), self.names.contains_key(&x.addr())) {
                (Node::Pow(b, p), false) if p.as_num().is_some_and(Rational::is_negative) => {
                    let r = -p.as_num().expect("numeric exponent");
                    self.power(&mut s, b, &r, 3);
                    denom.push(s);
                }
                _ => {
                    self.expr(&mut s, x, 2);
                    numer.push(s);
                }
            }
        }
        let single = numer.len() == 1 && denom.is_empty();
        if single {
            // A lone factor: write it again at the caller's precedence.
            let x = xs
                .iter()
                .find(|x| x.as_num().is_none() || self.names.contains_key(&x.addr()))
                .expect("a product has a non-numeric factor");
            return self.expr(out, x, min);
        }
        Self::paren(out, 2, min, |o| {
            if numer.is_empty() {
                o.push_str("1.0");
            }
            o.push_str(&numer.join(" * "));
            for d in &denom {
                o.push_str(" / ");
                o.push_str(d);
            }
        });
    }

    /// Writes b^r for a positive rational r.
    fn power(&self, out: &mut String, b: &Expr, r: &Rational, min: u8) {
        if r.is_one() {
            return self.expr(out, b, min);
        }
        if let Some(n) = r.to_i64().filter(|n| *n <= MAX_PRODUCT_POWER) {
            return Self::paren(out, 2, min, |o| {
                let mut s = String::new();
                self.expr(&mut s, b, 3);
                o.push_str(&vec![s; n as usize].join(" * "));
            });
        }
        let (name, arg) = match (self.lang, r.to_i64()) {
            _ if *r == Rational::new(1, 2) => (self.func(Func::Sqrt), None),
            (Lang::Rust, Some(n)) => ("f64::powi".to_string(), Some(n.to_string())),
            (Lang::Rust, None) => ("f64::powf".to_string(), Some(self.literal(r.to_f64()))),
            (Lang::C, _) => ("pow".to_string(), Some(self.literal(r.to_f64()))),
        };
        out.push_str(&name);
        out.push('(');
        self.expr(out, b, 0);
        if let Some(a) = arg {
            out.push_str(", ");
            out.push_str(&a);
        }
        out.push(')');
    }

    /// sign(a) for an atom or temporary a: 1, −1, or a itself (±0, NaN).
    fn sign(&self, out: &mut String, a: &Expr, min: u8) {
        let mut v = String::new();
        self.expr(&mut v, a, 5);
        match self.lang {
            Lang::Rust => Self::paren(out, 0, min.min(1), |o| {
                write!(
                    o,
                    "if {v} > 0.0 {{ 1.0 }} else if {v} < 0.0 {{ -1.0 }} else {{ {v} }}"
                )
                .expect("writing to a String cannot fail")
            }),
            Lang::C => write!(out, "({v} > 0.0 ? 1.0 : ({v} < 0.0 ? -1.0 : {v}))")
                .expect("writing to a String cannot fail"),
        }
    }
}

/// The parts of a generated function, shared by both languages.
struct Body {
    header: Vec<String>,
    inputs: Vec<(String, usize)>,
    temporaries: Vec<(String, String)>,
    assignments: Vec<String>,
    n_in: usize,
    n_out: usize,
}

fn build(
    lang: Lang,
    name: &str,
    inputs: &[Symbol],
    outputs: &[(&str, Vec<Expr>)],
) -> Result<Body, CodeError> {
    if !is_identifier(name) || lang.reserved(name) {
        return Err(CodeError::FunctionName(name.to_string()));
    }
    let mut index: FxHashMap<Symbol, usize> = FxHashMap::default();
    for (i, s) in inputs.iter().enumerate() {
        if index.insert(*s, i).is_some() {
            return Err(CodeError::DuplicateInput(s.name().to_string()));
        }
    }
    let mut used: FxHashSet<Symbol> = FxHashSet::default();
    for (block, exprs) in outputs {
        for s in exprs.iter().flat_map(Expr::symbols) {
            if !index.contains_key(&s) {
                return Err(CodeError::UnboundSymbol {
                    output: block.to_string(),
                    symbol: s.name().to_string(),
                });
            }
            used.insert(s);
        }
    }
    let entries = |n: usize| {
        if n == 1 {
            "1 entry".to_string()
        } else {
            format!("{n} entries")
        }
    };
    let mut header = vec![format!("Inputs `x`, {}:", entries(inputs.len()))];
    header.extend(
        inputs
            .iter()
            .enumerate()
            .map(|(i, s)| format!("- `x[{i}]`: {s}")),
    );
    let n_out: usize = outputs.iter().map(|(_, xs)| xs.len()).sum();
    header.push(String::new());
    header.push(format!("Outputs `out`, {}:", entries(n_out)));
    let mut start = 0;
    for (block, exprs) in outputs {
        header.push(match exprs.len() {
            1 => format!("- `out[{start}]`: {block}"),
            n => format!("- `out[{start}..{}]`: {block}", start + n),
        });
        start += exprs.len();
    }

    let mut writer = Writer {
        lang,
        names: FxHashMap::default(),
    };
    let mut bound_inputs = Vec::new();
    for (i, s) in inputs.iter().enumerate() {
        let n = s.name();
        let local = if lang.reserved(&n) {
            format!("x[{i}]")
        } else {
            n.to_string()
        };
        if used.contains(s) && !lang.reserved(&n) {
            bound_inputs.push((local.clone(), i));
        }
        writer.names.insert(Expr::symbol(*s).addr(), local);
    }
    let roots: Vec<Expr> = outputs
        .iter()
        .flat_map(|(_, xs)| xs.iter().cloned())
        .collect();
    let mut temporaries = Vec::new();
    for (k, t) in bound_subexpressions(&roots, &repeated_operands)
        .iter()
        .enumerate()
    {
        let mut s = String::new();
        writer.expr(&mut s, t, 0);
        let tname = format!("t{k}");
        temporaries.push((tname.clone(), s));
        writer.names.insert(t.addr(), tname);
    }
    let assignments = roots
        .iter()
        .map(|r| {
            let mut s = String::new();
            writer.expr(&mut s, r, 0);
            s
        })
        .collect();
    Ok(Body {
        header,
        inputs: bound_inputs,
        temporaries,
        assignments,
        n_in: inputs.len(),
        n_out: roots.len(),
    })
}

/// Straight-line code for a list of expressions: the temporaries to bind, in order,
/// then one expression text per entry, over inputs written as the caller names them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Statements {
    /// `(name, value)`: bind `name` to `value` in order (names `t0`, `t1`, … for the
    /// prefix `t`).
    pub temporaries: Vec<(String, String)>,
    /// The text of each expression, in the order given.
    pub values: Vec<String>,
}

/// [`Statements`] in Rust (`rust = true`) or C for `exprs`, each symbol written as the
/// text `inputs` gives it (a local's name, `p[3]`, …); shared subexpressions become
/// temporaries `{temporary}0`, `{temporary}1`, … (so no input text may be such a
/// name; `temporary` is `t` for the names of [`rust_function`]).
///
/// Errors: a symbol of `exprs` missing from `inputs` ([`CodeError::UnboundSymbol`],
/// naming the block `what`), or an input given twice.
///
/// ```
/// use kinodyn_sym::{parse, Symbol, print::statements};
/// let e = [parse("m*cos(q)^2").unwrap(), parse("cos(q)").unwrap()];
/// let inputs = [(Symbol::new("q"), "x[0]".to_string()), (Symbol::new("m"), "p[0]".to_string())];
/// let s = statements(true, &inputs, &e, "E", "t").unwrap();
/// assert_eq!(s.temporaries, [("t0".to_string(), "f64::cos(x[0])".to_string())]);
/// assert_eq!(s.values, ["p[0] * t0 * t0", "t0"]);
/// ```
pub fn statements(
    rust: bool,
    inputs: &[(Symbol, String)],
    exprs: &[Expr],
    what: &str,
    temporary: &str,
) -> Result<Statements, CodeError> {
    let lang = if rust { Lang::Rust } else { Lang::C };
    let mut writer = Writer {
        lang,
        names: FxHashMap::default(),
    };
    for (s, text) in inputs {
        if writer
            .names
            .insert(Expr::symbol(*s).addr(), text.clone())
            .is_some()
        {
            return Err(CodeError::DuplicateInput(s.name().to_string()));
        }
    }
    for s in exprs.iter().flat_map(Expr::symbols) {
        if !writer.names.contains_key(&Expr::symbol(s).addr()) {
            return Err(CodeError::UnboundSymbol {
                output: what.to_string(),
                symbol: s.name().to_string(),
            });
        }
    }
    let mut temporaries = Vec::new();
    for (k, t) in bound_subexpressions(exprs, &repeated_operands)
        .iter()
        .enumerate()
    {
        let mut s = String::new();
        writer.expr(&mut s, t, 0);
        let tname = format!("{temporary}{k}");
        temporaries.push((tname.clone(), s));
        writer.names.insert(t.addr(), tname);
    }
    let values = exprs
        .iter()
        .map(|r| {
            let mut s = String::new();
            writer.expr(&mut s, r, 0);
            s
        })
        .collect();
    Ok(Statements {
        temporaries,
        values,
    })
}

/// Is `name` usable as a local variable in generated Rust (`rust = true`) or C: an
/// identifier that is not a keyword, a math function, `x`, `out` or a temporary's name?
pub fn is_local_name(rust: bool, name: &str) -> bool {
    let lang = if rust { Lang::Rust } else { Lang::C };
    is_identifier(name) && !lang.reserved(name)
}

/// A Rust function `pub fn name(x: &[f64; N], out: &mut [f64; K])` computing `outputs`.
///
/// `inputs` gives the order of `x`; `outputs` are named blocks of expressions, written
/// to `out` one after the other (a matrix row-major, say). The doc comment of the
/// generated function names every entry of `x` and every block of `out`. Shared
/// subexpressions become `let t0 = …;` temporaries.
///
/// Errors: an output symbol missing from `inputs`, an input given twice, or a name that
/// is not a Rust identifier.
///
/// ```
/// use kinodyn_sym::{parse, Symbol, print::rust_function};
/// let e = parse("m*cos(q)^2 + cos(q)").unwrap();
/// let code = rust_function("energy", &[Symbol::new("q"), Symbol::new("m")], &[("E", vec![e])]).unwrap();
/// assert!(code.contains("pub fn energy(x: &[f64; 2], out: &mut [f64; 1]) {"));
/// assert!(code.contains("let t0 = f64::cos(q);"));
/// assert!(code.contains("out[0] = m * t0 * t0 + t0;"));
/// ```
pub fn rust_function(
    name: &str,
    inputs: &[Symbol],
    outputs: &[(&str, Vec<Expr>)],
) -> Result<String, CodeError> {
    let b = build(Lang::Rust, name, inputs, outputs)?;
    let mut s = String::new();
    let w = &mut s;
    let put = |w: &mut String, line: &str| {
        w.push_str(line);
        w.push('\n');
    };
    put(w, &format!("/// `{name}`: generated by kinodyn."));
    put(w, "///");
    for line in &b.header {
        put(w, format!("/// {}", rust_comment(line)).trim_end());
    }
    put(w, "#[allow(non_snake_case)]");
    put(
        w,
        &format!(
            "pub fn {name}(x: &[f64; {}], out: &mut [f64; {}]) {{",
            b.n_in, b.n_out
        ),
    );
    let reads_x = !b.inputs.is_empty()
        || b.assignments
            .iter()
            .chain(b.temporaries.iter().map(|(_, e)| e))
            .any(|e| e.contains("x["));
    if !reads_x {
        // Constant outputs read no input; say so rather than leave `x` unused.
        put(w, "    let _ = x;");
    }
    for (local, i) in &b.inputs {
        put(w, &format!("    let {local} = x[{i}];"));
    }
    for (t, e) in &b.temporaries {
        put(w, &format!("    let {t} = {e};"));
    }
    for (i, e) in b.assignments.iter().enumerate() {
        put(w, &format!("    out[{i}] = {e};"));
    }
    put(w, "}");
    Ok(s)
}

/// A C function `void name(const double *x, double *out)` computing `outputs`, after
/// `#include <math.h>`.
///
/// The same layout as [`rust_function`]: `x` has one entry per input, in order, and
/// `out` the blocks of `outputs` one after the other; a comment names them all. Shared
/// subexpressions become `const double t0 = …;` temporaries. Link with `-lm`.
///
/// Errors: as for [`rust_function`], with C's reserved words and math.h names.
///
/// ```
/// use kinodyn_sym::{parse, Symbol, print::c_function};
/// let e = parse("abs(v)*sqrt(v^2 + 1)").unwrap();
/// let code = c_function("f", &[Symbol::new("v")], &[("y", vec![e])]).unwrap();
/// assert!(code.contains("void f(const double *x, double *out)"));
/// assert!(code.contains("out[0] = sqrt(1.0 + v * v) * fabs(v);"));
/// ```
pub fn c_function(
    name: &str,
    inputs: &[Symbol],
    outputs: &[(&str, Vec<Expr>)],
) -> Result<String, CodeError> {
    let b = build(Lang::C, name, inputs, outputs)?;
    let mut s = String::new();
    let w = &mut s;
    let put = |w: &mut String, line: &str| {
        w.push_str(line);
        w.push('\n');
    };
    put(w, "#include <math.h>");
    put(w, "");
    put(w, &format!("/* {name}: generated by kinodyn."));
    for line in &b.header {
        put(w, format!(" * {}", c_comment(line)).trim_end());
    }
    put(w, " */");
    put(w, &format!("void {name}(const double *x, double *out)"));
    put(w, "{");
    for (local, i) in &b.inputs {
        put(w, &format!("    const double {local} = x[{i}];"));
    }
    for (t, e) in &b.temporaries {
        put(w, &format!("    const double {t} = {e};"));
    }
    for (i, e) in b.assignments.iter().enumerate() {
        put(w, &format!("    out[{i}] = {e};"));
    }
    put(w, "}");
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse;

    fn p(s: &str) -> Expr {
        parse(s).expect("test expression parses")
    }

    fn syms(names: &[&str]) -> Vec<Symbol> {
        names.iter().map(|n| Symbol::new(n)).collect()
    }

    /// The body lines of a generated function (between the braces).
    fn body(code: &str) -> Vec<String> {
        let start = code.find("{\n").expect("a body") + 2;
        let end = code.rfind('}').expect("a body");
        code[start..end]
            .lines()
            .map(|l| l.trim().to_string())
            .collect()
    }

    fn rust(inputs: &[&str], exprs: &[&str]) -> Vec<String> {
        let outs = vec![("y", exprs.iter().map(|s| p(s)).collect())];
        body(&rust_function("f", &syms(inputs), &outs).expect("generates"))
    }

    fn c(inputs: &[&str], exprs: &[&str]) -> Vec<String> {
        let outs = vec![("y", exprs.iter().map(|s| p(s)).collect())];
        body(&c_function("f", &syms(inputs), &outs).expect("generates"))
    }

    #[test]
    fn numbers_and_powers() {
        assert_eq!(
            rust(&["u"], &["u/2 + 1/3"]),
            ["let u = x[0];", "out[0] = 0.3333333333333333 + 0.5 * u;"].map(String::from)
        );
        assert_eq!(
            rust(&["u"], &["u^3 - u^-2"])[1],
            "out[0] = u * u * u - 1.0 / (u * u);"
        );
        assert_eq!(rust(&["u"], &["u^7"])[1], "out[0] = f64::powi(u, 7);");
        assert_eq!(
            rust(&["u"], &["u^(1/3)"])[1],
            "out[0] = f64::powf(u, 0.3333333333333333);"
        );
        assert_eq!(
            rust(&["u"], &["u^(-1/2)"])[1],
            "out[0] = 1.0 / f64::sqrt(u);"
        );
        assert_eq!(rust(&["u", "w"], &["u^w"])[2], "out[0] = f64::powf(u, w);");
        assert_eq!(c(&["u"], &["u^7"])[1], "out[0] = pow(u, 7.0);");
        assert_eq!(
            rust(&["r"], &["pi*r^2"])[1],
            "out[0] = std::f64::consts::PI * r * r;"
        );
        assert_eq!(c(&["r"], &["pi*r"])[1], "out[0] = 3.141592653589793 * r;");
    }

    #[test]
    fn signs_and_parentheses() {
        assert_eq!(rust(&["a", "b"], &["-a*b"])[2], "out[0] = -a * b;");
        assert_eq!(
            rust(&["a", "b", "c"], &["c - (a + b)"])[3],
            "out[0] = c - (a + b);"
        );
        assert_eq!(
            rust(&["a", "b", "c"], &["-(a + b)*c"])[3],
            "out[0] = -c * (a + b);"
        );
        assert_eq!(rust(&["a", "b"], &["-2*a/b"])[2], "out[0] = -2.0 * a / b;");
        assert_eq!(
            rust(&["a", "b"], &["a/(a + b)"])[2],
            "out[0] = a / (a + b);"
        );
        assert_eq!(rust(&["a"], &["-3"]), ["let _ = x;", "out[0] = -3.0;"]);
    }

    #[test]
    fn compound_bases_of_products_are_bound() {
        assert_eq!(
            rust(&["a", "b"], &["(a + b)^2"]),
            [
                "let a = x[0];",
                "let b = x[1];",
                "let t0 = a + b;",
                "out[0] = t0 * t0;"
            ]
            .map(String::from)
        );
    }

    #[test]
    fn shared_subexpressions_become_temporaries() {
        let lines = rust(
            &["q1", "q2", "l"],
            &["l*sin(q1 + q2)", "cos(q1 + q2)*sin(q1 + q2)"],
        );
        assert_eq!(
            lines,
            [
                "let q1 = x[0];",
                "let q2 = x[1];",
                "let l = x[2];",
                "let t0 = q1 + q2;",
                "let t1 = f64::sin(t0);",
                "out[0] = l * t1;",
                "out[1] = t1 * f64::cos(t0);"
            ]
            .map(String::from)
        );
        let lines = c(
            &["q1", "q2", "l"],
            &["l*sin(q1 + q2)", "cos(q1 + q2)*sin(q1 + q2)"],
        );
        assert_eq!(lines[3], "const double t0 = q1 + q2;");
        assert_eq!(lines[6], "out[1] = t1 * cos(t0);");
    }

    #[test]
    fn every_function() {
        let cases = [
            ("sin(u)", "f64::sin(u)", "sin(u)"),
            ("cos(u)", "f64::cos(u)", "cos(u)"),
            ("tan(u)", "f64::tan(u)", "tan(u)"),
            ("exp(u)", "f64::exp(u)", "exp(u)"),
            ("ln(u)", "f64::ln(u)", "log(u)"),
            ("sqrt(u)", "f64::sqrt(u)", "sqrt(u)"),
            ("abs(u)", "f64::abs(u)", "fabs(u)"),
            (
                "sign(u)",
                "if u > 0.0 { 1.0 } else if u < 0.0 { -1.0 } else { u }",
                "(u > 0.0 ? 1.0 : (u < 0.0 ? -1.0 : u))",
            ),
            ("atan2(u, w)", "f64::atan2(u, w)", "atan2(u, w)"),
            ("tanh(u)", "f64::tanh(u)", "tanh(u)"),
            ("asin(u)", "f64::asin(u)", "asin(u)"),
            ("acos(u)", "f64::acos(u)", "acos(u)"),
        ];
        for (src, r, cc) in cases {
            let last = |v: Vec<String>| v.last().cloned().expect("a line");
            assert_eq!(
                last(rust(&["u", "w"], &[src])),
                format!("out[0] = {r};"),
                "{src}"
            );
            assert_eq!(
                last(c(&["u", "w"], &[src])),
                format!("out[0] = {cc};"),
                "{src}"
            );
        }
        assert_eq!(
            rust(&["u"], &["2*sign(u)"])[1],
            "out[0] = 2.0 * (if u > 0.0 { 1.0 } else if u < 0.0 { -1.0 } else { u });"
        );
        assert_eq!(rust(&["u", "w"], &["sign(u + w)"])[2], "let t0 = u + w;");
    }

    #[test]
    fn reserved_names_are_read_from_x() {
        let lines = rust(&["type", "t0", "x"], &["type + t0*x"]);
        assert_eq!(lines, ["out[0] = x[0] + x[1] * x[2];"].map(String::from));
        let lines = c(&["sin", "double"], &["sin*double"]);
        assert_eq!(lines, ["out[0] = x[1] * x[0];"].map(String::from));
    }

    #[test]
    fn header_names_inputs_and_outputs() {
        let outs = vec![("M", vec![p("a"), p("b")]), ("h", vec![p("a*b")])];
        let code = rust_function("g", &syms(&["a", "b"]), &outs).expect("generates");
        assert!(
            code.contains("/// - `x[0]`: a\n/// - `x[1]`: b\n///\n/// Outputs"),
            "{code}"
        );
        assert!(
            code.contains("/// - `out[0..2]`: M\n/// - `out[2]`: h\n"),
            "{code}"
        );
        assert!(
            code.contains("pub fn g(x: &[f64; 2], out: &mut [f64; 3]) {"),
            "{code}"
        );
    }

    #[test]
    fn errors() {
        let outs = vec![("y", vec![p("a*b")])];
        assert_eq!(
            rust_function("f", &syms(&["a"]), &outs),
            Err(CodeError::UnboundSymbol {
                output: "y".into(),
                symbol: "b".into()
            })
        );
        assert_eq!(
            c_function("f", &syms(&["a", "b", "a"]), &outs),
            Err(CodeError::DuplicateInput("a".into()))
        );
        for bad in ["", "1f", "fn", "a-b", "x"] {
            assert_eq!(
                rust_function(bad, &syms(&["a", "b"]), &outs),
                Err(CodeError::FunctionName(bad.into()))
            );
        }
        assert_eq!(
            c_function("sqrt", &syms(&["a", "b"]), &outs),
            Err(CodeError::FunctionName("sqrt".into()))
        );
    }
}
