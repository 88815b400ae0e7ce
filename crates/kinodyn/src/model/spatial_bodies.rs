//! Validation of spatial `[[bodies]]`: the rigid bodies of a kinematic tree.
//!
//! A spatial body has a `joint` (its `type` revolute, continuous, prismatic or fixed;
//! the `coordinate` it moves by; its `axis`; its frame's origin `xyz`, `rpy` in the
//! parent's frame), an optional `parent` (an earlier body; absent: the fixed world),
//! `mass`, the centre of mass `com`, the 3 × 3 `inertia` about it in axes turned by
//! `inertia_rpy`, and drawing references `visual`. Every number is an expression of
//! the parameters: the joints alone move the bodies. Each coordinate is the
//! coordinate of one moving joint, and every moving joint has one.
//!
//! Checked here, at the key at fault: the shapes, the names, the symmetry of the
//! inertia, and at the parameters' values a nonzero finite axis, finite numbers, a
//! mass m ≥ 0 and an inertia whose eigenvalues are ≥ 0 (to rounding).

use super::context::Ctx;
use super::error::{ErrorKind, ModelError};
use super::expression::{expr, vector};
use super::file::{RawBody, RawInertia, RawJoint, Row};
use super::scope::{Allowed, Scope};
use super::types::{Coordinate, SpatialBody, SpatialJoint, SpatialJointKind};
use kinodyn_sym::{Expr, Symbol, equivalent};
use std::collections::HashMap;
use std::ops::Range;

/// The spatial bodies of `raw` (every body has a `joint`), for the coordinates given.
pub(crate) fn spatial_bodies(
    ctx: &Ctx,
    scope: &Scope,
    raw: &[RawBody],
    coordinates: &[Coordinate],
    values: &HashMap<Symbol, f64>,
) -> Result<Vec<SpatialBody>, ModelError> {
    let mut bodies: Vec<SpatialBody> = Vec::with_capacity(raw.len());
    let mut index: HashMap<&str, usize> = HashMap::new();
    let mut moved_by: Vec<Option<usize>> = vec![None; coordinates.len()];
    for (i, b) in raw.iter().enumerate() {
        let name = b.name.get_ref();
        let Some(joint) = &b.joint else {
            return Err(ctx.err(
                ErrorKind::Structure,
                Some(b.name.span()),
                format!("body `{name}` has no joint; the bodies of a model are all spatial (with `joint`) or all planar and point masses (with `position`)"),
            ));
        };
        for (key, span) in [
            ("position", b.position.as_ref().map(|p| p.span())),
            ("angle", b.angle.as_ref().map(|a| a.span())),
        ] {
            if let Some(span) = span {
                return Err(ctx.err(
                    ErrorKind::Structure,
                    Some(span),
                    format!("body `{name}` is a spatial body (it has a joint): it takes `com` and a 3 × 3 `inertia`, not `{key}`; its joint places it"),
                ));
            }
        }
        let parent = match &b.parent {
            Some(p) => Some(*index.get(p.get_ref().as_str()).ok_or_else(|| {
                ctx.err(
                    ErrorKind::Structure,
                    Some(p.span()),
                    format!("body `{name}`: no body named `{}` before it; a parent comes before its children", p.get_ref()),
                )
            })?),
            None => None,
        };
        let what = |k: &str| format!("body `{name}` {k}");
        let joint = spatial_joint(ctx, scope, name, joint, coordinates, &mut moved_by, i)?;
        let mass = expr(ctx, scope, &b.mass, Allowed::Parameters, &what("mass"))?;
        let com = triple(ctx, scope, b.com.as_ref(), [0, 0, 0], &what("com"))?;
        let inertia_rpy = triple(
            ctx,
            scope,
            b.inertia_rpy.as_ref(),
            [0, 0, 0],
            &what("inertia_rpy"),
        )?;
        let inertia = tensor(ctx, scope, b, &what("inertia"))?;
        let body = SpatialBody {
            name: name.clone(),
            parent,
            joint,
            mass,
            com,
            inertia,
            inertia_rpy,
            visual: b.visual.clone().unwrap_or_default(),
        };
        check_values(ctx, b, &body, values)?;
        index.insert(name.as_str(), i);
        bodies.push(body);
    }
    if let Some(k) = moved_by.iter().position(Option::is_none) {
        return Err(ctx.err(
            ErrorKind::Structure,
            super::file::section_span(ctx.text, "coordinates"),
            format!(
                "coordinate `{}` is the coordinate of no joint; with spatial bodies, each coordinate is one moving joint's",
                coordinates[k].name
            ),
        ));
    }
    Ok(bodies)
}

