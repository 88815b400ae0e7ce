//! `kinodyn derive MODEL [--format text|latex|json|rust|c]`: the model's symbolic
//! objects (see [`crate::report`] for the keys) as text laid out for a person, a LaTeX
//! block, JSON (with `kind`, `state` and `inputs`; values are expression strings), or
//! Rust or C functions. Parameters given with `--param` are substituted; the others
//! stay symbols (in code, they are read from `x` after the state and inputs).
//!
//! A dynamic model's f and g are printed factored, f = (q̇, −M⁻¹b), g = (0, M⁻¹B)
//! (see [`crate::factored`]); `--explicit-inverse` writes M⁻¹ out (n ≤ 3). Its code
//! adds the derivatives of M, b and B that ∂ẋ/∂x needs ([`crate::dynamic_code`]) and
//! `xdot_cholesky`, ẋ by an unrolled Cholesky solve ([`crate::xdot_code`];
//! `--fold-parameters` folds the parameter values in).

use crate::args::ModelArgs;
use crate::derivation::derive;
use crate::factored;
use crate::report::{self, Language};
use crate::xdot_code::xdot_code;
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
    /// Dynamic models with n <= 3: also f and g (and xdot, with `--jacobians` dfdx and
    /// dfdu) with M(q)^-1 written out symbolically, adj(M)/det(M) in normal form.
    #[arg(long)]
    explicit_inverse: bool,
    /// With --format rust|c: fold every parameter value (default or --param) into the
    /// generated xdot_cholesky function as a constant instead of reading `p`.
    #[arg(long)]
    fold_parameters: bool,
}

/// Runs `kinodyn derive`.
pub fn run(args: DeriveArgs) -> anyhow::Result<()> {
    let loaded = args.model.load()?;
    let mut d = derive(&loaded, args.jacobians)?;
    let format = if args.json { Format::Json } else { args.format };
    let dynamic = factored::prepare(&mut d, &loaded, args.explicit_inverse, args.jacobians)?;
    if args.fold_parameters && !matches!(format, Format::Rust | Format::C) {
        anyhow::bail!(crate::input::BadInput(
            "--fold-parameters: applies to --format rust|c only".to_string()
        ));
    }
    let out = match format {
        Format::Text => report::text(&d.report) + &dynamic.text(),
        Format::Latex => report::latex(&d.report) + &dynamic.latex(),
        Format::Json => format!("{}\n", dynamic.json(report::json(&d.report, true))),
        Format::Rust => {
            report::code(&d.report, Language::Rust, &d.parameters, &d.accelerations)?
                + &dynamic.code(&d, true)?
                + &xdot_code(&d, &loaded, true, args.fold_parameters)?
        }
        Format::C => {
            report::code(&d.report, Language::C, &d.parameters, &d.accelerations)?
                + &dynamic.code(&d, false)?
                + &xdot_code(&d, &loaded, false, args.fold_parameters)?
        }
    };
    crate::stdout::print(&out)
}
