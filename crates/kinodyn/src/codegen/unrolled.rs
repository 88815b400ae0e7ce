//! Rust and C source of an unrolled recursive algorithm ([`crate::unrolled`]): one
//! statement per node of the trace, constants written out (Ryū's shortest form),
//! the sine and cosine of each angle computed once (Rust: two angles per call of
//! the two-lane kernel, as [`super::xdot_function`]; C: libm).

use super::prelude::{Function, bind, function_text};
use super::{CodegenError, Target};
use crate::unrolled::graph::{Op, Value};
use crate::unrolled::{Algorithm, Unrolled};

/// The module of the trigonometric kernel inside a generated Rust function.
const TRIG: &str = "kinodyn_trig";

/// The text of a function `name` evaluating `program`.
///
/// Rust: `pub fn name(q: &[f64; n], v: &[f64; n], tau: &[f64; n], out: &mut [f64; m])`
/// for the ABA (`a` for the RNEA's q̈; the CRBA takes `q` only); C: `void name(const
/// double *q, …, double *out)` after `#include <math.h>`. `out` holds the outputs
/// (q̈, τ, or M by rows), then, for a program with its Jacobian, ∂outᵢ/∂xⱼ at
/// `m₀ + i · 3n + j` (x the input arrays joined, m₀ the number of values).
///
/// Errors: a function name the printer refuses.
pub fn unrolled_function(
    program: &Unrolled,
    target: Target,
    name: &str,
) -> Result<String, CodegenError> {
    let rust = target.is_rust();
    if !kinodyn_sym::print::is_function_name(rust, name) {
        return Err(kinodyn_sym::print::CodeError::FunctionName(name.to_string()).into());
    }
    let n = program.dof;
    let arrays = program.algorithm.inputs();
    let graph = program.graph();
    let outputs = program.outputs();
    let live = graph.reachable(outputs);
    let nodes = graph.nodes();
    let mut text: Vec<String> = vec![String::new(); nodes.len()];
    let mut body: Vec<String> = Vec::new();
    let operand = |text: &[String], v: Value| match v {
        Value::Const(c) if c < 0.0 => format!("({})", ryu::Buffer::new().format_finite(c)),
        Value::Const(c) => ryu::Buffer::new().format_finite(c).to_string(),
        Value::Node(k) => text[k as usize].clone(),
    };
    // Inputs, and the angles whose sine or cosine is read.
    let mut angles: Vec<Value> = Vec::new();
    for (k, op) in nodes.iter().enumerate() {
        if !live[k] {
            continue;
        }
        match *op {
            Op::Input(i) => {
                let (array, j) = (arrays[i as usize / n], i as usize % n);
                text[k] = format!("{array}{j}");
                bind(rust, &mut body, &text[k], &format!("{array}[{j}]"));
            }
            Op::Sin(a) | Op::Cos(a) if !angles.contains(&a) => angles.push(a),
            _ => {}
        }
    }
    let is_input =
        |v: Value| matches!(v, Value::Node(k) if matches!(nodes[k as usize], Op::Input(_)));
    let (early, late): (Vec<Value>, Vec<Value>) = angles.iter().partition(|&&a| is_input(a));
    let angle_index = |a: Value| angles.iter().position(|&b| b == a).unwrap_or(0);
    // The angles that are inputs: at the start, two per call in Rust.
    if rust {
        for pair in early.chunks(2) {
            if let [a, b] = *pair {
                let (i, j) = (angle_index(a), angle_index(b));
                body.push(format!(
                    "let ([s{i}, s{j}], [c{i}, c{j}]) = {TRIG}::sin_cos2([{}, {}]);",
                    operand(&text, a),
                    operand(&text, b)
                ));
            } else {
                let i = angle_index(pair[0]);
                body.push(format!(
                    "let (s{i}, c{i}) = {TRIG}::sin_cos({});",
                    operand(&text, pair[0])
                ));
            }
        }
    } else {
        for &a in &early {
            let i = angle_index(a);
            bind(
                false,
                &mut body,
                &format!("s{i}"),
                &format!("sin({})", operand(&text, a)),
            );
            bind(
                false,
                &mut body,
                &format!("c{i}"),
                &format!("cos({})", operand(&text, a)),
            );
        }
    }
    let mut called: Vec<Value> = early.clone();
    let mut temps = 0usize;
    for (k, op) in nodes.iter().enumerate() {
        if !live[k] {
            continue;
        }
        let expr = match *op {
            Op::Input(_) => continue,
            Op::Sin(a) | Op::Cos(a) => {
                let i = angle_index(a);
                if !called.contains(&a) {
                    called.push(a);
                    let arg = operand(&text, a);
                    if rust {
                        body.push(format!("let (s{i}, c{i}) = {TRIG}::sin_cos({arg});"));
                    } else {
                        bind(false, &mut body, &format!("s{i}"), &format!("sin({arg})"));
                        bind(false, &mut body, &format!("c{i}"), &format!("cos({arg})"));
                    }
                }
                text[k] = format!("{}{i}", if matches!(op, Op::Sin(_)) { 's' } else { 'c' });
                continue;
            }
            Op::Add(a, b) => format!("{} + {}", operand(&text, a), operand(&text, b)),
            Op::Sub(a, b) => format!("{} - {}", operand(&text, a), operand(&text, b)),
            Op::Mul(a, b) => format!("{} * {}", operand(&text, a), operand(&text, b)),
            Op::Div(a, b) => format!("{} / {}", operand(&text, a), operand(&text, b)),
            Op::Neg(a) => format!("-{}", operand(&text, a)),
        };
        text[k] = format!("t{temps}");
        temps += 1;
        bind(rust, &mut body, &text[k], &expr);
    }
    debug_assert!(late.iter().all(|a| called.contains(a)));
    for (i, &o) in outputs.iter().enumerate() {
        body.push(format!("out[{i}] = {};", operand(&text, o)));
    }
    let m = outputs.len();
    let signature = if rust {
        let args: Vec<String> = arrays.iter().map(|a| format!("{a}: &[f64; {n}]")).collect();
        format!("pub fn {name}({}, out: &mut [f64; {m}])", args.join(", "))
    } else {
        let args: Vec<String> = arrays
            .iter()
            .map(|a| format!("const double *{a}"))
            .collect();
        format!("void {name}({}, double *out)", args.join(", "))
    };
    let function = Function {
        name,
        doc: header(program),
        signature,
        arrays,
        body: &body,
        last: None,
    };
    Ok(function_text(target, &function))
}