fn spatial_joint(
    ctx: &Ctx,
    scope: &Scope,
    body: &str,
    raw: &toml::Spanned<RawJoint>,
    coordinates: &[Coordinate],
    moved_by: &mut [Option<usize>],
    i: usize,
) -> Result<SpatialJoint, ModelError> {
    let j = raw.get_ref();
    let kind = match j.kind.get_ref().as_str() {
        "revolute" => SpatialJointKind::Revolute,
        "continuous" => SpatialJointKind::Continuous,
        "prismatic" => SpatialJointKind::Prismatic,
        "fixed" => SpatialJointKind::Fixed,
        other => {
            return Err(ctx.err(
                ErrorKind::Value,
                Some(j.kind.span()),
                format!("body `{body}`: joint type `{other}` is not known; the types are revolute, continuous, prismatic and fixed"),
            ));
        }
    };
    let coordinate = match (&j.coordinate, kind) {
        (Some(c), SpatialJointKind::Fixed) => {
            return Err(ctx.err(
                ErrorKind::Structure,
                Some(c.span()),
                format!("body `{body}`: a fixed joint has no coordinate"),
            ));
        }
        (None, SpatialJointKind::Fixed) => None,
        (None, _) => {
            return Err(ctx.err(
                ErrorKind::Structure,
                Some(raw.span()),
                format!("body `{body}`: a {} joint needs `coordinate`, the name of the coordinate it moves by", kind.as_str()),
            ));
        }
        (Some(c), _) => {
            let Some(k) = coordinates.iter().position(|q| &q.name == c.get_ref()) else {
                return Err(ctx.err(
                    ErrorKind::UnknownSymbol,
                    Some(c.span()),
                    format!(
                        "body `{body}`: `{}` is not a coordinate of [coordinates]",
                        c.get_ref()
                    ),
                ));
            };
            if moved_by[k].is_some() {
                return Err(ctx.err(
                    ErrorKind::Structure,
                    Some(c.span()),
                    format!("body `{body}`: coordinate `{}` already moves another joint; each joint has its own", c.get_ref()),
                ));
            }
            moved_by[k] = Some(i);
            Some(k)
        }
    };
    let what = |k: &str| format!("body `{body}` joint.{k}");
    let damping = match &j.damping {
        Some(d) => expr(ctx, scope, d, Allowed::Parameters, &what("damping"))?,
        None => Expr::int(0),
    };
    Ok(SpatialJoint {
        kind,
        coordinate,
        axis: triple(ctx, scope, j.axis.as_ref(), [1, 0, 0], &what("axis"))?,
        xyz: triple(ctx, scope, j.xyz.as_ref(), [0, 0, 0], &what("xyz"))?,
        rpy: triple(ctx, scope, j.rpy.as_ref(), [0, 0, 0], &what("rpy"))?,
        damping,
        name: j.name.clone(),
        lower: j.lower,
        upper: j.upper,
        effort: j.effort,
        velocity: j.velocity,
        friction: j.friction,
    })
}

/// Three expressions of the parameters, or `default`.
fn triple(
    ctx: &Ctx,
    scope: &Scope,
    row: Option<&Row>,
    default: [i64; 3],
    what: &str,
) -> Result<[Expr; 3], ModelError> {
    let Some(row) = row else {
        return Ok(default.map(Expr::int));
    };
    let dim = super::expression::Dim {
        n: 3,
        sym: "3",
        what: "axis of space",
    };
    let v = vector(ctx, scope, row, Some(dim), Allowed::Parameters, what)?;
    Ok([v[0].clone(), v[1].clone(), v[2].clone()])
}

/// The 3 × 3 symmetric inertia tensor (zero when absent).
fn tensor(ctx: &Ctx, scope: &Scope, b: &RawBody, what: &str) -> Result<[[Expr; 3]; 3], ModelError> {
    let zero = || std::array::from_fn(|_| std::array::from_fn(|_| Expr::int(0)));
    let Some(raw) = &b.inertia else {
        return Ok(zero());
    };
    let shape_error = |span: Range<usize>| {
        ctx.err(
            ErrorKind::Shape,
            Some(span),
            format!(
                "{what} of a spatial body is a 3 × 3 matrix, three rows of three entries (kg m²)"
            ),
        )
    };
    let RawInertia::Tensor(rows) = raw.get_ref() else {
        return Err(shape_error(raw.span()));
    };
    if rows.len() != 3 {
        return Err(shape_error(raw.span()));
    }
    let mut out = zero();
    for (i, row) in rows.iter().enumerate() {
        if row.get_ref().len() != 3 {
            return Err(shape_error(row.span()));
        }
        let v = vector(ctx, scope, row, None, Allowed::Parameters, what)?;
        for (k, e) in v.into_iter().enumerate() {
            out[i][k] = e;
        }
    }
    for i in 0..3 {
        for k in 0..i {
            if !equivalent(&out[i][k], &out[k][i]) {
                return Err(ctx.err(
                    ErrorKind::NotSymmetric,
                    Some(rows[i].get_ref()[k].span()),
                    format!(
                        "{what} is not symmetric: entry ({}, {}) is `{}` but entry ({}, {}) is `{}`",
                        i + 1,
                        k + 1,
                        out[i][k],
                        k + 1,
                        i + 1,
                        out[k][i]
                    ),
                ));
            }
        }
    }
    Ok(out)
}

/// The body's numbers at the parameters' values: finite, a nonzero axis for a moving
/// joint, m ≥ 0, damping ≥ 0 and a positive semidefinite inertia.
fn check_values(
    ctx: &Ctx,
    raw: &RawBody,
    body: &SpatialBody,
    values: &HashMap<Symbol, f64>,
) -> Result<(), ModelError> {
    let span = || Some(raw.name.span());
    match super::spatial_tree::body_numbers(body, values) {
        Ok(_) => Ok(()),
        Err(why) => Err(ctx.err(ErrorKind::Value, span(), why)),
    }
}
