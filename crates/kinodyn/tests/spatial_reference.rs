//! The spatial algorithms on real arms against Pinocchio: the UR5 and the Panda arm
//! (fingers locked) of example-robot-data, and a double pendulum with every URDF
//! feature, at 20 random states each. The trees and the reference values are in
//! `tests/data/spatial/*.json`, written by `tools/spatial_reference.py` (which reads
//! each URDF and computes the values with Pinocchio). This test writes each tree back
//! as URDF text and reads it with [`kinodyn::urdf::read_urdf`], so the importer is
//! tested with the algorithms.

use kinodyn::spatial::{
    bias_forces, forward_dynamics, forward_kinematics, frame_jacobian, gravity_forces,
    inverse_dynamics, mass_matrix,
};
use nalgebra::{DMatrix, DVector};

#[path = "unrolled_support/robots.rs"]
mod robots;
use robots::{load, matrix, robot, vector};

/// |a − b| ≤ 1e-10 (1 + |b|), entry by entry in the max norm.
fn assert_close(what: &str, a: &DMatrix<f64>, b: &DMatrix<f64>) {
    let scale = 1.0 + b.amax();
    let err = (a - b).amax();
    assert!(err <= 1e-10 * scale, "{what}: error {err:e}\n{a}\nvs\n{b}");
}

fn column(v: DVector<f64>) -> DMatrix<f64> {
    DMatrix::from_column_slice(v.len(), 1, v.as_slice())
}

fn check(name: &str) {
    let data = load(name);
    let robot = robot(&data);
    let tree = &robot.tree;
    let coordinates: Vec<&str> = robot.joints.iter().map(|j| j.name.as_str()).collect();
    let expected: Vec<&str> = data["coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    assert_eq!(
        coordinates, expected,
        "{name}: the coordinates in Pinocchio's order"
    );
    let ee = data["end_effector"].as_str().unwrap();
    let ee_body = tree.bodies().iter().position(|b| b.name == ee).unwrap();
    for (k, s) in data["states"].as_array().unwrap().iter().enumerate() {
        let what = |object: &str| format!("{name} state {k}: {object}");
        let (q, v, tau, a) = (
            vector(&s["q"]),
            vector(&s["v"]),
            vector(&s["tau"]),
            vector(&s["a"]),
        );
        assert_close(&what("M"), &mass_matrix(tree, &q), &matrix(&s["M"]));
        assert_close(
            &what("b"),
            &column(bias_forces(tree, &q, &v)),
            &column(vector(&s["b"])),
        );
        assert_close(
            &what("gravity"),
            &column(gravity_forces(tree, &q)),
            &column(vector(&s["gravity"])),
        );
        assert_close(
            &what("rnea"),
            &column(inverse_dynamics(tree, &q, &v, &a)),
            &column(vector(&s["tau_rnea"])),
        );
        assert_close(
            &what("aba"),
            &column(forward_dynamics(tree, &q, &v, &tau)),
            &column(vector(&s["aba"])),
        );
        let pose = forward_kinematics(tree, &q)[ee_body];
        let mut homogeneous = DMatrix::identity(4, 4);
        homogeneous
            .view_mut((0, 0), (3, 3))
            .copy_from(&pose.rotation);
        homogeneous
            .view_mut((0, 3), (3, 1))
            .copy_from(&pose.translation);
        assert_close(
            &what("end-effector pose"),
            &homogeneous,
            &matrix(&s["ee_pose"]),
        );
        assert_close(
            &what("end-effector Jacobian"),
            &frame_jacobian(tree, &q, ee_body),
            &matrix(&s["ee_jacobian"]),
        );
    }
}

#[test]
fn the_ur5_agrees_with_pinocchio() {
    check("ur5");
}

#[test]
fn the_panda_arm_with_locked_fingers_agrees_with_pinocchio() {
    check("panda");
}

#[test]
fn the_double_pendulum_with_rotated_inertias_agrees_with_pinocchio() {
    check("double_pendulum");
}
