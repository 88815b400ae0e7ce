//! `kinodyn eval MODEL --q … [--qdot …] [--v …] [--u …] [--qddot …] [--jacobians]`:
//! the model's objects evaluated at a point, with the parameters at their defaults or
//! their `--param` values.
//!
//! - A kinematic model's state is q and `--u` gives its pseudo-velocities v: `G`,
//!   `f` = 0, `g` = G, `A` (where the file has constraints) and, with `--u`,
//!   `xdot` = G(q)u.
//! - A dynamic model's state is (q, q̇); `--qdot` absent means q̇ = 0; `--qddot` adds
//!   `tau` = M q̈ + b.
//! - A dynamic extension's state is (q, v) (`--v` absent means v = 0) and `--u` gives
//!   its accelerations v̇.
//! - Entries that need the inputs (`xdot`, `dfdx`, `dfdu`) appear only with `--u`.
//!
//! The text output names the point; `--json` prints the entries alone.

use crate::args::{ModelArgs, numbers};
use crate::cmd::show::input_names;
use crate::derivation::derive;
use crate::input::BadInput;
use crate::report::{self, Depends, Element, Entry, Key, Report, Value};
use clap::Args;
use kinodyn::compiled::CompiledDynamics;
use kinodyn::compiled::NotPositiveDefinite;
use kinodyn::model::ModelKind;
use kinodyn_sym::{Expr, Symbol};
use std::collections::HashMap;

/// Arguments of `kinodyn eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// The configuration q, one value per coordinate: `--q 0,0,pi/2`.
    #[arg(long, value_name = "Q,...", allow_hyphen_values = true)]
    q: String,
    /// The velocities q̇ of a dynamic model (default 0).
    #[arg(long, value_name = "QDOT,...", allow_hyphen_values = true)]
    qdot: Option<String>,
    /// The pseudo-velocities v of a nonholonomic dynamic model's reduced state.
    #[arg(long, value_name = "V,...", allow_hyphen_values = true)]
    v: Option<String>,
    /// The inputs u; for a kinematic model, its pseudo-velocities.
    #[arg(long, value_name = "U,...", allow_hyphen_values = true)]
    u: Option<String>,
    /// The accelerations q̈, for the inverse dynamics tau = M q̈ + b.
    #[arg(long, value_name = "QDDOT,...", allow_hyphen_values = true)]
    qddot: Option<String>,
    /// Also the Jacobians dfdx = ∂ẋ/∂x and dfdu = ∂ẋ/∂u (with `--u`).
    #[arg(long)]
    jacobians: bool,
    /// Print one JSON object instead of plain text.
    #[arg(long)]
    json: bool,
}

