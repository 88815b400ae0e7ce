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
//!   A nonholonomic dynamic model's `dfdx`, `dfdu` are numbers from its compiled
//!   reduced form, never derived symbolically
//!   ([`kinodyn::evaluation::symbolic_jacobians`]).
//!
//! - A nonholonomic dynamic model's state is (q, v) (`--v` absent means v = 0);
//!   `--qddot` gives the pseudo-accelerations v̇ of `tau`.
//!
//! The flags a model takes follow from its derivation's state (`kinodyn::derive`):
//! `--qdot` where the state holds q̇, `--v` where it holds pseudo-velocities, `--qddot`
//! where τ has accelerations. The text output names the point; `--json` prints the
//! entries alone.

use crate::args::{ModelArgs, numbers};
use crate::input::BadInput;
use crate::report::{self, Element};
use clap::Args;
use kinodyn::compiled::with_backend;
use kinodyn::derive::{Derivation, Velocities};
use kinodyn::evaluation::{Point, evaluate, symbolic_jacobians};
use kinodyn_sym::Symbol;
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
    /// Evaluate the compiled model (the Jacobians of a dynamic model) by the tape
    /// interpreter instead of machine code compiled at run time.
    #[arg(long)]
    no_jit: bool,
    /// The pose of every body frame in the world (models with spatial bodies).
    #[arg(long)]
    frames: bool,
    /// With `--frames`, each frame's 6 × n Jacobian of (ṗ, ω) = J q̇.
    #[arg(long, requires = "frames")]
    frame_jacobians: bool,
    /// Print one JSON object instead of plain text.
    #[arg(long)]
    json: bool,
}

/// Runs `kinodyn eval`.
pub fn run(args: EvalArgs) -> anyhow::Result<()> {
    let loaded = args.model.load()?;
    let m = &loaded.model;
    if m.is_spatial() {
        return tree(m, &args);
    }
    if args.frames {
        return Err(BadInput(format!(
            "--frames: `{}` has no spatial bodies (bodies with a joint), so no body frames",
            m.name()
        ))
        .into());
    }
    let symbolic = args.jacobians && symbolic_jacobians(m.kind());
    let d = loaded.derive(symbolic, false)?;
    refuse_flags(&d, &args)?;
    let names = |v: &[Symbol]| v.iter().map(Symbol::to_string).collect::<Vec<_>>();
    let mut point: HashMap<Symbol, f64> = HashMap::new();
    let mut notes = Vec::new();
    bind(&mut point, &mut notes, "q", &args.q, &names(&d.coordinates))?;
    let (flag, given, velocities) = match &d.velocities {
        Velocities::None => ("qdot", None, &[][..]),
        Velocities::Coordinates(qdot) => ("qdot", args.qdot.as_deref(), &qdot[..]),
        Velocities::Pseudo(v) => ("v", args.v.as_deref(), &v[..]),
    };
    match given {
        Some(s) => bind(&mut point, &mut notes, flag, s, &names(velocities))?,
        None => point.extend(velocities.iter().map(|s| (*s, 0.0))),
    }
    if let Some(s) = &args.u {
        bind(&mut point, &mut notes, "u", s, &d.report.inputs)?;
    }
    if let Some(s) = &args.qddot {
        bind(&mut point, &mut notes, "qddot", s, &names(&d.accelerations))?;
    }
    notes.extend(parameters_note(m));
    let at = Point {
        values: point,
        inputs: args.u.is_some(),
        accelerations: args.qddot.is_some(),
        jacobians: args.jacobians,
    };
    let backend = crate::cmd::simulate::backend(args.no_jit);
    let mut values = with_backend(backend, || evaluate(&d, m, &at))?;
    values.notes = notes;
    if args.json {
        crate::stdout::println(&report::json(&values, false).to_string())
    } else {
        crate::stdout::print(&report::text(&values))
    }
}

/// `eval` of a model with spatial bodies ([`super::eval_tree`]): its state is
/// (q, q̇); `--v` and `--jacobians` do not apply.
fn tree(m: &kinodyn::model::Model, args: &EvalArgs) -> anyhow::Result<()> {
    if args.v.is_some() {
        return Err(BadInput(format!(
            "--v: `{}` is a dynamic model of spatial bodies; its state is (q, q_dot)",
            m.name()
        ))
        .into());
    }
    if args.jacobians {
        return Err(BadInput(format!(
            "--jacobians: dfdx and dfdu of `{}`, a model of spatial bodies evaluated by the recursive algorithms, are not available; --frames --frame-jacobians gives the body frames' Jacobians",
            m.name()
        ))
        .into());
    }
    let at = super::eval_tree::TreePoint {
        q: &args.q,
        qdot: args.qdot.as_deref(),
        u: args.u.as_deref(),
        qddot: args.qddot.as_deref(),
        frames: args.frames,
        frame_jacobians: args.frame_jacobians,
        json: args.json,
    };
    super::eval_tree::run(m, &at, parameters_note(m).into_iter().collect())
}

/// The flags that the model's state does not take, refused naming the flag: `--qdot`
/// without q̇ in the state, `--v` without pseudo-velocities, `--qddot` where τ has no
/// accelerations.
fn refuse_flags(d: &Derivation, args: &EvalArgs) -> Result<(), BadInput> {
    let v_names = |v: &[Symbol]| {
        v.iter()
            .map(Symbol::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    };
    let why = match &d.velocities {
        Velocities::None => {
            "its state is q alone (give its pseudo-velocities v with --u)".to_string()
        }
        Velocities::Coordinates(_) => {
            "its state is (q, q_dot); --v is the reduced state of a nonholonomic dynamic model"
                .to_string()
        }
        Velocities::Pseudo(v) if d.accelerations.is_empty() => format!(
            "its state is (q, v) (give v = ({}) with --v, the accelerations v_dot with --u)",
            v_names(v)
        ),
        Velocities::Pseudo(v) => format!(
            "its state is (q, v) with q_dot = G(q) v: give the pseudo-velocities {} with --v",
            v_names(v)
        ),
    };
    let takes_qdot = matches!(d.velocities, Velocities::Coordinates(_));
    let takes_v = matches!(d.velocities, Velocities::Pseudo(_));
    for (flag, given, takes) in [
        ("qdot", args.qdot.is_some(), takes_qdot),
        ("v", args.v.is_some(), takes_v),
        ("qddot", args.qddot.is_some(), !d.accelerations.is_empty()),
    ] {
        if given && !takes {
            return Err(BadInput(format!(
                "--{flag}: `{}` is a {} model; {why}",
                d.report.model, d.report.kind
            )));
        }
    }
    Ok(())
}

/// The text note `params: a = 1, b = 2` of the model's parameter values, if it has any.
fn parameters_note(m: &kinodyn::model::Model) -> Option<String> {
    let with_params: Vec<String> = m
        .parameters()
        .iter()
        .map(|p| format!("{} = {}", p.name, p.value.text()))
        .collect();
    (!with_params.is_empty()).then(|| format!("params: {}", with_params.join(", ")))
}

/// Parses the vector flag `--flag`, one value per name, into `point`; a note for the
/// text output records the values.
fn bind(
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
