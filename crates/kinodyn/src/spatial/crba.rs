//! The composite-rigid-body algorithm (CRBA; Featherstone 2008, §6.2): the joint-space
//! mass matrix M(q) of a kinematic tree.
//!
//! Inward, each body's composite inertia (itself and everything it carries):
//! I^cᵢ = Iᵢ + Σ_children X_jᵀ I^c_j X_j. Then M_ii = Sᵢᵀ I^cᵢ Sᵢ and, walking from i to
//! the root with F = I^cᵢSᵢ carried by F ← X_jᵀF, M_ij = M_ji = S_jᵀF for each ancestor j.

use super::tree::KinematicTree;
use nalgebra::{DMatrix, DVector, Matrix6};

/// M(q), n × n, symmetric positive definite when every moving joint carries mass
/// (kg m², kg m or kg entries).
///
/// # Panics
/// If `q`'s length is not the tree's number of coordinates.
pub fn mass_matrix(tree: &KinematicTree, q: &DVector<f64>) -> DMatrix<f64> {
    tree.assert_lengths(&[("q", q)]);
    let bodies = tree.bodies();
    let poses: Vec<_> = (0..bodies.len()).map(|i| tree.parent_pose(i, q)).collect();
    let transforms: Vec<Matrix6<f64>> = poses.iter().map(|p| p.motion_matrix()).collect();
    let mut composite: Vec<Matrix6<f64>> = bodies.iter().map(|b| b.inertia.matrix()).collect();
    for i in (0..bodies.len()).rev() {
        if let Some(p) = bodies[i].parent {
            let x = &transforms[i];
            let carried = x.transpose() * composite[i] * x;
            composite[p] += carried;
        }
    }
    let n = tree.dof();
    let mut m = DMatrix::zeros(n, n);
    for i in 0..bodies.len() {
        let Some(ki) = tree.coordinate(i) else {
            continue;
        };
        let mut f = composite[i] * bodies[i].joint.motion_subspace();
        m[(ki, ki)] = bodies[i].joint.motion_subspace().dot(&f);
        let mut j = i;
        while let Some(p) = bodies[j].parent {
            f = poses[j].force_to_parent(&f);
            j = p;
            if let Some(kj) = tree.coordinate(j) {
                let mij = bodies[j].joint.motion_subspace().dot(&f);
                m[(ki, kj)] = mij;
                m[(kj, ki)] = mij;
            }
        }
    }
    m
}
