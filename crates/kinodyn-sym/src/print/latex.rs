//! LaTeX printer: expressions as they are typeset in the lecture.
//!
//! Products are juxtaposed (`m_{2} l_{1}`), with `\cdot` only where a factor begins
//! with a digit; negative powers and rational coefficients become `\frac{}{}`; `x^{1/2}`
//! is `\sqrt{x}`; powers of sin, cos, tan and tanh are written `\cos^{2}\left(q_{2}\right)`;
//! parentheses are `\left( \right)` and only where precedence needs them. Terms and
//! factors keep the structural order of [`Expr`], except that a sum's constant term is
//! written last. Symbol names are typeset by [`latex_symbol`].
//!
//! The output is meant for reading, not for parsing back.

use super::signed::{strip_sign, write_signed_terms};
use crate::expr::{Expr, Func, Node};
use crate::rational::Rational;
use std::fmt::{self, Write};

/// Greek letters that LaTeX has commands for, by their spelled-out names.
const GREEK: [&str; 40] = [
    "alpha",
    "beta",
    "gamma",
    "delta",
    "epsilon",
    "varepsilon",
    "zeta",
    "eta",
    "theta",
    "vartheta",
    "iota",
    "kappa",
    "lambda",
    "mu",
    "nu",
    "xi",
    "pi",
    "varpi",
    "rho",
    "varrho",
    "sigma",
    "varsigma",
    "tau",
    "upsilon",
    "phi",
    "varphi",
    "chi",
    "psi",
    "omega",
    "Gamma",
    "Delta",
    "Theta",
    "Lambda",
    "Xi",
    "Pi",
    "Sigma",
    "Upsilon",
    "Phi",
    "Psi",
    "Omega",
];

/// The longest Greek name that `s` starts with.
fn greek_prefix(s: &str) -> Option<&'static str> {
    GREEK
        .iter()
        .copied()
        .filter(|g| s.starts_with(g))
        .max_by_key(|g| g.len())
}

/// A name without accent or underscores, split into its head (Greek, one letter, or an
/// upright word) and the subscript that follows the head (letters and digits, with a
/// digit), if any.
fn split_base(name: &str) -> (String, String) {
    let (head, rest) = match greek_prefix(name) {
        Some(g) => (format!("\\{g}"), &name[g.len()..]),
        None => {
            let first = name.chars().next().map_or(0, char::len_utf8);
            (name[..first].to_string(), &name[first..])
        }
    };
    let subscript =
        rest.chars().all(|c| c.is_ascii_alphanumeric()) && rest.chars().any(|c| c.is_ascii_digit());
    if rest.is_empty() || subscript {
        (head, rest.to_string())
    } else {
        (format!("\\mathrm{{{name}}}"), String::new())
    }
}

/// One piece of a subscript: Greek, a word set upright, or as it is.
fn subscript_piece(p: &str) -> String {
    if GREEK.contains(&p) {
        format!("\\{p}")
    } else if p.len() > 1 && p.chars().all(|c| c.is_ascii_alphabetic()) {
        format!("\\mathrm{{{p}}}")
    } else {
        p.to_string()
    }
}

/// Writes a symbol name in LaTeX; see [`latex_symbol`].
pub fn write_latex_symbol(out: &mut dyn Write, name: &str) -> fmt::Result {
    if !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return write!(out, "\\mathrm{{{}}}", super::comment::latex_mathrm(name));
    }
    let (stem, accent) = if let Some(s) = name.strip_suffix("_ddot") {
        (s, Some("ddot"))
    } else if let Some(s) = name.strip_suffix("_dot") {
        (s, Some("dot"))
    } else {
        (name, None)
    };
    if stem.is_empty() {
        return write!(out, "\\mathrm{{{}}}", name.replace('_', "\\_"));
    }
    let (base, sub) = stem.split_once('_').unwrap_or((stem, ""));
    let (head, own) = split_base(base);
    // The base's own subscript and the underscore pieces make one subscript: q1_ref is
    // q_{1,ref}, never a double subscript.
    let pieces: Vec<String> = std::iter::once(own)
        .filter(|p| !p.is_empty())
        .chain(
            sub.split('_')
                .filter(|p| !p.is_empty())
                .map(subscript_piece),
        )
        .collect();
    match accent {
        Some(a) => write!(out, "\\{a}{{{head}}}")?,
        None => out.write_str(&head)?,
    }
    if !pieces.is_empty() {
        write!(out, "_{{{}}}", pieces.join(","))?;
    }
    Ok(())
}

