//! Validation: a raw model file (with its variant merged) → [`Model`].
//!
//! Order of checks: TOML syntax and keys; `format`; the variant; names (declared once,
//! not reserved); then each section's expressions, symbols and shapes; then that the
//! model is of one of the three kinds; last, what the pieces mean together
//! (satisfiable holonomic constraints, a mass matrix with det ≢ 0, a given G that fits
//! the constraints: see `semantics.rs`). The first mistake found is reported.

use super::context::Ctx;
use super::dynamics::dynamics;
use super::error::{ErrorKind, ModelError};
use super::expression::{Dim, matrix, vector};
use super::file::{RawKind, RawModel, section_span};
use super::scope::{Allowed, Role, Scope};
use super::types::{Coordinate, CoordinateKind, Extension, Parameter};
use super::{Model, semantics, variant};
use kinodyn_sym::Symbol;
use std::ops::Range;
use std::sync::Arc;
use toml::Spanned;

/// Parses `text` (named `origin`), merges `variant` if given, and validates.
pub(crate) fn build(
    text: Arc<str>,
    origin: &str,
    variant: Option<&str>,
) -> Result<Model, ModelError> {
    let ctx = Ctx {
        origin,
        text: &text,
    };
    let mut raw: RawModel = toml::from_str(&text).map_err(|e| {
        let message = e.message().trim().replace('\n', "; ");
        let kind = if message.starts_with("unknown field") {
            ErrorKind::UnknownKey
        } else {
            ErrorKind::Toml
        };
        ctx.err(kind, e.span(), message)
    })?;
    if let Some(f) = &raw.format {
        if *f.get_ref() != 1 {
            return Err(ctx.err(
                ErrorKind::Format,
                Some(f.span()),
                format!(
                    "format = {} is not supported; this kinodyn reads format 1",
                    f.get_ref()
                ),
            ));
        }
    }
    let mut offered = raw.variants.take().unwrap_or_default().0;
    let variants = offered
        .iter()
        .map(|(k, v)| (k.get_ref().clone(), v.doc.clone()))
        .collect::<Vec<_>>();
    if let Some(name) = variant {
        let Some(i) = offered.iter().position(|(k, _)| k.get_ref() == name) else {
            let names: Vec<&str> = variants.iter().map(|(n, _)| n.as_str()).collect();
            let have = if names.is_empty() {
                "it has none".to_string()
            } else {
                format!("it has: {}", names.join(", "))
            };
            return Err(ctx.err(
                ErrorKind::UnknownVariant,
                None,
                format!("unknown variant `{name}`; {have}"),
            ));
        };
        variant::apply(&mut raw, offered.swap_remove(i).1);
    }

    let mut scope = Scope::default();
    let coordinates = coordinates(&ctx, &mut scope, &raw)?;
    let n = coordinates.len();
    let parameters = parameters(&ctx, &mut scope, &raw)?;
    let inputs = declare_names(
        &ctx,
        &mut scope,
        raw.inputs.as_ref().map(|i| &i.names),
        Role::Input,
    )?;
    let kin = raw.kinematics.clone().unwrap_or_default();
    let mut kinematics_inputs = kin
        .inputs
        .as_ref()
        .map(|_| declare_names(&ctx, &mut scope, kin.inputs.as_ref(), Role::PseudoVelocity))
        .transpose()?;
    for b in raw.bodies.iter().flatten() {
        scope.declare(&ctx, b.name.get_ref(), b.name.span(), Role::Body)?;
    }

    let has_dynamics = raw.dynamics.is_some() || raw.bodies.is_some();
    let dynamics = if has_dynamics {
        Some(dynamics(
            &ctx,
            &scope,
            &raw,
            &coordinates,
            &parameters,
            inputs.len(),
        )?)
    } else {
        if let Some(i) = &raw.inputs {
            return Err(ctx.err(ErrorKind::Structure, Some(i.names.span()), "[inputs] names the inputs of a dynamic model, and this model has no [dynamics]; a kinematic model's inputs are [kinematics] inputs"));
        }
        None
    };

    let cons = raw.constraints.clone().unwrap_or_default();
    let per_coordinate = Dim {
        n,
        sym: "n",
        what: "coordinate",
    };
    let pfaffian = match &cons.pfaffian {
        Some(m) => matrix(
            &ctx,
            &scope,
            m,
            None,
            Some(per_coordinate),
            Allowed::Configuration,
            "constraints.pfaffian",
        )?,
        None => Vec::new(),
    };
    let holonomic = match &cons.holonomic {
        Some(h) => vector(
            &ctx,
            &scope,
            h,
            None,
            Allowed::Configuration,
            "constraints.holonomic",
        )?,
        None => Vec::new(),
    };
    let holonomic_at: Vec<Range<usize>> = cons
        .holonomic
        .as_ref()
        .map(|h| h.get_ref().iter().map(Spanned::span).collect())
        .unwrap_or_default();
    for (i, (h, at)) in holonomic.iter().zip(&holonomic_at).enumerate() {
        constant_constraint(&ctx, i, h, at)?;
    }

    let kinematics_g = match &kin.g {
        Some(g) => {
            let cols = kinematics_inputs.as_ref().map(|v| Dim {
                n: v.len(),
                sym: "m",
                what: "kinematics input",
            });
            let g = matrix(
                &ctx,
                &scope,
                g,
                Some(per_coordinate),
                cols,
                Allowed::Configuration,
                "kinematics.G",
            )?;
            if kinematics_inputs.is_none() {
                let names: Vec<String> = (1..=g[0].len()).map(|j| format!("v{j}")).collect();
                for v in &names {
                    scope.declare(
                        &ctx,
                        v,
                        kin.g.as_ref().map_or(0..0, |g| g.span()),
                        Role::PseudoVelocity,
                    )?;
                }
                kinematics_inputs = Some(names);
            }
            Some(g)
        }
        None => None,
    };

    let constrained = !pfaffian.is_empty() || !holonomic.is_empty();
    if dynamics.as_ref().is_some_and(|d| !d.spatial.is_empty()) && (constrained || kin.g.is_some())
    {
        let at = section_span(&text, "constraints").or_else(|| section_span(&text, "kinematics"));
        return Err(ctx.err(ErrorKind::Structure, at, "spatial bodies (with joints) form an unconstrained kinematic tree here: [constraints] and kinematics.G do not go with them"));
    }
    if kinematics_inputs.is_some() && kinematics_g.is_none() && !constrained {
        return Err(ctx.err(ErrorKind::Structure, section_span(&text, "kinematics"), "kinematics.inputs names the columns of G, but there is neither kinematics.G nor a constraint to derive it from"));
    }
    if dynamics.is_none() && kinematics_g.is_none() && !constrained {
        return Err(ctx.err(ErrorKind::Structure, None, "the model has no dynamics (dynamics.mass_matrix or [[bodies]]), no kinematics.G and no constraint: it says nothing to derive"));
    }

    let (extension, inputs) =
        match extension(&ctx, &raw, dynamics.is_some(), kinematics_g.is_some())? {
            Some(e) => {
                let v = kinematics_inputs.as_deref().unwrap_or_default();
                let span = raw.extension.as_ref().map_or(0..0, Spanned::span);
                let mut a = Vec::with_capacity(v.len());
                for name in v {
                    let rate = format!("{name}_dot");
                    scope.declare(&ctx, &rate, span.clone(), Role::Input)?;
                    a.push(rate);
                }
                (Some(e), a)
            }
            None => (None, inputs),
        };

    let spans = semantics::Spans {
        g: kin.g.as_ref().map(Spanned::span),
        mass_matrix: raw
            .dynamics
            .as_ref()
            .and_then(|d| d.mass_matrix.as_ref())
            .map(Spanned::span),
        holonomic: cons.holonomic.as_ref().map_or_else(Vec::new, |h| {
            h.get_ref().iter().map(Spanned::span).collect()
        }),
    };
    let name = raw.name.map_or_else(|| stem(origin), |s| s.into_inner());
    let model = Model {
        title: raw.title.map_or_else(|| name.clone(), |s| s.into_inner()),
        name,
        source: raw.source.map(|s| s.into_inner()),
        origin: origin.to_string(),
        text: text.clone(),
        variant: variant.map(str::to_string),
        variants,
        overrides: Vec::new(),
        coordinates,
        parameters,
        inputs,
        dynamics,
        pfaffian,
        holonomic,
        holonomic_at,
        kinematics_inputs,
        kinematics_g,
        extension,
    };
    super::zero_denominator::check(&model)?;
    semantics::check(&ctx, &model, &spans)?;
    Ok(model)
}

