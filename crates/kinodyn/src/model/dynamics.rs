//! Validation of `[dynamics]` and `[[bodies]]`.
//!
//! Either `mass_matrix` M(q) (n × n, symmetric: M_ij and M_ji must be equivalent
//! expressions) or `[[bodies]]` (each with mass, position p(q) of 2 or 3 entries,
//! and, for a planar body, `inertia` with `angle` together) — not both. `gravity`
//! (the acceleration vector, as long as the positions) goes with bodies only.
//! `potential` V(q); `forces` f_ext(q, q̇) (n entries); `dissipation` R(q, q̇);
//! `input_matrix` B(q), n × m, required when there are m > 0 inputs.

use super::context::Ctx;
use super::error::{ErrorKind, ModelError};
use super::expression::{Dim, expr, matrix, vector};
use super::file::{RawBody, RawInertia, RawModel, section_span};
use super::scope::{Allowed, Scope};
use super::types::{Body, Coordinate, Dynamics, Parameter};
use kinodyn_sym::{Expr, equivalent};

/// The dynamics of `raw`, for its coordinates and parameters and m inputs.
pub(crate) fn dynamics(
    ctx: &Ctx,
    scope: &Scope,
    raw: &RawModel,
    coordinates: &[Coordinate],
    parameters: &[Parameter],
    m: usize,
) -> Result<Dynamics, ModelError> {
    let n = coordinates.len();
    let d = raw.dynamics.clone().unwrap_or_default();
    let spatial = raw.bodies.iter().flatten().any(|b| b.joint.is_some());
    // A spatial body's numbers, gravity and B are constants of the parameters.
    let cfg = if spatial {
        Allowed::Parameters
    } else {
        Allowed::Configuration
    };
    let per_coordinate = Dim {
        n,
        sym: "n",
        what: "coordinate",
    };
    let bodies_given = raw.bodies.as_ref().is_some_and(|b| !b.is_empty());
    let mass_matrix = match (&d.mass_matrix, bodies_given) {
        (Some(mm), true) => {
            return Err(ctx.err(
                ErrorKind::Structure,
                Some(mm.span()),
                "give either dynamics.mass_matrix or [[bodies]], not both",
            ));
        }
        (None, false) => {
            let at =
                section_span(ctx.text, "dynamics").or_else(|| section_span(ctx.text, "bodies"));
            return Err(ctx.err(
                ErrorKind::Structure,
                at,
                "a dynamic model needs dynamics.mass_matrix, or [[bodies]] to derive it from",
            ));
        }
        (Some(mm), false) => {
            let rows = matrix(
                ctx,
                scope,
                mm,
                Some(per_coordinate),
                Some(per_coordinate),
                cfg,
                "dynamics.mass_matrix",
            )?;
            check_symmetric(ctx, mm, &rows)?;
            Some(rows)
        }
        (None, true) => None,
    };
    let spatial_bodies = if spatial {
        let values = parameters.iter().map(|p| (p.symbol, p.value)).collect();
        let raw_bodies = raw.bodies.as_deref().unwrap_or_default();
        super::spatial_bodies::spatial_bodies(ctx, scope, raw_bodies, coordinates, &values)?
    } else {
        Vec::new()
    };
    if spatial {
        for (key, span) in [
            ("potential", d.potential.as_ref().map(|p| p.span())),
            ("forces", d.forces.as_ref().map(|p| p.span())),
            ("dissipation", d.dissipation.as_ref().map(|p| p.span())),
        ] {
            if let Some(span) = span {
                return Err(ctx.err(ErrorKind::Structure, Some(span), format!("dynamics.{key} does not go with spatial bodies, whose dynamics are evaluated numerically: gravity is dynamics.gravity and damping each joint's joint.damping")));
            }
        }
    }
    let bodies = if spatial {
        Vec::new()
    } else {
        raw.bodies
            .iter()
            .flatten()
            .map(|b| body(ctx, scope, b))
            .collect::<Result<Vec<_>, _>>()?
    };
    if let (Some(first), Some(raw_bodies)) = (bodies.first(), &raw.bodies) {
        if let Some((b, rb)) = bodies
            .iter()
            .zip(raw_bodies)
            .find(|(b, _)| b.dimension() != first.dimension())
        {
            return Err(ctx.err(
                ErrorKind::Shape,
                rb.position.as_ref().map(|p| p.span()),
                format!("body `{}` has a {}-D position, and body `{}` a {}-D one; all bodies share one space", b.name, b.dimension(), first.name, first.dimension()),
            ));
        }
    }
    let gravity = match &d.gravity {
        Some(g) if spatial => {
            let dim = Dim {
                n: 3,
                sym: "3",
                what: "axis of space, for spatial bodies",
            };
            Some(vector(ctx, scope, g, Some(dim), cfg, "dynamics.gravity")?)
        }
        Some(g) if bodies.is_empty() => {
            return Err(ctx.err(ErrorKind::Structure, Some(g.span()), "dynamics.gravity goes with [[bodies]]; with a mass_matrix, write gravity into dynamics.potential"));
        }
        Some(g) => {
            let dim = Dim {
                n: bodies[0].dimension(),
                sym: "d",
                what: "axis of the bodies' positions",
            };
            Some(vector(ctx, scope, g, Some(dim), cfg, "dynamics.gravity")?)
        }
        None => None,
    };
    let potential = d
        .potential
        .as_ref()
        .map(|p| expr(ctx, scope, p, cfg, "dynamics.potential"))
        .transpose()?;
    let forces = d
        .forces
        .as_ref()
        .map(|f| {
            vector(
                ctx,
                scope,
                f,
                Some(per_coordinate),
                Allowed::State,
                "dynamics.forces",
            )
        })
        .transpose()?;
    let dissipation = d
        .dissipation
        .as_ref()
        .map(|r| expr(ctx, scope, r, Allowed::State, "dynamics.dissipation"))
        .transpose()?;
    let per_input = Dim {
        n: m,
        sym: "m",
        what: "input",
    };
    let input_matrix = match &d.input_matrix {
        Some(b) => matrix(
            ctx,
            scope,
            b,
            Some(per_coordinate),
            Some(per_input),
            cfg,
            "dynamics.input_matrix",
        )?,
        None if m == 0 => vec![Vec::new(); n],
        None => {
            let at = raw.inputs.as_ref().map(|i| i.names.span());
            return Err(ctx.err(ErrorKind::Structure, at, format!("dynamics.input_matrix is missing: with {m} inputs, B(q) (n × m) maps them to the coordinates")));
        }
    };
    Ok(Dynamics {
        mass_matrix,
        bodies,
        spatial: spatial_bodies,
        gravity,
        potential,
        forces,
        dissipation,
        input_matrix,
    })
}

