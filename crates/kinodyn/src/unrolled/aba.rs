//! The articulated-body algorithm over any [`Real`]: q̈ = M(q)⁻¹(τ − b(q, q̇)), as
//! [`crate::spatial::forward_dynamics`] (Featherstone 2008, §7.3).
//!
//! 1. Outward: vᵢ = Xᵢv_λ + Sᵢq̇ᵢ, cᵢ = vᵢ × Sᵢq̇ᵢ, pᴬᵢ = vᵢ ×* Iᵢvᵢ, Iᴬᵢ = Iᵢ.
//! 2. Inward: Uᵢ = IᴬᵢSᵢ, Dᵢ = SᵢᵀUᵢ, uᵢ = τᵢ − Sᵢᵀpᴬᵢ; the parent receives
//!    Xᵢᵀ(Iᴬᵢ − UᵢUᵢᵀ/Dᵢ)Xᵢ and Xᵢᵀ(pᴬᵢ + Iᵃᵢcᵢ + Uᵢuᵢ/Dᵢ).
//! 3. Outward from a₀ = (0, −g): a′ = Xᵢa_λ + cᵢ, q̈ᵢ = (uᵢ − Uᵢᵀa′)/Dᵢ,
//!    aᵢ = a′ + Sᵢq̈ᵢ.
//!
//! 1/Dᵢ is computed once per joint and multiplied.

use super::algebra::{
    Constant, Inertia, V6, add6, cross_force, cross_motion, dot6, scale6, subspace,
};
use super::real::Real;
use super::rnea::{base_acceleration, parent_poses};
use crate::spatial::KinematicTree;

/// q̈ (n entries) from q, q̇, τ (n entries each).
pub(super) fn forward_dynamics<S: Real>(
    tree: &KinematicTree,
    q: &[S],
    qdot: &[S],
    tau: &[S],
    k: Constant<'_, S>,
) -> Vec<S> {
    let bodies = tree.bodies();
    let nb = bodies.len();
    let poses = parent_poses(tree, q, k);
    let zero = [k(0.0); 6];
    let mut v: Vec<V6<S>> = Vec::with_capacity(nb);
    let mut c: Vec<V6<S>> = Vec::with_capacity(nb);
    let mut ia: Vec<Inertia<S>> = Vec::with_capacity(nb);
    let mut pa: Vec<V6<S>> = Vec::with_capacity(nb);
    for (i, b) in bodies.iter().enumerate() {
        let vp = b.parent.map_or(zero, |p| v[p]);
        let qd = tree.coordinate(i).map_or(k(0.0), |j| qdot[j]);
        let vj = scale6(&subspace(&b.joint, k), qd);
        let vi = add6(&poses[i].motion_to_child(&vp), &vj);
        let inertia = Inertia::constant(&b.inertia, k);
        c.push(cross_motion(&vi, &vj));
        pa.push(cross_force(&vi, &inertia.apply(&vi)));
        ia.push(inertia);
        v.push(vi);
    }
    let mut u_col: Vec<V6<S>> = vec![zero; nb];
    let mut d_inv = vec![k(0.0); nb];
    let mut u = vec![k(0.0); nb];
    for i in (0..nb).rev() {
        let s = subspace(&bodies[i].joint, k);
        let (ia_passed, pa_passed) = if let Some(j) = tree.coordinate(i) {
            u_col[i] = ia[i].apply(&s);
            d_inv[i] = k(1.0) / dot6(&s, &u_col[i]);
            u[i] = tau[j] - dot6(&s, &pa[i]);
            let ia_a = ia[i].minus_outer(&u_col[i], d_inv[i]);
            let pa_a = add6(
                &add6(&pa[i], &ia_a.apply(&c[i])),
                &scale6(&u_col[i], u[i] * d_inv[i]),
            );
            (ia_a, pa_a)
        } else {
            (ia[i], add6(&pa[i], &ia[i].apply(&c[i])))
        };
        if let Some(p) = bodies[i].parent {
            let carried = poses[i].inertia_to_parent(&ia_passed);
            ia[p] = ia[p].plus(&carried);
            pa[p] = add6(&pa[p], &poses[i].force_to_parent(&pa_passed));
        }
    }
    let mut a: Vec<V6<S>> = Vec::with_capacity(nb);
    let mut qddot = vec![k(0.0); tree.dof()];
    for (i, b) in bodies.iter().enumerate() {
        let ap = b
            .parent
            .map_or_else(|| base_acceleration(tree, k), |p| a[p]);
        let mut ai = add6(&poses[i].motion_to_child(&ap), &c[i]);
        if let Some(j) = tree.coordinate(i) {
            qddot[j] = (u[i] - dot6(&u_col[i], &ai)) * d_inv[i];
            ai = add6(&ai, &scale6(&subspace(&b.joint, k), qddot[j]));
        }
        a.push(ai);
    }
    qddot
}
