#!/usr/bin/env python3
"""Reference values for spatial rigid-body dynamics, computed with Pinocchio.

For three fixed-base robots, the UR5 and the Panda arm of example-robot-data and a
double pendulum whose URDF this script writes itself, it writes
crates/kinodyn/tests/data/spatial/<robot>.json with

- the kinematic tree as read from the URDF text (xml.etree, not Pinocchio's model):
  joints in tree order with origin xyz/rpy, axis and limits, links with mass, centre of
  mass frame and inertia tensor; the root link, gravity, locked joints;
- 20 random states (q within the joint limits, v, tau, a uniform in [-1, 1]) and at each
  Pinocchio's mass matrix M(q) (crba), b(q, v) = rnea(q, v, 0), the gravity torques
  g(q), tau_rnea = rnea(q, v, a) = M a + b, the forward dynamics aba(q, v, tau), and the
  end-effector frame's world pose oMf and its 6 x n Jacobian in LOCAL_WORLD_ALIGNED.

Before writing, it checks (a failed check stops it): M symmetric positive definite and
M a + b = rnea(q, v, a); aba(q, v, rnea(q, v, a)) = a to 1e-9; and, from the extracted
tree alone with numpy, the end-effector pose (to 1e-12), its Jacobian, the mass matrix
M = sum_i m_i Jv_i^T Jv_i + Jw_i^T I_i Jw_i and the gravity torques
g = -sum_i m_i Jv_i^T g0 against Pinocchio's.

Run from anywhere (it finds the repository from its own path):
    pip install pin example-robot-data-loaders numpy
    python3 tools/spatial_reference.py            (writes the files)
    python3 tools/spatial_reference.py --check    (compares, exit status 1 if stale)
The output is deterministic for given package versions (seeded generators).
"""

import importlib.metadata
import math
import os
import sys
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import example_robot_data

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "crates" / "kinodyn" / "tests" / "data" / "spatial"
COMMAND = "python3 tools/spatial_reference.py"
STATES = 20
GRAVITY = [0.0, 0.0, -9.81]

# Our own double pendulum. It covers the URDF features a reader gets wrong most often:
# full inertia tensors with products of inertia, inertial origins with rpy, joint
# origins with rpy, a signed axis (0 -1 0), a continuous joint, a fixed joint to the
# tip, a root link without <inertial>, and a <transmission> whose <joint> tag is not a
# joint of the tree.
DOUBLE_PENDULUM_URDF = """<?xml version="1.0"?>
<robot name="double_pendulum">
  <link name="world"/>
  <joint name="shoulder" type="revolute">
    <parent link="world"/>
    <child link="upper"/>
    <origin xyz="0.05 -0.02 1.5" rpy="0.1 -0.2 0.3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.0" effort="40" velocity="6"/>
  </joint>
  <link name="upper">
    <inertial>
      <origin xyz="0.02 0.01 -0.45" rpy="0.3 -0.1 0.25"/>
      <mass value="2.5"/>
      <inertia ixx="0.21" ixy="-0.012" ixz="0.018" iyy="0.19" iyz="0.009" izz="0.035"/>
    </inertial>
  </link>
  <joint name="elbow" type="continuous">
    <parent link="upper"/>
    <child link="lower"/>
    <origin xyz="0.0 0.03 -0.9" rpy="-0.15 0.05 0.4"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="lower">
    <inertial>
      <origin xyz="-0.015 0.02 -0.35" rpy="-0.2 0.15 -0.3"/>
      <mass value="1.3"/>
      <inertia ixx="0.075" ixy="0.004" ixz="-0.006" iyy="0.07" iyz="0.003" izz="0.012"/>
    </inertial>
  </link>
  <joint name="tip_joint" type="fixed">
    <parent link="lower"/>
    <child link="tip"/>
    <origin xyz="0.01 0.0 -0.7" rpy="0.0 0.5 -0.25"/>
  </joint>
  <link name="tip"/>
  <transmission name="shoulder_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="shoulder"/>
    <actuator name="shoulder_motor"/>
  </transmission>
</robot>
"""