/// Runs `kinodyn eval`.
pub fn run(args: EvalArgs) -> anyhow::Result<()> {
    let loaded = args.model.load()?;
    if loaded.model.kind() == ModelKind::NonholonomicDynamic {
        let p = crate::constrained::Point {
            q: &args.q,
            qdot: args.qdot.as_deref(),
            v: args.v.as_deref(),
            u: args.u.as_deref(),
            qddot: args.qddot.as_deref(),
            jacobians: args.jacobians,
            json: args.json,
        };
        return crate::constrained::eval(&loaded, &p);
    }
    let m = &loaded.model;
    let kind = m.kind();
    let names = |v: Vec<&str>| v.into_iter().map(str::to_string).collect::<Vec<_>>();
    let coords = names(m.coordinate_names());
    let velocities: Vec<String> = m.velocity_symbols().iter().map(|s| s.to_string()).collect();
    let accelerations: Vec<String> = coords.iter().map(|c| format!("{c}_ddot")).collect();
    let d = derive(&loaded, args.jacobians)?;
    let inputs = d.report.inputs.clone();

    let not_for = |flag: &str, why: &str| {
        BadInput(format!(
            "--{flag}: `{}` is a {} model; {why}",
            m.name(),
            kind.as_str()
        ))
    };
    if kind == ModelKind::Kinematic {
        let why = "its state is q alone (give its pseudo-velocities v with --u)";
        for (flag, given) in [("qdot", &args.qdot), ("v", &args.v), ("qddot", &args.qddot)] {
            if given.is_some() {
                return Err(not_for(flag, why).into());
            }
        }
    }
    if kind == ModelKind::DynamicExtension {
        let why = "its state is (q, v) (give v with --v, the accelerations v_dot with --u)";
        for (flag, given) in [("qdot", &args.qdot), ("qddot", &args.qddot)] {
            if given.is_some() {
                return Err(not_for(flag, why).into());
            }
        }
    }
    if kind == ModelKind::Dynamic && args.v.is_some() {
        return Err(not_for(
            "v",
            "--v is the reduced state of a nonholonomic dynamic model",
        )
        .into());
    }

    let mut point: HashMap<Symbol, f64> = m.parameter_values();
    let mut notes = Vec::new();
    bind(&mut point, &mut notes, "q", &args.q, &coords)?;
    if matches!(kind, ModelKind::Dynamic | ModelKind::NonholonomicDynamic) {
        match &args.qdot {
            Some(s) => bind(&mut point, &mut notes, "qdot", s, &velocities)?,
            None => {
                for s in m.velocity_symbols() {
                    point.insert(s, 0.0);
                }
            }
        }
    }
    let v_names: Vec<String> = match kind {
        ModelKind::DynamicExtension => d.report.state[coords.len()..].to_vec(),
        _ => Vec::new(),
    };
    match &args.v {
        Some(s) => bind(&mut point, &mut notes, "v", s, &v_names)?,
        None if kind == ModelKind::DynamicExtension => {
            for v in &v_names {
                point.insert(Symbol::new(v), 0.0);
            }
        }
        None => {}
    }
    if let Some(s) = &args.u {
        bind(&mut point, &mut notes, "u", s, &inputs)?;
    }
    if let Some(s) = &args.qddot {
        bind(&mut point, &mut notes, "qddot", s, &accelerations)?;
    }
    notes.extend(parameters_note(m));

    let mut values = evaluate_at(&d.report, &point, args.u.is_some(), args.qddot.is_some())?;
    values.notes = notes;
    if let (ModelKind::Dynamic, Some(eom)) = (kind, &d.equations) {
        let dynamics = CompiledDynamics::new(eom, &m.parameter_bindings())?;
        control_form_values(
            m,
            &dynamics,
            &point,
            args.u.is_some(),
            args.jacobians,
            &mut values,
        )?;
    }
    all_finite(&values)?;
    if args.json {
        crate::stdout::println(&report::json(&values, false).to_string())
    } else {
        crate::stdout::print(&report::text(&values))
    }
}

/// f(x) = (q̇, −M⁻¹b), g(x) = (0, M⁻¹B) and, with inputs, ẋ = f + g u (and with
/// `jacobians` ∂ẋ/∂x, ∂ẋ/∂u), evaluated by the compiled dynamics (compiled from the
/// equations of motion the report was derived from, not derived again): M is factored
/// numerically (Cholesky), never inverted symbolically.
fn control_form_values(
    m: &kinodyn::model::Model,
    dynamics: &CompiledDynamics,
    point: &HashMap<Symbol, f64>,
    with_inputs: bool,
    jacobians: bool,
    values: &mut report::Report<f64>,
) -> anyhow::Result<()> {
    let (n, k) = (dynamics.n_coordinates(), dynamics.n_inputs());
    let value = |s: &Symbol| point.get(s).copied().unwrap_or(0.0);
    let x: Vec<f64> = m
        .coordinate_symbols()
        .iter()
        .chain(m.velocity_symbols().iter())
        .map(value)
        .collect();
    let u: Vec<f64> = input_names(m)
        .iter()
        .map(|s| value(&Symbol::new(s)))
        .collect();
    let singular = |e: NotPositiveDefinite| {
        anyhow::anyhow!(
            "the mass matrix M(q) is singular or not positive definite at this state: {e}"
        )
    };
    let rows = |flat: &[f64], width: usize| -> Vec<Vec<f64>> {
        (0..flat.len().checked_div(width).unwrap_or(2 * n))
            .map(|i| flat[i * width..(i + 1) * width].to_vec())
            .collect()
    };
    let (mut f, mut g) = (vec![0.0; 2 * n], vec![0.0; 2 * n * k]);
    dynamics
        .drift_and_input_fields(&x, &mut f, &mut g)
        .map_err(singular)?;
    let g_rows = if k == 0 {
        vec![Vec::new(); 2 * n]
    } else {
        rows(&g, k)
    };
    if with_inputs {
        let xdot: Vec<f64> = (0..2 * n)
            .map(|i| f[i] + (0..k).map(|j| g[i * k + j] * u[j]).sum::<f64>())
            .collect();
        values.insert(Entry {
            key: Key::StateDerivative,
            value: Value::Vector(xdot),
        });
    }
    values.insert(Entry {
        key: Key::Drift,
        value: Value::Vector(f),
    });
    values.insert(Entry {
        key: Key::InputFields,
        value: Value::Matrix(g_rows),
    });
    if jacobians {
        let (mut dfdx, mut dfdu) = (vec![0.0; 4 * n * n], vec![0.0; 2 * n * k]);
        dynamics
            .jacobians(&x, &u, &mut dfdx, &mut dfdu)
            .map_err(singular)?;
        let dfdu_rows = if k == 0 {
            vec![Vec::new(); 2 * n]
        } else {
            rows(&dfdu, k)
        };
        values.insert(Entry {
            key: Key::StateJacobian,
            value: Value::Matrix(rows(&dfdx, 2 * n)),
        });
        values.insert(Entry {
            key: Key::InputJacobian,
            value: Value::Matrix(dfdu_rows),
        });
    }
    Ok(())
}