fn check_symmetric(
    ctx: &Ctx,
    raw: &super::file::Matrix,
    m: &[Vec<Expr>],
) -> Result<(), ModelError> {
    for i in 0..m.len() {
        for j in 0..i {
            if !equivalent(&m[i][j], &m[j][i]) {
                return Err(ctx.err(
                    ErrorKind::NotSymmetric,
                    Some(raw.get_ref()[i].get_ref()[j].span()),
                    format!(
                        "dynamics.mass_matrix is not symmetric: entry ({}, {}) is `{}` but entry ({}, {}) is `{}`",
                        i + 1, j + 1, m[i][j], j + 1, i + 1, m[j][i]
                    ),
                ));
            }
        }
    }
    Ok(())
}

fn body(ctx: &Ctx, scope: &Scope, b: &RawBody) -> Result<Body, ModelError> {
    let name = b.name.get_ref();
    let cfg = Allowed::Configuration;
    let what = |k: &str| format!("body `{name}` {k}");
    let Some(raw_position) = &b.position else {
        return Err(ctx.err(
            ErrorKind::Structure,
            Some(b.name.span()),
            format!("body `{name}` has no position: a planar body or point mass gives its centre of mass `position`, a spatial body its `joint`"),
        ));
    };
    for (key, span) in [
        ("parent", b.parent.as_ref().map(|p| p.span())),
        ("com", b.com.as_ref().map(|p| p.span())),
        ("inertia_rpy", b.inertia_rpy.as_ref().map(|p| p.span())),
    ] {
        if let Some(span) = span {
            return Err(ctx.err(
                ErrorKind::Structure,
                Some(span),
                format!(
                    "body `{name}` has a position, not a joint: `{key}` belongs to a spatial body"
                ),
            ));
        }
    }
    let dim = raw_position.get_ref().len();
    if dim != 2 && dim != 3 {
        return Err(ctx.err(
            ErrorKind::Shape,
            Some(raw_position.span()),
            format!(
                "{} has {dim} entries; expected 2 (planar) or 3 (point mass in 3-D)",
                what("position")
            ),
        ));
    }
    let position = vector(ctx, scope, raw_position, None, cfg, &what("position"))?;
    let mass = expr(ctx, scope, &b.mass, cfg, &what("mass"))?;
    let raw_inertia = match &b.inertia {
        Some(i) => match i.get_ref() {
            RawInertia::Scalar(e) => Some(toml::Spanned::new(i.span(), e.clone())),
            RawInertia::Tensor(_) => {
                return Err(ctx.err(
                    ErrorKind::Shape,
                    Some(i.span()),
                    format!("{}: a planar body's moment of inertia is one expression; a 3 × 3 inertia belongs to a spatial body (with `joint`)", what("inertia")),
                ));
            }
        },
        None => None,
    };
    let inertia = raw_inertia
        .as_ref()
        .map(|e| expr(ctx, scope, e, cfg, &what("inertia")))
        .transpose()?;
    let angle = b
        .angle
        .as_ref()
        .map(|e| expr(ctx, scope, e, cfg, &what("angle")))
        .transpose()?;
    let lone = raw_inertia.as_ref().or(b.angle.as_ref());
    if let Some(at) = lone {
        if dim == 3 {
            return Err(ctx.err(
                ErrorKind::Structure,
                Some(at.span()),
                format!("body `{name}` is a point mass in 3-D: it takes no inertia or angle"),
            ));
        }
        if inertia.is_some() != angle.is_some() {
            return Err(ctx.err(
                ErrorKind::Structure,
                Some(at.span()),
                format!("body `{name}`: inertia and angle go together (rotational energy ½ I θ̇²)"),
            ));
        }
    }
    Ok(Body {
        name: name.clone(),
        mass,
        inertia,
        position,
        angle,
    })
}
