//! `kinodyn derive MODEL [--format text|latex|json|rust|c]`: the model's symbolic
//! objects (see [`crate::report`] for the keys) as text laid out for a person, a LaTeX
//! block, JSON (with `kind`, `state` and `inputs`; values are expression strings), or
//! Rust or C functions. Parameters given with `--param` are substituted; the others
//! stay symbols (in code, they are read from `x` after the state and inputs).

use crate::args::ModelArgs;
use crate::derivation::derive;
use crate::report::{self, Language};
use clap::{Args, ValueEnum};

/// How `derive` prints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Named matrices with aligned columns.
    Text,
    /// One `\begin{aligned}` display block (needs amsmath).
    Latex,
    /// One JSON object.
    Json,
    /// One Rust function per object.
    Rust,
    /// One C function per object.
    C,
}

/// Arguments of `kinodyn derive`.
#[derive(Debug, Args)]
pub struct DeriveArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// The output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// Also the Jacobians dfdx = ∂ẋ/∂x and dfdu = ∂ẋ/∂u.
    #[arg(long)]
    jacobians: bool,
    /// The same as `--format json`.
    #[arg(long)]
    json: bool,
}

/// Runs `kinodyn derive`.
pub fn run(args: DeriveArgs) -> anyhow::Result<()> {
    let loaded = args.model.load()?;
    let d = derive(&loaded, args.jacobians)?;
    let format = if args.json { Format::Json } else { args.format };
    let out = match format {
        Format::Text => report::text(&d.report),
        Format::Latex => report::latex(&d.report),
        Format::Json => format!("{}\n", report::json(&d.report, true)),
        Format::Rust => report::code(&d.report, Language::Rust, &d.parameters, &d.accelerations)?,
        Format::C => report::code(&d.report, Language::C, &d.parameters, &d.accelerations)?,
    };
    print!("{out}");
    Ok(())
}