/// A symbol name typeset in LaTeX.
///
/// The rule, applied in order:
/// 1. a suffix `_dot` or `_ddot` becomes the accent `\dot{}` or `\ddot{}` over the base;
/// 2. an underscore starts a subscript: `m_1` is `m_{1}`, and further underscores
///    separate subscript pieces with commas (`a_i_j` is `a_{i,j}`, `q1_ref` is
///    `q_{1,\mathrm{ref}}`); a piece that is a word is set upright;
/// 3. the base is a Greek name spelled out (`theta` is `\theta`, `Omega` is `\Omega`) or
///    one letter; what follows it is a subscript when it is letters and digits with at
///    least one digit (`q1` is `q_{1}`, `lc2` is `l_{c2}`, `theta1` is `\theta_{1}`);
/// 4. any other name is set upright as a word (`mass` is `\mathrm{mass}`); a name
///    with characters other than ASCII letters, digits and `_` (none a model file
///    accepts) is set upright with TeX's special characters escaped
///    ([`latex_mathrm`](super::latex_mathrm)).
///
/// ```
/// use kinodyn_sym::print::latex_symbol;
/// assert_eq!(latex_symbol("q1_dot"), r"\dot{q}_{1}");
/// assert_eq!(latex_symbol("theta_ddot"), r"\ddot{\theta}");
/// assert_eq!(latex_symbol("lc2"), "l_{c2}");
/// assert_eq!(latex_symbol("I_zz"), r"I_{\mathrm{zz}}");
/// ```
pub fn latex_symbol(name: &str) -> String {
    let mut s = String::new();
    write_latex_symbol(&mut s, name).expect("writing to a String cannot fail");
    s
}

/// Binding strength of the printed form: 1 sum, 2 product or signed, 4 power, 5 atom.
fn precedence(e: &Expr) -> u8 {
    match e.node() {
        Node::Add(_) => 1,
        Node::Mul(_) => 2,
        Node::Num(r) if r.is_negative() || !r.is_integer() => 2,
        Node::Pow(_, x) if x.as_num().is_some_and(Rational::is_negative) => 2,
        Node::Pow(_, x) if is_half(x) => 5,
        Node::Pow(..) => 4,
        Node::Call(..) => 4,
        _ => 5,
    }
}

fn is_half(x: &Expr) -> bool {
    x.as_num() == Some(&Rational::new(1, 2))
}

fn write_paren(out: &mut dyn Write, e: &Expr, min: u8) -> fmt::Result {
    if precedence(e) < min {
        out.write_str("\\left(")?;
        write_latex(out, e)?;
        out.write_str("\\right)")
    } else {
        write_latex(out, e)
    }
}

/// Writes factors side by side, with `\cdot` before a factor that begins with a digit.
fn write_factors(out: &mut dyn Write, xs: &[Expr], min: u8) -> fmt::Result {
    if xs.is_empty() {
        return out.write_char('1');
    }
    for (i, x) in xs.iter().enumerate() {
        let mut s = String::new();
        if xs.len() == 1 {
            write_latex(&mut s, x)?;
        } else {
            write_paren(&mut s, x, min)?;
        }
        if i > 0 {
            let digit = s.starts_with(|c: char| c.is_ascii_digit());
            out.write_str(if digit { " \\cdot " } else { " " })?;
        }
        out.write_str(&s)?;
    }
    Ok(())
}

/// Writes a product with a positive coefficient, as a fraction where it has a
/// denominator.
fn write_product(out: &mut dyn Write, xs: &[Expr]) -> fmt::Result {
    let mut coefficient = Rational::ONE;
    let mut numer: Vec<Expr> = Vec::new();
    let mut denom: Vec<Expr> = Vec::new();
    for x in xs {
        match x.node() {
            Node::Num(r) => coefficient = &coefficient * r,
            Node::Pow(b, e) if e.as_num().is_some_and(Rational::is_negative) => {
                denom.push(Expr::pow(b.clone(), -e));
            }
            _ => numer.push(x.clone()),
        }
    }
    let p = Expr::num(coefficient.numer_big().into());
    let q = Expr::num(coefficient.denom_big().into());
    if denom.is_empty() && !q.is_one() {
        // A rational coefficient in front: \frac{1}{2} m v^{2}.
        write!(out, "\\frac{{{p}}}{{{q}}}")?;
        if numer.is_empty() {
            return Ok(());
        }
        let mut s = String::new();
        write_factors(&mut s, &numer, 3)?;
        let digit = s.starts_with(|c: char| c.is_ascii_digit());
        out.write_str(if digit { " \\cdot " } else { " " })?;
        return out.write_str(&s);
    }
    if !p.is_one() {
        numer.insert(0, p);
    }
    if !q.is_one() {
        denom.insert(0, q);
    }
    if denom.is_empty() {
        return write_factors(out, &numer, 3);
    }
    out.write_str("\\frac{")?;
    write_factors(out, &numer, 3)?;
    out.write_str("}{")?;
    write_factors(out, &denom, 3)?;
    out.write_char('}')
}