/// A holonomic constraint hᵢ = c that names no symbol is refused at its entry: c ≠ 0
/// holds at no configuration, c = 0 at every one (it constrains nothing and its
/// gradient, the row ∂hᵢ/∂q, is zero).
fn constant_constraint(
    ctx: &Ctx,
    i: usize,
    h: &kinodyn_sym::Expr,
    at: &Range<usize>,
) -> Result<(), ModelError> {
    if !h.symbols().is_empty() {
        return Ok(());
    }
    let no_symbols: std::collections::HashMap<Symbol, f64> = std::collections::HashMap::new();
    let c = kinodyn_sym::eval(h, &no_symbols).unwrap_or(f64::NAN);
    let why = if h.is_zero() || c == 0.0 {
        "it holds at every configuration and constrains nothing".to_string()
    } else {
        format!("h = {c:e} is never zero, so no configuration satisfies it")
    };
    Err(ctx.err(
        ErrorKind::Unsatisfiable,
        Some(at.clone()),
        format!(
            "constraints.holonomic entry {} is the constant `{h}`: {why}; a holonomic constraint is h(q) = 0 for a function h of the coordinates",
            i + 1
        ),
    ))
}

/// The `extension` key: "dynamic" (the dynamic extension v̇ = a of q̇ = G(q)v), which
/// needs a kinematic model that gives G.
fn extension(
    ctx: &Ctx,
    raw: &RawModel,
    has_dynamics: bool,
    has_g: bool,
) -> Result<Option<Extension>, ModelError> {
    let Some(e) = &raw.extension else {
        return Ok(None);
    };
    if e.get_ref() != "dynamic" {
        return Err(ctx.err(
            ErrorKind::Value,
            Some(e.span()),
            format!(
                "extension = \"{}\" is not known; the one extension is \"dynamic\" (v_dot = a, the dynamic extension of q_dot = G(q) v)",
                e.get_ref()
            ),
        ));
    }
    if has_dynamics {
        return Err(ctx.err(ErrorKind::Structure, Some(e.span()), "extension = \"dynamic\" extends a kinematic model q_dot = G(q) v, and this model has [dynamics]; a nonholonomic dynamic model has its pseudo-acceleration form already"));
    }
    if !has_g {
        return Err(ctx.err(
            ErrorKind::Structure,
            Some(e.span()),
            "extension = \"dynamic\" needs kinematics.G: the extension is x_dot = (G(q) v, a)",
        ));
    }
    Ok(Some(Extension::Dynamic))
}

