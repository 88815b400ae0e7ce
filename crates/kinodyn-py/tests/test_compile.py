"""compile(): f(x, u) and its Jacobians at one state or at N, against eval(), closed
forms and finite differences."""

import math

import numpy as np
import pytest

import kinodyn
from conftest import BUILTINS


def random_states(model, count, rng):
    n, m = len(model.state), len(model.inputs)
    return rng.uniform(-1.5, 1.5, (count, n)), rng.uniform(-1, 1, (count, m))


def eval_args(model, x, u):
    """eval() keywords of the state x = (q, velocities) and the inputs u."""
    n = len(model.coordinates)
    kw = {"q": x[:n], "u": u}
    if len(x) > n:
        kw["qdot" if model.kind == "dynamic" else "v"] = x[n:]
    return kw


@pytest.mark.parametrize("name", BUILTINS)
def test_f_on_a_stack_of_states_equals_eval_per_state(name):
    """10^5 states in one call, against f at each state alone and, on a sample of
    them, against eval()'s xdot (the report's own route)."""
    rng = np.random.default_rng(7)
    model = kinodyn.Model.builtin(name)
    f = model.compile()
    X, U = random_states(model, 100_000, rng)
    Y = f(X, U)
    assert Y.shape == X.shape
    for i in rng.choice(len(X), 300, replace=False):
        np.testing.assert_array_equal(Y[i], f(X[i], U[i]))
        want = model.eval(**eval_args(model, X[i], U[i]))["xdot"]
        np.testing.assert_allclose(Y[i], want, rtol=1e-12, atol=1e-12)


def test_the_unicycle_is_g_of_q_times_v():
    f = kinodyn.Model.builtin("unicycle").compile()
    rng = np.random.default_rng(3)
    X, U = rng.uniform(-3, 3, (1000, 3)), rng.uniform(-2, 2, (1000, 2))
    th, v, w = X[:, 2], U[:, 0], U[:, 1]
    want = np.stack([v * np.cos(th), v * np.sin(th), w], axis=1)
    np.testing.assert_allclose(f(X, U), want, rtol=1e-14, atol=1e-14)


def test_one_u_for_every_state_and_u_none_is_zero():
    f = kinodyn.Model.builtin("pendulum").compile()
    X = np.array([[0.1, 0.0], [0.5, 1.0], [-1.0, 2.0]])
    np.testing.assert_array_equal(f(X, [0.3]), f(X, np.full((3, 1), 0.3)))
    np.testing.assert_array_equal(f(X), f(X, [0.0]))
    # one state, N inputs
    assert f(X[0], np.zeros((3, 1))).shape == (3, 2)
    # the pendulum: theta_ddot = (tau - m g l sin theta) / (m l^2) with m = l = 1
    np.testing.assert_allclose(f(X)[:, 1], -9.81 * np.sin(X[:, 0]), rtol=1e-14)


def test_jacobians_equal_eval_and_finite_differences():
    rng = np.random.default_rng(11)
    for name in ["planar_2link", "unicycle", "cart_pole"]:
        model = kinodyn.Model.builtin(name)
        f = model.compile()
        X, U = random_states(model, 50, rng)
        A, B = f.jacobians(X, U)
        n, m = X.shape[1], U.shape[1]
        assert A.shape == (50, n, n) and B.shape == (50, n, m)
        for i in range(5):
            r = model.eval(**eval_args(model, X[i], U[i]), jacobians=True)
            np.testing.assert_allclose(A[i], r["dfdx"], rtol=1e-10, atol=1e-10)
            np.testing.assert_allclose(B[i], r["dfdu"], rtol=1e-10, atol=1e-10)
            a1, b1 = f.jacobians(X[i], U[i])
            np.testing.assert_array_equal(a1, A[i])
            np.testing.assert_array_equal(b1, B[i])
            h = 1e-6
            for j in range(n):
                e = np.zeros(n)
                e[j] = h
                fd = (f(X[i] + e, U[i]) - f(X[i] - e, U[i])) / (2 * h)
                np.testing.assert_allclose(A[i][:, j], fd, rtol=1e-6, atol=1e-6)


def test_energy_of_the_pendulum():
    f = kinodyn.Model.builtin("pendulum").compile()
    X = np.array([[0.3, 1.2], [-2.0, 0.0]])
    want = 0.5 * X[:, 1] ** 2 - 9.81 * np.cos(X[:, 0])
    np.testing.assert_allclose(f.energy(X), want, rtol=1e-14)
    assert f.energy(X[0]) == pytest.approx(want[0], rel=1e-14)
    assert kinodyn.Model.builtin("unicycle").compile().energy([0, 0, 0]) is None
    assert f.energy(np.zeros((0, 2))).shape == (0,)


