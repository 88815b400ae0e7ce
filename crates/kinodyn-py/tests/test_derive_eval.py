"""derive() and eval(): the objects as the command line prints them, and values
checked against closed forms."""

import math
import zlib

import numpy as np
import pytest

import kinodyn
from conftest import BUILTINS, csv, short

HEADER = {"kind", "state", "inputs", "control_form"}


@pytest.mark.parametrize("name", BUILTINS)
def test_derive_equals_the_command_line(cli, name):
    want = cli("derive", name, "--json")
    d = kinodyn.Model.builtin(name).derive()
    assert d.to_dict() == {k: v for k, v in want.items() if k not in HEADER}
    assert (d.kind, d.state, d.inputs) == (want["kind"], want["state"], want["inputs"])
    assert list(d) == d.keys() == [k for k in want if k not in HEADER]


def test_derive_binds_parameters_as_the_command_line_does(cli):
    want = cli("derive", "planar_2link", "--param", "l1=0.5,m2=pi/4", "--json")
    m = kinodyn.Model.builtin("planar_2link", params={"l1": 0.5, "m2": "pi/4"})
    got = m.derive().to_dict()
    assert got == {k: v for k, v in want.items() if k not in HEADER}


def test_derive_with_jacobians_and_explicit_inverse(cli):
    want = cli("derive", "pendulum", "--jacobians", "--explicit-inverse", "--json")
    d = kinodyn.Model.builtin("pendulum").derive(jacobians=True, explicit_inverse=True)
    assert d.to_dict() == {k: v for k, v in want.items() if k not in HEADER}
    with pytest.raises(ValueError):
        kinodyn.Model.builtin("unicycle").derive(explicit_inverse=True)


def test_expressions_entry():
    d = kinodyn.Model.builtin("unicycle").derive()
    G = d["G"]
    assert G.key == "G" and G.title == "G(q)" and G.shape == (3, 2) and len(G) == 3
    assert G.tolist() == [["cos(theta)", "0"], ["sin(theta)", "0"], ["0", "1"]]
    assert G[1, 0] == "sin(theta)" and G[-1] == ["0", "1"]
    assert G.latex().startswith("\\begin{bmatrix}") and "\\cos" in G.latex()
    assert "G(q) &=" in d.latex()
    assert "M" not in d
    with pytest.raises(KeyError):
        d["M"]
    with pytest.raises(IndexError):
        G[3, 0]
    xdot = d["xdot"]
    assert xdot.shape == (3,) and xdot[2] == "omega"


def arm_mass_matrix(p, q2):
    """M(q) of the two-link arm in closed form (the lecture's Example 2)."""
    m11 = p["m1"] * p["lc1"] ** 2 + p["m2"] * (
        p["l1"] ** 2 + p["lc2"] ** 2 + 2 * p["l1"] * p["lc2"] * math.cos(q2)
    ) + p["I1"] + p["I2"]
    m12 = p["m2"] * (p["lc2"] ** 2 + p["l1"] * p["lc2"] * math.cos(q2)) + p["I2"]
    m22 = p["m2"] * p["lc2"] ** 2 + p["I2"]
    return np.array([[m11, m12], [m12, m22]])


def test_eval_mass_matrix_equals_the_closed_form():
    rng = np.random.default_rng(1)
    arm = kinodyn.Model.builtin("planar_2link", params={"l1": 0.7, "m2": 1.3, "lc2": 0.4})
    p = arm.parameters
    for _ in range(20):
        q = rng.uniform(-math.pi, math.pi, 2)
        M = arm.eval(q=q)["M"]
        np.testing.assert_allclose(M, arm_mass_matrix(p, q[1]), rtol=1e-14, atol=1e-14)


def test_eval_tau_is_m_qddot_plus_b_and_xdot_inverts_it():
    arm = kinodyn.Model.builtin("planar_2link")
    q, qdot, qddot = [0.3, -1.1], [0.4, 2.0], [-0.7, 0.25]
    r = arm.eval(q=q, qdot=qdot, qddot=qddot)
    np.testing.assert_allclose(r["tau"], r["M"] @ qddot + r["b"], rtol=1e-13)
    # driving the arm with u = tau gives back the accelerations qddot
    xdot = arm.eval(q=q, qdot=qdot, u=r["tau"])["xdot"]
    np.testing.assert_allclose(xdot, np.concatenate([qdot, qddot]), rtol=1e-12, atol=1e-12)


def point_args(model, rng):
    """Random eval arguments for `model`, as (Python keywords, command-line flags)."""
    n, m = len(model.coordinates), len(model.inputs)
    q = short(rng.uniform(-1, 1, n))
    u = short(rng.uniform(-1, 1, m))
    kw, flags = {"q": q, "u": u}, ["--q", csv(q), "--u", csv(u)]
    nv = len(model.state) - n
    if nv:
        vel = short(rng.uniform(-1, 1, nv))
        arg = "qdot" if model.kind == "dynamic" else "v"
        kw[arg] = vel
        flags += [f"--{arg}", csv(vel)]
    return kw, flags


@pytest.mark.parametrize("name", BUILTINS)
@pytest.mark.parametrize("jacobians", [False, True])
def test_eval_equals_the_command_line(cli, name, jacobians):
    rng = np.random.default_rng(zlib.crc32(name.encode()))
    model = kinodyn.Model.builtin(name)
    kw, flags = point_args(model, rng)
    extra = ["--jacobians"] if jacobians else []
    want = cli("eval", name, *flags, *extra, "--json")
    got = model.eval(**kw, jacobians=jacobians)
    assert list(got) == list(want)
    for k, v in want.items():
        w = np.array(v, dtype=float)
        assert got[k].shape == w.shape or w.size == 0, k
        np.testing.assert_array_equal(got[k], w.reshape(got[k].shape))


def test_eval_without_u_leaves_out_the_entries_that_need_it():
    r = kinodyn.Model.builtin("unicycle").eval(q=[0, 0, 0.3])
    assert "xdot" not in r
    np.testing.assert_allclose(r["G"], [[math.cos(0.3), 0], [math.sin(0.3), 0], [0, 1]], rtol=1e-15)


@pytest.mark.parametrize(
    "name, kw",
    [
        ("planar_2link", {"q": [0.1]}),
        ("planar_2link", {"q": [0.1, 0.2, 0.3]}),
        ("planar_2link", {"q": [[0.1, 0.2]]}),
        ("planar_2link", {"q": [0.1, float("nan")]}),
        ("planar_2link", {"q": ["a", 0.2]}),
        ("planar_2link", {"q": [0.1, 0.2], "v": [0.0, 0.0]}),
        ("planar_2link", {"q": [0.1, 0.2], "u": [1.0]}),
        ("unicycle", {"q": [0, 0, 0], "qdot": [0, 0, 0]}),
        ("unicycle", {"q": [0, 0, 0], "qddot": [0, 0, 0]}),
        ("unicycle_dynamic", {"q": [0, 0, 0], "qdot": [0, 0, 0]}),
    ],
)
def test_bad_points_raise_value_error(name, kw):
    with pytest.raises(ValueError):
        kinodyn.Model.builtin(name).eval(**kw)
