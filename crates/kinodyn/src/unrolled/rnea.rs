//! The recursive Newton-Euler algorithm over any [`Real`]: τ = M(q)q̈ + b(q, q̇), as
//! [`crate::spatial::inverse_dynamics`] (Featherstone 2008, §5.3).
//!
//! Outward: vᵢ = Xᵢv_λ + Sᵢq̇ᵢ, aᵢ = Xᵢa_λ + Sᵢq̈ᵢ + vᵢ × Sᵢq̇ᵢ from v₀ = 0,
//! a₀ = (0, −g), and fᵢ = Iᵢaᵢ + vᵢ ×* Iᵢvᵢ. Inward: τᵢ = Sᵢᵀfᵢ, f_λ += Xᵢᵀfᵢ.

use super::algebra::{
    Constant, Frame, Inertia, ParentPose, V6, add6, cross_force, cross_motion, dot6, scale6,
    subspace,
};
use super::real::Real;
use crate::spatial::KinematicTree;

/// The pose of every body in its parent at q.
pub(super) fn parent_poses<S: Real>(
    tree: &KinematicTree,
    q: &[S],
    k: Constant<'_, S>,
) -> Vec<ParentPose<S>> {
    tree.bodies()
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let qi = tree.coordinate(i).map_or(k(0.0), |c| q[c]);
            ParentPose {
                origin: Frame::constant(&b.origin, k),
                joint: Frame::joint(&b.joint, qi, k),
            }
        })
        .collect()
}

/// a₀ = (0, −g), the base's acceleration standing for gravity.
pub(super) fn base_acceleration<S: Real>(tree: &KinematicTree, k: Constant<'_, S>) -> V6<S> {
    let g = tree.gravity();
    [k(0.0), k(0.0), k(0.0), k(-g[0]), k(-g[1]), k(-g[2])]
}

/// τ (n entries) from q, q̇, q̈ (n entries each).
pub(super) fn inverse_dynamics<S: Real>(
    tree: &KinematicTree,
    q: &[S],
    qdot: &[S],
    qddot: &[S],
    k: Constant<'_, S>,
) -> Vec<S> {
    let bodies = tree.bodies();
    let poses = parent_poses(tree, q, k);
    let zero = [k(0.0); 6];
    let mut v: Vec<V6<S>> = Vec::with_capacity(bodies.len());
    let mut a: Vec<V6<S>> = Vec::with_capacity(bodies.len());
    let mut f: Vec<V6<S>> = Vec::with_capacity(bodies.len());
    for (i, b) in bodies.iter().enumerate() {
        let s = subspace(&b.joint, k);
        let (vp, ap) = match b.parent {
            Some(p) => (v[p], a[p]),
            None => (zero, base_acceleration(tree, k)),
        };
        let (qd, qdd) = tree
            .coordinate(i)
            .map_or((k(0.0), k(0.0)), |c| (qdot[c], qddot[c]));
        let vj = scale6(&s, qd);
        let vi = add6(&poses[i].motion_to_child(&vp), &vj);
        let ai = add6(
            &add6(&poses[i].motion_to_child(&ap), &scale6(&s, qdd)),
            &cross_motion(&vi, &vj),
        );
        let inertia = Inertia::constant(&b.inertia, k);
        f.push(add6(
            &inertia.apply(&ai),
            &cross_force(&vi, &inertia.apply(&vi)),
        ));
        v.push(vi);
        a.push(ai);
    }
    let mut tau = vec![k(0.0); tree.dof()];
    for i in (0..bodies.len()).rev() {
        if let Some(c) = tree.coordinate(i) {
            tau[c] = dot6(&subspace(&bodies[i].joint, k), &f[i]);
        }
        if let Some(p) = bodies[i].parent {
            let fp = poses[i].force_to_parent(&f[i]);
            f[p] = add6(&f[p], &fp);
        }
    }
    tau
}
