//! Spatial bodies in the model file, and URDF robots as models.
//!
//! - A hand-written model file of a spatial double pendulum gives the closed-form
//!   M(q) and gravity torques, also with a parameter overridden.
//! - The 3-DOF arm fixture (`tests/data/urdf/arm3.urdf`: an empty root, a continuous
//!   joint, a signed axis, rpy origins, a massless link, a prismatic joint, inertial
//!   rpy, a welded tool, a transmission) imported as a model file and loaded again
//!   gives the M(q) and q̈ of the tree read from the URDF directly, to 1e-12.
//! - The UR5 of `tests/data/spatial/ur5.json` (Pinocchio's numbers) falling under
//!   gravity with τ = 0 from a state of the file, DOPRI5 at rtol = atol = 1e-10 over
//!   5 s: its energy (from the CRBA and forward kinematics, a route apart from the
//!   ABA that drives it) drifts by less than 1e-8 relative; M at the file's first
//!   state is Pinocchio's.
//! - Mistakes of spatial bodies are refused at their line and column.

use kinodyn::compiled::{self, CompiledSystem, SystemSpec, TreeSystem};
use kinodyn::model::{ErrorKind, Model};
use kinodyn::sim::{Dopri5Options, Input, Method, Options, Status, System, simulate};
use kinodyn::spatial::{forward_dynamics, mass_matrix};
use kinodyn::urdf::{UrdfOptions, read_urdf};
use nalgebra::DVector;
use serde_json::Value;

const PENDULUM: &str = r#"
name = "double_pendulum_3d"
[coordinates]
q1 = { kind = "angle" }
q2 = { kind = "angle" }
[parameters]
m1 = 1.5
m2 = 0.7
l1 = 0.8
lc2 = 0.4
g = 9.81
[inputs]
names = ["tau1", "tau2"]
[dynamics]
gravity = [0, 0, "-g"]
input_matrix = [[1, 0], [0, 1]]

[[bodies]]
name = "upper"
joint = { type = "revolute", coordinate = "q1", axis = [0, 1, 0] }
mass = "m1"
com = [0, 0, "-l1"]

[[bodies]]
name = "lower"
parent = "upper"
joint = { type = "continuous", coordinate = "q2", axis = [0, 1, 0], xyz = [0, 0, "-l1"] }
mass = "m2"
com = [0, 0, "-lc2"]
inertia = [[0.01, 0, 0], [0, 0.02, 0], [0, 0, 0.01]]
"#;

/// The point-mass-and-rod double pendulum swinging in the x-z plane about y, q from
/// the downward vertical: M and the gravity torques in closed form.
fn pendulum_closed_form(
    q: [f64; 2],
    (m1, m2, l1, lc2, g, iy): (f64, f64, f64, f64, f64, f64),
) -> ([[f64; 2]; 2], [f64; 2]) {
    let c2 = q[1].cos();
    let m11 = m1 * l1 * l1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + iy;
    let m12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + iy;
    let m22 = m2 * lc2 * lc2 + iy;
    let g1 = (m1 * l1 + m2 * l1) * g * q[0].sin() + m2 * lc2 * g * (q[0] + q[1]).sin();
    let g2 = m2 * lc2 * g * (q[0] + q[1]).sin();
    ([[m11, m12], [m12, m22]], [g1, g2])
}