def test_empty_stacks_give_empty_results():
    f = kinodyn.Model.builtin("planar_2link").compile()
    assert f(np.zeros((0, 4))).shape == (0, 4)
    A, B = f.jacobians(np.zeros((0, 4)))
    assert A.shape == (0, 4, 4) and B.shape == (0, 4, 2)
    assert f(np.zeros(4), np.zeros((0, 2))).shape == (0, 4)


def test_forms_of_a_constrained_model():
    uni = kinodyn.Model.builtin("unicycle_dynamic")
    reduced = uni.compile()
    assert reduced.form == "reduced"
    assert reduced.state == ["x", "y", "theta", "v", "omega"]
    full = uni.compile("multipliers")
    assert full.state == ["x", "y", "theta", "x_dot", "y_dot", "theta_dot"]
    with pytest.raises(ValueError):
        kinodyn.Model.builtin("pendulum").compile("reduced")
    with pytest.raises(ValueError):
        uni.compile("no_such_form")


@pytest.mark.parametrize(
    "x, u",
    [
        (np.zeros(3), None),
        (np.zeros((4, 3)), None),
        (np.zeros((4, 2)), np.zeros((5, 1))),
        (np.zeros((2, 2, 2)), None),
        (np.zeros(2), np.zeros(2)),
        ("ab", None),
    ],
)
def test_bad_shapes_raise_value_error(x, u):
    f = kinodyn.Model.builtin("pendulum").compile()
    with pytest.raises(ValueError):
        f(x, u)


def test_a_singular_mass_matrix_names_its_row():
    text = """
format = 1
[coordinates]
q = {}
r = {}
[parameters]
[inputs]
names = ["u"]
[dynamics]
mass_matrix = [["1", "0"], ["0", "r^2"]]
input_matrix = [[1], [0]]
"""
    f = kinodyn.Model.from_toml(text).compile()
    X = np.array([[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]])
    with pytest.raises(ValueError, match="row 1"):
        f(X, [0.0])
    np.testing.assert_array_equal(f(X[0], [2.0]), [0.0, 0.0, 2.0, 0.0])


def test_a_system_pickles_as_its_model_and_form():
    import pickle

    m = kinodyn.Model.builtin("unicycle_dynamic", params={"m": 2.0})
    f = m.compile("multipliers")
    g = pickle.loads(pickle.dumps(f))
    assert g.form == "multipliers" and g.state == f.state
    X = np.random.default_rng(2).uniform(-1, 1, (100, 6))
    np.testing.assert_array_equal(g(X, [0.5, -0.5]), f(X, [0.5, -0.5]))


# A rear-wheel-drive car with its dynamics: q = (x, y, theta, phi), the rear wheel
# and the front wheel roll without slipping, driven by a force along the heading
# and a steering torque; q_dot = G(q) v with v = (forward speed, steering rate).
# Its reduced mass matrix G^T K G = diag(m + J tan(phi)^2 / l^2, Js) depends on q.
CAR_DYNAMIC = """
format = 1
name = "car_dynamic"
[coordinates]
x = {}
y = {}
theta = { kind = "angle" }
phi = { kind = "angle" }
[parameters]
m = 2.0
J = 0.7
Js = 0.05
l = 1.3
[inputs]
names = ["F", "T"]
[dynamics]
mass_matrix = [["m", 0, 0, 0], [0, "m", 0, 0], [0, 0, "J", 0], [0, 0, 0, "Js"]]
input_matrix = [["cos(theta)", 0], ["sin(theta)", 0], [0, 0], [0, 1]]
[constraints]
pfaffian = [
  ["sin(theta)", "-cos(theta)", 0, 0],
  ["sin(theta + phi)", "-cos(theta + phi)", "-l*cos(phi)", 0],
]
[kinematics]
inputs = ["v", "w"]
G = [["cos(theta)", 0], ["sin(theta)", 0], ["tan(phi)/l", 0], [0, 1]]
"""


def constrained_models():
    return [
        kinodyn.Model.builtin("unicycle_dynamic", params={"J": 0.3}),
        kinodyn.Model.from_toml(CAR_DYNAMIC),
    ]


