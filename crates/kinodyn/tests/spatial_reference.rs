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
use kinodyn::urdf::{UrdfOptions, UrdfRobot, read_urdf};
use nalgebra::{DMatrix, DVector, Vector3};
use serde_json::Value;

fn load(robot: &str) -> Value {
    let path = format!(
        "{}/tests/data/spatial/{robot}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn triple(v: &Value) -> String {
    let n = numbers(v);
    format!("{:?} {:?} {:?}", n[0], n[1], n[2])
}

/// The URDF text of the tree in the reference file.
fn urdf_text(data: &Value) -> String {
    let mut out = format!("<robot name='{}'>\n", data["robot"].as_str().unwrap());
    for link in data["links"].as_array().unwrap() {
        out += &format!("<link name='{}'>", link["name"].as_str().unwrap());
        if let Some(mass) = link.get("mass") {
            let i = numbers(&link["inertia"]);
            out += &format!(
                "<inertial><origin xyz='{}' rpy='{}'/><mass value='{:?}'/>\
                 <inertia ixx='{:?}' ixy='{:?}' ixz='{:?}' iyy='{:?}' iyz='{:?}' izz='{:?}'/></inertial>",
                triple(&link["com_xyz"]),
                triple(&link["com_rpy"]),
                mass.as_f64().unwrap(),
                i[0],
                i[1],
                i[2],
                i[3],
                i[4],
                i[5]
            );
        }
        out += "</link>\n";
    }
    for joint in data["joints"].as_array().unwrap() {
        out += &format!(
            "<joint name='{}' type='{}'><parent link='{}'/><child link='{}'/><origin xyz='{}' rpy='{}'/>",
            joint["name"].as_str().unwrap(),
            joint["type"].as_str().unwrap(),
            joint["parent"].as_str().unwrap(),
            joint["child"].as_str().unwrap(),
            triple(&joint["origin_xyz"]),
            triple(&joint["origin_rpy"]),
        );
        if let Some(axis) = joint.get("axis") {
            out += &format!("<axis xyz='{}'/>", triple(axis));
        }
        if let Some(m) = joint.get("mimic") {
            out += &format!(
                "<mimic joint='{}' multiplier='{:?}' offset='{:?}'/>",
                m["joint"].as_str().unwrap(),
                m["multiplier"].as_f64().unwrap(),
                m["offset"].as_f64().unwrap()
            );
        }
        out += "</joint>\n";
    }
    out + "</robot>\n"
}

fn robot(data: &Value) -> UrdfRobot {
    let locked = data["locked"]
        .as_object()
        .map(|m| {
            m.iter()
                .map(|(k, v)| (k.clone(), v.as_f64().unwrap()))
                .collect()
        })
        .unwrap_or_default();
    let options = UrdfOptions {
        locked,
        gravity: Vector3::from_vec(numbers(&data["gravity"])),
    };
    read_urdf(&urdf_text(data), &options).unwrap()
}

fn vector(v: &Value) -> DVector<f64> {
    DVector::from_vec(numbers(v))
}

fn matrix(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v.as_array().unwrap().iter().map(numbers).collect();
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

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
