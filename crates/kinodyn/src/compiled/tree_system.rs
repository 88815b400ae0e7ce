//! A kinematic tree of spatial bodies as a dynamic system, evaluated numerically by
//! the recursive algorithms of [`crate::spatial`]:
//!
//! ```text
//! M(q)q̈ + b(q, q̇) + D q̇ = B u,   x = (q, q̇) ∈ ℝ²ⁿ,
//! ```
//!
//! q̈ by the articulated-body algorithm with τ = B u − D q̇ (ABA, O(n)), b by the
//! recursive Newton-Euler algorithm (RNEA), M by the composite-rigid-body algorithm
//! (CRBA). D = diag(dᵢ) is the joints' viscous damping (N m s/rad, N s/m), B the
//! model's constant input matrix. Vectors are in the model's coordinate order. The
//! energy is E = T + V = ½ q̇ᵀM(q)q̇ − Σᵢ mᵢ gᵀcᵢ(q) (J), cᵢ body i's centre of mass in
//! the world.

use crate::model::{Model, ModelError, TreeDynamics};
use crate::sim::{System, SystemError};
use crate::spatial::{self, Pose};
use nalgebra::{DMatrix, DVector};

/// A model with spatial bodies, run as ẋ = (q̇, q̈(q, q̇, u)).
///
/// ```
/// use kinodyn::compiled::TreeSystem;
/// use kinodyn::model::Model;
/// use kinodyn::sim::System;
/// let text = r#"
/// [coordinates]
/// q = { kind = "angle" }
/// [dynamics]
/// gravity = [0, 0, -9.81]
/// [[bodies]]
/// name = "bob"
/// joint = { type = "revolute", coordinate = "q", axis = [0, 1, 0] }
/// mass = 2
/// com = [0, 0, -0.5]
/// "#;
/// let pendulum = TreeSystem::from_model(&Model::from_str(text, "bob.toml").unwrap()).unwrap();
/// let mut dx = [0.0; 2];
/// pendulum.rhs(0.0, &[0.3, 0.0], &[], &mut dx).unwrap();
/// assert!((dx[1] + 9.81 / 0.5 * 0.3f64.sin()).abs() < 1e-12); // q̈ = −(g/l) sin q
/// ```
#[derive(Debug, Clone)]
pub struct TreeSystem {
    dynamics: TreeDynamics,
    state_names: Vec<String>,
    input_names: Vec<String>,
}

impl TreeSystem {
    /// The model's tree at its current parameter values.
    pub fn from_model(model: &Model) -> Result<TreeSystem, ModelError> {
        Ok(TreeSystem {
            dynamics: model.tree_dynamics()?,
            state_names: super::dynamic_state_names(model),
            input_names: model.inputs().to_vec(),
        })
    }

    /// The tree, its coordinate map, damping and B.
    pub fn dynamics(&self) -> &TreeDynamics {
        &self.dynamics
    }

    /// The number n of coordinates.
    pub fn n_coordinates(&self) -> usize {
        self.dynamics.coordinates.len()
    }

    /// A vector in the model's coordinate order written in the tree's.
    fn to_tree(&self, x: &[f64]) -> DVector<f64> {
        DVector::from_iterator(
            self.n_coordinates(),
            self.dynamics.coordinates.iter().map(|&k| x[k]),
        )
    }

    /// A vector in the tree's coordinate order written in the model's.
    fn to_model(&self, x: &DVector<f64>) -> DVector<f64> {
        let mut out = DVector::zeros(x.len());
        for (t, &k) in self.dynamics.coordinates.iter().enumerate() {
            out[k] = x[t];
        }
        out
    }

    fn damping_force(&self, qdot: &[f64]) -> DVector<f64> {
        DVector::from_iterator(
            qdot.len(),
            qdot.iter().zip(&self.dynamics.damping).map(|(v, d)| d * v),
        )
    }

    /// M(q), n × n (kg m², kg m, kg), by the CRBA.
    pub fn mass_matrix(&self, q: &[f64]) -> DMatrix<f64> {
        let m = spatial::mass_matrix(&self.dynamics.tree, &self.to_tree(q));
        let map = &self.dynamics.coordinates;
        DMatrix::from_fn(q.len(), q.len(), |i, j| {
            let (a, b) = (position(map, i), position(map, j));
            m[(a, b)]
        })
    }