/// The doc comment lines: what the function computes, its arrays, its cost.
fn header(program: &Unrolled) -> Vec<String> {
    let n = program.dof;
    let what = match program.algorithm {
        Algorithm::ForwardDynamics => {
            "q_ddot = M(q)^-1 (tau - b(q, v)) by the articulated-body algorithm (ABA)"
        }
        Algorithm::InverseDynamics => {
            "tau = M(q) a + b(q, v) by the recursive Newton-Euler algorithm (RNEA)"
        }
        Algorithm::MassMatrix => "M(q) by the composite-rigid-body algorithm (CRBA)",
    };
    let mut h = vec![
        format!("{what}, unrolled over a fixed kinematic tree with its numbers folded in."),
        String::new(),
    ];
    for a in program.algorithm.inputs() {
        let meaning = match *a {
            "q" => "joint positions (rad, m)",
            "v" => "joint velocities q_dot",
            "tau" => "joint forces (N m, N)",
            _ => "joint accelerations q_ddot",
        };
        h.push(format!("- `{a}` ({n}): {meaning}"));
    }
    let m0 = program.algorithm.n_outputs(n);
    let values = match program.algorithm {
        Algorithm::MassMatrix => format!("M, {n} x {n} by rows"),
        Algorithm::ForwardDynamics => "q_ddot".to_string(),
        Algorithm::InverseDynamics => "tau".to_string(),
    };
    if program.with_jacobian {
        let ni = program.n_inputs();
        h.push(format!(
            "- `out` ({}): {values}, then d out_i / d x_j at {m0} + {ni} i + j, x = ({})",
            program.n_outputs(),
            program.algorithm.inputs().join(", ")
        ));
    } else {
        h.push(format!("- `out` ({m0}): {values}"));
    }
    let c = program.operation_counts();
    h.push(String::new());
    h.push(format!(
        "Cost: {} sin_cos, {} multiplications, {} additions, {} divisions, {} negations.",
        c.sin_cos, c.mul, c.add, c.div, c.neg
    ));
    h
}