# ---------------------------------------------------------------------------------
# The URDF tree, read from the XML
# ---------------------------------------------------------------------------------


def floats(text, default):
    return [float(x) for x in text.split()] if text is not None else list(default)


def read_origin(elem):
    """(xyz, rpy) of an <origin> child of elem; the URDF default is zero."""
    o = elem.find("origin")
    if o is None:
        return [0.0] * 3, [0.0] * 3
    return floats(o.get("xyz"), [0.0] * 3), floats(o.get("rpy"), [0.0] * 3)


def read_tree(urdf_text):
    """Joints in tree order (depth first, children in file order), links in the same
    order (the root first), and the root link's name."""
    robot = ET.fromstring(urdf_text)
    links = {}
    for le in robot.findall("link"):  # direct children only: no <gazebo> etc.
        link = {"name": le.get("name")}
        inertial = le.find("inertial")
        if inertial is not None:
            xyz, rpy = read_origin(inertial)
            i = inertial.find("inertia")
            link["mass"] = float(inertial.find("mass").get("value"))
            link["com_xyz"] = xyz
            link["com_rpy"] = rpy
            link["inertia"] = [float(i.get(k)) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")]
        links[link["name"]] = link
    joints = []
    # robot.findall("joint") takes direct children of <robot> only, so the <joint> tags
    # inside <transmission> are skipped.
    for je in robot.findall("joint"):
        xyz, rpy = read_origin(je)
        joint = {
            "name": je.get("name"),
            "type": je.get("type"),
            "parent": je.find("parent").get("link"),
            "child": je.find("child").get("link"),
            "origin_xyz": xyz,
            "origin_rpy": rpy,
        }
        assert joint["type"] in ("revolute", "continuous", "prismatic", "fixed"), joint
        if joint["type"] != "fixed":
            axis = je.find("axis")
            joint["axis"] = floats(axis.get("xyz") if axis is not None else None, [1.0, 0.0, 0.0])
        lim = je.find("limit")
        if lim is not None and joint["type"] != "fixed":
            keys = ("lower", "upper", "effort", "velocity")
            joint["limit"] = {k: float(lim.get(k)) for k in keys if lim.get(k) is not None}
        mimic = je.find("mimic")
        if mimic is not None:
            joint["mimic"] = {
                "joint": mimic.get("joint"),
                "multiplier": float(mimic.get("multiplier", "1")),
                "offset": float(mimic.get("offset", "0")),
            }
        joints.append(joint)
    children = {j["child"] for j in joints}
    roots = [name for name in links if name not in children]
    assert len(roots) == 1, roots
    by_parent = {}
    for j in joints:
        by_parent.setdefault(j["parent"], []).append(j)
    ordered, order_links = [], [links[roots[0]]]

    def visit(link):
        for j in by_parent.get(link, []):
            ordered.append(j)
            order_links.append(links[j["child"]])
            visit(j["child"])

    visit(roots[0])
    assert len(ordered) == len(joints) and len(order_links) == len(links)
    return ordered, order_links, roots[0]


# ---------------------------------------------------------------------------------
# Kinematics and dynamics from the tree alone (numpy), for the checks
# ---------------------------------------------------------------------------------


def rot_rpy(rpy):
    """URDF rpy: fixed-axis roll, pitch, yaw, R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def rot_axis(u, theta):
    """Rodrigues: rotation by theta about the unit vector u."""
    k = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    return np.eye(3) + math.sin(theta) * k + (1 - math.cos(theta)) * k @ k


def pose(xyz, rpy):
    t = np.eye(4)
    t[:3, :3] = rot_rpy(rpy)
    t[:3, 3] = xyz
    return t


def tree_walk(joints, root, values):
    """World pose of every link, and for every moving joint its world axis, its world
    origin, and the joint's index. values: the joint values by name (locked joints
    included). A joint's frame is its child link's frame: T_child = T_parent
    T_origin(xyz, rpy) T_motion(q), the motion about/along the axis in that frame."""
    world = {root: np.eye(4)}
    axes = {}
    for j in joints:
        t = world[j["parent"]] @ pose(j["origin_xyz"], j["origin_rpy"])
        motion = np.eye(4)
        if j["type"] != "fixed":
            u = np.array(j["axis"]) / np.linalg.norm(j["axis"])
            qj = values[j["name"]]
            if j["type"] in ("revolute", "continuous"):
                motion[:3, :3] = rot_axis(u, qj)
            else:
                motion[:3, 3] = u * qj
            axes[j["name"]] = (t[:3, :3] @ u, t[:3, 3].copy())
        world[j["child"]] = t @ motion
    return world, axes


def ancestors(joints, link):
    """Names of the joints on the path from the root to link."""
    by_child = {j["child"]: j for j in joints}
    path = []
    while link in by_child:
        path.append(by_child[link]["name"])
        link = by_child[link]["parent"]
    return set(path)


def point_jacobian(joints, axes, coords, point, link):
    """6 x n Jacobian [linear; angular], world axes, of the point rigidly attached to
    link: column k is [a x (p - o); a] for a revolute joint, [a; 0] for a prismatic
    one, where a is the joint's world axis and o its world origin."""
    kinds = {j["name"]: j["type"] for j in joints}
    on_path = ancestors(joints, link)
    jac = np.zeros((6, len(coords)))
    for k, name in enumerate(coords):
        if name not in on_path:
            continue
        a, o = axes[name]
        if kinds[name] == "prismatic":
            jac[:3, k] = a
        else:
            jac[:3, k] = np.cross(a, point - o)
            jac[3:, k] = a
    return jac


