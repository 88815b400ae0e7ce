//! The generated ẋ = (q̇, M⁻¹(Bu − b)) function.

use super::cholesky::{self, Term};
use super::names::{InputName, input_names};
use super::{CodegenError, Parameters, Target, trig};
use crate::compiled::fold;
use crate::mechanics::EquationsOfMotion;
use crate::model::ModelKind;
use kinodyn_sym::print::statements;
use kinodyn_sym::{Expr, Symbol};

/// The module of the trigonometric kernel inside a generated Rust function.
const TRIG: &str = "kinodyn_trig";

/// The lints generated Rust may trip, allowed on the function.
const RUST_ALLOWS: &str = "#[allow(non_snake_case, unused_parens, unused_variables, clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal, clippy::too_many_lines, clippy::neg_multiply, clippy::precedence)]";

/// The text of a function `name` computing ẋ = (q̇, q̈), M(q) q̈ = B(q)u − b(q, q̇),
/// for the unconstrained dynamic model `eom` (see the [module docs](super)).
///
/// Rust: `pub fn name(x: &[f64; 2n], u: &[f64; m], out: &mut [f64; 2n]) -> Result<(), usize>`,
/// with `p: &[f64; k]` after `u` when the parameters are inputs; `Err(j)` when the
/// pivot j of M's Cholesky factorisation fails. C: `int name(const double *x,
/// const double *u, [const double *p,] double *out)` returning 0, or 1 + j, after
/// `#include <math.h>`. x = (q, q̇); units follow the model (q̈ in rad/s² or m/s²).
///
/// Errors: a model with constraints, a parameter without value or input, a value
/// not finite, or a function name the printer refuses.
pub fn xdot_function(
    eom: &EquationsOfMotion,
    target: Target,
    parameters: &Parameters<'_>,
    name: &str,
) -> Result<String, CodegenError> {
    if eom.kind != ModelKind::Dynamic {
        return Err(CodegenError::NotDynamic(eom.kind.as_str()));
    }
    let rust = target.is_rust();
    if !kinodyn_sym::print::is_local_name(rust, name) {
        return Err(kinodyn_sym::print::CodeError::FunctionName(name.to_string()).into());
    }
    let (n, m) = (eom.q.len(), eom.inputs.len());
    // The values: M's upper triangle, b, B.
    let mut exprs: Vec<Expr> = Vec::new();
    for i in 0..n {
        exprs.extend(eom.mass_matrix[i][i..].iter().cloned());
    }
    exprs.extend(eom.b.iter().cloned());
    exprs.extend(eom.input_matrix.iter().flatten().cloned());
    let (exprs, param_syms): (Vec<Expr>, &[Symbol]) = match parameters {
        Parameters::Folded(values) => (fold(&exprs, values)?, &[]),
        Parameters::Inputs(p) => (exprs, p),
    };
    let mut state = eom.q.clone();
    state.extend_from_slice(&eom.qdot);
    let x_names = input_names(rust, "x", &state);
    let p_names = input_names(rust, "p", param_syms);
    let names: Vec<&InputName> = x_names.iter().chain(&p_names).collect();
    let mut inputs: Vec<(Symbol, String)> = names
        .iter()
        .map(|i| (i.symbol, i.text().to_string()))
        .collect();
    let (replaced, angles) = trig::plan(&exprs);
    for k in 0..angles.len() {
        let (sk, ck) = trig::symbols(k);
        inputs.push((sk, format!("s_{k}")));
        inputs.push((ck, format!("c_{k}")));
    }
    let st = statements(rust, &inputs, &replaced, "xdot", "t")?;

    let mut body: Vec<String> = Vec::new();
    let bind = |body: &mut Vec<String>, local: &str, value: &str| {
        body.push(if rust {
            format!("let {local} = {value};")
        } else {
            format!("const double {local} = {value};")
        });
    };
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
    let args = statements(rust, &inputs, &calls, "xdot", "ta")?;
    used.extend(calls.iter().flat_map(Expr::symbols));
    used.sort();
    used.dedup();
    for i in &names {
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
    // Value k as a local `name`, or None when identically zero.
    let local = |body: &mut Vec<String>, k: usize, name: String| -> Term {
        if exprs[k].is_zero() {
            None
        } else {
            bind(body, &name, &st.values[k]);
            Some(name)
        }
    };
    let mut k = 0;
    let mut mass: Vec<Vec<Term>> = vec![vec![None; n]; n];
    for i in 0..n {
        for j in i..n {
            mass[i][j] = local(&mut body, k, format!("m_{i}_{j}"));
            k += 1;
        }
    }
    let mut force: Vec<Term> = Vec::with_capacity(n);
    for i in 0..n {
        // −b_i + Σ_j B_ij u_j, in the order of `CompiledDynamics::acceleration`.
        let mut s = local(&mut body, k + i, format!("b_{i}"))
            .map(|t| format!("-{t}"))
            .unwrap_or_default();
        for j in 0..m {
            let kb = k + n + i * m + j;
            let term = if exprs[kb].is_one() {
                Some(format!("u[{j}]"))
            } else {
                local(&mut body, kb, format!("bu_{i}_{j}")).map(|t| format!("{t} * u[{j}]"))
            };
            if let Some(t) = term {
                s = if s.is_empty() {
                    t
                } else {
                    format!("{s} + {t}")
                };
            }
        }
        force.push(if s.is_empty() {
            None
        } else {
            bind(&mut body, &format!("f_{i}"), &s);
            Some(format!("f_{i}"))
        });
    }
    let (lines, z) = cholesky::solve(target, &mass, &force);
    body.extend(lines);
    for i in 0..n {
        body.push(format!("out[{i}] = x[{}];", n + i));
    }
    for (i, zi) in z.iter().enumerate() {
        body.push(format!(
            "out[{}] = {};",
            n + i,
            zi.as_deref().unwrap_or("0.0")
        ));
    }
    let reads_u = body.iter().any(|l| l.contains("u["));
    let reads_p = body.iter().any(|l| l.contains("p["));
    let uses_trig = body.iter().any(|l| l.contains(TRIG));
    Ok(assemble(
        target,
        name,
        eom,
        param_syms,
        &body,
        (reads_u, reads_p, uses_trig),
        parameters,
    ))
}

/// The doc comment lines: what the function computes and the layout of its arrays.
fn header(eom: &EquationsOfMotion, params: &[Symbol], folded: bool) -> Vec<String> {
    let (n, m) = (eom.q.len(), eom.inputs.len());
    let list = |s: &[Symbol]| {
        s.iter()
            .map(|s| s.name().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut state = eom.q.clone();
    state.extend_from_slice(&eom.qdot);
    let mut h = vec![
        "xdot = f(x) + g(x) u = (q_dot, q_ddot), M(q) q_ddot = B(q) u - b(q, q_dot),".to_string(),
        "solved by an unrolled Cholesky factorisation M = L L^T.".to_string(),
        String::new(),
        format!("- `x` ({}): {}", 2 * n, list(&state)),
        format!("- `u` ({m}): {}", list(&eom.inputs)),
    ];
    if !folded {
        h.push(format!("- `p` ({}): {}", params.len(), list(params)));
    }
    h.push(format!("- `out` ({}): d/dt of x", 2 * n));
    h.push(String::new());
    h.push(if folded {
        "Parameters folded in as constants.".to_string()
    } else {
        "Parameters read from `p`.".to_string()
    });
    h
}

fn assemble(
    target: Target,
    name: &str,
    eom: &EquationsOfMotion,
    params: &[Symbol],
    body: &[String],
    (reads_u, reads_p, uses_trig): (bool, bool, bool),
    parameters: &Parameters<'_>,
) -> String {
    let (n, m) = (eom.q.len(), eom.inputs.len());
    let folded = matches!(parameters, Parameters::Folded(_));
    let mut s = String::new();
    let mut put = |line: &str| {
        s.push_str(line);
        s.push('\n');
    };
    match target {
        Target::Rust => {
            put(&format!("/// `{name}`: generated by kinodyn."));
            put("///");
            for l in header(eom, params, folded) {
                put(format!("/// {l}").trim_end());
            }
            put("///");
            put(
                "/// Returns `Err(j)` when pivot j of M is not positive (M not positive definite).",
            );
            put(RUST_ALLOWS);
            put("#[rustfmt::skip]");
            let p_arg = if folded {
                String::new()
            } else {
                format!(" p: &[f64; {}],", params.len())
            };
            put(&format!(
                "pub fn {name}(x: &[f64; {}], u: &[f64; {m}],{p_arg} out: &mut [f64; {}]) -> Result<(), usize> {{",
                2 * n,
                2 * n
            ));
            if !reads_u {
                put("    let _ = u;");
            }
            if !folded && !reads_p {
                put("    let _ = p;");
            }
            for l in body {
                put(&format!("    {l}"));
            }
            if uses_trig {
                put("    // sin_cos, sin_cos2 (two angles in two lanes): kinodyn_sym::trig_kernel");
                put("    #[allow(dead_code)]");
                put(&format!("    mod {TRIG} {{"));
                for l in kinodyn_sym::TRIG_KERNEL_SOURCE.lines() {
                    put(format!("        {l}").trim_end());
                }
                put("    }");
            }
            put("    Ok(())");
            put("}");
        }
        Target::C => {
            put("#include <math.h>");
            put("");
            put(&format!("/* {name}: generated by kinodyn."));
            for l in header(eom, params, folded) {
                put(format!(" * {l}").trim_end());
            }
            put(" *");
            put(
                " * Returns 0, or 1 + j when pivot j of M is not positive (M not positive definite).",
            );
            put(" */");
            let p_arg = if folded { "" } else { " const double *p," };
            put(&format!(
                "int {name}(const double *x, const double *u,{p_arg} double *out)"
            ));
            put("{");
            if !reads_u {
                put("    (void)u;");
            }
            if !folded && !reads_p {
                put("    (void)p;");
            }
            for l in body {
                put(&format!("    {l}"));
            }
            put("    return 0;");
            put("}");
        }
    }
    s
}
