//! `kinodyn simulate MODEL --x0 … [--u EXPR,…] --tf T [--method rk4|dopri5|dop853] …`: the
//! trajectory of a model from an initial state under inputs given as expressions of
//! the time `t`, the state names and the parameters.
//!
//! - A kinematic model's state is q and its inputs are the pseudo-velocities v.
//! - A dynamic model's state is x = (q, q̇), named `q1, …, q1_dot, …`; its energy
//!   E = T + V (J) is recorded as a diagnostic.
//! - Constrained dynamic models are simulated in a `--form` (see [`system::build`]).
//!
//! The run starts at t = 0. Defaults: `--method dopri5` with `--rtol 1e-9 --atol
//! 1e-9` (also the tolerances of `--method dop853`, Dormand–Prince 8(5,3)); without
//! `--u`, u = 0. A run that ends with a status other than `finished`
//! or `event` (a failure, or a budget of `--max-steps` or `--max-samples` reached)
//! writes the trajectory so far (to `--out`, and to stdout with `--json`) and exits
//! with code 1.
//!
//! Before any work, the files are checked ([`crate::files::Paths`]): an output that
//! is an input or another output, or that cannot be written, is bad input.
//!
//! The initial state is checked against the model's constraints before any work
//! ([`kinodyn::constraints::initial_state`]): q₀ against the holonomic constraints
//! (`--holonomic-tolerance`) and, in a state (q, q̇) (`--form multipliers`), q̇₀
//! against A(q₀)ᵀq̇₀ = 0 (`--velocity-tolerance`); a state off them is bad input
//! with the residual.
//!
//! With `--batch N`, N runs draw the `--vary` ranges from `--seed` ([`batch`]);
//! every draw is checked so before the first run.

mod batch;
mod inputs;
mod output;
mod picture;
mod progress;
mod setup;
mod system;

use crate::args::{ModelArgs, numbers};
use crate::files::Paths;
use crate::input::BadInput;
use clap::Args;
use kinodyn::compiled::{Backend, Baumgarte};
use kinodyn::constraints::{
    HOLONOMIC_TOLERANCE, InitialStateCheck, InitialStateError, Tolerances, VELOCITY_TOLERANCE,
};
use kinodyn::model::Model;
use kinodyn::sim::{
    Budget, Dop853Options, Dopri5Options, Method, Options, Output, Status, System, Trajectory,
    simulate,
};
use output::{OutFormat, RunJson};
use setup::{MethodArg, Setup, sim_error, split_state};
use std::cell::Cell;
use std::path::{Path, PathBuf};
use system::FormArg;

/// The default relative and absolute tolerances of `--method dopri5` and `dop853`.
pub const DEFAULT_TOLERANCE: f64 = 1e-9;