def inertia_matrix(six):
    ixx, ixy, ixz, iyy, iyz, izz = six
    return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])


def tree_mass_and_gravity(joints, links, root, values, coords):
    """M = sum_i m_i Jv_i^T Jv_i + Jw_i^T (R_i I_i R_i^T) Jw_i over the links, with Jv_i
    the Jacobian of the centre of mass and R_i the world rotation of the <inertial>
    frame, and g = -sum_i m_i Jv_i^T g0 (the generalised gravity torques)."""
    world, axes = tree_walk(joints, root, values)
    n = len(coords)
    m_tree, g_tree = np.zeros((n, n)), np.zeros(n)
    for link in links:
        if "mass" not in link:
            continue
        t = world[link["name"]] @ pose(link["com_xyz"], link["com_rpy"])
        jac = point_jacobian(joints, axes, coords, t[:3, 3], link["name"])
        jv, jw = jac[:3], jac[3:]
        inertia = t[:3, :3] @ inertia_matrix(link["inertia"]) @ t[:3, :3].T
        m_tree += link["mass"] * jv.T @ jv + jw.T @ inertia @ jw
        g_tree -= link["mass"] * jv.T @ np.array(GRAVITY)
    return m_tree, g_tree


# ---------------------------------------------------------------------------------
# Pinocchio's values
# ---------------------------------------------------------------------------------


def pin_configuration(model, coords, kinds, angles):
    """Pinocchio's q from joint values: a continuous joint is (cos q, sin q)."""
    q = np.zeros(model.nq)
    for name, value in zip(coords, angles):
        jm = model.joints[model.getJointId(name)]
        if kinds[name] == "continuous":
            assert jm.nq == 2
            q[jm.idx_q], q[jm.idx_q + 1] = math.cos(value), math.sin(value)
        else:
            assert jm.nq == 1
            q[jm.idx_q] = value
    return q


def close(a, b, tol, what):
    err = float(np.max(np.abs(np.asarray(a) - np.asarray(b)))) if np.size(a) else 0.0
    assert err <= tol, f"{what}: max difference {err:.3e} > {tol:.1e}"


