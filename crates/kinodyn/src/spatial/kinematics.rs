//! Forward kinematics of a kinematic tree: every body's pose in the world, and the
//! Jacobian of a body frame's velocity.

use super::joint::JointKind;
use super::pose::Pose;
use super::tree::KinematicTree;
use nalgebra::{DMatrix, DVector};

/// The pose of every body's frame in the world at q, in tree order:
/// ⁰Tᵢ = ⁰T_λ ∘ originᵢ ∘ jointᵢ(qᵢ).
///
/// # Panics
/// If `q`'s length is not the tree's number of coordinates.
pub fn forward_kinematics(tree: &KinematicTree, q: &DVector<f64>) -> Vec<Pose> {
    tree.assert_lengths(&[("q", q)]);
    let mut world: Vec<Pose> = Vec::with_capacity(tree.bodies().len());
    for (i, b) in tree.bodies().iter().enumerate() {
        let local = tree.parent_pose(i, q);
        let pose = match b.parent {
            Some(p) => world[p].compose(&local),
            None => local,
        };
        world.push(pose);
    }
    world
}

/// The 6 × n Jacobian J(q) of body `body`'s frame: (ṗ, ω) = J q̇, with ṗ the velocity
/// of the frame's origin (m/s) and ω its angular velocity (rad/s), both in the world's
/// axes (the linear part first, as robotics texts and Pinocchio's LOCAL_WORLD_ALIGNED
/// frame Jacobian write it). Column k is (zₖ × (p − oₖ), zₖ) for a revolute joint with
/// world axis zₖ through oₖ, and (zₖ, 0) for a prismatic one, for each joint between
/// the body and the world; the others are zero.
///
/// # Panics
/// If `q`'s length is not the tree's number of coordinates, or `body` is out of range.
pub fn frame_jacobian(tree: &KinematicTree, q: &DVector<f64>, body: usize) -> DMatrix<f64> {
    let world = forward_kinematics(tree, q);
    let bodies = tree.bodies();
    let p = world[body].translation;
    let mut jac = DMatrix::zeros(6, tree.dof());
    let mut j = Some(body);
    while let Some(i) = j {
        if let Some(k) = tree.coordinate(i) {
            let frame = &world[i];
            let (lin, ang) = match bodies[i].joint.kind {
                JointKind::Revolute(a) => {
                    let z = frame.rotation * a;
                    (z.cross(&(p - frame.translation)), z)
                }
                JointKind::Prismatic(a) => (frame.rotation * a, nalgebra::Vector3::zeros()),
                JointKind::Fixed => unreachable!("a fixed joint has no coordinate"),
            };
            jac.fixed_view_mut::<3, 1>(0, k).copy_from(&lin);
            jac.fixed_view_mut::<3, 1>(3, k).copy_from(&ang);
        }
        j = bodies[i].parent;
    }
    jac
}