/// Arguments of `kinodyn simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// The initial state, one value per state: q for a kinematic model, (q, q_dot)
    /// for a dynamic one (`--x0 0.5,0`). Required, except for a model of spatial
    /// bodies (a URDF robot), which starts at rest at q = 0 without it.
    #[arg(long, value_name = "X0,...", allow_hyphen_values = true)]
    x0: Option<String>,
    /// The inputs, one expression each of t, the state names and the parameters
    /// (`--u "sin(t), -0.5*q_dot"`); for a kinematic model its pseudo-velocities.
    /// Absent: u = 0.
    #[arg(long, value_name = "EXPR,...", allow_hyphen_values = true)]
    u: Option<String>,
    /// A segment of a piecewise input, repeatable: its duration (s) and m
    /// expressions of its own time t (0 at its start) and the states
    /// (`--segment "2: 1, 0" --segment "1: 0, 0.5*t"`); the last goes on past its end.
    #[arg(long, value_name = "DURATION:EXPR,...", allow_hyphen_values = true,
          conflicts_with_all = ["u", "segments", "u_table"])]
    segment: Vec<String>,
    /// Piecewise inputs from FILE.json: `{"segments": [{"inputs": [...], "duration":
    /// T}, ...]}`, as `kinodyn steer --json` prints a plan.
    #[arg(long, value_name = "FILE.json", conflicts_with_all = ["u", "u_table"])]
    segments: Option<PathBuf>,
    /// Sampled inputs from FILE.csv: a header `t,NAME,...` naming the model's
    /// inputs in order, then rows; interpolated linearly (`--hold`: held).
    #[arg(long, value_name = "FILE.csv", conflicts_with = "u")]
    u_table: Option<PathBuf>,
    /// Hold each sample of --u-table until the next (zero-order hold).
    #[arg(long)]
    hold: bool,
    /// The final time (s, > 0); the run starts at t = 0.
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    tf: String,
    /// The integrator.
    #[arg(long, value_enum, default_value_t = MethodArg::Dopri5)]
    method: MethodArg,
    /// Relative tolerance of dopri5 and dop853 (default 1e-9).
    #[arg(long, value_name = "R", allow_hyphen_values = true)]
    rtol: Option<String>,
    /// Absolute tolerance of dopri5 and dop853 (default 1e-9).
    #[arg(long, value_name = "A", allow_hyphen_values = true)]
    atol: Option<String>,
    /// The step of rk4 (needed), or the output spacing of dopri5 and dop853
    /// (absent: their accepted steps) (s).
    #[arg(long, value_name = "H", allow_hyphen_values = true)]
    dt: Option<String>,
    /// How a constrained dynamic model is simulated (default reduced).
    #[arg(long, value_enum)]
    form: Option<FormArg>,
    /// The Baumgarte gains of --form multipliers, `ALPHA` or `ALPHA,BETA` (s⁻¹;
    /// default 10,10; 0 switches the stabilisation off).
    #[arg(long, value_name = "ALPHA[,BETA]", allow_hyphen_values = true)]
    baumgarte: Option<String>,
    /// Drive a constrained dynamic model's reduced form by its pseudo-accelerations
    /// a = v_dot (the inputs `<v>_dot`), realised by u = B⁻¹(M a + b).
    #[arg(long)]
    pseudo_accelerations: bool,
    /// Write the trajectory to FILE: CSV for `.csv`, JSON for `.json`.
    #[arg(long, value_name = "FILE.csv|FILE.json")]
    out: Option<PathBuf>,
    /// Draw the run into FILE.svg: the states and inputs over time, and for a
    /// vehicle (states x, y, theta) its path in the plane and its motion in
    /// configuration space.
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<PathBuf>,
    /// Run N simulations, drawing the `--vary` ranges.
    #[arg(long, value_name = "N")]
    batch: Option<usize>,
    /// The seed of a batch's draws (default 0).
    #[arg(long, value_name = "S")]
    seed: Option<u64>,
    /// A range a batch draws uniformly: a state (its initial value) or a
    /// parameter, `--vary theta=-0.5..0.5`; repeatable.
    #[arg(long, value_name = "NAME=LO..HI", allow_hyphen_values = true)]
    vary: Vec<String>,
    /// The most steps (accepted and rejected) a run may take; a run that needs
    /// more ends with the status `step_budget`.
    #[arg(long, value_name = "N", default_value_t = Budget::DEFAULT_LIMIT as u64)]
    max_steps: u64,
    /// The most samples a run may record (the initial one included); a run that
    /// would record more ends with the status `sample_budget`.
    #[arg(long, value_name = "N", default_value_t = Budget::DEFAULT_LIMIT)]
    max_samples: usize,
    /// The relative tolerance τ of the initial configuration on the holonomic
    /// constraints: |hᵢ(q₀)| ≤ τ · max(1, Σ|terms of hᵢ at q₀|).
    #[arg(long, value_name = "TOL", default_value_t = HOLONOMIC_TOLERANCE,
          allow_hyphen_values = true)]
    holonomic_tolerance: f64,
    /// The relative tolerance τ of the initial velocities of a state (q, q_dot)
    /// (--form multipliers) on the constraints A(q)ᵀq̇ = 0:
    /// |aᵢ(q₀)ᵀq̇₀| ≤ τ · max(1, Σⱼ|aᵢⱼ(q₀) q̇₀ⱼ|).
    #[arg(long, value_name = "TOL", default_value_t = VELOCITY_TOLERANCE,
          allow_hyphen_values = true)]
    velocity_tolerance: f64,
    /// Evaluate the model by the tape interpreter instead of machine code compiled
    /// at run time (the results are the same bit for bit).
    #[arg(long)]
    no_jit: bool,
    /// Print one JSON object instead of plain text.
    #[arg(long)]
    json: bool,
}

