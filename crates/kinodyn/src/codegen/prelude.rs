//! The straight-line start of a generated function, shared by ẋ of the dynamic
//! model ([`super::xdot_function`]) and of the kinematic model
//! ([`super::kinematic_xdot_function`]): the inputs bound to locals, the sine and
//! cosine of each angle once ([`super::trig`]: Rust two at a time with the
//! two-lane kernel, C by libm), sums of angles by the addition formulas, and the
//! values' shared subexpressions as temporaries; and the function around the
//! body ([`function_text`]: doc comment, signature, unread arrays marked read,
//! the kernel's module in Rust).

use super::CodegenError;
use super::names::InputName;
use super::trig;
use kinodyn_sym::print::{c_comment, rust_comment, statements};
use kinodyn_sym::{Expr, Symbol};

/// The module of the trigonometric kernel inside a generated Rust function.
const TRIG: &str = "kinodyn_trig";

/// Appends `let local = value;` (Rust) or `const double local = value;` (C).
pub(super) fn bind(rust: bool, body: &mut Vec<String>, local: &str, value: &str) {
    body.push(if rust {
        format!("let {local} = {value};")
    } else {
        format!("const double {local} = {value};")
    });
}

/// The signature's parameter argument (`" p: &[f64; k],"` in Rust,
/// `" const double *p,"` in C, empty for `None`) for `k` parameters read from `p`,
/// and the arrays that the body may leave unread ([`Function::arrays`]).
pub(super) fn parameter_argument(
    rust: bool,
    k: Option<usize>,
) -> (String, &'static [&'static str]) {
    match (k, rust) {
        (None, _) => (String::new(), &["u"]),
        (Some(k), true) => (format!(" p: &[f64; {k}],"), &["u", "p"]),
        (Some(_), false) => (" const double *p,".to_string(), &["u", "p"]),
    }
}

/// The lines that compute what `exprs` read, and the text of each expression in
/// terms of them; `names` are the inputs, `what` names the function in errors.
pub(super) fn prelude(
    rust: bool,
    names: &[&InputName],
    exprs: &[Expr],
    what: &str,
) -> Result<(Vec<String>, Vec<String>), CodegenError> {
    let mut inputs: Vec<(Symbol, String)> = names
        .iter()
        .map(|i| (i.symbol, i.text().to_string()))
        .collect();
    let (replaced, angles) = trig::plan(exprs);
    for k in 0..angles.len() {
        let (sk, ck) = trig::symbols(k);
        inputs.push((sk, format!("s_{k}")));
        inputs.push((ck, format!("c_{k}")));
    }
    let st = statements(rust, &inputs, &replaced, what, "t")?;

    let mut body: Vec<String> = Vec::new();
    let bind = |body: &mut Vec<String>, local: &str, value: &str| bind(rust, body, local, value);
    let mut used: Vec<Symbol> = replaced.iter().flat_map(Expr::symbols).collect();
    // Which sines and cosines are read: by the values, then by the sums.
    let mut need = vec![(false, false); angles.len()];
    for (k, nk) in need.iter_mut().enumerate() {
        let (sk, ck) = trig::symbols(k);
        *nk = (used.contains(&sk), used.contains(&ck));
    }
    for k in (0..angles.len()).rev() {
        if let (trig::Angle::Sum(a, r), (true, _) | (_, true)) = (&angles[k], need[k]) {
            need[*a] = (true, true);
            need[*r] = (true, true);
        }
    }
    let calls: Vec<Expr> = angles
        .iter()
        .zip(&need)
        .filter_map(|(a, n)| match a {
            trig::Angle::Call(e) if n.0 || n.1 => Some(e.clone()),
            _ => None,
        })
        .collect();
    let args = statements(rust, &inputs, &calls, what, "ta")?;
    used.extend(calls.iter().flat_map(Expr::symbols));
    used.sort();
    used.dedup();
    for i in names {
        if let (Some(local), true) = (&i.local, used.contains(&i.symbol)) {
            bind(&mut body, local, &i.entry);
        }
    }
    for (t, v) in &args.temporaries {
        bind(&mut body, t, v);
    }
    // The calls, in order: (angle, text of its argument, sine read, cosine read).
    let mut call_values = args.values.iter();
    let mut called: Vec<(usize, &String, bool, bool)> = Vec::new();
    for (k, a) in angles.iter().enumerate() {
        let (ns, nc) = need[k];
        if let (trig::Angle::Call(_), true) = (a, ns || nc) {
            let v = call_values.next().expect("one text per call");
            called.push((k, v, ns, nc));
        }
    }
    if rust {
        // Two angles per call of the two-lane kernel, the last one alone if odd.
        let name = |k: usize, read: bool, p: char| {
            if read {
                format!("{p}_{k}")
            } else {
                "_".to_string()
            }
        };
        for pair in called.chunks(2) {
            if let [(k1, v1, s1, c1), (k2, v2, s2, c2)] = *pair {
                body.push(format!(
                    "let ([{}, {}], [{}, {}]) = {TRIG}::sin_cos2([{v1}, {v2}]);",
                    name(k1, s1, 's'),
                    name(k2, s2, 's'),
                    name(k1, c1, 'c'),
                    name(k2, c2, 'c'),
                ));
                continue;
            }
            let (k, v, ns, nc) = pair[0];
            match (ns, nc) {
                (true, true) => body.push(format!("let (s_{k}, c_{k}) = {TRIG}::sin_cos({v});")),
                (true, false) => bind(&mut body, &format!("s_{k}"), &format!("{TRIG}::sin({v})")),
                _ => bind(&mut body, &format!("c_{k}"), &format!("{TRIG}::cos({v})")),
            }
        }
    } else {
        for &(k, v, ns, nc) in &called {
            if ns {
                bind(&mut body, &format!("s_{k}"), &format!("sin({v})"));
            }
            if nc {
                bind(&mut body, &format!("c_{k}"), &format!("cos({v})"));
            }
        }
    }
    for (k, a) in angles.iter().enumerate() {
        let (ns, nc) = need[k];
        if let trig::Angle::Sum(p, r) = a {
            if ns {
                bind(
                    &mut body,
                    &format!("s_{k}"),
                    &format!("s_{p} * c_{r} + c_{p} * s_{r}"),
                );
            }
            if nc {
                bind(
                    &mut body,
                    &format!("c_{k}"),
                    &format!("c_{p} * c_{r} - s_{p} * s_{r}"),
                );
            }
        }
    }
    for (t, v) in &st.temporaries {
        bind(&mut body, t, v);
    }
    Ok((body, st.values))
}