def reference(name, urdf_text, model, locked, end_effector, seed, source):
    joints, links, root = read_tree(urdf_text)
    kinds = {j["name"]: j["type"] for j in joints}
    coords = [j["name"] for j in joints if j["type"] != "fixed" and j["name"] not in locked]
    # Pinocchio's joints, in the order of q and v, are the tree's moving joints.
    assert list(model.names)[1:] == coords, (list(model.names), coords)
    assert model.nv == len(coords)
    close(model.gravity.linear, GRAVITY, 0.0, "gravity")
    close(model.armature, np.zeros(model.nv), 0.0, "armature")
    fid = model.getFrameId(end_effector)
    bodies = [f.name for f in model.frames if f.type == pin.FrameType.BODY]
    assert bodies[-1] == end_effector, bodies[-1]
    assert all(j["parent"] != end_effector for j in joints), "end effector is a leaf"
    data = model.createData()
    rng = np.random.default_rng(seed)
    n = model.nv
    bounds = []
    for c in coords:
        j = next(j for j in joints if j["name"] == c)
        if j["type"] == "continuous":
            bounds.append((-math.pi, math.pi))
        else:
            bounds.append((j["limit"]["lower"], j["limit"]["upper"]))
    lo, hi = np.array(bounds).T
    states = []
    for _ in range(STATES):
        angles = lo + (hi - lo) * rng.random(n)
        v = rng.uniform(-1.0, 1.0, n)
        tau = rng.uniform(-1.0, 1.0, n)
        a = rng.uniform(-1.0, 1.0, n)
        q = pin_configuration(model, coords, kinds, angles)

        m_upper = pin.crba(model, data, q).copy()
        m = np.triu(m_upper) + np.triu(m_upper, 1).T  # crba fills the upper triangle
        b = pin.rnea(model, data, q, v, np.zeros(n)).copy()
        g = pin.computeGeneralizedGravity(model, data, q).copy()
        tau_rnea = pin.rnea(model, data, q, v, a).copy()
        qdd = pin.aba(model, data, q, v, tau).copy()
        pin.framesForwardKinematics(model, data, q)
        o_m_f = data.oMf[fid].homogeneous.copy()
        jac = pin.computeFrameJacobian(model, data, q, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).copy()

        # Pinocchio against itself.
        close(m, m.T, 0.0, f"{name}: M symmetric")
        assert np.linalg.eigvalsh(m).min() > 0, f"{name}: M positive definite"
        close(m @ a + b, tau_rnea, 1e-10, f"{name}: M a + b = rnea(q, v, a)")
        close(pin.aba(model, data, q, v, tau_rnea), a, 1e-9, f"{name}: aba(rnea(a)) = a")
        close(m @ qdd + b, tau, 1e-9, f"{name}: M aba + b = tau")
        close(pin.rnea(model, data, q, np.zeros(n), np.zeros(n)), g, 1e-12, f"{name}: g = rnea(q, 0, 0)")

        # The extracted tree against Pinocchio.
        values = dict(zip(coords, angles))
        values.update(locked)
        world, axes = tree_walk(joints, root, values)
        close(world[end_effector], o_m_f, 1e-12, f"{name}: tree-walk pose of {end_effector}")
        jac_tree = point_jacobian(joints, axes, coords, world[end_effector][:3, 3], end_effector)
        close(jac_tree, jac, 1e-12, f"{name}: tree-walk Jacobian of {end_effector}")
        m_tree, g_tree = tree_mass_and_gravity(joints, links, root, values, coords)
        close(m_tree, m, 1e-12, f"{name}: tree mass matrix")
        close(g_tree, g, 1e-11, f"{name}: tree gravity torques")

        states.append({
            "q": angles.tolist(),
            "v": v.tolist(),
            "tau": tau.tolist(),
            "a": a.tolist(),
            "M": m.tolist(),
            "b": b.tolist(),
            "gravity": g.tolist(),
            "tau_rnea": tau_rnea.tolist(),
            "aba": qdd.tolist(),
            "ee_pose": o_m_f.tolist(),
            "ee_jacobian": jac.tolist(),
        })
    return {
        "source": source,
        "robot": name,
        "root": root,
        "gravity": GRAVITY,
        "coordinates": coords,
        "locked": locked,
        "end_effector": end_effector,
        "jacobian_frame": "LOCAL_WORLD_ALIGNED",
        "joints": joints,
        "links": links,
        "states": states,
    }