/// The files of the command: the model file (when MODEL is a path), `--u-table` and
/// `--segments` read; `--out` and `--plot` written.
fn paths(args: &SimulateArgs) -> Paths {
    let mut paths = Paths::new();
    let model = Path::new(&args.model.model);
    if model.is_file() {
        paths.input("MODEL", model);
    }
    for (flag, file) in [("--u-table", &args.u_table), ("--segments", &args.segments)] {
        if let Some(f) = file {
            paths.input(flag, f);
        }
    }
    for (flag, file) in [("--out", &args.out), ("--plot", &args.plot)] {
        if let Some(f) = file {
            paths.output(flag, f);
        }
    }
    paths
}

/// The backend of `--no-jit`: the interpreter, else machine code.
pub fn backend(no_jit: bool) -> Backend {
    if no_jit {
        Backend::Interpreter
    } else {
        Backend::Jit
    }
}

/// Runs `kinodyn simulate`.
pub fn run(args: SimulateArgs) -> anyhow::Result<()> {
    let out = args.out.as_deref().map(OutFormat::of).transpose()?;
    paths(&args).check()?;
    let loaded = args.model.load()?;
    let model = loaded.model;
    let spec = batch::spec(args.batch, args.seed, &args.vary)?;
    if let (Some(plot), Some(_)) = (&args.plot, &spec) {
        return Err(BadInput(format!(
            "--plot {}: draws a single run; for a batch, write the runs with --out and \
             draw one with `kinodyn plot`",
            plot.display()
        ))
        .into());
    }
    let varied = spec
        .as_ref()
        .map(|s| batch::varied_parameters(s, &model))
        .unwrap_or_default();
    let baumgarte = args.baumgarte.as_deref().map(baumgarte_gains).transpose()?;
    let family = system::build(
        &model,
        &args.model.model,
        args.form,
        baumgarte,
        args.pseudo_accelerations,
        !varied.is_empty(),
        backend(args.no_jit),
    )?;
    let states = family.nominal().state_names();
    let inputs = family.nominal().input_names();
    let x0 = match &args.x0 {
        Some(x0) => numbers("x0", x0, &states)?,
        None if model.is_spatial() => vec![0.0; states.len()],
        None => {
            return Err(BadInput(format!(
                "--x0 is required: the initial state of `{}`, one value per state ({})",
                model.name(),
                states.join(", ")
            ))
            .into());
        }
    };
    let check = initial_state_check(&model, &args)?;
    if let Some((q, qdot)) = split_state(&model, &states, family.nominal(), &x0) {
        let none: &[(&str, f64)] = &[];
        check.check(&q, qdot, none).map_err(|e| {
            BadInput(format!(
                "--x0 {}: {e}; {}",
                args.x0.as_deref().unwrap_or("(zero)"),
                match &e {
                    InitialStateError::Holonomic(_) =>
                        "start on the constraint surface, or raise --holonomic-tolerance",
                    InitialStateError::Velocity(_) =>
                        "start with A(q)ᵀq̇ = 0 (q̇ = G(q)v for some v), or raise \
                         --velocity-tolerance",
                }
            ))
        })?;
    }
    let sources = inputs::Sources {
        u: args.u.as_deref(),
        segments: &args.segment,
        segments_file: args.segments.as_deref(),
        table: args.u_table.as_deref(),
        hold: args.hold,
        max_bytes: crate::bounds::max_data_bytes(),
    };
    let input = inputs::signal(sources, &inputs, &states, &model, &varied)?;
    let opts = options(&args)?;
    let setup = Setup {
        model,
        family,
        check,
        states,
        inputs,
        x0,
        input,
        opts,
        method: args.method,
    };
    match spec {
        Some(spec) => batch::run(&setup, &spec, out, args.out.as_deref(), args.json),
        None => single(
            &setup,
            out,
            args.out.as_deref(),
            args.plot.as_deref(),
            args.json,
        ),
    }
}