#[test]
fn a_spatial_double_pendulum_has_the_closed_form_mass_matrix() {
    let model = Model::from_str(PENDULUM, "pendulum.toml").unwrap();
    assert!(model.is_spatial());
    let system = TreeSystem::from_model(&model).unwrap();
    for (model, p) in [
        (model.clone(), (1.5, 0.7, 0.8, 0.4, 9.81, 0.02)),
        (
            model.with_params(&[("l1", 1.1), ("g", 1.62)]).unwrap(),
            (1.5, 0.7, 1.1, 0.4, 1.62, 0.02),
        ),
    ] {
        let system = TreeSystem::from_model(&model).unwrap();
        for q in [[0.3, -0.7], [2.0, 1.1], [-1.2, 3.0]] {
            let (m, g) = pendulum_closed_form(q, p);
            let got = system.mass_matrix(&q);
            let grav = system.gravity(&q);
            for i in 0..2 {
                assert!((grav[i] - g[i]).abs() < 1e-12, "{q:?} g{i}");
                for j in 0..2 {
                    assert!((got[(i, j)] - m[i][j]).abs() < 1e-12, "{q:?} M{i}{j}");
                }
            }
        }
    }
    // compiled::system gives the tree system for the model's own form
    let built = compiled::system(&model, &SystemSpec::default()).unwrap();
    assert!(matches!(built, CompiledSystem::Tree(_)));
    let mut dx = [0.0; 4];
    built
        .rhs(0.0, &[0.3, -0.7, 0.0, 0.0], &[0.0, 0.0], &mut dx)
        .unwrap();
    let qdd = system.acceleration(&[0.3, -0.7], &[0.0, 0.0], &[0.0, 0.0]);
    assert_eq!(&dx[2..], qdd.as_slice());
    // M q̈ + g = 0 at rest: the ABA's q̈ against the closed form
    let (m, g) = pendulum_closed_form([0.3, -0.7], (1.5, 0.7, 0.8, 0.4, 9.81, 0.02));
    for i in 0..2 {
        let r = m[i][0] * dx[2] + m[i][1] * dx[3] + g[i];
        assert!(r.abs() < 1e-12, "row {i}: {r}");
    }
}

