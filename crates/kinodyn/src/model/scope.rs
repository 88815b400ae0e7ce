//! The names a model declares, and which of them an expression may use.
//!
//! Every name (coordinate, its velocity `<coord>_dot`, parameter, input,
//! pseudo-velocity, body) is declared once, is an identifier (an ASCII letter, then
//! letters, digits and `_`), and is not reserved (`pi`, `t`, a function name).
//! Coordinates and parameters may appear in every expression; velocities only in
//! `dynamics.forces` and `dynamics.dissipation`; inputs, pseudo-velocities, body names
//! and time `t` in none.

use super::context::Ctx;
use super::error::{ErrorKind, ModelError};
use super::file::RawExpr;
use kinodyn_sym::{Expr, Func};
use std::collections::HashMap;
use std::ops::Range;
use toml::Spanned;

/// What a declared name is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Role {
    Coordinate,
    Velocity,
    Parameter,
    Input,
    PseudoVelocity,
    Body,
}

impl Role {
    fn describe(self) -> &'static str {
        match self {
            Role::Coordinate => "a coordinate",
            Role::Velocity => "a velocity",
            Role::Parameter => "a parameter",
            Role::Input => "an input",
            Role::PseudoVelocity => "a pseudo-velocity of [kinematics]",
            Role::Body => "a body",
        }
    }
}

/// Which symbols an expression may hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Allowed {
    /// Coordinates and parameters: functions of q.
    Configuration,
    /// Coordinates, velocities and parameters: functions of (q, q̇).
    State,
    /// Parameters alone: the numbers of a spatial body, whose joint moves it.
    Parameters,
}

/// The declared names, with where each was declared.
#[derive(Default)]
pub(crate) struct Scope {
    names: HashMap<String, (Role, Range<usize>)>,
}

impl Scope {
    /// Declares `name` (written at `span`) as `role`.
    pub fn declare(
        &mut self,
        ctx: &Ctx,
        name: &str,
        span: Range<usize>,
        role: Role,
    ) -> Result<(), ModelError> {
        let bad = |m: String| ctx.err(ErrorKind::Name, Some(span.clone()), m);
        let mut chars = name.chars();
        let ident = chars.next().is_some_and(|c| c.is_ascii_alphabetic())
            && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !ident {
            return Err(bad(format!(
                "`{name}` is not a valid name: a name is an ASCII letter followed by letters, digits and `_`"
            )));
        }
        if name == "pi" || name == "t" || Func::from_name(name).is_some() {
            return Err(bad(format!(
                "`{name}` is reserved (pi, t and the function names) and cannot be {}",
                role.describe()
            )));
        }
        if let Some((was, at)) = self.names.get(name) {
            let (l, c) = super::error::line_col(ctx.text, at.start.min(ctx.text.len()));
            let m = if *was == Role::Velocity {
                format!(
                    "`{name}` is already the velocity of coordinate `{}` (line {l}, column {c})",
                    name.trim_end_matches("_dot")
                )
            } else {
                format!(
                    "`{name}` is declared twice: it is already {} (line {l}, column {c})",
                    was.describe()
                )
            };
            return Err(bad(m));
        }
        self.names.insert(name.to_string(), (role, span));
        Ok(())
    }

    /// Checks that every symbol of `e` (parsed from `raw`) may appear in `what`.
    pub fn check(
        &self,
        ctx: &Ctx,
        e: &Expr,
        raw: &Spanned<RawExpr>,
        allowed: Allowed,
        what: &str,
    ) -> Result<(), ModelError> {
        for s in e.symbols() {
            let name = s.name();
            let role = self.names.get(&*name).map(|(r, _)| *r);
            let problem = match role {
                Some(Role::Parameter) => continue,
                Some(Role::Coordinate) if allowed != Allowed::Parameters => continue,
                Some(Role::Coordinate) => format!(
                    "coordinate `{name}` cannot appear here: a spatial body's numbers are constants or parameters, and its joint moves it"
                ),
                Some(Role::Velocity) if allowed == Allowed::State => continue,
                Some(Role::Velocity) => format!(
                    "velocity `{name}` may appear only in dynamics.forces and dynamics.dissipation"
                ),
                Some(Role::Input) => {
                    format!("`{name}` is an input; inputs enter only through dynamics.input_matrix")
                }
                Some(r) => format!(
                    "`{name}` is {} and cannot appear in an expression",
                    r.describe()
                ),
                None if &*name == "t" => "time `t` cannot appear in a model file".to_string(),
                None => {
                    let may = match allowed {
                        Allowed::State => {
                            "not a coordinate, velocity (`<coordinate>_dot`) or parameter"
                        }
                        Allowed::Configuration => "not a coordinate or parameter",
                        Allowed::Parameters => "not a parameter",
                    };
                    format!("unknown symbol `{name}`: {may}")
                }
            };
            return Err(ctx.err(
                ErrorKind::UnknownSymbol,
                Some(symbol_span(ctx, raw, &name)),
                format!("{what}: {problem}"),
            ));
        }
        Ok(())
    }
}

/// The span of the first whole-word occurrence of `name` in the string `raw`, or the
/// whole string.
fn symbol_span(ctx: &Ctx, raw: &Spanned<RawExpr>, name: &str) -> Range<usize> {
    let span = raw.span();
    let RawExpr::Text(s) = raw.get_ref() else {
        return span;
    };
    let word = |c: Option<char>| c.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_');
    let found = s
        .match_indices(name)
        .map(|(i, _)| i)
        .find(|&i| !word(s[..i].chars().next_back()) && !word(s[i + name.len()..].chars().next()));
    match found {
        Some(i) => {
            let at = ctx.inner_offset(&span, s, i);
            if at == span.start {
                span
            } else {
                at..at + name.len()
            }
        }
        None => span,
    }
}