fn coordinates(
    ctx: &Ctx,
    scope: &mut Scope,
    raw: &RawModel,
) -> Result<Vec<Coordinate>, ModelError> {
    let given = raw.coordinates.as_ref().map_or(&[][..], |c| &c.0);
    if given.is_empty() {
        return Err(ctx.err(ErrorKind::Structure, section_span(ctx.text, "coordinates"), "the model has no coordinates: list them in [coordinates], e.g. `x = {}` or `theta = { kind = \"angle\" }`"));
    }
    given
        .iter()
        .map(|(k, c)| {
            let name = k.get_ref();
            scope.declare(ctx, name, k.span(), Role::Coordinate)?;
            let velocity = format!("{name}_dot");
            scope.declare(ctx, &velocity, k.span(), Role::Velocity)?;
            Ok(Coordinate {
                name: name.clone(),
                symbol: Symbol::new(name),
                velocity: Symbol::new(&velocity),
                kind: match c.kind {
                    RawKind::Angle => CoordinateKind::Angle,
                    RawKind::Length => CoordinateKind::Length,
                },
                unit: c.unit.clone(),
                doc: c.doc.clone(),
            })
        })
        .collect()
}

fn parameters(ctx: &Ctx, scope: &mut Scope, raw: &RawModel) -> Result<Vec<Parameter>, ModelError> {
    let given = raw.parameters.as_ref().map_or(&[][..], |c| &c.0);
    given
        .iter()
        .map(|(k, p)| {
            let name = k.get_ref();
            scope.declare(ctx, name, k.span(), Role::Parameter)?;
            if !p.value.is_finite() {
                return Err(ctx.err(
                    ErrorKind::Value,
                    Some(k.span()),
                    format!("parameter `{name}` = {} is not a finite number", p.value),
                ));
            }
            Ok(Parameter {
                name: name.clone(),
                symbol: Symbol::new(name),
                default: p.value,
                value: p.value,
                unit: p.unit.clone(),
                doc: p.doc.clone(),
            })
        })
        .collect()
}

fn declare_names(
    ctx: &Ctx,
    scope: &mut Scope,
    names: Option<&super::file::Names>,
    role: Role,
) -> Result<Vec<String>, ModelError> {
    let Some(names) = names else {
        return Ok(Vec::new());
    };
    names
        .get_ref()
        .iter()
        .map(|s| {
            scope.declare(ctx, s.get_ref(), s.span(), role)?;
            Ok(s.get_ref().clone())
        })
        .collect()
}

/// The file name without directories and extension.
fn stem(origin: &str) -> String {
    let base = origin.rsplit(['/', '\\']).next().unwrap_or(origin);
    base.strip_suffix(".toml").unwrap_or(base).to_string()
}