    /// b(q, q̇) = C(q, q̇)q̇ + g(q) + D q̇ (N m or N): the RNEA at q̈ = 0, plus damping.
    pub fn bias(&self, q: &[f64], qdot: &[f64]) -> DVector<f64> {
        let b = spatial::bias_forces(&self.dynamics.tree, &self.to_tree(q), &self.to_tree(qdot));
        self.to_model(&b) + self.damping_force(qdot)
    }

    /// g(q), the generalised gravity forces (the RNEA at q̇ = q̈ = 0).
    pub fn gravity(&self, q: &[f64]) -> DVector<f64> {
        self.to_model(&spatial::gravity_forces(
            &self.dynamics.tree,
            &self.to_tree(q),
        ))
    }

    /// τ = M(q)q̈ + b(q, q̇) (the RNEA, plus damping).
    pub fn inverse_dynamics(&self, q: &[f64], qdot: &[f64], qddot: &[f64]) -> DVector<f64> {
        let tau = spatial::inverse_dynamics(
            &self.dynamics.tree,
            &self.to_tree(q),
            &self.to_tree(qdot),
            &self.to_tree(qddot),
        );
        self.to_model(&tau) + self.damping_force(qdot)
    }

    /// q̈ = M(q)⁻¹(B u − b(q, q̇)) by the ABA; non-finite where M(q) is singular.
    pub fn acceleration(&self, q: &[f64], qdot: &[f64], u: &[f64]) -> DVector<f64> {
        let tau =
            &self.dynamics.input_matrix * DVector::from_column_slice(u) - self.damping_force(qdot);
        let qdd = spatial::forward_dynamics(
            &self.dynamics.tree,
            &self.to_tree(q),
            &self.to_tree(qdot),
            &self.to_tree(tau.as_slice()),
        );
        self.to_model(&qdd)
    }

    /// Every body's frame in the world at q, in body order.
    pub fn frames(&self, q: &[f64]) -> Vec<Pose> {
        spatial::forward_kinematics(&self.dynamics.tree, &self.to_tree(q))
    }

    /// The 6 × n Jacobian of body `body`'s frame, (ṗ, ω) = J q̇ in the world's axes
    /// ([`spatial::frame_jacobian`]), its columns in the model's coordinate order.
    pub fn frame_jacobian(&self, q: &[f64], body: usize) -> DMatrix<f64> {
        let j = spatial::frame_jacobian(&self.dynamics.tree, &self.to_tree(q), body);
        let map = &self.dynamics.coordinates;
        DMatrix::from_fn(6, q.len(), |r, c| j[(r, position(map, c))])
    }

    /// T = ½ q̇ᵀM(q)q̇ (J).
    pub fn kinetic_energy(&self, q: &[f64], qdot: &[f64]) -> f64 {
        let v = DVector::from_column_slice(qdot);
        0.5 * v.dot(&(self.mass_matrix(q) * &v))
    }

    /// V = −Σᵢ mᵢ gᵀcᵢ(q) (J), cᵢ body i's centre of mass in the world.
    pub fn potential_energy(&self, q: &[f64]) -> f64 {
        let tree = &self.dynamics.tree;
        let g = tree.gravity();
        self.frames(q)
            .iter()
            .zip(tree.bodies())
            .map(|(pose, b)| {
                let c = pose.rotation * b.inertia.com + pose.translation;
                -b.inertia.mass * g.dot(&c)
            })
            .sum()
    }
}

/// The tree coordinate of model coordinate `k`.
fn position(map: &[usize], k: usize) -> usize {
    map.iter()
        .position(|&m| m == k)
        .expect("every model coordinate is a joint's")
}

impl System for TreeSystem {
    fn dim(&self) -> usize {
        2 * self.n_coordinates()
    }
    fn n_inputs(&self) -> usize {
        self.input_names.len()
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), SystemError> {
        let n = self.n_coordinates();
        let (q, qdot) = x.split_at(n);
        let qdd = self.acceleration(q, qdot, u);
        if !qdd.iter().all(|v| v.is_finite()) {
            return Err(SystemError::SingularMassMatrix);
        }
        dx[..n].copy_from_slice(qdot);
        dx[n..].copy_from_slice(qdd.as_slice());
        Ok(())
    }
    fn energy(&self, x: &[f64]) -> Option<f64> {
        let (q, qdot) = x.split_at(self.n_coordinates());
        Some(self.kinetic_energy(q, qdot) + self.potential_energy(q))
    }
    fn state_names(&self) -> Vec<String> {
        self.state_names.clone()
    }
    fn input_names(&self) -> Vec<String> {
        self.input_names.clone()
    }
}
