//! Rust and C code printers: one straight-line function per set of outputs.
//!
//! The generated function reads its inputs from `x` (in the order given, each named in
//! a comment) and writes the outputs, concatenated in order, to `out`. An input is
//! bound to the local of [`local_name`] (its name and `_`: `let q1_ = x[0];`), so no
//! name collides with a keyword, a C macro or the code's own names. Subexpressions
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

/// Rust's strict, reserved and weak keywords, the prelude's values and the names a
/// generated function uses (`f64`, `std`, `core`, `main`).
const RUST_RESERVED: &[&str] = &[
    "as",
    "async",
    "await",
    "break",
    "const",
    "continue",
    "crate",
    "dyn",
    "else",
    "enum",
    "extern",
    "false",
    "fn",
    "for",
    "gen",
    "if",
    "impl",
    "in",
    "let",
    "loop",
    "match",
    "mod",
    "move",
    "mut",
    "pub",
    "ref",
    "return",
    "self",
    "Self",
    "static",
    "struct",
    "super",
    "trait",
    "true",
    "try",
    "type",
    "unsafe",
    "use",
    "where",
    "while",
    "abstract",
    "become",
    "box",
    "do",
    "final",
    "macro",
    "override",
    "priv",
    "typeof",
    "unsized",
    "virtual",
    "yield",
    "union",
    "macro_rules",
    "raw",
    "safe",
    "Some",
    "None",
    "Ok",
    "Err",
    "f64",
    "std",
    "core",
    "alloc",
    "main",
];

/// C's keywords (C89 to C23, with the GNU `asm` and `typeof`), the functions and
/// macros of `<math.h>`, the macros of `<stdlib.h>` and `<errno.h>`, and `main`; a
/// function of these names would clash with their declarations (an `f` or `l` suffix
/// is checked too, see [`c_reserved`]).
const C_RESERVED: &[&str] = &[
    "auto",
    "break",
    "case",
    "char",
    "const",
    "continue",
    "default",
    "do",
    "double",
    "else",
    "enum",
    "extern",
    "float",
    "for",
    "goto",
    "if",
    "inline",
    "int",
    "long",
    "register",
    "restrict",
    "return",
    "short",
    "signed",
    "sizeof",
    "static",
    "struct",
    "switch",
    "typedef",
    "union",
    "unsigned",
    "void",
    "volatile",
    "while",
    "bool",
    "true",
    "false",
    "alignas",
    "alignof",
    "constexpr",
    "nullptr",
    "static_assert",
    "thread_local",
    "typeof",
    "typeof_unqual",
    "asm",
    "fortran",
    "acos",
    "asin",
    "atan",
    "atan2",
    "cos",
    "sin",
    "tan",
    "acosh",
    "asinh",
    "atanh",
    "cosh",
    "sinh",
    "tanh",
    "exp",
    "exp2",
    "expm1",
    "frexp",
    "ilogb",
    "ldexp",
    "log",
    "log10",
    "log1p",
    "log2",
    "logb",
    "modf",
    "scalbn",
    "scalbln",
    "cbrt",
    "fabs",
    "hypot",
    "pow",
    "sqrt",
    "erf",
    "erfc",
    "lgamma",
    "tgamma",
    "ceil",
    "floor",
    "nearbyint",
    "rint",
    "lrint",
    "llrint",
    "round",
    "lround",
    "llround",
    "trunc",
    "fmod",
    "remainder",
    "remquo",
    "copysign",
    "nan",
    "nextafter",
    "nexttoward",
    "fdim",
    "fmax",
    "fmin",
    "fma",
    "j0",
    "j1",
    "jn",
    "y0",
    "y1",
    "yn",
    "gamma",
    "drem",
    "finite",
    "significand",
    "exp10",
    "pow10",
    "sincos",
    "fpclassify",
    "isfinite",
    "isinf",
    "isnan",
    "isnormal",
    "signbit",
    "isgreater",
    "isgreaterequal",
    "isless",
    "islessequal",
    "islessgreater",
    "isunordered",
    "HUGE_VAL",
    "HUGE_VALF",
    "HUGE_VALL",
    "INFINITY",
    "NAN",
    "FP_INFINITE",
    "FP_NAN",
    "FP_NORMAL",
    "FP_SUBNORMAL",
    "FP_ZERO",
    "FP_ILOGB0",
    "FP_ILOGBNAN",
    "FP_FAST_FMA",
    "FP_FAST_FMAF",
    "FP_FAST_FMAL",
    "MATH_ERRNO",
    "MATH_ERREXCEPT",
    "math_errhandling",
    "M_E",
    "M_LOG2E",
    "M_LOG10E",
    "M_LN2",
    "M_LN10",
    "M_PI",
    "M_PI_2",
    "M_PI_4",
    "M_1_PI",
    "M_2_PI",
    "M_2_SQRTPI",
    "M_SQRT2",
    "M_SQRT1_2",
    "EXIT_SUCCESS",
    "EXIT_FAILURE",
    "RAND_MAX",
    "MB_CUR_MAX",
    "NULL",
    "EDOM",
    "ERANGE",
    "EILSEQ",
    "errno",
    "main",
    "math",
];

