//! Reading a URDF document: links and joints checked, then ordered into a tree.

use super::{JointInfo, UrdfError, UrdfOptions, UrdfRobot};
use crate::spatial::{Body, Joint, KinematicTree, Pose, RigidInertia};
use nalgebra::Vector3;
use roxmltree::{Document, Node};
use std::collections::HashMap;

/// The robot described by the URDF `text`.
pub fn read_urdf(text: &str, options: &UrdfOptions) -> Result<UrdfRobot, UrdfError> {
    let doc = Document::parse(text).map_err(|e| {
        let p = e.pos();
        UrdfError {
            line: p.row,
            column: p.col,
            message: format!("not well-formed XML: {e}"),
        }
    })?;
    let robot = doc.root_element();
    let at = |node: Node, message: String| {
        let p = doc.text_pos_at(node.range().start);
        UrdfError {
            line: p.row,
            column: p.col,
            message,
        }
    };
    if robot.tag_name().name() != "robot" {
        return Err(at(
            robot,
            format!(
                "the root element is <{}>, not <robot>",
                robot.tag_name().name()
            ),
        ));
    }
    let name = robot.attribute("name").unwrap_or("").to_string();
    let mut links: Vec<(String, RigidInertia, Node)> = Vec::new();
    let mut meshes: Vec<Vec<String>> = Vec::new();
    let mut link_index: HashMap<String, usize> = HashMap::new();
    for link in robot.children().filter(|n| n.has_tag_name("link")) {
        let link_name = required(link, "name").map_err(|m| at(link, m))?;
        if link_index
            .insert(link_name.to_string(), links.len())
            .is_some()
        {
            return Err(at(link, format!("a second link named `{link_name}`")));
        }
        links.push((
            link_name.to_string(),
            inertial(link).map_err(|(n, m)| at(n, m))?,
            link,
        ));
        meshes.push(visual_meshes(link));
    }
    if links.is_empty() {
        return Err(at(robot, "the robot has no <link>".into()));
    }
    let joints: Vec<JointText> = robot
        .children()
        .filter(|n| n.has_tag_name("joint"))
        .map(|j| joint_text(j, &link_index).map_err(|(n, m)| at(n, m)))
        .collect::<Result<_, _>>()?;
    let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
    for (k, j) in joints.iter().enumerate() {
        if parent_joint[j.child].replace(k).is_some() {
            return Err(at(
                j.node,
                format!("link `{}` is the child of two joints", links[j.child].0),
            ));
        }
    }
    let roots: Vec<usize> = (0..links.len())
        .filter(|&i| parent_joint[i].is_none())
        .collect();
    let [root] = roots[..] else {
        let names: Vec<&str> = roots.iter().map(|&i| links[i].0.as_str()).collect();
        return Err(at(
            robot,
            format!("the links must form one tree; the roots found are {names:?}"),
        ));
    };
    let locked = locked_positions(robot, &joints, options).map_err(|(n, m)| at(n, m))?;
    // Depth-first from the root, children in document order, without recursion.
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
    for (k, j) in joints.iter().enumerate() {
        children[j.parent].push(k);
    }
    let mut body_of_link: Vec<Option<usize>> = vec![None; links.len()];
    let mut bodies = vec![Body::new(
        &links[root].0,
        None,
        Joint::fixed(),
        Pose::identity(),
        links[root].1,
    )];
    body_of_link[root] = Some(0);
    let mut visuals = vec![meshes[root].clone()];
    let mut origin_rpy = vec![[0.0; 3]];
    let mut infos = Vec::new();
    let mut stack: Vec<usize> = children[root].iter().rev().copied().collect();
    while let Some(k) = stack.pop() {
        let j = &joints[k];
        let parent = body_of_link[j.parent].expect("a parent is placed before its children");
        let (joint, origin) = match locked[k] {
            Some(value) => (Joint::fixed(), j.origin.compose(&j.joint.pose(value))),
            None => (j.joint, j.origin),
        };
        if joint.moves() {
            infos.push(j.info.clone());
        }
        body_of_link[j.child] = Some(bodies.len());
        visuals.push(meshes[j.child].clone());
        origin_rpy.push(j.rpy);
        bodies.push(Body::new(
            &links[j.child].0,
            Some(parent),
            joint,
            origin,
            links[j.child].1,
        ));
        stack.extend(children[j.child].iter().rev());
    }
    if let Some(i) = body_of_link.iter().position(|b| b.is_none()) {
        return Err(at(
            links[i].2,
            format!(
                "link `{}` is not connected to the root `{}` (a cycle of joints)",
                links[i].0, links[root].0
            ),
        ));
    }
    let tree = KinematicTree::new(bodies, options.gravity).map_err(|e| at(robot, e.to_string()))?;
    Ok(UrdfRobot {
        name,
        tree,
        joints: infos,
        visuals,
        origin_rpy,
    })
}

