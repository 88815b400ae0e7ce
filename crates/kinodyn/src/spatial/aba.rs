//! The articulated-body algorithm (ABA; Featherstone 2008, §7.3): forward dynamics
//! q̈ = M(q)⁻¹(τ − b(q, q̇)) of a kinematic tree in O(n), without forming M.
//!
//! 1. Outward: vᵢ = Xᵢv_λ + Sᵢq̇ᵢ, the velocity-product acceleration cᵢ = vᵢ × Sᵢq̇ᵢ,
//!    and the bias force pᵢ = vᵢ ×* Iᵢvᵢ; Iᴬᵢ = Iᵢ, pᴬᵢ = pᵢ.
//! 2. Inward: Uᵢ = IᴬᵢSᵢ, Dᵢ = SᵢᵀUᵢ, uᵢ = τᵢ − Sᵢᵀpᴬᵢ; the parent receives
//!    Xᵢᵀ(Iᴬᵢ − UᵢUᵢᵀ/Dᵢ)Xᵢ and Xᵢᵀ(pᴬᵢ + Iᵃᵢcᵢ + Uᵢuᵢ/Dᵢ).
//! 3. Outward, from a₀ = (0, −g): a′ = Xᵢa_λ + cᵢ, q̈ᵢ = (uᵢ − Uᵢᵀa′)/Dᵢ, aᵢ = a′ + Sᵢq̈ᵢ.
//!
//! A fixed joint passes its whole articulated inertia to the parent (no Dᵢ).

use super::motion::{Force, Motion, cross_force, cross_motion, spatial};
use super::tree::KinematicTree;
use nalgebra::{DVector, Matrix6, Vector3};

/// q̈ (rad/s² or m/s²), n entries, from q, q̇ and the joint forces τ (n entries each).
/// A joint whose articulated inertia Dᵢ is zero (nothing with mass moves with it)
/// gives a non-finite q̈ᵢ, which the caller must treat as a singular model.
///
/// # Panics
/// If a vector's length is not the tree's number of coordinates.
pub fn forward_dynamics(
    tree: &KinematicTree,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
    tau: &DVector<f64>,
) -> DVector<f64> {
    tree.assert_lengths(&[("q", q), ("q_dot", qdot), ("tau", tau)]);
    let bodies = tree.bodies();
    let nb = bodies.len();
    let poses: Vec<_> = (0..nb).map(|i| tree.parent_pose(i, q)).collect();
    let mut v: Vec<Motion> = Vec::with_capacity(nb);
    let mut c: Vec<Motion> = Vec::with_capacity(nb);
    let mut ia: Vec<Matrix6<f64>> = Vec::with_capacity(nb);
    let mut pa: Vec<Force> = Vec::with_capacity(nb);
    for (i, b) in bodies.iter().enumerate() {
        let vp = b.parent.map_or(Motion::zeros(), |p| v[p]);
        let vj = b.joint.motion_subspace() * tree.at(i, qdot);
        let vi = poses[i].motion_to_child(&vp) + vj;
        c.push(cross_motion(&vi, &vj));
        ia.push(b.inertia.matrix());
        pa.push(cross_force(&vi, &b.inertia.momentum(&vi)));
        v.push(vi);
    }
    let mut u_col: Vec<Force> = vec![Force::zeros(); nb];
    let mut d = vec![0.0; nb];
    let mut u = vec![0.0; nb];
    for i in (0..nb).rev() {
        let s = bodies[i].joint.motion_subspace();
        let (ia_passed, pa_passed) = if tree.coordinate(i).is_some() {
            u_col[i] = ia[i] * s;
            d[i] = s.dot(&u_col[i]);
            u[i] = tree.at(i, tau) - s.dot(&pa[i]);
            let ia_a = ia[i] - u_col[i] * u_col[i].transpose() / d[i];
            let pa_a = pa[i] + ia_a * c[i] + u_col[i] * (u[i] / d[i]);
            (ia_a, pa_a)
        } else {
            (ia[i], pa[i] + ia[i] * c[i])
        };
        if let Some(p) = bodies[i].parent {
            let x = poses[i].motion_matrix();
            let carried = x.transpose() * ia_passed * x;
            ia[p] += carried;
            pa[p] += x.transpose() * pa_passed;
        }
    }
    let base_acceleration = spatial(&Vector3::zeros(), &-tree.gravity());
    let mut a: Vec<Motion> = Vec::with_capacity(nb);
    let mut qddot = DVector::zeros(tree.dof());
    for (i, b) in bodies.iter().enumerate() {
        let ap = b.parent.map_or(base_acceleration, |p| a[p]);
        let mut ai = poses[i].motion_to_child(&ap) + c[i];
        if let Some(k) = tree.coordinate(i) {
            qddot[k] = (u[i] - u_col[i].dot(&ai)) / d[i];
            ai += b.joint.motion_subspace() * qddot[k];
        }
        a.push(ai);
    }
    qddot
}