fn arm3() -> String {
    let path = format!("{}/tests/data/urdf/arm3.urdf", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(path).unwrap()
}

/// A few states of the arm: q (the prismatic joint within its range), q̇, τ.
fn arm_states() -> Vec<([f64; 3], [f64; 3], [f64; 3])> {
    vec![
        ([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
        ([0.4, -1.1, 0.12], [0.7, -0.3, 0.2], [1.0, -2.0, 3.0]),
        ([-2.5, 1.7, 0.29], [-1.0, 0.9, -0.4], [-0.5, 0.25, -1.0]),
    ]
}

#[test]
fn an_imported_arm_has_the_dynamics_of_the_urdf_read_directly() {
    let text = arm3();
    let robot = read_urdf(&text, &UrdfOptions::default()).unwrap();
    let file = kinodyn::urdf::model_file(&robot, "arm3.urdf");
    // the written file loads by itself, and Model::from_urdf is that file
    let written = Model::from_str(&file, "arm3.toml").unwrap();
    let direct = Model::from_urdf(&text, "arm3.urdf", &UrdfOptions::default()).unwrap();
    assert_eq!(direct.text(), file);
    assert_eq!(
        written.coordinate_names(),
        ["waist", "shoulder_pitch", "extend"]
    );
    assert_eq!(
        written.inputs(),
        ["tau_waist", "tau_shoulder_pitch", "tau_extend"]
    );
    // the welded tool is merged: a massless frame left behind
    let tool = written
        .spatial_bodies()
        .iter()
        .find(|b| b.name == "tool")
        .unwrap();
    assert_eq!(tool.mass.to_string(), "0");
    let shoulder = written
        .spatial_bodies()
        .iter()
        .find(|b| b.name == "shoulder")
        .unwrap();
    assert_eq!(shoulder.visual, ["package://arm3/meshes/shoulder.stl"]);
    assert!(file.contains("type = \"continuous\""));
    assert!(file.contains("lower = -2.0, upper = 2.0, effort = 40.0, velocity = 3.0"));
    let system = TreeSystem::from_model(&written).unwrap();
    assert_eq!(system.dynamics().damping, [0.05, 0.0, 0.0]);
    for (q, qd, tau) in arm_states() {
        let (qv, qdv) = (DVector::from_row_slice(&q), DVector::from_row_slice(&qd));
        let m_direct = mass_matrix(&robot.tree, &qv);
        let m_model = system.mass_matrix(&q);
        let scale = m_direct.norm();
        assert!((m_model - &m_direct).norm() < 1e-12 * scale, "{q:?}");
        // damping is dissipation: τ − D q̇ drives the tree
        let mut driven = DVector::from_row_slice(&tau);
        driven[0] -= 0.05 * qd[0];
        let qdd_direct = forward_dynamics(&robot.tree, &qv, &qdv, &driven);
        let qdd_model = system.acceleration(&q, &qd, &tau);
        let err = (qdd_model - &qdd_direct).norm();
        assert!(err < 1e-12 * qdd_direct.norm().max(1.0), "{q:?}: {err:e}");
    }
}

fn ur5() -> Value {
    let path = format!("{}/tests/data/spatial/ur5.json", env!("CARGO_MANIFEST_DIR"));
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

/// The UR5's URDF text, from the tree the reference file stores as written.
fn ur5_urdf(data: &Value) -> String {
    let mut out = String::from("<robot name='ur5'>\n");
    for link in data["links"].as_array().unwrap() {
        out += &format!("<link name='{}'>", link["name"].as_str().unwrap());
        if let Some(mass) = link.get("mass") {
            let i = numbers(&link["inertia"]);
            out += &format!(
                "<inertial><origin xyz='{}' rpy='{}'/><mass value='{:?}'/><inertia ixx='{:?}' \
                 ixy='{:?}' ixz='{:?}' iyy='{:?}' iyz='{:?}' izz='{:?}'/></inertial>",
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
        if let Some(l) = joint.get("limit") {
            out += &format!(
                "<limit lower='{:?}' upper='{:?}' effort='{:?}' velocity='{:?}'/>",
                l["lower"].as_f64().unwrap(),
                l["upper"].as_f64().unwrap(),
                l["effort"].as_f64().unwrap(),
                l["velocity"].as_f64().unwrap()
            );
        }
        out += "</joint>\n";
    }
    out + "</robot>\n"
}

#[test]
fn a_falling_ur5_keeps_its_energy_to_1e_8_relative() {
    let data = ur5();
    let model = Model::from_urdf(&ur5_urdf(&data), "ur5.urdf", &UrdfOptions::default()).unwrap();
    let system = compiled::system(&model, &SystemSpec::default()).unwrap();
    let CompiledSystem::Tree(tree) = &system else {
        panic!("a URDF model is a tree system");
    };
    let state = &data["states"][0];
    let q = numbers(&state["q"]);
    // M(q) is Pinocchio's
    let m = tree.mass_matrix(&q);
    let reference: Vec<Vec<f64>> = state["M"].as_array().unwrap().iter().map(numbers).collect();
    for (i, row) in reference.iter().enumerate() {
        for (j, x) in row.iter().enumerate() {
            assert!((m[(i, j)] - x).abs() < 1e-10 * x.abs().max(1.0), "M{i}{j}");
        }
    }
    let mut x0 = q.clone();
    x0.extend([0.0; 6]);
    let method = Method::Dopri5(Dopri5Options {
        rtol: 1e-10,
        atol: 1e-10,
        ..Default::default()
    });
    let traj = simulate(
        &system,
        &mut Input::constant(&[0.0; 6]),
        &x0,
        &Options::new(0.0, 5.0, method),
    )
    .unwrap();
    assert_eq!(traj.status, Status::Finished);
    let e0 = system.energy(&x0).unwrap();
    assert!((e0 - tree.potential_energy(&q)).abs() < 1e-12 * e0.abs());
    let mut drift: f64 = 0.0;
    let mut fastest: f64 = 0.0;
    for x in &traj.x {
        drift = drift.max((system.energy(x).unwrap() - e0).abs() / e0.abs());
        fastest = fastest.max(x[6..].iter().fold(0.0f64, |a, v| a.max(v.abs())));
    }
    assert!(drift < 1e-8, "relative energy drift {drift:e}");
    // it really falls: the joints move at rad/s, so kinetic and potential energy trade
    assert!(fastest > 1.0, "fastest joint {fastest}");
}

fn error_at(text: &str) -> (ErrorKind, (usize, usize), String) {
    let e = Model::from_str(text, "bad.toml").unwrap_err();
    (e.kind(), e.line_col().unwrap(), e.to_string())
}

#[test]
fn mistakes_of_spatial_bodies_are_refused_where_they_are() {
    let base = "[coordinates]\nq = { kind = \"angle\" }\n[dynamics]\ngravity = [0, 0, -9.81]\n[[bodies]]\nname = \"a\"\n";
    let cases: [(&str, ErrorKind, (usize, usize), &str); 7] = [
        (
            "joint = { type = \"revolute\", coordinate = \"q\" }\nmass = \"2*q\"\n",
            ErrorKind::UnknownSymbol,
            (8, 11),
            "coordinate `q` cannot appear",
        ),
        (
            "joint = { type = \"hinge\", coordinate = \"q\" }\nmass = 1\n",
            ErrorKind::Value,
            (7, 18),
            "joint type `hinge`",
        ),
        (
            "parent = \"b\"\njoint = { type = \"revolute\", coordinate = \"q\" }\nmass = 1\n",
            ErrorKind::Structure,
            (7, 10),
            "no body named `b` before it",
        ),
        (
            "joint = { type = \"revolute\", coordinate = \"p\" }\nmass = 1\n",
            ErrorKind::UnknownSymbol,
            (7, 43),
            "`p` is not a coordinate",
        ),
        (
            "joint = { type = \"revolute\", coordinate = \"q\" }\nmass = 1\ninertia = [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]\n",
            ErrorKind::NotSymmetric,
            (9, 26),
            "not symmetric",
        ),
        (
            "joint = { type = \"revolute\", coordinate = \"q\", axis = [0, 0, 0] }\nmass = 1\n",
            ErrorKind::Value,
            (6, 8),
            "joint.axis is zero",
        ),
        (
            "joint = { type = \"fixed\" }\nmass = -1\n",
            ErrorKind::Value,
            (6, 8),
            "mass = -1 is negative",
        ),
    ];
    for (tail, kind, at, says) in cases {
        let (k, lc, msg) = error_at(&format!("{base}{tail}"));
        assert_eq!((k, lc), (kind, at), "{msg}");
        assert!(msg.contains(says), "{msg}");
    }
    // a coordinate no joint moves, and a planar body among spatial ones
    let (k, _, msg) = error_at(&format!("{base}joint = {{ type = \"fixed\" }}\nmass = 1\n"));
    assert_eq!(k, ErrorKind::Structure);
    assert!(
        msg.contains("coordinate `q` is the coordinate of no joint"),
        "{msg}"
    );
    let (k, lc, msg) = error_at(&format!(
        "{base}joint = {{ type = \"revolute\", coordinate = \"q\" }}\nmass = 1\n[[bodies]]\nname = \"p\"\nmass = 1\nposition = [0, 0, 0]\n"
    ));
    assert_eq!((k, lc), (ErrorKind::Structure, (10, 8)), "{msg}");
}

#[test]
fn a_broken_urdf_is_refused_at_its_line_and_column() {
    let text = arm3().replace("<axis xyz=\"0 -1 0\"/>", "<axis xyz=\"0 -1\"/>");
    let e = Model::from_urdf(&text, "arm3.urdf", &UrdfOptions::default()).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Urdf);
    let line = text
        .lines()
        .position(|l| l.contains("<axis xyz=\"0 -1\"/>"))
        .unwrap()
        + 1;
    let column = text.lines().nth(line - 1).unwrap().find('<').unwrap() + 1;
    assert_eq!(e.line_col(), Some((line, column)), "{e}");
    assert!(
        e.to_string()
            .starts_with(&format!("arm3.urdf:{line}:{column}: ")),
        "{e}"
    );
}