/// A `<joint>` as written.
struct JointText<'a, 'input> {
    node: Node<'a, 'input>,
    name: String,
    joint: Joint,
    parent: usize,
    child: usize,
    origin: Pose,
    rpy: [f64; 3],
    mimic: Option<(String, f64, f64, Node<'a, 'input>)>,
    info: JointInfo,
}

type Located<'a, 'input, T> = Result<T, (Node<'a, 'input>, String)>;

fn joint_text<'a, 'input>(
    j: Node<'a, 'input>,
    links: &HashMap<String, usize>,
) -> Located<'a, 'input, JointText<'a, 'input>> {
    let name = required(j, "name").map_err(|m| (j, m))?.to_string();
    let kind_name = required(j, "type").map_err(|m| (j, m))?;
    let axis = match child(j, "axis") {
        Some(a) => {
            let v = Vector3::from(triple(a, "xyz", [1.0, 0.0, 0.0])?);
            if !(v.norm() > 0.0 && v.norm().is_finite()) {
                return Err((
                    a,
                    format!("joint `{name}`: the axis must be a nonzero finite vector"),
                ));
            }
            v
        }
        None => Vector3::x(),
    };
    let kind = match kind_name {
        "revolute" | "continuous" => Joint::revolute(axis),
        "prismatic" => Joint::prismatic(axis),
        "fixed" => Joint::fixed(),
        other => {
            return Err((
                j,
                format!(
                    "joint `{name}`: type `{other}` is not supported (revolute, continuous, prismatic and fixed are)"
                ),
            ));
        }
    };
    let link_of = |tag: &str| -> Located<'a, 'input, usize> {
        let node = child(j, tag).ok_or((j, format!("joint `{name}` has no <{tag}>")))?;
        let link = required(node, "link").map_err(|m| (node, m))?;
        links
            .get(link)
            .copied()
            .ok_or((node, format!("joint `{name}`: no link named `{link}`")))
    };
    let (parent, child_link) = (link_of("parent")?, link_of("child")?);
    let child_name = child(j, "child")
        .and_then(|c| c.attribute("link"))
        .unwrap_or_default()
        .to_string();
    let (origin, rpy) = origin(j)?;
    let limit = child(j, "limit");
    let number = |node: Option<Node<'a, 'input>>, attr: &str| -> Located<'a, 'input, Option<f64>> {
        match node.and_then(|n| n.attribute(attr).map(|v| (n, v))) {
            Some((n, v)) => scalar(n, attr, v).map(Some),
            None => Ok(None),
        }
    };
    let position_limits = if kind_name == "continuous" {
        None
    } else {
        match (number(limit, "lower")?, number(limit, "upper")?) {
            (None, None) => None,
            (lo, hi) => Some((lo.unwrap_or(0.0), hi.unwrap_or(0.0))),
        }
    };
    let dynamics = child(j, "dynamics");
    let mimic = match child(j, "mimic") {
        Some(m) => Some((
            required(m, "joint").map_err(|e| (m, e))?.to_string(),
            number(Some(m), "multiplier")?.unwrap_or(1.0),
            number(Some(m), "offset")?.unwrap_or(0.0),
            m,
        )),
        None => None,
    };
    let info = JointInfo {
        name: name.clone(),
        child: child_name,
        position_limits,
        effort_limit: number(limit, "effort")?,
        velocity_limit: number(limit, "velocity")?,
        damping: number(dynamics, "damping")?.unwrap_or(0.0),
        friction: number(dynamics, "friction")?.unwrap_or(0.0),
    };
    Ok(JointText {
        node: j,
        name,
        joint: kind,
        parent,
        child: child_link,
        origin,
        rpy,
        mimic,
        info,
    })
}