/// The kernel's source as a private module `kinodyn_trig`, indented for the end of
/// a Rust function body that calls it: the text stays self-contained.
fn trig_module() -> Vec<String> {
    let mut lines = vec![
        "    // sin_cos, sin_cos2 (two angles in two lanes): kinodyn_sym::trig_kernel".to_string(),
        "    #[allow(dead_code)]".to_string(),
        format!("    mod {TRIG} {{"),
    ];
    for l in kinodyn_sym::TRIG_KERNEL_SOURCE.lines() {
        lines.push(format!("        {l}").trim_end().to_string());
    }
    lines.push("    }".to_string());
    lines
}

/// The lints generated Rust may trip, allowed on the function.
const RUST_ALLOWS: &str = "#[allow(non_snake_case, unused_parens, unused_variables, clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal, clippy::too_many_lines, clippy::neg_multiply, clippy::precedence)]";

/// The names of `symbols`, comma-separated (for the doc comments).
pub(super) fn symbol_list(symbols: &[Symbol]) -> String {
    symbols
        .iter()
        .map(|s| s.name().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// A generated function, to be written out by [`function_text`].
pub(super) struct Function<'a> {
    /// Its name.
    pub(super) name: &'a str,
    /// The doc comment's lines after its first (`name`: generated by kinodyn.);
    /// an empty string is a blank line.
    pub(super) doc: Vec<String>,
    /// Rust: the signature up to its body's `{`; C: the declarator.
    pub(super) signature: String,
    /// The array arguments that the body may leave unread (`u`, `p`): each one it
    /// does not index is marked as read, so that no warning is given.
    pub(super) arrays: &'a [&'a str],
    /// The statements.
    pub(super) body: &'a [String],
    /// The last statement, if any (`Ok(())`, `return 0;`).
    pub(super) last: Option<&'a str>,
}

/// The text of `f` in `target`: its doc comment, the lints allowed (Rust), the
/// signature, the body indented, and in Rust the kernel's module where the body
/// calls it; C after `#include <math.h>`.
pub(super) fn function_text(target: super::Target, f: &Function<'_>) -> String {
    let rust = target.is_rust();
    let mut s = String::new();
    let mut put = |line: &str| {
        s.push_str(line);
        s.push('\n');
    };
    if rust {
        put(&format!("/// `{}`: generated by kinodyn.", f.name));
        put("///");
        for l in &f.doc {
            put(format!("/// {}", rust_comment(l)).trim_end());
        }
        put(RUST_ALLOWS);
        put("#[rustfmt::skip]");
        put(&format!("{} {{", f.signature));
    } else {
        put("#include <math.h>");
        put("");
        put(&format!("/* {}: generated by kinodyn.", f.name));
        for l in &f.doc {
            put(format!(" * {}", c_comment(l)).trim_end());
        }
        put(" */");
        put(&f.signature);
        put("{");
    }
    for a in f.arrays {
        let indexed = format!("{a}[");
        if !f.body.iter().any(|l| l.contains(&indexed)) {
            put(&if rust {
                format!("    let _ = {a};")
            } else {
                format!("    (void){a};")
            });
        }
    }
    for l in f.body {
        put(&format!("    {l}"));
    }
    if rust && f.body.iter().any(|l| l.contains(TRIG)) {
        for l in trig_module() {
            put(&l);
        }
    }
    if let Some(last) = f.last {
        put(&format!("    {last}"));
    }
    put("}");
    s
}