/// Splits a leading negative coefficient off a term: (is_negative, |term|).
fn write_num(out: &mut dyn Write, r: &Rational) -> fmt::Result {
    if r.is_negative() {
        out.write_char('-')?;
    }
    let r = r.abs();
    if r.is_integer() {
        write!(out, "{r}")
    } else {
        write!(out, "\\frac{{{}}}{{{}}}", r.numer_big(), r.denom_big())
    }
}

/// The LaTeX command of a function written `\name\left(x\right)`.
fn func_command(f: Func) -> &'static str {
    match f {
        Func::Sin => "\\sin",
        Func::Cos => "\\cos",
        Func::Tan => "\\tan",
        Func::Exp => "\\exp",
        Func::Ln => "\\ln",
        Func::Tanh => "\\tanh",
        Func::Asin => "\\arcsin",
        Func::Acos => "\\arccos",
        Func::Sign => "\\operatorname{sgn}",
        Func::Atan2 => "\\operatorname{atan2}",
        Func::Sqrt | Func::Abs => "",
    }
}

fn write_args(out: &mut dyn Write, xs: &[Expr]) -> fmt::Result {
    out.write_str("\\left(")?;
    for (i, x) in xs.iter().enumerate() {
        if i > 0 {
            out.write_str(", ")?;
        }
        write_latex(out, x)?;
    }
    out.write_str("\\right)")
}

fn write_call(out: &mut dyn Write, f: Func, xs: &[Expr]) -> fmt::Result {
    match f {
        Func::Sqrt => {
            out.write_str("\\sqrt{")?;
            write_latex(out, &xs[0])?;
            out.write_char('}')
        }
        Func::Abs => {
            out.write_str("\\left|")?;
            write_latex(out, &xs[0])?;
            out.write_str("\\right|")
        }
        _ => {
            out.write_str(func_command(f))?;
            write_args(out, xs)
        }
    }
}

fn write_pow(out: &mut dyn Write, b: &Expr, x: &Expr) -> fmt::Result {
    if x.as_num().is_some_and(Rational::is_negative) {
        out.write_str("\\frac{1}{")?;
        write_latex(out, &Expr::pow(b.clone(), -x))?;
        return out.write_char('}');
    }
    if is_half(x) {
        out.write_str("\\sqrt{")?;
        write_latex(out, b)?;
        return out.write_char('}');
    }
    if let (Node::Call(f, args), Some(n)) = (b.node(), x.as_num().and_then(Rational::to_i64)) {
        if matches!(f, Func::Sin | Func::Cos | Func::Tan | Func::Tanh) {
            write!(out, "{}^{{{n}}}", func_command(*f))?;
            return write_args(out, args);
        }
    }
    match b.node() {
        Node::Call(Func::Sqrt | Func::Abs, _) => write_latex(out, b)?,
        _ => write_paren(out, b, 5)?,
    }
    out.write_str("^{")?;
    write_latex(out, x)?;
    out.write_char('}')
}

/// Writes `e` in LaTeX (math mode, without delimiters); see [`latex`].
pub fn write_latex(out: &mut dyn Write, e: &Expr) -> fmt::Result {
    match e.node() {
        Node::Num(r) => write_num(out, r),
        Node::Pi => out.write_str("\\pi"),
        Node::Sym(s) => write_latex_symbol(out, &s.name()),
        Node::Add(xs) => {
            // The constant term, first in structural order, is written last: x - 1.
            let mut terms: Vec<&Expr> = xs.iter().collect();
            if terms[0].as_num().is_some() {
                terms.rotate_left(1);
            }
            write_signed_terms(out, terms, |out, t| write_paren(out, t, 2))
        }
        Node::Mul(xs) => {
            let (neg, abs) = strip_sign(e);
            if neg {
                out.write_char('-')?;
                return write_paren(out, &abs, 2);
            }
            write_product(out, xs)
        }
        Node::Pow(b, x) => write_pow(out, b, x),
        Node::Call(f, xs) => write_call(out, *f, xs),
    }
}