/// One run: the trajectory to `--out`, the summary (or the JSON) on stdout.
fn single(
    s: &Setup,
    out: Option<OutFormat>,
    path: Option<&std::path::Path>,
    plot: Option<&std::path::Path>,
    json: bool,
) -> anyhow::Result<()> {
    let bar = progress::Progress::new(progress::PER_MILLE, "simulate");
    let tracked = progress::Tracked {
        system: s.family.nominal(),
        progress: &bar,
        t0: s.opts.t0,
        tf: s.opts.tf,
        last: Cell::new(0),
    };
    let mut input = s.input.clone();
    let traj = simulate(&tracked, &mut input, &s.x0, &s.opts).map_err(sim_error);
    bar.finish();
    let traj = traj?;
    if let (Some(format), Some(path)) = (out, path) {
        output::write_run(path, format, &traj, s)?;
    }
    let drawing = match plot {
        Some(file) => Some(picture::draw(file, &s.model, &traj, &s.states, &s.inputs)?),
        None => None,
    };
    if json {
        let mut j = RunJson::new(&traj, &s.names(), None);
        if let (Some(file), Some(d)) = (plot, &drawing) {
            j.plot = Some(
                serde_json::json!({"file": file.display().to_string(), "pictures": d.pictures}),
            );
        }
        crate::stdout::print_with(|w| {
            output::write_json(w, &j)?;
            w.write_all(b"\n")
        })?;
    } else {
        let mut text = output::run_text(&traj, s);
        if let (Some(file), Some(d)) = (plot, &drawing) {
            text.push_str(&crate::cmd::plot::summary(
                &file.display().to_string(),
                &d.pictures,
            ));
            text.push('\n');
        }
        output::print(&text)?;
    }
    if traj.status.is_success() {
        Ok(())
    } else {
        Err(anyhow::anyhow!("{}", ended(&traj, &s.opts)))
    }
}

/// Why a run that did not succeed ended: its status and time, and the flag that
/// raises a budget it reached.
fn ended(traj: &Trajectory, opts: &Options) -> String {
    let t = traj.last().map_or(opts.t0, |(t, _)| t);
    let budget = match traj.status {
        Status::StepBudget => format!(
            " (it took the {} steps of --max-steps; raise it to go on)",
            opts.budget.max_steps
        ),
        Status::SampleBudget => format!(
            " (it recorded the {} samples of --max-samples; raise it, or give a larger --dt)",
            opts.budget.max_samples
        ),
        Status::NonFinite => " (a value became NaN or infinite after it)".to_string(),
        _ => String::new(),
    };
    format!(
        "the run ended with status `{}` at t = {t} s{budget}; the trajectory up to there is \
         written",
        traj.status
    )
}

/// The check of the initial states against the model's constraints, within
/// `--holonomic-tolerance` and `--velocity-tolerance` (finite, ≥ 0).
fn initial_state_check(model: &Model, args: &SimulateArgs) -> Result<InitialStateCheck, BadInput> {
    for (flag, tolerance) in [
        ("holonomic-tolerance", args.holonomic_tolerance),
        ("velocity-tolerance", args.velocity_tolerance),
    ] {
        if !(tolerance.is_finite() && tolerance >= 0.0) {
            return Err(BadInput(format!(
                "--{flag} {tolerance}: must be a finite number, 0 or more"
            )));
        }
    }
    let tolerances = Tolerances {
        holonomic: args.holonomic_tolerance,
        velocity: args.velocity_tolerance,
    };
    Ok(InitialStateCheck::new(model, tolerances))
}

/// The one number of the flag `--flag`.
fn scalar(flag: &str, text: &str) -> Result<f64, BadInput> {
    Ok(numbers(flag, text, &[flag.to_string()])?[0])
}

/// The number of `--flag`, which must be > 0.
fn positive(flag: &str, text: &str, what: &str) -> Result<f64, BadInput> {
    let v = scalar(flag, text)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(BadInput(format!("--{flag} {text}: {what} must be > 0")))
    }
}

/// The samples of a grid of spacing `dt` over [0, `tf`]: the grid times before
/// t_f (within 10⁻⁹·dt), and t_f.
fn grid_samples(tf: f64, dt: f64) -> f64 {
    (tf / dt - 1e-9).ceil().max(1.0) + 1.0
}

