//! `kinodyn derive MODEL [--format text|latex|json|rust|c|c-header]`: the model's
//! symbolic objects (see [`crate::report`] for the keys) as text laid out for a
//! person, a LaTeX block, JSON (with `kind`, `state` and `inputs`; values are
//! expression strings), Rust or C functions, or the C header declaring those
//! functions. Parameters given with `--param` are substituted; the others stay
//! symbols (in code, they are read from `x` after the state and inputs).
//!
//! The objects are `kinodyn::derive`'s. A dynamic model's f and g are printed
//! factored, f = (q̇, −M⁻¹b), g = (0, M⁻¹B) (see [`crate::report::Factored`]);
//! `--explicit-inverse` writes M⁻¹ out (n ≤ 3). Its code adds the functions of
//! [`kinodyn::codegen::derivation`]: a dynamic model's derivatives of M, b and B that
//! ∂ẋ/∂x needs and `xdot_cholesky`, ẋ by an unrolled Cholesky solve, or a kinematic
//! model's `xdot_kinematic` (`--fold-parameters` folds the parameter values into ẋ;
//! without it the `--param` values are substituted and the other parameters are read
//! from `p`). Every generated function's
//! name starts with the model's prefix (`--prefix`, else
//! [`kinodyn::codegen::names::function_prefix`] of the model's name).

use crate::args::ModelArgs;
use crate::input::BadInput;
use crate::report::{self, Factored, Language};
use clap::{Args, ValueEnum};
use kinodyn::codegen::Target;
use kinodyn::codegen::derivation::{derivative_functions, xdot_functions};
use kinodyn::codegen::names::function_prefix;
use kinodyn_sym::Symbol;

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
    /// The C header declaring the functions of `--format c`.
    CHeader,
}

impl Format {
    /// Is this a format of generated code?
    fn is_code(self) -> bool {
        matches!(self, Format::Rust | Format::C | Format::CHeader)
    }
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
    /// With --format rust|c|c-header: fold every parameter value (default or --param)
    /// into the generated xdot_cholesky function as a constant instead of reading `p`.
    #[arg(long)]
    fold_parameters: bool,
    /// With --format rust|c|c-header: the prefix of every generated function's name
    /// (PREFIX_mass_matrix, ...): an ASCII letter, then letters, digits and single `_`s,
    /// not ending in `_`. Default: the model's name, each run of other characters than
    /// letters and digits replaced by `_`.
    #[arg(long, value_name = "PREFIX")]
    prefix: Option<String>,
}

/// Is `p` a prefix that `--prefix` accepts: an ASCII letter, then letters, digits and
/// `_`, with no `__` and no final `_`? Then `{p}_{function}` is a function name of
/// both languages ([`kinodyn_sym::print::is_function_name`]).
fn valid_prefix(p: &str) -> bool {
    let mut cs = p.chars();
    cs.next().is_some_and(|c| c.is_ascii_alphabetic())
        && cs.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !p.contains("__")
        && !p.ends_with('_')
}

/// Runs `kinodyn derive`.
pub fn run(args: DeriveArgs) -> anyhow::Result<()> {
    let format = if args.json { Format::Json } else { args.format };
    if args.fold_parameters && !format.is_code() {
        anyhow::bail!(BadInput(
            "--fold-parameters: applies to --format rust|c|c-header only".to_string()
        ));
    }
    if let Some(p) = &args.prefix {
        if !format.is_code() {
            anyhow::bail!(BadInput(
                "--prefix: applies to --format rust|c|c-header only".to_string()
            ));
        }
        if !valid_prefix(p) {
            anyhow::bail!(BadInput(format!(
                "--prefix: `{p}` is not a prefix: an ASCII letter, then letters, digits and single `_`s, not ending in `_`"
            )));
        }
    }
    let loaded = args.model.load()?;
    let d = loaded.derive(args.jacobians, args.explicit_inverse)?;
    let factored = d.factored.as_ref().map(Factored::of);
    let prefix = args
        .prefix
        .clone()
        .unwrap_or_else(|| function_prefix(loaded.model.name()));
    let code = |lang: Language| -> anyhow::Result<String> {
        let target = if lang == Language::Rust {
            Target::Rust
        } else {
            Target::C
        };
        Ok(report::code(
            &d.report,
            lang,
            &names(&d.parameters),
            &names(&d.accelerations),
            &prefix,
        )? + &derivative_functions(&d, target, &prefix)?
            + &xdot_functions(&d, &loaded.model, target, args.fold_parameters, &prefix)?)
    };
    let out = match format {
        Format::Text => {
            report::text(&d.report) + &factored.as_ref().map_or(String::new(), Factored::text)
        }
        Format::Latex => {
            report::latex(&d.report) + &factored.as_ref().map_or(String::new(), Factored::latex)
        }
        Format::Json => {
            let mut j = report::json(&d.report, true);
            if let Some(f) = &factored {
                j["control_form"] = f.json();
            }
            format!("{j}\n")
        }
        Format::Rust => code(Language::Rust)?,
        Format::C => report::c_file(&code(Language::C)?),
        Format::CHeader => {
            report::c_header(&d.report.model, d.report.kind, &prefix, &code(Language::C)?)
        }
    };
    crate::stdout::print(&out)
}

/// The names of `symbols`.
fn names(symbols: &[Symbol]) -> Vec<String> {
    symbols.iter().map(Symbol::to_string).collect()
}
