//! The `kinodyn` command-line tool: thin glue over the kinodyn library.
//!
//! Each subcommand lives in its own module under [`cmd`]; this file only parses the
//! command line, dispatches, and turns errors into exit codes:
//!
//! - 0 on success;
//! - 2 on bad user input (a malformed expression, an unknown flag, a missing argument,
//!   a bad model file, an input over a resource bound of [`bounds`]), as clap does
//!   for usage errors; a model file's mistake is shown
//!   with miette's graphical report: the file, line and column, and the line with the
//!   mistake underlined and labelled;
//! - 1 on any other failure.
//!
//! Results go to stdout only through [`stdout`], which ends quietly on a closed
//! pipe (`print!` would panic there): `print_stdout` warns on any other use.

#![warn(clippy::print_stdout)]

mod args;
mod bounds;
mod cmd;
mod files;
mod input;
mod plot_units;
mod report;
mod stdout;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Derive, analyse, simulate and steer models of robotic mechanical systems.
#[derive(Debug, Parser)]
#[command(name = "kinodyn", version, propagate_version = true)]
struct Cli {
    #[command(flatten)]
    bounds: bounds::BoundArgs,
    #[command(subcommand)]
    command: Command,
}

/// The subcommands of `kinodyn`.
#[derive(Debug, Subcommand)]
enum Command {
    /// The built-in models, one a line: name and title.
    Models(cmd::models::ModelsArgs),
    /// Print a model file (a built-in model's name, or a path).
    Show(cmd::show::ShowArgs),
    /// Derive a model's objects: G, f, g, xdot for a kinematic model; M, b, B, C,
    /// gravity, tau for a dynamic one.
    Derive(cmd::derive::DeriveArgs),
    /// Analyse a model: constraints, nonholonomy, controllability, accessibility and
    /// the linearisation at a point.
    Analyze(cmd::analyze::AnalyzeArgs),
    /// Evaluate a model's objects at a point.
    Eval(cmd::eval::EvalArgs),
    /// Write a URDF robot as a model file with spatial bodies.
    Import(cmd::import::ImportArgs),
    /// Work with a single expression: simplify, differentiate, print as LaTeX, evaluate.
    Expr(cmd::expr::ExprArgs),
    /// Simulate a model from an initial state under given inputs: the trajectory,
    /// how the run ended, the energy drift; batches of runs with drawn initial states
    /// or parameters.
    Simulate(Box<cmd::simulate::SimulateArgs>),
    /// Steer a vehicle from one pose to another: the plan's segments, the pose it
    /// reaches and the error.
    Steer(cmd::steer::SteerArgs),
    /// Draw a saved trajectory (CSV) as SVG: the path in the plane, the configuration
    /// space (x, y, theta) in 3-D, and time series.
    Plot(cmd::plot::PlotArgs),
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Models(args) => cmd::models::run(args),
        Command::Show(args) => cmd::show::run(args),
        Command::Derive(args) => cmd::derive::run(args),
        Command::Eval(args) => cmd::eval::run(args),
        Command::Import(args) => cmd::import::run(args),
        Command::Analyze(args) => cmd::analyze::run(args),
        Command::Expr(args) => cmd::expr::run(args),
        Command::Simulate(args) => cmd::simulate::run(*args),
        Command::Steer(args) => cmd::steer::run(args),
        Command::Plot(args) => cmd::plot::run(args),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    bounds::set(cli.bounds.clone());
    // A size limit hit where no library call checked for it still ends the command
    // as bad input, never with a result computed past the limit.
    let result = kinodyn_sym::checked(|| run(cli)).unwrap_or_else(|e| Err(e.into()));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            let limit = bounds::size_limit(&err);
            if let Some(e) = err.downcast_ref::<kinodyn::model::ModelError>() {
                eprintln!("{}", model_error_report(e));
                if e.kind() == kinodyn::model::ErrorKind::TooLarge {
                    // The file's length, or an expression over a limit of the normal form.
                    let flag = limit.map_or("--max-file-bytes BYTES".to_string(), |k| {
                        format!("{} N", bounds::limit_flag(k))
                    });
                    eprintln!("  help: raise the limit with {flag}");
                }
                return ExitCode::from(2);
            }
            match limit {
                Some(k) => eprintln!("error: {err:#}; raise it with {} N", bounds::limit_flag(k)),
                None => eprintln!("error: {err:#}"),
            }
            if err.downcast_ref::<input::BadInput>().is_some() || limit.is_some() {
                ExitCode::from(2)
            } else {
                ExitCode::FAILURE
            }
        }
    }
}

/// A model file's error as miette's graphical report: `origin:line:column: message`,
/// then the offending line with the span underlined and labelled. Colours only when
/// stderr is a terminal that supports them; no terminal hyperlinks.
fn model_error_report(e: &kinodyn::model::ModelError) -> String {
    let handler = miette::MietteHandlerOpts::new()
        .terminal_links(false)
        .force_graphical(true)
        .context_lines(1)
        .build();
    format!("{:?}", Graphical(e, &handler))
}

/// A diagnostic rendered by a miette handler through `Debug`.
struct Graphical<'a>(&'a dyn miette::Diagnostic, &'a miette::MietteHandler);

impl std::fmt::Debug for Graphical<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        miette::ReportHandler::debug(self.1, self.0, f)
    }
}