/// A run whose grid asks for more than its budget, refused before it starts:
/// rk4's steps over `--max-steps`, its samples (or dopri5's and dop853's at the
/// spacing `--dt`) over `--max-samples`.
fn check_grid(method: MethodArg, tf: f64, dt: f64, text: &str, b: &Budget) -> Result<(), BadInput> {
    let samples = grid_samples(tf, dt);
    let what = if method == MethodArg::Rk4 {
        "steps"
    } else {
        "samples"
    };
    let over = |flag: &str, limit: f64| {
        BadInput(format!(
            "--dt {text}: tf/dt = {:.3e} {what}, more than the {limit:e} a run may take \
             (--{flag}); give a larger --dt, or raise --{flag}",
            tf / dt
        ))
    };
    if method == MethodArg::Rk4 && samples - 1.0 > b.max_steps as f64 {
        return Err(over("max-steps", b.max_steps as f64));
    }
    if samples > b.max_samples as f64 {
        return Err(over("max-samples", b.max_samples as f64));
    }
    Ok(())
}

/// The time span, method and output from `--tf`, `--method`, `--rtol`, `--atol`,
/// `--dt`.
fn options(args: &SimulateArgs) -> Result<Options, BadInput> {
    let tf = positive("tf", &args.tf, "the final time (the run starts at t = 0)")?;
    let dt = args
        .dt
        .as_deref()
        .map(|s| positive("dt", s, "the step"))
        .transpose()?;
    let tolerance = |flag: &str, given: &Option<String>| -> Result<f64, BadInput> {
        match given {
            None => Ok(DEFAULT_TOLERANCE),
            Some(_) if args.method == MethodArg::Rk4 => Err(BadInput(format!(
                "--{flag}: rk4 takes a fixed step (--dt) and no tolerance; use --method dopri5 \
                 or dop853"
            ))),
            Some(s) => positive(flag, s, "the tolerance"),
        }
    };
    let (rtol, atol) = (
        tolerance("rtol", &args.rtol)?,
        tolerance("atol", &args.atol)?,
    );
    if args.max_steps == 0 {
        return Err(BadInput(
            "--max-steps 0: a run needs at least 1 step".to_string(),
        ));
    }
    if args.max_samples == 0 {
        return Err(BadInput(
            "--max-samples 0: a run records at least its initial sample".to_string(),
        ));
    }
    let budget = Budget {
        max_steps: args.max_steps,
        max_samples: args.max_samples,
    };
    if let (Some(dt), Some(text)) = (dt, &args.dt) {
        check_grid(args.method, tf, dt, text, &budget)?;
    }
    let opts = match args.method {
        MethodArg::Rk4 => {
            let dt = dt.ok_or_else(|| {
                BadInput("--dt: --method rk4 needs its step, e.g. --dt 0.01".to_string())
            })?;
            Options::new(0.0, tf, Method::Rk4 { dt })
        }
        adaptive => {
            let method = match adaptive {
                MethodArg::Dop853 => Method::Dop853(Dop853Options {
                    rtol,
                    atol,
                    ..Dop853Options::default()
                }),
                _ => Method::Dopri5(Dopri5Options {
                    rtol,
                    atol,
                    ..Dopri5Options::default()
                }),
            };
            let opts = Options::new(0.0, tf, method);
            match dt {
                Some(dt) => opts.with_output(Output::Every(dt)),
                None => opts,
            }
        }
    };
    Ok(opts.with_budget(budget))
}

/// `--baumgarte ALPHA[,BETA]`: α and β (s⁻¹), finite and ≥ 0; β defaults to α.
fn baumgarte_gains(text: &str) -> Result<Baumgarte, BadInput> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let gain = |s: &str| -> Result<f64, BadInput> {
        match s.parse::<f64>() {
            Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
            _ => Err(BadInput(format!(
                "--baumgarte {text}: `{s}` is not a gain; give ALPHA or ALPHA,BETA, \
                 numbers >= 0 (1/s)"
            ))),
        }
    };
    match parts.as_slice() {
        [a] => Ok(Baumgarte::critical(gain(a)?)),
        [a, b] => Ok(Baumgarte {
            alpha: gain(a)?,
            beta: gain(b)?,
        }),
        _ => Err(BadInput(format!(
            "--baumgarte {text}: give ALPHA or ALPHA,BETA (1/s)"
        ))),
    }
}
