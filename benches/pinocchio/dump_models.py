#!/usr/bin/env python3
"""Pinocchio's own models of the UR5 and of the Panda arm (fingers locked at 0 m), as
example-robot-data loads them, written as plain text for the C++ harness (bench.cpp),
which rebuilds them joint by joint: so the harness compiles Pinocchio's algorithms
from its headers with its own flags and needs none of its compiled libraries.

Also writes, per robot, 8 states (q, v, tau, a) and Pinocchio's aba, rnea and crba
there, for the harness to check the rebuilt model and kinodyn's generated C against.

    python3 dump_models.py OUT_DIR      (writes OUT_DIR/ur5.txt, OUT_DIR/panda.txt)

Format, one record a line, numbers in repr: `joint TYPE PARENT AXIS(3)
ROTATION(9, by rows) TRANSLATION(3)` with TYPE one of RX RY RZ PX PY PZ
RevoluteUnaligned PrismaticUnaligned; `inertia JOINT MASS LEVER(3) I(6: xx xy yy xz yz
zz)`; `state` followed by q v tau a aba rnea and crba (n x n by rows), all on one
line.
"""

import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import example_robot_data


def models():
    yield "ur5", example_robot_data.load("ur5").model
    panda = example_robot_data.load("panda").model
    locked = ["panda_finger_joint1", "panda_finger_joint2"]
    q_ref = pin.neutral(panda)
    yield "panda", pin.buildReducedModel(panda, [panda.getJointId(n) for n in locked], q_ref)


def numbers(xs):
    return " ".join(repr(float(x)) for x in np.asarray(xs).ravel())


def dump(model, seed):
    lines = []
    for j in range(1, model.njoints):
        jm = model.joints[j]
        kind = jm.shortname().replace("JointModel", "")
        axis = [0.0, 0.0, 0.0]
        if kind.endswith("Unaligned"):
            axis = list(jm.axis)
        m = model.jointPlacements[j]
        lines.append(f"joint {kind} {model.parents[j]} {numbers(axis)} "
                     f"{numbers(m.rotation)} {numbers(m.translation)}")
    for j in range(1, model.njoints):
        y = model.inertias[j]
        i = y.inertia
        six = [i[0, 0], i[0, 1], i[1, 1], i[0, 2], i[1, 2], i[2, 2]]
        lines.append(f"inertia {j} {repr(float(y.mass))} {numbers(y.lever)} {numbers(six)}")
    data = model.createData()
    rng = np.random.default_rng(seed)
    n = model.nv
    for _ in range(8):
        q = pin.randomConfiguration(model)
        v, tau, a = (rng.uniform(-1, 1, n) for _ in range(3))
        qdd = pin.aba(model, data, q, v, tau)
        t = pin.rnea(model, data, q, v, a)
        mm = pin.crba(model, data, q)
        mm = np.triu(mm) + np.triu(mm, 1).T
        lines.append("state " + " ".join(numbers(x) for x in (q, v, tau, a, qdd, t, mm)))
    return "\n".join(lines) + "\n"


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: python3 dump_models.py OUT_DIR")
    out = Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    for seed, (name, model) in enumerate(models()):
        (out / f"{name}.txt").write_text(dump(model, seed), encoding="utf-8")
        print(f"wrote {out / name}.txt ({model.nv} joints, pin {pin.__version__})")


if __name__ == "__main__":
    main()
