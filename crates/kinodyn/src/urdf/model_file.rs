//! A robot read from URDF written as a kinodyn model file, with spatial `[[bodies]]`
//! (docs/model-format.md).
//!
//! - Each link is a body, in tree order; each moving joint's coordinate is named
//!   after the joint, and its input (a torque in N m, a force in N) `tau_<joint>`,
//!   with B = 1: M(q)q̈ + b(q, q̇) + D q̇ = τ.
//! - A link welded by a fixed joint is merged into the body it is welded to (its
//!   mass, centre of mass and inertia added to that body's by Steiner's theorem),
//!   and stays as a massless frame, so that its pose is still reported.
//! - Each inertia is written in its body's axes (`inertia_rpy` zero): I_c = R I Rᵀ
//!   of the URDF's `<inertial>`, made exactly symmetric (½(I_c + I_cᵀ)).
//! - Joint limits, effort and velocity limits and friction are metadata of the joint;
//!   its damping is dissipation, the joint force −d q̇; the meshes are `visual`
//!   references.
//! - Names that are not identifiers of the model format (`-`, `.`, a leading digit,
//!   a reserved name, a clash) are made into ones: other characters become `_`, a
//!   leading `j_` or a trailing `_2`, `_3`, … is added. The joint's own name is kept
//!   as `joint.name`.
//!
//! Numbers are written as the shortest decimals that read back to the same f64.

use super::UrdfRobot;
use crate::spatial::{JointKind, Pose, RigidInertia};
use kinodyn_sym::Func;
use nalgebra::Rotation3;
use std::collections::HashSet;
use std::fmt::Write;

/// The model file of `robot`; `source` says where it was read from (a file name).
pub fn model_file(robot: &UrdfRobot, source: &str) -> String {
    let tree = &robot.tree;
    let bodies = tree.bodies();
    let mut used = HashSet::new();
    let body_names: Vec<String> = bodies
        .iter()
        .map(|b| identifier(&b.name, &mut used, "b_"))
        .collect();
    let mut coordinates = Vec::new();
    for info in &robot.joints {
        let q = identifier(&info.name, &mut used, "j_");
        used.insert(format!("{q}_dot"));
        coordinates.push(q);
    }
    let inputs: Vec<String> = coordinates
        .iter()
        .map(|q| identifier(&format!("tau_{q}"), &mut used, "u_"))
        .collect();
    let inertias = merged_inertias(robot);

    let mut out = String::new();
    let name = if robot.name.is_empty() {
        "robot"
    } else {
        &robot.name
    };
    let _ = writeln!(out, "format = 1");
    let _ = writeln!(out, "name = {}", quoted(name));
    let _ = writeln!(
        out,
        "title = {}",
        quoted(&format!("{name}, {} joints, from URDF", coordinates.len()))
    );
    let _ = writeln!(out, "source = {}", quoted(source));
    let _ = writeln!(out, "\n[coordinates]");
    for (k, q) in coordinates.iter().enumerate() {
        let i = (0..bodies.len())
            .find(|&i| tree.coordinate(i) == Some(k))
            .expect("every coordinate is a body's joint");
        let (kind, unit) = match bodies[i].joint.kind {
            JointKind::Prismatic(_) => ("length", "m"),
            _ => ("angle", "rad"),
        };
        let _ = writeln!(
            out,
            "{q} = {{ kind = \"{kind}\", unit = \"{unit}\", doc = {} }}",
            quoted(&format!(
                "joint `{}` of link `{}`",
                robot.joints[k].name, bodies[i].name
            ))
        );
    }
    if !inputs.is_empty() {
        let _ = writeln!(
            out,
            "\n[inputs]\nnames = [{}]",
            list(inputs.iter().map(|s| quoted(s)))
        );
    }
    let g = tree.gravity();
    let _ = writeln!(out, "\n[dynamics]\ngravity = [{}]", numbers(g.iter()));
    if !inputs.is_empty() {
        let n = inputs.len();
        let rows = (0..n).map(|i| {
            format!(
                "[{}]",
                list((0..n).map(|j| if i == j { "1" } else { "0" }.to_string()))
            )
        });
        let _ = writeln!(out, "input_matrix = [{}]", list(rows));
    }
    for (i, b) in bodies.iter().enumerate() {
        let _ = writeln!(out, "\n[[bodies]]\nname = {}", quoted(&body_names[i]));
        if let Some(p) = b.parent {
            let _ = writeln!(out, "parent = {}", quoted(&body_names[p]));
        }
        let _ = writeln!(out, "joint = {}", joint_table(robot, i, &coordinates));
        let r = &inertias[i];
        let _ = writeln!(out, "mass = {}", number(r.mass));
        if r.com.iter().any(|&x| x != 0.0) {
            let _ = writeln!(out, "com = [{}]", numbers(r.com.iter()));
        }
        // R I Rᵀ is symmetric to rounding: its mean with its transpose exactly.
        let sym = (r.inertia_com + r.inertia_com.transpose()) * 0.5;
        if sym.iter().any(|&x| x != 0.0) {
            let rows = (0..3).map(|k| format!("[{}]", numbers(sym.row(k).iter())));
            let _ = writeln!(out, "inertia = [{}]", list(rows));
        }
        if !robot.visuals[i].is_empty() {
            let _ = writeln!(
                out,
                "visual = [{}]",
                list(robot.visuals[i].iter().map(|s| quoted(s)))
            );
        }
    }
    out
}

