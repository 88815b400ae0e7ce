//! The generated ẋ = G(q)v function of a kinematic model.

use super::names::{InputName, input_names};
use super::prelude::{Function, bind, function_text, parameter_argument, prelude, symbol_list};
use super::{CodegenError, Parameters, Target};
use crate::compiled::fold;
use kinodyn_sym::{Expr, Symbol};

/// A kinematic model q̇ = G(q)v: its coordinates q (n), pseudo-velocities v (m)
/// and G (n rows of m entries).
#[derive(Debug, Clone, Copy)]
pub struct Kinematics<'a> {
    /// The coordinates q, the state x.
    pub q: &'a [Symbol],
    /// The pseudo-velocities v, the input u.
    pub v: &'a [Symbol],
    /// G(q), row by row.
    pub g: &'a [Vec<Expr>],
}

/// The text of a function `name` computing ẋ = q̇ = G(q)u for the kinematic model
/// `kin` (x = q, u = v), each row's products Gᵢⱼuⱼ summed in the order of j,
/// entries identically zero left out and entries one written as uⱼ alone.
///
/// Rust: `pub fn name(x: &[f64; n], u: &[f64; m], out: &mut [f64; n])`, with
/// `p: &[f64; k]` after `u` when the parameters are inputs. C: `void name(const
/// double *x, const double *u, [const double *p,] double *out)` after
/// `#include <math.h>`. Units follow the model (q̇ in the units of q per second).
/// Sines and cosines as for [`super::xdot_function`]: once per angle, two at a
/// time by the two-lane kernel in Rust.
///
/// Errors: G not n × m, a parameter without value or input, a value not finite,
/// or a function name the printer refuses.
///
/// ```
/// use kinodyn::codegen::{Kinematics, Parameters, Target, kinematic_xdot_function};
/// use kinodyn::model::Model;
/// let model = Model::load("unicycle").unwrap();
/// let q = model.coordinate_symbols();
/// let v: Vec<_> = model.kinematics_inputs().unwrap().iter().map(|n| kinodyn_sym::Symbol::new(n)).collect();
/// let kin = Kinematics { q: &q, v: &v, g: model.kinematics_g().unwrap() };
/// let values = model.parameter_bindings();
/// let code = kinematic_xdot_function(&kin, Target::Rust, &Parameters::Folded(&values), "xdot").unwrap();
/// assert!(code.contains("pub fn xdot(x: &[f64; 3], u: &[f64; 2], out: &mut [f64; 3]) {"));
/// assert!(code.contains("kinodyn_trig::sin_cos(theta_)"));
/// ```
pub fn kinematic_xdot_function(
    kin: &Kinematics<'_>,
    target: Target,
    parameters: &Parameters<'_>,
    name: &str,
) -> Result<String, CodegenError> {
    let rust = target.is_rust();
    if !kinodyn_sym::print::is_function_name(rust, name) {
        return Err(kinodyn_sym::print::CodeError::FunctionName(name.to_string()).into());
    }
    let (n, m) = (kin.q.len(), kin.v.len());
    if kin.g.len() != n || kin.g.iter().any(|row| row.len() != m) {
        return Err(CodegenError::Shape(format!(
            "G must be {n} × {m} (coordinates × pseudo-velocities)"
        )));
    }
    let exprs: Vec<Expr> = kin.g.iter().flatten().cloned().collect();
    let (exprs, param_syms): (Vec<Expr>, &[Symbol]) = match parameters {
        Parameters::Folded(values) => (fold(&exprs, values)?, &[]),
        Parameters::Inputs(p) => (exprs, p),
    };
    let x_names = input_names("x", kin.q);
    let p_names = input_names("p", param_syms);
    let names: Vec<&InputName> = x_names.iter().chain(&p_names).collect();
    let (mut body, values) = prelude(rust, &names, &exprs, name)?;
    for i in 0..n {
        let mut sum = String::new();
        for j in 0..m {
            let k = i * m + j;
            let term = if exprs[k].is_zero() {
                continue;
            } else if exprs[k].is_one() {
                format!("u[{j}]")
            } else {
                let local = format!("g_{i}_{j}");
                bind(rust, &mut body, &local, &values[k]);
                format!("{local} * u[{j}]")
            };
            sum = if sum.is_empty() {
                term
            } else {
                format!("{sum} + {term}")
            };
        }
        let sum = if sum.is_empty() { "0.0".into() } else { sum };
        body.push(format!("out[{i}] = {sum};"));
    }
    let (p_arg, arrays) =
        parameter_argument(rust, (!param_syms.is_empty()).then_some(param_syms.len()));
    let signature = if rust {
        format!("pub fn {name}(x: &[f64; {n}], u: &[f64; {m}],{p_arg} out: &mut [f64; {n}])")
    } else {
        format!("void {name}(const double *x, const double *u,{p_arg} double *out)")
    };
    let function = Function {
        name,
        doc: header(kin, param_syms),
        signature,
        arrays,
        body: &body,
        last: None,
    };
    Ok(function_text(target, &function))
}

/// The doc comment lines: what the function computes and the layout of its arrays.
fn header(kin: &Kinematics<'_>, params: &[Symbol]) -> Vec<String> {
    let mut h = vec![
        "xdot = G(q) u, the kinematic model q_dot = G(q) v (x = q, u = v).".to_string(),
        String::new(),
        format!("- `x` ({}): {}", kin.q.len(), symbol_list(kin.q)),
        format!("- `u` ({}): {}", kin.v.len(), symbol_list(kin.v)),
    ];
    if !params.is_empty() {
        h.push(format!("- `p` ({}): {}", params.len(), symbol_list(params)));
    }
    h.push(format!("- `out` ({}): d/dt of x", kin.q.len()));
    h
}
