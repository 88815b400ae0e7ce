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
use super::file::{RawBody, RawModel, section_span};
use super::scope::{Allowed, Scope};
use super::types::{Body, Dynamics};
use kinodyn_sym::{Expr, equivalent};

/// The dynamics of `raw`, for n coordinates and m inputs.
pub(crate) fn dynamics(
    ctx: &Ctx,
    scope: &Scope,
    raw: &RawModel,
    n: usize,
    m: usize,
) -> Result<Dynamics, ModelError> {
    let d = raw.dynamics.clone().unwrap_or_default();
    let cfg = Allowed::Configuration;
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
    let bodies = raw
        .bodies
        .iter()
        .flatten()
        .map(|b| body(ctx, scope, b))
        .collect::<Result<Vec<_>, _>>()?;
    if let (Some(first), Some(raw_bodies)) = (bodies.first(), &raw.bodies) {
        if let Some((b, rb)) = bodies
            .iter()
            .zip(raw_bodies)
            .find(|(b, _)| b.dimension() != first.dimension())
        {
            return Err(ctx.err(
                ErrorKind::Shape,
                Some(rb.position.span()),
                format!("body `{}` has a {}-D position, and body `{}` a {}-D one; all bodies share one space", b.name, b.dimension(), first.name, first.dimension()),
            ));
        }
    }
    let gravity = match &d.gravity {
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
    let dim = b.position.get_ref().len();
    if dim != 2 && dim != 3 {
        return Err(ctx.err(
            ErrorKind::Shape,
            Some(b.position.span()),
            format!(
                "{} has {dim} entries; expected 2 (planar) or 3 (point mass in 3-D)",
                what("position")
            ),
        ));
    }
    let position = vector(ctx, scope, &b.position, None, cfg, &what("position"))?;
    let mass = expr(ctx, scope, &b.mass, cfg, &what("mass"))?;
    let inertia = b
        .inertia
        .as_ref()
        .map(|e| expr(ctx, scope, e, cfg, &what("inertia")))
        .transpose()?;
    let angle = b
        .angle
        .as_ref()
        .map(|e| expr(ctx, scope, e, cfg, &what("angle")))
        .transpose()?;
    let lone = b.inertia.as_ref().or(b.angle.as_ref());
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