def central_differences(f, x, u, h=1e-6):
    """(df/dx, df/du) of f at (x, u) by central differences."""
    n, m = len(x), len(u)
    A = np.zeros((n, n))
    B = np.zeros((n, m))
    for j in range(n):
        e = np.zeros(n)
        e[j] = h
        A[:, j] = (f(x + e, u) - f(x - e, u)) / (2 * h)
    for j in range(m):
        e = np.zeros(m)
        e[j] = h
        B[:, j] = (f(x, u + e) - f(x, u - e)) / (2 * h)
    return A, B


@pytest.mark.parametrize("form", [None, "pseudo_accelerations", "multipliers"])
@pytest.mark.parametrize("which", [0, 1])
def test_constrained_jacobians_equal_finite_differences(form, which):
    """The reduced and multiplier forms' Jacobians (their tapes in dual numbers,
    the saddle-point system differentiated) and the pseudo-accelerations form's,
    against central differences of f itself (the multiplier form at states off the
    constraints too, where its Baumgarte terms act)."""
    model = constrained_models()[which]
    f = model.compile(form)
    rng = np.random.default_rng(5 + which)
    X = rng.uniform(-1, 1, (20, len(f.state)))
    U = rng.uniform(-1, 1, (20, len(f.inputs)))
    A, B = f.jacobians(X, U)
    n, m = len(f.state), len(f.inputs)
    assert A.shape == (20, n, n) and B.shape == (20, n, m)
    for i in range(20):
        fa, fb = central_differences(f, X[i], U[i])
        np.testing.assert_allclose(A[i], fa, rtol=1e-7, atol=1e-7)
        np.testing.assert_allclose(B[i], fb, rtol=1e-7, atol=1e-7)
        a1, b1 = f.jacobians(X[i], U[i])
        np.testing.assert_array_equal(a1, A[i])
        np.testing.assert_array_equal(b1, B[i])
    if form == "multipliers":
        # x_dot = (q_dot, q_ddot): the rows of q_dot are (0, I) in x and 0 in u
        k = len(model.coordinates)
        top = np.hstack([np.zeros((k, k)), np.eye(k)])
        np.testing.assert_array_equal(A[:, :k, :], np.broadcast_to(top, (20, k, 2 * k)))
        np.testing.assert_array_equal(B[:, :k, :], 0.0)
    if form == "pseudo_accelerations":
        # x_dot = (G(q) v, a): the rows of v_dot are 0 in x and the identity in a
        k = len(model.coordinates)
        np.testing.assert_array_equal(A[:, k:, :], 0.0)
        np.testing.assert_array_equal(B[:, :k, :], 0.0)
        np.testing.assert_array_equal(B[:, k:, :], np.broadcast_to(np.eye(m), (20, m, m)))


def test_the_reduced_unicycle_jacobians_in_closed_form():
    """x_dot = (v cos th, v sin th, w, u1/m, u2/J): df/dx has -v sin th, v cos th in
    the theta column, cos th, sin th in the v column, 1 for w; df/du = diag(1/m, 1/J)
    below."""
    f = kinodyn.Model.builtin("unicycle_dynamic", params={"m": 2.0, "J": 0.5}).compile()
    x = np.array([0.3, -0.2, 0.7, 1.5, -0.4])
    A, B = f.jacobians(x, [0.2, 0.1])
    th, v = x[2], x[3]
    want = np.zeros((5, 5))
    want[0, 2], want[1, 2] = -v * np.sin(th), v * np.cos(th)
    want[0, 3], want[1, 3], want[2, 4] = np.cos(th), np.sin(th), 1.0
    np.testing.assert_allclose(A, want, rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(B, [[0, 0], [0, 0], [0, 0], [0.5, 0], [0, 2.0]], rtol=1e-15, atol=1e-15)


def test_the_reduced_jacobians_equal_eval(cli):
    """Model.eval(..., jacobians=True) and kinodyn eval --jacobians at the same point."""
    from conftest import csv

    model = kinodyn.Model.builtin("unicycle_dynamic")
    q, v, u = [0.25, -0.5, 0.75], [1.25, -0.5], [0.5, 0.25]
    A, B = model.compile().jacobians(q + v, u)
    want = cli("eval", "unicycle_dynamic", "--q", csv(q), "--v", csv(v), "--u", csv(u), "--jacobians", "--json")
    np.testing.assert_allclose(A, np.array(want["dfdx"]), rtol=1e-14, atol=1e-14)
    np.testing.assert_allclose(B, np.array(want["dfdu"]), rtol=1e-14, atol=1e-14)
