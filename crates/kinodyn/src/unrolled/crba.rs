//! The composite-rigid-body algorithm over any [`Real`]: M(q), as
//! [`crate::spatial::mass_matrix`] (Featherstone 2008, §6.2).
//!
//! Inward, I^cᵢ = Iᵢ + Σ_children X_jᵀ I^c_j X_j; then M_ii = SᵢᵀI^cᵢSᵢ and, with
//! F = I^cᵢSᵢ carried towards the root by F ← X_jᵀF, M_ij = M_ji = S_jᵀF.

use super::algebra::{Constant, Inertia, dot6, subspace};
use super::real::Real;
use super::rnea::parent_poses;
use crate::spatial::KinematicTree;

/// M(q), n × n by rows (both triangles).
pub(super) fn mass_matrix<S: Real>(tree: &KinematicTree, q: &[S], k: Constant<'_, S>) -> Vec<S> {
    let bodies = tree.bodies();
    let poses = parent_poses(tree, q, k);
    let mut composite: Vec<Inertia<S>> = bodies
        .iter()
        .map(|b| Inertia::constant(&b.inertia, k))
        .collect();
    for i in (0..bodies.len()).rev() {
        if let Some(p) = bodies[i].parent {
            let carried = poses[i].inertia_to_parent(&composite[i]);
            composite[p] = composite[p].plus(&carried);
        }
    }
    let n = tree.dof();
    let mut m = vec![k(0.0); n * n];
    for i in 0..bodies.len() {
        let Some(ki) = tree.coordinate(i) else {
            continue;
        };
        let s = subspace(&bodies[i].joint, k);
        let mut f = composite[i].apply(&s);
        m[ki * n + ki] = dot6(&s, &f);
        let mut j = i;
        while let Some(p) = bodies[j].parent {
            f = poses[j].force_to_parent(&f);
            j = p;
            if let Some(kj) = tree.coordinate(j) {
                let mij = dot6(&subspace(&bodies[j].joint, k), &f);
                m[ki * n + kj] = mij;
                m[kj * n + ki] = mij;
            }
        }
    }
    m
}