/// Largest integer power written out as a product.
const MAX_PRODUCT_POWER: i64 = 4;

/// Is `s` reserved in C: listed in [`C_RESERVED`], or a listed name with an `f` or
/// `l` suffix (`sinf`, `powl`, `M_PIl`)?
fn c_reserved(s: &str) -> bool {
    C_RESERVED.contains(&s)
        || s.strip_suffix(['f', 'l'])
            .is_some_and(|b| C_RESERVED.contains(&b))
}

/// Is `s` an ASCII letter followed by ASCII letters, digits and `_` (the names a
/// model file may declare)?
fn is_plain_name(s: &str) -> bool {
    let mut cs = s.chars();
    cs.next().is_some_and(|c| c.is_ascii_alphabetic())
        && cs.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Is `s` a temporary's name, `t` and digits?
fn is_temporary_name(s: &str) -> bool {
    s.strip_prefix('t')
        .is_some_and(|d| !d.is_empty() && d.chars().all(|c| c.is_ascii_digit()))
}

/// The local variable that generated code binds a symbol named `name` to: the name
/// followed by `_` (`q1` is `q1_`, `fn` is `fn_`, `M_PI` is `M_PI_`), for a name of an
/// ASCII letter followed by letters, digits and `_`; `None` for any other name, which
/// the code reads from its array entry (`x[3]`) at every use.
///
/// The rule is the same in Rust and C, and injective (two names, two locals). No Rust
/// or C keyword, no macro of the C library and no name of Rust's prelude ends with
/// `_`, and neither does any name the generated code gives its own values (`t0`,
/// `m_0_1`, `tol`, `x`, `out`, …), so a local never collides with one.
///
/// ```
/// use kinodyn_sym::print::local_name;
/// assert_eq!(local_name("theta").as_deref(), Some("theta_"));
/// assert_eq!(local_name("None").as_deref(), Some("None_"));
/// assert_eq!(local_name("sin#0"), None);
/// ```
pub fn local_name(name: &str) -> Option<String> {
    is_plain_name(name).then(|| format!("{name}_"))
}

impl Lang {
    /// Is `s` reserved as a function name (see [`is_function_name`])?
    fn reserved(self, s: &str) -> bool {
        let listed = match self {
            Lang::Rust => RUST_RESERVED.contains(&s),
            Lang::C => c_reserved(s),
        };
        listed || ["x", "u", "p", "out"].contains(&s) || is_temporary_name(s)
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
    /// The source literal of `v`: the shortest decimal that reads back to the same
    /// f64 (Ryū, by the `ryu` crate: `0.5`, `2.0`, `1e300`, `-1.5e-7`), valid Rust
    /// and C alike; ±∞ (a rational beyond the f64 range) as the language's
    /// infinity, its sign kept.
    fn literal(&self, v: f64) -> String {
        if v.is_finite() {
            return ryu::Buffer::new().format_finite(v).to_string();
        }
        let infinity = match self.lang {
            Lang::Rust => "f64::INFINITY",
            Lang::C => "INFINITY",
        };
        if v < 0.0 {
            format!("-{infinity}")
        } else {
            infinity.to_string()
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
    if !is_function_name(lang == Lang::Rust, name) {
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
        let text = match local_name(&s.name()) {
            Some(local) => {
                if used.contains(s) {
                    bound_inputs.push((local.clone(), i));
                }
                local
            }
            None => format!("x[{i}]"),
        };
        writer.names.insert(Expr::symbol(*s).addr(), text);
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

/// Does the body read `x` (a bound input, or an entry `x[i]` in an expression)?
fn reads_input(b: &Body) -> bool {
    !b.inputs.is_empty()
        || b.assignments
            .iter()
            .chain(b.temporaries.iter().map(|(_, e)| e))
            .any(|e| e.contains("x["))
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

/// Is `name` usable as the name of a generated Rust (`rust = true`) or C function: an
/// ASCII letter followed by letters, digits and `_`, without `__` (reserved in C++),
/// and none of the language's keywords, the names of its standard library that the
/// code could meet (Rust's `Some`, `f64`; C's `<math.h>` functions and macros such as
/// `M_PI` and `HUGE_VAL`, `<stdlib.h>`'s macros), the arguments `x`, `u`, `p`, `out`,
/// or a temporary's name (`t0`).
///
/// ```
/// use kinodyn_sym::print::is_function_name;
/// assert!(is_function_name(false, "planar_2link_mass_matrix"));
/// assert!(!is_function_name(false, "M_PI") && !is_function_name(false, "sinf"));
/// assert!(!is_function_name(true, "Some") && !is_function_name(true, "fn"));
/// ```
pub fn is_function_name(rust: bool, name: &str) -> bool {
    let lang = if rust { Lang::Rust } else { Lang::C };
    is_plain_name(name) && !name.contains("__") && !lang.reserved(name)
}

/// A Rust function `pub fn name(x: &[f64; N], out: &mut [f64; K])` computing `outputs`.
///
/// `inputs` gives the order of `x`; `outputs` are named blocks of expressions, written
/// to `out` one after the other (a matrix row-major, say). The doc comment of the
/// generated function names every entry of `x` and every block of `out` (its text
/// escaped by [`rust_comment`]). Each input is bound to the local
/// of [`local_name`] (`let q_ = x[0];`); shared subexpressions become `let t0 = …;`
/// temporaries.
///
/// Errors: an output symbol missing from `inputs`, an input given twice, or a function
/// name that [`is_function_name`] refuses (a keyword, `Some`, `f64`, …).
///
/// ```
/// use kinodyn_sym::{parse, Symbol, print::rust_function};
/// let e = parse("m*cos(q)^2 + cos(q)").unwrap();
/// let code = rust_function("energy", &[Symbol::new("q"), Symbol::new("m")], &[("E", vec![e])]).unwrap();
/// assert!(code.contains("pub fn energy(x: &[f64; 2], out: &mut [f64; 1]) {"));
/// assert!(code.contains("let t0 = f64::cos(q_);"));
/// assert!(code.contains("out[0] = m_ * t0 * t0 + t0;"));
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
    if !reads_input(&b) {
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
/// Inputs are bound as in Rust ([`local_name`]: `const double M_PI_ = x[0];`).
///
/// Errors: as for [`rust_function`], with C's reserved words and math.h names.
///
/// ```
/// use kinodyn_sym::{parse, Symbol, print::c_function};
/// let e = parse("abs(v)*sqrt(v^2 + 1)").unwrap();
/// let code = c_function("f", &[Symbol::new("v")], &[("y", vec![e])]).unwrap();
/// assert!(code.contains("void f(const double *x, double *out)"));
/// assert!(code.contains("out[0] = sqrt(1.0 + v_ * v_) * fabs(v_);"));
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
    if !reads_input(&b) {
        // Constant outputs read no input; say so rather than leave `x` unused.
        put(w, "    (void)x;");
    }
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
    fn literals_read_back_to_their_f64() {
        for lang in [Lang::Rust, Lang::C] {
            let w = Writer {
                lang,
                names: FxHashMap::default(),
            };
            // ryu's shortest forms: a float literal in Rust and C alike (`2.0`, not
            // the integer `2`; an exponent makes `1e300` a float literal)
            for (v, want) in [
                (2.0, "2.0"),
                (0.1, "0.1"),
                (1.0 / 3.0, "0.3333333333333333"),
                (1e300, "1e300"),
                (1e-7, "1e-7"),
                (-1.5e-7, "-1.5e-7"),
                (1e16, "1e16"),
                (-0.0, "-0.0"),
            ] {
                let s = w.literal(v);
                assert_eq!(s, want);
                assert_eq!(s.parse::<f64>().unwrap().to_bits(), f64::to_bits(v));
            }
            let inf = if lang == Lang::Rust {
                "f64::INFINITY"
            } else {
                "INFINITY"
            };
            assert_eq!(w.literal(f64::INFINITY), inf);
            assert_eq!(w.literal(f64::NEG_INFINITY), format!("-{inf}"));
        }
    }

    #[test]
    fn numbers_and_powers() {
        assert_eq!(
            rust(&["u"], &["u/2 + 1/3"]),
            ["let u_ = x[0];", "out[0] = 0.3333333333333333 + 0.5 * u_;"].map(String::from)
        );
        assert_eq!(
            rust(&["u"], &["u^3 - u^-2"])[1],
            "out[0] = u_ * u_ * u_ - 1.0 / (u_ * u_);"
        );
        assert_eq!(rust(&["u"], &["u^7"])[1], "out[0] = f64::powi(u_, 7);");
        assert_eq!(
            rust(&["u"], &["u^(1/3)"])[1],
            "out[0] = f64::powf(u_, 0.3333333333333333);"
        );
        assert_eq!(
            rust(&["u"], &["u^(-1/2)"])[1],
            "out[0] = 1.0 / f64::sqrt(u_);"
        );
        assert_eq!(
            rust(&["u", "w"], &["u^w"])[2],
            "out[0] = f64::powf(u_, w_);"
        );
        assert_eq!(c(&["u"], &["u^7"])[1], "out[0] = pow(u_, 7.0);");
        assert_eq!(
            rust(&["r"], &["pi*r^2"])[1],
            "out[0] = std::f64::consts::PI * r_ * r_;"
        );
        assert_eq!(c(&["r"], &["pi*r"])[1], "out[0] = 3.141592653589793 * r_;");
    }

    #[test]
    fn signs_and_parentheses() {
        assert_eq!(rust(&["a", "b"], &["-a*b"])[2], "out[0] = -a_ * b_;");
        assert_eq!(
            rust(&["a", "b", "c"], &["c - (a + b)"])[3],
            "out[0] = c_ - (a_ + b_);"
        );
        assert_eq!(
            rust(&["a", "b", "c"], &["-(a + b)*c"])[3],
            "out[0] = -c_ * (a_ + b_);"
        );
        assert_eq!(
            rust(&["a", "b"], &["-2*a/b"])[2],
            "out[0] = -2.0 * a_ / b_;"
        );
        assert_eq!(
            rust(&["a", "b"], &["a/(a + b)"])[2],
            "out[0] = a_ / (a_ + b_);"
        );
        assert_eq!(rust(&["a"], &["-3"]), ["let _ = x;", "out[0] = -3.0;"]);
        // C marks the unread `x` too, so -Wextra finds no unused parameter.
        assert_eq!(c(&["a"], &["-3"]), ["(void)x;", "out[0] = -3.0;"]);
    }

    #[test]
    fn compound_bases_of_products_are_bound() {
        assert_eq!(
            rust(&["a", "b"], &["(a + b)^2"]),
            [
                "let a_ = x[0];",
                "let b_ = x[1];",
                "let t0 = a_ + b_;",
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
                "let q1_ = x[0];",
                "let q2_ = x[1];",
                "let l_ = x[2];",
                "let t0 = q1_ + q2_;",
                "let t1 = f64::sin(t0);",
                "out[0] = l_ * t1;",
                "out[1] = t1 * f64::cos(t0);"
            ]
            .map(String::from)
        );
        let lines = c(
            &["q1", "q2", "l"],
            &["l*sin(q1 + q2)", "cos(q1 + q2)*sin(q1 + q2)"],
        );
        assert_eq!(lines[3], "const double t0 = q1_ + q2_;");
        assert_eq!(lines[6], "out[1] = t1 * cos(t0);");
    }

    #[test]
    fn every_function() {
        let cases = [
            ("sin(u)", "f64::sin(u_)", "sin(u_)"),
            ("cos(u)", "f64::cos(u_)", "cos(u_)"),
            ("tan(u)", "f64::tan(u_)", "tan(u_)"),
            ("exp(u)", "f64::exp(u_)", "exp(u_)"),
            ("ln(u)", "f64::ln(u_)", "log(u_)"),
            ("sqrt(u)", "f64::sqrt(u_)", "sqrt(u_)"),
            ("abs(u)", "f64::abs(u_)", "fabs(u_)"),
            (
                "sign(u)",
                "if u_ > 0.0 { 1.0 } else if u_ < 0.0 { -1.0 } else { u_ }",
                "(u_ > 0.0 ? 1.0 : (u_ < 0.0 ? -1.0 : u_))",
            ),
            ("atan2(u, w)", "f64::atan2(u_, w_)", "atan2(u_, w_)"),
            ("tanh(u)", "f64::tanh(u_)", "tanh(u_)"),
            ("asin(u)", "f64::asin(u_)", "asin(u_)"),
            ("acos(u)", "f64::acos(u_)", "acos(u_)"),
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
            "out[0] = 2.0 * (if u_ > 0.0 { 1.0 } else if u_ < 0.0 { -1.0 } else { u_ });"
        );
        assert_eq!(rust(&["u", "w"], &["sign(u + w)"])[2], "let t0 = u_ + w_;");
    }

    #[test]
    fn rust_keyword_parameter_names_become_locals_with_a_trailing_underscore() {
        let lines = rust(&["type", "t0", "x", "Some"], &["type + t0*x*Some"]);
        assert_eq!(
            lines,
            [
                "let type_ = x[0];",
                "let t0_ = x[1];",
                "let x_ = x[2];",
                "let Some_ = x[3];",
                "out[0] = type_ + Some_ * t0_ * x_;"
            ]
            .map(String::from)
        );
    }

    #[test]
    fn c_reserved_macro_parameter_names_become_locals_with_a_trailing_underscore() {
        let lines = c(&["M_PI", "double", "asm"], &["M_PI*double + asm"]);
        assert_eq!(
            lines,
            [
                "const double M_PI_ = x[0];",
                "const double double_ = x[1];",
                "const double asm_ = x[2];",
                "out[0] = asm_ + M_PI_ * double_;"
            ]
            .map(String::from)
        );
    }

    #[test]
    fn a_name_that_is_no_identifier_is_read_from_its_entry() {
        let outs = vec![("y", vec![Expr::symbol(Symbol::new("a b")) * p("c")])];
        let code = c_function("f", &syms(&["a b", "c"]), &outs).expect("generates");
        assert!(code.contains("out[0] = x[0] * c_;"), "{code}");
        assert!(code.contains(" * - `x[0]`: a b\n"), "{code}");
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
        for bad in [
            "", "1f", "fn", "a-b", "x", "Some", "None", "Ok", "Err", "_f", "a__b", "typeof",
        ] {
            assert_eq!(
                rust_function(bad, &syms(&["a", "b"]), &outs),
                Err(CodeError::FunctionName(bad.into()))
            );
        }
        for bad in [
            "sqrt",
            "sinf",
            "M_PI",
            "M_PIl",
            "HUGE_VAL",
            "asm",
            "typeof",
            "EXIT_FAILURE",
            "_F",
            "__f",
        ] {
            assert_eq!(
                c_function(bad, &syms(&["a", "b"]), &outs),
                Err(CodeError::FunctionName(bad.into()))
            );
        }
    }
}