/// The `joint = { … }` inline table of body `i`.
fn joint_table(robot: &UrdfRobot, i: usize, coordinates: &[String]) -> String {
    let tree = &robot.tree;
    let b = &tree.bodies()[i];
    let mut items = Vec::new();
    let axis = match b.joint.kind {
        JointKind::Revolute(a) | JointKind::Prismatic(a) => Some(a),
        JointKind::Fixed => None,
    };
    let coordinate = tree.coordinate(i);
    let kind = match (b.joint.kind, coordinate) {
        (JointKind::Fixed, _) | (_, None) => "fixed",
        (JointKind::Prismatic(_), _) => "prismatic",
        (JointKind::Revolute(_), Some(k)) if robot.joints[k].position_limits.is_none() => {
            "continuous"
        }
        (JointKind::Revolute(_), _) => "revolute",
    };
    items.push(format!("type = \"{kind}\""));
    if let Some(k) = coordinate {
        items.push(format!("coordinate = {}", quoted(&coordinates[k])));
        if let Some(a) = axis {
            items.push(format!("axis = [{}]", numbers(a.iter())));
        }
    }
    let o = &b.origin;
    if o.translation.iter().any(|&x| x != 0.0) {
        items.push(format!("xyz = [{}]", numbers(o.translation.iter())));
    }
    let rpy = rpy_of(o, robot.origin_rpy[i]);
    if rpy.iter().any(|&x| x != 0.0) {
        items.push(format!("rpy = [{}]", numbers(rpy.iter())));
    }
    if let Some(k) = coordinate {
        let info = &robot.joints[k];
        if info.damping != 0.0 {
            items.push(format!("damping = {}", number(info.damping)));
        }
        items.push(format!("name = {}", quoted(&info.name)));
        if let Some((lo, hi)) = info.position_limits {
            items.push(format!("lower = {}, upper = {}", number(lo), number(hi)));
        }
        for (key, v) in [
            ("effort", info.effort_limit),
            ("velocity", info.velocity_limit),
        ] {
            if let Some(v) = v {
                items.push(format!("{key} = {}", number(v)));
            }
        }
        if info.friction != 0.0 {
            items.push(format!("friction = {}", number(info.friction)));
        }
    }
    format!("{{ {} }}", items.join(", "))
}

/// The rpy of `pose`'s rotation: `written` when it gives that rotation exactly (the
/// URDF's own numbers), else read from the matrix.
fn rpy_of(pose: &Pose, written: [f64; 3]) -> [f64; 3] {
    if Pose::from_xyz_rpy([0.0; 3], written).rotation == pose.rotation {
        return written;
    }
    let (r, p, y) = Rotation3::from_matrix_unchecked(pose.rotation).euler_angles();
    [r, p, y]
}

/// Each body's inertia with the bodies welded to it by fixed joints merged in; a
/// merged body keeps no mass.
fn merged_inertias(robot: &UrdfRobot) -> Vec<RigidInertia> {
    let tree = &robot.tree;
    let bodies = tree.bodies();
    let mut inertias: Vec<RigidInertia> = bodies.iter().map(|b| b.inertia).collect();
    // host[i]: the body i is welded to, and i's pose in it.
    let mut host: Vec<(usize, Pose)> = Vec::with_capacity(bodies.len());
    for (i, b) in bodies.iter().enumerate() {
        let welded = tree.coordinate(i).is_none();
        let h = match (b.parent, welded) {
            (Some(p), true) => {
                let (hp, pose) = host[p];
                (hp, pose.compose(&b.origin))
            }
            _ => (i, Pose::identity()),
        };
        if h.0 != i {
            let moved = inertias[i].in_parent(&h.1.rotation, &h.1.translation);
            inertias[h.0] = inertias[h.0].merged(&moved);
            inertias[i] = RigidInertia::zero();
        }
        host.push(h);
    }
    inertias
}

/// `name` made an identifier of the model format and unused (then recorded as used).
fn identifier(name: &str, used: &mut HashSet<String>, prefix: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if !s.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) {
        s = format!("{prefix}{s}");
    }
    let reserved = |s: &str| s == "pi" || s == "t" || Func::from_name(s).is_some();
    let mut candidate = s.clone();
    let mut k = 2;
    while reserved(&candidate) || used.contains(&candidate) {
        candidate = format!("{s}_{k}");
        k += 1;
    }
    used.insert(candidate.clone());
    candidate
}

fn quoted(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn list(items: impl Iterator<Item = String>) -> String {
    items.collect::<Vec<_>>().join(", ")
}

/// The shortest decimal that reads back to `x` (a TOML float or integer).
fn number(x: f64) -> String {
    let x = if x == 0.0 { 0.0 } else { x };
    format!("{x:?}")
}

fn numbers<'a>(xs: impl Iterator<Item = &'a f64>) -> String {
    list(xs.map(|&x| number(x)))
}