/// `e` in LaTeX, for math mode.
///
/// ```
/// use kinodyn_sym::{parse, latex};
/// let e = parse("m2*l1*lc2*cos(q2) + theta_dot^2/2").unwrap();
/// assert_eq!(latex(&e), r"\frac{1}{2} \dot{\theta}^{2} + l_{1} l_{c2} m_{2} \cos\left(q_{2}\right)");
/// assert_eq!(latex(&parse("sqrt(x)/(1 + y)").unwrap()), r"\frac{\sqrt{x}}{y + 1}");
/// ```
pub fn latex(e: &Expr) -> String {
    let mut s = String::new();
    write_latex(&mut s, e).expect("writing to a String cannot fail");
    s
}

/// A matrix of expressions as `\begin{bmatrix} … \end{bmatrix}`, one row a line.
///
/// `rows` is the list of rows; rows may differ in length (LaTeX pads them).
///
/// ```
/// use kinodyn_sym::{parse, latex_matrix};
/// let m = vec![vec![parse("a").unwrap(), parse("b").unwrap()], vec![parse("0").unwrap(), parse("c").unwrap()]];
/// assert_eq!(latex_matrix(&m), "\\begin{bmatrix}\na & b \\\\\n0 & c\n\\end{bmatrix}");
/// ```
pub fn latex_matrix(rows: &[Vec<Expr>]) -> String {
    let body: Vec<String> = rows
        .iter()
        .map(|row| row.iter().map(latex).collect::<Vec<_>>().join(" & "))
        .collect();
    format!(
        "\\begin{{bmatrix}}\n{}\n\\end{{bmatrix}}",
        body.join(" \\\\\n")
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse;

    fn tex(s: &str) -> String {
        latex(&parse(s).expect("test expression parses"))
    }

    #[test]
    fn symbols() {
        let cases = [
            ("x", "x"),
            ("q1", "q_{1}"),
            ("q12", "q_{12}"),
            ("lc2", "l_{c2}"),
            ("I1", "I_{1}"),
            ("m_1", "m_{1}"),
            ("theta", "\\theta"),
            ("Theta", "\\Theta"),
            ("phi", "\\phi"),
            ("varphi", "\\varphi"),
            ("omega", "\\omega"),
            ("tau", "\\tau"),
            ("lambda", "\\lambda"),
            ("beta", "\\beta"),
            ("eta", "\\eta"),
            ("theta2", "\\theta_{2}"),
            ("q1_dot", "\\dot{q}_{1}"),
            ("theta_dot", "\\dot{\\theta}"),
            ("q2_ddot", "\\ddot{q}_{2}"),
            ("phi_1_dot", "\\dot{\\phi}_{1}"),
            ("x_ref", "x_{\\mathrm{ref}}"),
            ("tau_theta", "\\tau_{\\theta}"),
            ("a_i_j", "a_{i,j}"),
            ("mass", "\\mathrm{mass}"),
            ("thetax", "\\mathrm{thetax}"),
            ("v_dot", "\\dot{v}"),
            ("q1_ref", "q_{1,\\mathrm{ref}}"),
            ("lc2_dot", "\\dot{l}_{c2}"),
            ("q1_dot_dot", "\\dot{q}_{1,\\mathrm{dot}}"),
            ("a}b\\c$", "\\mathrm{a\\}b\\backslash{}c\\$}"),
            ("x\ny", "\\mathrm{x<U+000A>y}"),
        ];
        for (name, want) in cases {
            assert_eq!(latex_symbol(name), want, "{name}");
        }
    }

    #[test]
    fn sums_and_products() {
        assert_eq!(tex("a - b + c"), "a + c - b");
        assert_eq!(tex("1 - x"), "-x + 1");
        assert_eq!(tex("-a - b"), "-a - b");
        assert_eq!(tex("2*x*y"), "2 x y");
        assert_eq!(tex("-(a + b)"), "-\\left(a + b\\right)");
        assert_eq!(tex("c*(a + b)"), "c \\left(a + b\\right)");
        assert_eq!(tex("c - 2*(a + b)"), "c - 2 \\left(a + b\\right)");
        assert_eq!(tex("pi*r^2"), "\\pi r^{2}");
        assert_eq!(tex("3*2^x"), "3 \\cdot 2^{x}");
    }

    #[test]
    fn fractions() {
        assert_eq!(tex("1/2"), "\\frac{1}{2}");
        assert_eq!(tex("-3/4"), "-\\frac{3}{4}");
        assert_eq!(tex("m*v^2/2"), "\\frac{1}{2} m v^{2}");
        assert_eq!(tex("3*x/2"), "\\frac{3}{2} x");
        assert_eq!(tex("1/x"), "\\frac{1}{x}");
        assert_eq!(tex("a/(b*c^2)"), "\\frac{a}{b c^{2}}");
        assert_eq!(tex("-a/(2*b)"), "-\\frac{a}{2 b}");
        assert_eq!(tex("(a + b)/(c - d)"), "\\frac{a + b}{c - d}");
        assert_eq!(tex("x/2*3^y"), "\\frac{1}{2} x \\cdot 3^{y}");
        assert_eq!(tex("1/(x + 1)^2"), "\\frac{1}{\\left(x + 1\\right)^{2}}");
    }

    #[test]
    fn powers() {
        assert_eq!(tex("x^2"), "x^{2}");
        assert_eq!(tex("x^(1/3)"), "x^{\\frac{1}{3}}");
        assert_eq!(tex("x^0.5"), "\\sqrt{x}");
        assert_eq!(tex("x^(-1/2)"), "\\frac{1}{\\sqrt{x}}");
        assert_eq!(tex("(a + b)^2"), "\\left(a + b\\right)^{2}");
        assert_eq!(tex("(a*b)^x"), "\\left(a b\\right)^{x}");
        assert_eq!(tex("(x^y)^z"), "\\left(x^{y}\\right)^{z}");
        assert_eq!(tex("x^(y + 1)"), "x^{y + 1}");
        assert_eq!(tex("(-2)^x"), "\\left(-2\\right)^{x}");
        assert_eq!(tex("q1_dot^2"), "\\dot{q}_{1}^{2}");
    }

    #[test]
    fn every_function() {
        let cases = [
            ("sin(q1)", "\\sin\\left(q_{1}\\right)"),
            ("cos(q1 + q2)", "\\cos\\left(q_{1} + q_{2}\\right)"),
            ("tan(theta)", "\\tan\\left(\\theta\\right)"),
            ("exp(-t)", "\\exp\\left(-t\\right)"),
            ("ln(x)", "\\ln\\left(x\\right)"),
            ("sqrt(x^2 + y^2)", "\\sqrt{x^{2} + y^{2}}"),
            ("abs(x - 1)", "\\left|x - 1\\right|"),
            ("sign(v)", "\\operatorname{sgn}\\left(v\\right)"),
            ("atan2(y, x)", "\\operatorname{atan2}\\left(y, x\\right)"),
            ("tanh(x)", "\\tanh\\left(x\\right)"),
            ("asin(x)", "\\arcsin\\left(x\\right)"),
            ("acos(x)", "\\arccos\\left(x\\right)"),
        ];
        let mut seen = Vec::new();
        for (src, want) in cases {
            let e = parse(src).expect("test expression parses");
            if let Node::Call(f, _) = e.node() {
                seen.push(*f);
            }
            assert_eq!(latex(&e), want, "{src}");
        }
        seen.sort();
        assert_eq!(seen, Func::ALL.to_vec(), "one case per function");
    }

    #[test]
    fn powers_of_functions() {
        assert_eq!(tex("sin(q1)^2"), "\\sin^{2}\\left(q_{1}\\right)");
        assert_eq!(tex("cos(q2)^3*m"), "m \\cos^{3}\\left(q_{2}\\right)");
        assert_eq!(tex("1/cos(x)"), "\\frac{1}{\\cos\\left(x\\right)}");
        assert_eq!(tex("exp(x)^y"), "\\left(\\exp\\left(x\\right)\\right)^{y}");
        assert_eq!(tex("sqrt(x)^3"), "\\sqrt{x}^{3}");
        assert_eq!(tex("abs(x)^3"), "\\left|x\\right|^{3}");
    }

    #[test]
    fn matrix() {
        let rows = vec![
            vec![parse("q1").unwrap(), parse("-1/2").unwrap()],
            vec![parse("x*y").unwrap(), parse("pi").unwrap()],
        ];
        assert_eq!(
            latex_matrix(&rows),
            "\\begin{bmatrix}\nq_{1} & -\\frac{1}{2} \\\\\nx y & \\pi\n\\end{bmatrix}"
        );
    }
}