/// The text note `params: a = 1, b = 2` of the model's parameter values, if it has any.
pub(crate) fn parameters_note(m: &kinodyn::model::Model) -> Option<String> {
    let with_params: Vec<String> = m
        .parameters()
        .iter()
        .map(|p| format!("{} = {}", p.name, p.value.text()))
        .collect();
    (!with_params.is_empty()).then(|| format!("params: {}", with_params.join(", ")))
}

/// The entries of `report` evaluated at `point`: those of the state always, those
/// that need u only `with_inputs`, τ only `with_accelerations`.
pub(crate) fn evaluate_at(
    report: &Report<Expr>,
    point: &HashMap<Symbol, f64>,
    with_inputs: bool,
    with_accelerations: bool,
) -> anyhow::Result<Report<f64>> {
    report.try_map(|e| {
        let needed = match e.key.depends() {
            Depends::State => true,
            Depends::Inputs => with_inputs,
            Depends::Accelerations => with_accelerations,
        };
        if !needed {
            return Ok(None);
        }
        e.value
            .try_map(|x| kinodyn_sym::eval(x, point))
            .map(Some)
            .map_err(|u| anyhow::anyhow!("`{}` has no value for `{}`", e.key.json(), u.0))
    })
}

/// Fails, naming the first entry and element, if a value is NaN or infinite (the
/// point is off a function's domain, or the numbers overflow): eval prints numbers,
/// never a `null` or `NaN` in their place.
pub(crate) fn all_finite(values: &Report<f64>) -> anyhow::Result<()> {
    for e in values.entries() {
        if let Some((i, v)) = e
            .value
            .elements()
            .into_iter()
            .enumerate()
            .find(|(_, v)| !v.is_finite())
        {
            anyhow::bail!(
                "`{}` is not finite at this point (element {} is {v}): the point is off the \
                 domain of its functions, or the values overflow",
                e.key.json(),
                i + 1
            );
        }
    }
    Ok(())
}

/// Parses the vector flag `--flag`, one value per name, into `point`; a note for the
/// text output records the values.
pub(crate) fn bind(
    point: &mut HashMap<Symbol, f64>,
    notes: &mut Vec<String>,
    flag: &str,
    text: &str,
    names: &[String],
) -> Result<(), BadInput> {
    let values = numbers(flag, text, names)?;
    let shown: Vec<String> = names
        .iter()
        .zip(&values)
        .map(|(n, v)| format!("{n} = {}", v.text()))
        .collect();
    notes.push(format!("{:<7} {}", format!("{flag}:"), shown.join(", ")));
    for (n, v) in names.iter().zip(values) {
        point.insert(Symbol::new(n), v);
    }
    Ok(())
}
