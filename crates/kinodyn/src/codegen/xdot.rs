//! The generated ẋ = (q̇, M⁻¹(Bu − b)) function.

use super::cholesky::{self, Term};
use super::names::{InputName, input_names};
use super::prelude::{Function, bind, function_text, parameter_argument, prelude, symbol_list};
use super::{CodegenError, Parameters, Target};
use crate::compiled::fold;
use crate::mechanics::EquationsOfMotion;
use crate::model::{ModelKind, WrongKind};
use kinodyn_sym::{Expr, Symbol};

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
        return Err(WrongKind {
            model: eom.model.clone(),
            kind: eom.kind,
            what: "the functions of x_dot = (q_dot, M^-1 (B u - b)), which miss the \
                   constraint forces of a nonholonomic model,",
            needed: &[ModelKind::Dynamic],
        }
        .into());
    }
    let rust = target.is_rust();
    if !kinodyn_sym::print::is_function_name(rust, name) {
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
    let x_names = input_names("x", &state);
    let p_names = input_names("p", param_syms);
    let names: Vec<&InputName> = x_names.iter().chain(&p_names).collect();
    let (mut body, values) = prelude(rust, &names, &exprs, "xdot")?;
    let bind = |body: &mut Vec<String>, local: &str, value: &str| bind(rust, body, local, value);
    // Value k as a local `name`, or None when identically zero.
    let local = |body: &mut Vec<String>, k: usize, name: String| -> Term {
        if exprs[k].is_zero() {
            None
        } else {
            bind(body, &name, &values[k]);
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
    let folded = matches!(parameters, Parameters::Folded(_));
    let mut doc = header(eom, param_syms, folded);
    doc.push(String::new());
    let (p_arg, arrays) = parameter_argument(rust, (!folded).then_some(param_syms.len()));
    let w = 2 * n;
    let signature = if target.is_rust() {
        doc.push(
            "Returns `Err(j)` when pivot j of M is not positive (M not positive definite)."
                .to_string(),
        );
        format!(
            "pub fn {name}(x: &[f64; {w}], u: &[f64; {m}],{p_arg} out: &mut [f64; {w}]) -> Result<(), usize>"
        )
    } else {
        doc.push(
            "Returns 0, or 1 + j when pivot j of M is not positive (M not positive definite)."
                .to_string(),
        );
        format!("int {name}(const double *x, const double *u,{p_arg} double *out)")
    };
    let last = if target.is_rust() {
        "Ok(())"
    } else {
        "return 0;"
    };
    let function = Function {
        name,
        doc,
        signature,
        arrays,
        body: &body,
        last: Some(last),
    };
    Ok(function_text(target, &function))
}

/// The doc comment lines: what the function computes and the layout of its arrays.
fn header(eom: &EquationsOfMotion, params: &[Symbol], folded: bool) -> Vec<String> {
    let (n, m) = (eom.q.len(), eom.inputs.len());
    let mut state = eom.q.clone();
    state.extend_from_slice(&eom.qdot);
    let mut h = vec![
        "xdot = f(x) + g(x) u = (q_dot, q_ddot), M(q) q_ddot = B(q) u - b(q, q_dot),".to_string(),
        "solved by an unrolled Cholesky factorisation M = L L^T.".to_string(),
        String::new(),
        format!("- `x` ({}): {}", 2 * n, symbol_list(&state)),
        format!("- `u` ({m}): {}", symbol_list(&eom.inputs)),
    ];
    if !folded {
        h.push(format!("- `p` ({}): {}", params.len(), symbol_list(params)));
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