/// The value each locked joint is held at: the options' value, or for a mimic joint
/// of a locked joint, multiplier × value + offset.
fn locked_positions<'a, 'input>(
    robot: Node<'a, 'input>,
    joints: &[JointText<'a, 'input>],
    options: &UrdfOptions,
) -> Located<'a, 'input, Vec<Option<f64>>> {
    let index: HashMap<&str, usize> = joints
        .iter()
        .enumerate()
        .map(|(k, j)| (j.name.as_str(), k))
        .collect();
    let mut locked = vec![None; joints.len()];
    for (name, value) in &options.locked {
        let &k = index
            .get(name.as_str())
            .ok_or((robot, format!("no joint named `{name}` to lock")))?;
        locked[k] = Some(*value);
    }
    for (k, j) in joints.iter().enumerate() {
        let Some((leader, multiplier, offset, node)) = &j.mimic else {
            continue;
        };
        if locked[k].is_some() {
            continue;
        }
        match index.get(leader.as_str()).and_then(|&l| locked[l]) {
            Some(v) => locked[k] = Some(multiplier * v + offset),
            None => {
                return Err((
                    *node,
                    format!(
                        "joint `{}` mimics `{leader}`: a mimic joint is read only when it, or \
                         the joint it follows, is locked",
                        j.name
                    ),
                ));
            }
        }
    }
    Ok(locked)
}

/// The mass properties of a `<link>`'s `<inertial>`, or none.
fn inertial<'a, 'input>(link: Node<'a, 'input>) -> Located<'a, 'input, RigidInertia> {
    let Some(inertial) = child(link, "inertial") else {
        return Ok(RigidInertia::zero());
    };
    let mass_node =
        child(inertial, "mass").ok_or((inertial, "<inertial> has no <mass>".to_string()))?;
    let mass = scalar(
        mass_node,
        "value",
        required(mass_node, "value").map_err(|m| (mass_node, m))?,
    )?;
    if mass < 0.0 {
        return Err((mass_node, format!("the mass {mass} is negative")));
    }
    let tensor = match child(inertial, "inertia") {
        Some(i) => {
            let mut t = [0.0; 6];
            for (slot, attr) in t.iter_mut().zip(["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]) {
                if let Some(v) = i.attribute(attr) {
                    *slot = scalar(i, attr, v)?;
                }
            }
            t
        }
        None => [0.0; 6],
    };
    let (xyz, rpy) = match child(inertial, "origin") {
        Some(o) => (triple(o, "xyz", [0.0; 3])?, triple(o, "rpy", [0.0; 3])?),
        None => ([0.0; 3], [0.0; 3]),
    };
    Ok(RigidInertia::from_urdf(mass, xyz, rpy, tensor))
}

/// The `filename`s of a `<link>`'s `<visual><geometry><mesh>` elements, in order.
fn visual_meshes(link: Node) -> Vec<String> {
    link.children()
        .filter(|n| n.has_tag_name("visual"))
        .filter_map(|v| child(v, "geometry"))
        .filter_map(|g| child(g, "mesh"))
        .filter_map(|m| m.attribute("filename"))
        .map(str::to_string)
        .collect()
}

/// A joint's `<origin>` pose (identity when absent), with its rpy as written.
fn origin<'a, 'input>(j: Node<'a, 'input>) -> Located<'a, 'input, (Pose, [f64; 3])> {
    Ok(match child(j, "origin") {
        Some(o) => {
            let rpy = triple(o, "rpy", [0.0; 3])?;
            (Pose::from_xyz_rpy(triple(o, "xyz", [0.0; 3])?, rpy), rpy)
        }
        None => (Pose::identity(), [0.0; 3]),
    })
}

fn child<'a, 'input>(node: Node<'a, 'input>, tag: &str) -> Option<Node<'a, 'input>> {
    node.children().find(|n| n.has_tag_name(tag))
}

fn required<'a>(node: Node<'a, '_>, attr: &str) -> Result<&'a str, String> {
    node.attribute(attr)
        .ok_or_else(|| format!("<{}> has no `{attr}` attribute", node.tag_name().name()))
}

fn scalar<'a, 'input>(node: Node<'a, 'input>, attr: &str, text: &str) -> Located<'a, 'input, f64> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err((node, format!("`{attr}` = `{text}` is not a finite number"))),
    }
}

/// Three numbers separated by white space, or `default` when the attribute is absent.
fn triple<'a, 'input>(
    node: Node<'a, 'input>,
    attr: &str,
    default: [f64; 3],
) -> Located<'a, 'input, [f64; 3]> {
    let Some(text) = node.attribute(attr) else {
        return Ok(default);
    };
    let values: Vec<&str> = text.split_whitespace().collect();
    if values.len() != 3 {
        return Err((node, format!("`{attr}` = `{text}` must be three numbers")));
    }
    let mut out = [0.0; 3];
    for (slot, v) in out.iter_mut().zip(values) {
        *slot = scalar(node, attr, v)?;
    }
    Ok(out)
}
