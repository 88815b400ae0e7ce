//! The `kinodyn` command-line tool: thin glue over the kinodyn library.
//!
//! Each subcommand lives in its own module under [`cmd`]; this file only parses the
//! command line, dispatches, and turns errors into exit codes:
//!
//! - 0 on success;
//! - 2 on bad user input (a malformed expression, an unknown flag, a missing argument),
//!   as clap does for usage errors;
//! - 1 on any other failure.

mod cmd;
mod input;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Derive, analyse, simulate and steer models of robotic mechanical systems.
#[derive(Debug, Parser)]
#[command(name = "kinodyn", version, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The subcommands of `kinodyn`.
#[derive(Debug, Subcommand)]
enum Command {
    /// Work with a single expression: simplify, differentiate, print as LaTeX, evaluate.
    Expr(cmd::expr::ExprArgs),
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Expr(args) => cmd::expr::run(args),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            if err.downcast_ref::<input::BadInput>().is_some() {
                ExitCode::from(2)
            } else {
                ExitCode::FAILURE
            }
        }
    }
}
