//! The recursive Newton-Euler algorithm (RNEA; Featherstone 2008, §5.3): inverse
//! dynamics τ = M(q)q̈ + b(q, q̇) of a kinematic tree in O(n).
//!
//! Outward, each body's velocity and acceleration (in its own frame):
//! vᵢ = Xᵢ v_λ + Sᵢq̇ᵢ, aᵢ = Xᵢ a_λ + Sᵢq̈ᵢ + vᵢ × Sᵢq̇ᵢ, from v₀ = 0 and a₀ = (0, −g)
//! (gravity as an upward acceleration of the base). The force each body needs:
//! fᵢ = Iᵢaᵢ + vᵢ ×* Iᵢvᵢ. Inward, τᵢ = Sᵢᵀfᵢ and f_λ += Xᵢᵀfᵢ.

use super::motion::{Force, Motion, cross_force, cross_motion, spatial};
use super::tree::KinematicTree;
use nalgebra::{DVector, Vector3};

/// τ = M(q)q̈ + b(q, q̇), n entries (N m or N), from q, q̇ and q̈ (n entries each).
///
/// # Panics
/// If a vector's length is not the tree's number of coordinates (see
/// [`KinematicTree::check_len`]).
pub fn inverse_dynamics(
    tree: &KinematicTree,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
    qddot: &DVector<f64>,
) -> DVector<f64> {
    tree.assert_lengths(&[("q", q), ("q_dot", qdot), ("q_ddot", qddot)]);
    let bodies = tree.bodies();
    let poses: Vec<_> = (0..bodies.len()).map(|i| tree.parent_pose(i, q)).collect();
    let base_acceleration = spatial(&Vector3::zeros(), &-tree.gravity());
    let mut v: Vec<Motion> = Vec::with_capacity(bodies.len());
    let mut f: Vec<Force> = Vec::with_capacity(bodies.len());
    let mut a: Vec<Motion> = Vec::with_capacity(bodies.len());
    for (i, b) in bodies.iter().enumerate() {
        let x = &poses[i];
        let s = b.joint.motion_subspace();
        let (vp, ap) = match b.parent {
            Some(p) => (v[p], a[p]),
            None => (Motion::zeros(), base_acceleration),
        };
        let vj = s * tree.at(i, qdot);
        let vi = x.motion_to_child(&vp) + vj;
        let ai = x.motion_to_child(&ap) + s * tree.at(i, qddot) + cross_motion(&vi, &vj);
        let h = b.inertia.momentum(&vi);
        f.push(b.inertia.momentum(&ai) + cross_force(&vi, &h));
        v.push(vi);
        a.push(ai);
    }
    let mut tau = DVector::zeros(tree.dof());
    for i in (0..bodies.len()).rev() {
        if let Some(k) = tree.coordinate(i) {
            tau[k] = bodies[i].joint.motion_subspace().dot(&f[i]);
        }
        if let Some(p) = bodies[i].parent {
            let fp = poses[i].force_to_parent(&f[i]);
            f[p] += fp;
        }
    }
    tau
}

/// b(q, q̇) = τ at q̈ = 0: the velocity and gravity forces, n entries.
pub fn bias_forces(tree: &KinematicTree, q: &DVector<f64>, qdot: &DVector<f64>) -> DVector<f64> {
    inverse_dynamics(tree, q, qdot, &DVector::zeros(tree.dof()))
}

/// The gravity forces ∂V/∂q = τ at q̇ = q̈ = 0, n entries.
pub fn gravity_forces(tree: &KinematicTree, q: &DVector<f64>) -> DVector<f64> {
    let zero = DVector::zeros(tree.dof());
    inverse_dynamics(tree, q, &zero, &zero)
}
