//! A model's spatial bodies at its parameter values: the numeric
//! [`KinematicTree`] that [`crate::spatial`]'s recursive algorithms evaluate.
//!
//! The tree's coordinates are its moving joints in body order; the model's are the
//! `[coordinates]` in file order. [`TreeDynamics::coordinates`] maps the one to the
//! other.

use super::types::{SpatialBody, SpatialJointKind};
use super::{ErrorKind, Model, ModelError};
use crate::spatial::{Body, Joint, KinematicTree, Pose, RigidInertia};
use kinodyn_sym::{Expr, Symbol};
use nalgebra::{DMatrix, Matrix3, Vector3};
use std::collections::HashMap;

/// The numbers of a model with spatial bodies: M(q)q̈ + b(q, q̇) + D q̇ = B u, with
/// M and b those of the tree, D = diag(dᵢ) the joints' viscous damping and B
/// constant.
#[derive(Debug, Clone, PartialEq)]
pub struct TreeDynamics {
    /// The bodies with their joints and inertias, and gravity.
    pub tree: KinematicTree,
    /// For each coordinate k of the tree, the index of the model's coordinate.
    pub coordinates: Vec<usize>,
    /// The damping dᵢ ≥ 0 of each model coordinate's joint (N m s/rad or N s/m).
    pub damping: Vec<f64>,
    /// B, n × m, in the model's coordinate order.
    pub input_matrix: DMatrix<f64>,
}

fn number(e: &Expr, values: &HashMap<Symbol, f64>, what: &str) -> Result<f64, String> {
    match kinodyn_sym::eval(e, values) {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(v) => Err(format!("{what} is {v}, not a finite number")),
        Err(u) => Err(format!("{what} has the unbound symbol `{}`", u.0)),
    }
}

fn triple(e: &[Expr; 3], values: &HashMap<Symbol, f64>, what: &str) -> Result<[f64; 3], String> {
    Ok([
        number(&e[0], values, what)?,
        number(&e[1], values, what)?,
        number(&e[2], values, what)?,
    ])
}

/// The joint, its origin, the inertia and the damping of `body` at `values`, or
/// what is wrong with them.
pub(crate) fn body_numbers(
    body: &SpatialBody,
    values: &HashMap<Symbol, f64>,
) -> Result<(Joint, Pose, RigidInertia, f64), String> {
    let name = &body.name;
    let j = &body.joint;
    let axis = Vector3::from(triple(&j.axis, values, "joint.axis")?);
    let moves = j.kind != SpatialJointKind::Fixed;
    if moves && axis.norm() == 0.0 {
        return Err(format!("body `{name}`: joint.axis is zero"));
    }
    let joint = match j.kind {
        SpatialJointKind::Revolute | SpatialJointKind::Continuous => Joint::revolute(axis),
        SpatialJointKind::Prismatic => Joint::prismatic(axis),
        SpatialJointKind::Fixed => Joint::fixed(),
    };
    let origin = Pose::from_xyz_rpy(
        triple(&j.xyz, values, "joint.xyz")?,
        triple(&j.rpy, values, "joint.rpy")?,
    );
    let damping = number(&j.damping, values, "joint.damping")?;
    if damping < 0.0 {
        return Err(format!(
            "body `{name}`: joint.damping = {damping} is negative"
        ));
    }
    let mass = number(&body.mass, values, "mass")?;
    if mass < 0.0 {
        return Err(format!("body `{name}`: mass = {mass} is negative"));
    }
    let mut tensor = Matrix3::zeros();
    for r in 0..3 {
        for c in 0..3 {
            tensor[(r, c)] = number(&body.inertia[r][c], values, "inertia")?;
        }
    }
    let scale = tensor.abs().max().max(f64::MIN_POSITIVE);
    let smallest = tensor.symmetric_eigenvalues().min();
    if smallest < -1e-12 * scale {
        return Err(format!(
            "body `{name}`: the inertia has the negative eigenvalue {smallest}; an inertia tensor is positive semidefinite"
        ));
    }
    let rotation = crate::spatial::Pose::from_xyz_rpy(
        [0.0; 3],
        triple(&body.inertia_rpy, values, "inertia_rpy")?,
    )
    .rotation;
    let com = Vector3::from(triple(&body.com, values, "com")?);
    let inertia = RigidInertia::new(mass, com, rotation * tensor * rotation.transpose());
    Ok((joint, origin, inertia, damping))
}

impl Model {
    /// The spatial bodies of the model's kinematic tree (empty unless its
    /// `[[bodies]]` have joints).
    pub fn spatial_bodies(&self) -> &[SpatialBody] {
        self.dynamics.as_ref().map_or(&[], |d| &d.spatial)
    }

    /// Whether the model is a kinematic tree of spatial bodies, whose dynamics are
    /// evaluated numerically ([`Model::tree_dynamics`]).
    pub fn is_spatial(&self) -> bool {
        !self.spatial_bodies().is_empty()
    }

    /// The spatial bodies at the current parameter values, with gravity (zero when
    /// the file gives none), the joints' damping and B. Fails, naming the body and
    /// key, when a value makes a number invalid (a negative mass, a zero axis), or
    /// for a model without spatial bodies.
    pub fn tree_dynamics(&self) -> Result<TreeDynamics, ModelError> {
        let values = self.parameter_values();
        let fail = |why: String| self.flag_error(ErrorKind::Value, why);
        if !self.is_spatial() {
            return Err(self.flag_error(
                ErrorKind::Structure,
                format!(
                    "`{}` has no spatial bodies (bodies with a joint)",
                    self.name
                ),
            ));
        }
        let n = self.coordinates.len();
        let mut bodies = Vec::new();
        let mut coordinates = Vec::new();
        let mut damping = vec![0.0; n];
        for b in self.spatial_bodies() {
            let (joint, origin, inertia, d) = body_numbers(b, &values).map_err(fail)?;
            if let Some(k) = b.joint.coordinate {
                coordinates.push(k);
                damping[k] = d;
            }
            bodies.push(Body::new(&b.name, b.parent, joint, origin, inertia));
        }
        let gravity = match self.gravity() {
            Some(g) if g.len() == 3 => Vector3::from(
                triple(
                    &[g[0].clone(), g[1].clone(), g[2].clone()],
                    &values,
                    "dynamics.gravity",
                )
                .map_err(fail)?,
            ),
            _ => Vector3::zeros(),
        };
        let tree = KinematicTree::new(bodies, gravity).map_err(|e| fail(e.to_string()))?;
        let rows = self.input_matrix().unwrap_or(&[]);
        let m = self.inputs.len();
        let mut input_matrix = DMatrix::zeros(n, m);
        for (i, row) in rows.iter().enumerate() {
            for (k, e) in row.iter().enumerate() {
                input_matrix[(i, k)] = number(e, &values, "dynamics.input_matrix").map_err(fail)?;
            }
        }
        Ok(TreeDynamics {
            tree,
            coordinates,
            damping,
            input_matrix,
        })
    }
}
