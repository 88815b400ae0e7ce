//! The arguments shared by the commands that load a model: MODEL, `--variant`,
//! `--param`, and the comma-separated vector flags (`--q -1.2,pi/2`).
//!
//! Lists are split at commas outside parentheses, so `--u "atan2(1, 2), 0"` is two
//! entries. Numbers are constant expressions (`-1.5`, `pi/2`, `sqrt(2)`). Every failure
//! is a [`BadInput`] whose message starts with the flag it is about.

use crate::input::{self, BadInput, Binding};
use clap::Args;
use kinodyn::derive::{Derivation, DeriveError, DeriveOptions, derive};
use kinodyn::model::{ErrorKind, Model};
use kinodyn_sym::Expr;

/// MODEL, `--variant NAME` and `--param NAME=VALUE`.
#[derive(Debug, Args)]
pub struct ModelArgs {
    /// A built-in model's name (see `kinodyn models`) or the path to a model file.
    #[arg(value_name = "MODEL")]
    pub model: String,
    /// Merge the model file's variant `[variants.NAME]` into it.
    #[arg(long, value_name = "NAME")]
    pub variant: Option<String>,
    /// Override parameters: `--param l1=1.5`, repeatable, or a list `--param l1=1,m1=2`.
    /// Values are numbers or constant expressions (`pi/2`).
    #[arg(long = "param", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    pub params: Vec<String>,
}

/// A model as the command line asks for it: the variant merged in and the parameter
/// overrides applied, with the overrides also kept as expressions.
#[derive(Debug, Clone)]
pub struct LoadedModel {
    /// The model, with the variant and parameter values applied.
    pub model: Model,
    /// The parameters given by `--param`, each with its value as written (`pi/2`).
    pub overrides: Vec<Binding>,
}

impl ModelArgs {
    /// Loads MODEL, merges `--variant`, applies `--param`.
    ///
    /// A bad model file is a [`kinodyn::model::ModelError`] (rendered with its line and
    /// column by `main`); an unknown variant or parameter is a [`BadInput`] naming the
    /// flag.
    pub fn load(&self) -> anyhow::Result<LoadedModel> {
        let overrides = self.overrides()?;
        let mut model = Model::load_bounded(&self.model, crate::bounds::max_file_bytes())?;
        if let Some(v) = &self.variant {
            model = model.with_variant(v).map_err(|e| match e.kind() {
                ErrorKind::UnknownVariant => {
                    anyhow::Error::new(BadInput(format!("--variant {v}: {}", e.message())))
                }
                _ => anyhow::Error::new(e),
            })?;
        }
        let mut values = Vec::with_capacity(overrides.len());
        for b in &overrides {
            let v = input::constant(b).map_err(|e| BadInput(format!("--param: {e}")))?;
            values.push((b.name.name(), v));
        }
        let pairs: Vec<(&str, f64)> = values.iter().map(|(n, v)| (&**n, *v)).collect();
        let model = model.with_params(&pairs).map_err(|e| match e.kind() {
            ErrorKind::UnknownParameter | ErrorKind::Value => {
                anyhow::Error::new(BadInput(format!("--param: {}", e.message())))
            }
            _ => anyhow::Error::new(e),
        })?;
        Ok(LoadedModel { model, overrides })
    }

    /// The `--param` bindings, every list split; a name given twice is an error.
    fn overrides(&self) -> Result<Vec<Binding>, BadInput> {
        let items: Vec<String> = self
            .params
            .iter()
            .flat_map(|p| split_list(p).into_iter().map(|(_, s)| s.trim().to_string()))
            .collect();
        input::bindings(&items).map_err(|e| BadInput(format!("--param: {e}")))
    }
}

impl LoadedModel {
    /// The model's objects (`kinodyn::derive`), the `--param` values bound as written;
    /// with `jacobians`, ∂ẋ/∂x and ∂ẋ/∂u; with `explicit_inverse`, M⁻¹ written out.
    /// A refusal of the explicit inverse names `--explicit-inverse` (bad input).
    pub fn derive(&self, jacobians: bool, explicit_inverse: bool) -> anyhow::Result<Derivation> {
        if self.model.is_spatial() {
            return Err(BadInput(format!(
                "MODEL `{}`: its bodies are spatial bodies of a kinematic tree, evaluated numerically by the recursive algorithms (RNEA, CRBA, ABA); there are no symbolic objects to derive or analyse (`kinodyn eval` and `kinodyn simulate` take it)",
                self.model.name()
            ))
            .into());
        }
        let options = DeriveOptions {
            overrides: self
                .overrides
                .iter()
                .map(|b| (b.name, b.value.clone()))
                .collect(),
            jacobians,
            explicit_inverse,
        };
        derive(&self.model, &options).map_err(|e| match e {
            DeriveError::WrongKind(_) | DeriveError::InverseTooLarge { .. } if explicit_inverse => {
                anyhow::Error::new(BadInput(format!("--explicit-inverse: {e}")))
            }
            DeriveError::NotAParameter { .. } | DeriveError::NotANumber { .. } => {
                anyhow::Error::new(BadInput(format!("--param: {e}")))
            }
            e => anyhow::Error::new(e),
        })
    }
}

