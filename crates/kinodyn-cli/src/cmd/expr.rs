//! `kinodyn expr`: one expression of the model-file language, simplified,
//! differentiated, printed as LaTeX or evaluated.
//!
//! `simplify` and `diff` bring the result to normal form under the size limits
//! (`--max-terms`, `--max-degree`, `--max-products`): one too large to expand is bad
//! input (exit 2), its message naming the subexpression that hit the limit.
//!
//! Each operation prints its result alone on the last line of stdout: an expression,
//! or a number for `eval`. With `--json` it prints one JSON object instead, with the
//! keys `input` (EXPR as given), `bindings` (name to value), `result` and, for `diff`,
//! `var`. A non-finite value of `eval` prints as `NaN`, `inf` or `-inf`, and as `null`
//! in JSON.

use crate::input::{self, BadInput, Binding};
use clap::{Args, Subcommand};
use kinodyn_sym::{Expr, Symbol, diff, normal, subs};
use serde_json::{Map, Value, json};
use std::collections::HashMap;

/// Arguments of `kinodyn expr`.
#[derive(Debug, Args)]
pub struct ExprArgs {
    #[command(subcommand)]
    op: Op,
}

/// What to do with the expression.
#[derive(Debug, Subcommand)]
enum Op {
    /// Print the normal form of EXPR, with the bindings substituted.
    Simplify(Plain),
    /// Print ∂EXPR/∂VAR in normal form, with the bindings substituted after differentiating.
    Diff(DiffArgs),
    /// Print EXPR as LaTeX, with the bindings substituted.
    Latex(Plain),
    /// Print the value of EXPR, every symbol bound to a number.
    Eval(Plain),
}

/// EXPR, then bindings.
#[derive(Debug, Args)]
struct Plain {
    /// The expression, e.g. "m2*l1*lc2*cos(q2)" (`^` is power, `pi` is π).
    #[arg(value_name = "EXPR", allow_hyphen_values = true)]
    expr: String,
    /// Bindings NAME=VALUE: VALUE is an expression (for eval, a number or an
    /// expression of numbers such as -1.5 or pi/2).
    #[arg(value_name = "NAME=VALUE")]
    bindings: Vec<String>,
    /// Print one JSON object instead of plain text.
    #[arg(long)]
    json: bool,
}

/// EXPR, VAR, then bindings.
#[derive(Debug, Args)]
struct DiffArgs {
    /// The expression to differentiate.
    #[arg(value_name = "EXPR", allow_hyphen_values = true)]
    expr: String,
    /// The variable to differentiate with respect to.
    #[arg(value_name = "VAR")]
    var: String,
    /// Bindings NAME=VALUE, substituted into the derivative.
    #[arg(value_name = "NAME=VALUE")]
    bindings: Vec<String>,
    /// Print one JSON object instead of plain text.
    #[arg(long)]
    json: bool,
}

/// Runs `kinodyn expr`.
pub fn run(args: ExprArgs) -> anyhow::Result<()> {
    match args.op {
        Op::Simplify(a) => {
            let (e, bs) = read(&a.expr, &a.bindings)?;
            let r = kinodyn_sym::checked(|| normal(&substitute(&e, &bs)))?;
            emit(
                a.json,
                &a.expr,
                bindings_json(&bs),
                None,
                Value::from(r.to_string()),
                &r.to_string(),
            )?;
        }
        Op::Diff(a) => {
            let (e, bs) = read(&a.expr, &a.bindings)?;
            let x: Symbol = input::symbol(&a.var)?;
            let r = kinodyn_sym::checked(|| normal(&substitute(&diff(&e, x), &bs)))?;
            let text = r.to_string();
            emit(
                a.json,
                &a.expr,
                bindings_json(&bs),
                Some(&a.var),
                Value::from(text.clone()),
                &text,
            )?;
        }
        Op::Latex(a) => {
            let (e, bs) = read(&a.expr, &a.bindings)?;
            let text = to_latex(&substitute(&e, &bs));
            emit(
                a.json,
                &a.expr,
                bindings_json(&bs),
                None,
                Value::from(text.clone()),
                &text,
            )?;
        }
        Op::Eval(a) => {
            let (e, bs) = read(&a.expr, &a.bindings)?;
            let mut values: HashMap<Symbol, f64> = HashMap::with_capacity(bs.len());
            let mut shown = Map::new();
            for b in &bs {
                let v = input::constant(b)?;
                values.insert(b.name, v);
                shown.insert(b.name.to_string(), Value::from(v));
            }
            let v = kinodyn_sym::eval(&e, &values).map_err(|u| {
                BadInput(format!(
                    "cannot evaluate EXPR: no value for the symbol `{}`; bind it as {}=VALUE",
                    u.0, u.0
                ))
            })?;
            if !v.is_finite() {
                anyhow::bail!(
                    "EXPR `{}` has no finite value here ({v}): the point is off the domain of \
                     its functions (sqrt, log, division by zero), or the value overflows",
                    a.expr
                );
            }
            emit(
                a.json,
                &a.expr,
                Value::Object(shown),
                None,
                Value::from(v),
                &v.to_string(),
            )?;
        }
    }
    Ok(())
}

/// Parses EXPR and the bindings.
fn read(expr: &str, bindings: &[String]) -> Result<(Expr, Vec<Binding>), BadInput> {
    Ok((input::expression(expr)?, input::bindings(bindings)?))
}

/// `e` with every bound symbol replaced by its value, simultaneously.
fn substitute(e: &Expr, bs: &[Binding]) -> Expr {
    if bs.is_empty() {
        return e.clone();
    }
    let map = bs.iter().map(|b| (b.name, b.value.clone())).collect();
    subs(e, &map)
}

/// The bindings as a JSON object from name to the value's text.
fn bindings_json(bs: &[Binding]) -> Value {
    Value::Object(
        bs.iter()
            .map(|b| (b.name.to_string(), Value::from(b.value.to_string())))
            .collect(),
    )
}

/// The LaTeX form of an expression.
fn to_latex(e: &Expr) -> String {
    kinodyn_sym::latex(e)
}

/// Prints the result: the plain `text` alone on a line, or one JSON object.
fn emit(
    as_json: bool,
    input: &str,
    bindings: Value,
    var: Option<&str>,
    result: Value,
    text: &str,
) -> anyhow::Result<()> {
    if as_json {
        let mut obj = json!({ "input": input, "bindings": bindings, "result": result });
        if let Some(v) = var {
            obj["var"] = Value::from(v);
        }
        crate::stdout::println(&obj.to_string())
    } else {
        crate::stdout::println(text)
    }
}