# ---------------------------------------------------------------------------------
# Output: JSON, numbers as Python's repr (the shortest text that reads back exactly)
# ---------------------------------------------------------------------------------


def dump(v, indent=0):
    pad = "  " * indent
    if isinstance(v, dict):
        if not v:
            return "{}"
        items = [f'{pad}  {dump_str(k)}: {dump(val, indent + 1)}' for k, val in v.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(v, list):
        if all(not isinstance(x, (list, dict)) for x in v):
            return "[" + ", ".join(dump(x, indent) for x in v) + "]"
        items = [pad + "  " + dump(x, indent + 1) for x in v]
        return "[\n" + ",\n".join(items) + "\n" + pad + "]"
    if isinstance(v, str):
        return dump_str(v)
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "true" if v else "false"
    x = float(v)
    assert math.isfinite(x)
    return "0.0" if x == 0 else repr(x)


def dump_str(s):
    out = ['"']
    for ch in s:
        if ch in '"\\':
            out.append("\\" + ch)
        elif ord(ch) < 0x20:
            out.append(f"\\u{ord(ch):04x}")
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)


def source(urdf):
    return {
        "generated_by": "tools/spatial_reference.py",
        "command": COMMAND,
        "pin": pin.__version__,
        "example_robot_data": importlib.metadata.version("example-robot-data"),
        "numpy": np.__version__,
        "urdf": urdf,
    }


def robots():
    """(name, URDF text, Pinocchio model, locked joints, end-effector link, seed, source)."""
    ur5 = example_robot_data.load("ur5")
    with open(ur5.urdf, encoding="utf-8") as fh:
        yield ("ur5", fh.read(), ur5.model, {}, "tool0", 1,
               source("example-robot-data robots/ur_description/urdf/ur5_robot.urdf"))

    panda = example_robot_data.load("panda")
    with open(panda.urdf, encoding="utf-8") as fh:
        text = fh.read()
    locked = {"panda_finger_joint1": 0.0, "panda_finger_joint2": 0.0}
    q_ref = pin.neutral(panda.model)
    for name, value in locked.items():
        q_ref[panda.model.joints[panda.model.getJointId(name)].idx_q] = value
    arm = pin.buildReducedModel(panda.model, [panda.model.getJointId(n) for n in locked], q_ref)
    yield ("panda", text, arm, locked, "panda_hand_tcp", 2,
           source("example-robot-data robots/panda_description/urdf/panda.urdf"))

    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "double_pendulum.urdf")
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(DOUBLE_PENDULUM_URDF)
        model = pin.buildModelFromUrdf(path)
    yield ("double_pendulum", DOUBLE_PENDULUM_URDF, model, {}, "tip", 3,
           source("DOUBLE_PENDULUM_URDF in tools/spatial_reference.py"))


def main():
    check = sys.argv[1:] == ["--check"]
    if sys.argv[1:] and not check:
        sys.exit("usage: python3 tools/spatial_reference.py [--check]")
    OUT.mkdir(parents=True, exist_ok=True)
    differ = []
    for name, text, model, locked, ee, seed, src in robots():
        body = dump(reference(name, text, model, locked, ee, seed, src)) + "\n"
        target = OUT / f"{name}.json"
        rel = target.relative_to(ROOT).as_posix()
        if check:
            same = target.exists() and target.read_text(encoding="utf-8") == body
            print(f"{'up to date' if same else 'DIFFERS'}: {rel}", flush=True)
            if not same:
                differ.append(rel)
        else:
            target.write_text(body, encoding="utf-8")
            print(f"wrote {rel} ({len(body)} bytes)", flush=True)
    if differ:
        sys.exit(1)


if __name__ == "__main__":
    main()