/// Splits `s` at the commas outside parentheses: each piece with its character offset
/// in `s`. An empty `s` is one empty piece.
pub fn split_list(s: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let (mut depth, mut start, mut start_chars) = (0i64, 0usize, 0usize);
    for (chars, (i, c)) in s.char_indices().enumerate() {
        match c {
            '(' => depth += 1,
            ')' => depth -= 1,
            ',' if depth <= 0 => {
                out.push((start_chars, &s[start..i]));
                start = i + 1;
                start_chars = chars + 1;
            }
            _ => {}
        }
    }
    out.push((start_chars, &s[start..]));
    out
}

/// The expressions of the list flag `--flag`: one per comma-separated piece.
pub fn expressions(flag: &str, s: &str) -> Result<Vec<Expr>, BadInput> {
    split_list(s)
        .into_iter()
        .enumerate()
        .map(|(i, (offset, piece))| {
            if piece.trim().is_empty() {
                let list = if s.trim().is_empty() {
                    " (an empty list)".to_string()
                } else {
                    format!(" {s}")
                };
                return Err(BadInput(format!(
                    "--{flag}{list}: entry {} is empty",
                    i + 1
                )));
            }
            kinodyn_sym::parse(piece).map_err(|e| {
                let column = offset + e.column;
                let shown: String = s
                    .chars()
                    .map(|c| if c.is_whitespace() { ' ' } else { c })
                    .collect();
                BadInput(format!(
                    "--{flag}: entry {} `{}`: column {column}: {}\n  {shown}\n  {}^",
                    i + 1,
                    piece.trim(),
                    e.message,
                    " ".repeat(column - 1)
                ))
            })
        })
        .collect()
}

/// The numbers of the vector flag `--flag`, which must have one entry per name of
/// `names` (the names are shown when the length is wrong).
pub fn numbers(flag: &str, s: &str, names: &[String]) -> Result<Vec<f64>, BadInput> {
    let exprs = expressions(flag, s)?;
    if exprs.len() != names.len() {
        return Err(BadInput(format!(
            "--{flag} {s}: expected {} values ({}), got {}",
            names.len(),
            names.join(", "),
            exprs.len()
        )));
    }
    let pieces = split_list(s);
    exprs
        .iter()
        .zip(names)
        .zip(&pieces)
        .map(|((e, name), (_, piece))| {
            let piece = piece.trim();
            let v = kinodyn_sym::eval(e, &[]).map_err(|u| {
                BadInput(format!(
                    "--{flag}: the value for `{name}` must be a number or an expression of numbers, but `{piece}` has the symbol `{}`",
                    u.0
                ))
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(BadInput(format!(
                    "--{flag}: the value for `{name}`, `{piece}`, is {v}, not a finite number"
                )))
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commas_inside_parentheses_do_not_split() {
        let parts = split_list("atan2(y, x), 0,max(1,(2,3))");
        let texts: Vec<&str> = parts.iter().map(|p| p.1).collect();
        assert_eq!(texts, ["atan2(y, x)", " 0", "max(1,(2,3))"]);
        assert_eq!(parts.iter().map(|p| p.0).collect::<Vec<_>>(), [0, 12, 15]);
        assert_eq!(split_list(""), [(0, "")]);
    }

    #[test]
    fn numbers_are_constant_expressions() {
        let names = ["a".to_string(), "b".to_string()];
        let v = numbers("q", "-pi/2, 2^3", &names).unwrap();
        assert_eq!(v, [-std::f64::consts::FRAC_PI_2, 8.0]);
        let e = numbers("q", "1", &names).unwrap_err();
        assert!(e.0.starts_with("--q") && e.0.contains("expected 2"), "{e}");
        let e = numbers("q", "1,y", &names).unwrap_err();
        assert!(e.0.contains("`y`") && e.0.contains("`b`"), "{e}");
        let e = numbers("q", "1, 2*", &names).unwrap_err();
        assert!(e.0.contains("column 6"), "{e}");
        assert_eq!(e.0.lines().nth(2).and_then(|l| l.find('^')), Some(2 + 5));
        let e = numbers("q", "1,", &names).unwrap_err();
        assert!(e.0.contains("entry 2 is empty"), "{e}");
        let e = numbers("q", "", &names).unwrap_err();
        assert_eq!(e.0, "--q (an empty list): entry 1 is empty");
        let e = numbers("q", "1,ln(0)", &names).unwrap_err();
        assert!(e.0.contains("not a finite number"), "{e}");
        let e = numbers("q", "1, 1e400", &names).unwrap_err();
        assert!(e.0.contains("`1e400`, is inf"), "{e}");
    }
}
