"""simulate(): one run, against closed forms and the command line's trajectory."""

import math
import zlib

import numpy as np
import pytest

import kinodyn
from conftest import BUILTINS, csv, short


def test_the_unicycle_drives_its_circle():
    uni = kinodyn.Model.builtin("unicycle")
    tr = uni.simulate([0, 0, 0], 2.0, u=[1.0, 0.5], rtol=1e-11, atol=1e-11)
    assert tr.status == "finished" and tr.success
    assert tr.state == ["x", "y", "theta"] and tr.inputs == ["v", "omega"]
    assert tr.t[0] == 0.0 and tr.t[-1] == 2.0
    t = tr.t
    want = np.stack([2 * np.sin(0.5 * t), 2 * (1 - np.cos(0.5 * t)), 0.5 * t], axis=1)
    np.testing.assert_allclose(tr.x, want, atol=1e-9)
    np.testing.assert_array_equal(tr.u, np.tile([1.0, 0.5], (len(t), 1)))
    assert tr.x.shape == (len(tr), 3) and tr.energy is None


def test_the_pendulum_keeps_its_energy():
    p = kinodyn.Model.builtin("pendulum")
    tr = p.simulate([1.0, 0.0], 5.0, method="dop853", rtol=1e-12, atol=1e-12)
    assert tr.success
    assert np.ptp(tr.energy) < 1e-9
    assert tr.energy[0] == pytest.approx(-9.81 * math.cos(1.0), rel=1e-15)


@pytest.mark.parametrize(
    "name, x0, u, flags",
    [
        ("pendulum", [0.5, 0.0], None, []),
        ("pendulum", [0.5, 0.0], ["sin(t) - 0.1*q_dot"], ["--u", "sin(t) - 0.1*q_dot"]),
        ("planar_2link", [0.3, -0.2, 0.0, 1.0], [0.0, "0.5*cos(t)"], ["--u", "0, 0.5*cos(t)"]),
        ("unicycle_dynamic", [0, 0, 0.1, 1.0, 0.2], [0.0, 0.1], ["--u", "0,0.1"]),
    ],
)
@pytest.mark.parametrize("method", [["dopri5"], ["dop853", "--dt", "0.1"], ["rk4", "--dt", "0.01"]])
def test_a_run_equals_the_command_line(cli, name, x0, u, flags, method):
    kw = {"method": method[0]}
    if len(method) > 1:
        kw["dt"] = float(method[2])
    want = cli("simulate", name, "--x0", csv(x0), "--tf", "1.5", "--method", *method, *flags, "--json")
    tr = kinodyn.Model.builtin(name).simulate(x0, 1.5, u=u, **kw)
    assert tr.status == want["status"]
    np.testing.assert_array_equal(tr.t, want["t"])
    np.testing.assert_array_equal(tr.x, np.array(want["x"]).reshape(tr.x.shape))
    np.testing.assert_array_equal(tr.u, np.array(want["u"]).reshape(tr.u.shape))
    assert tr.stats == want["stats"]
    for diag in ("energy", "constraint_residual"):
        if diag in want:
            np.testing.assert_array_equal(getattr(tr, diag), want[diag])
        else:
            assert getattr(tr, diag) is None


def test_a_callable_input_equals_the_same_expression():
    p = kinodyn.Model.builtin("pendulum")
    a = p.simulate([0.2, 0.0], 2.0, u=["-2*q - q_dot"])
    b = p.simulate([0.2, 0.0], 2.0, u=lambda t, x: [-2 * x[0] - x[1]])
    np.testing.assert_allclose(b.x, a.x, rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(b.u, a.u, rtol=1e-15, atol=1e-15)


def test_an_exception_in_the_input_is_raised():
    def u(t, x):
        if t > 0.5:
            raise ZeroDivisionError("controller failed")
        return [0.0]

    with pytest.raises(ZeroDivisionError, match="controller failed"):
        kinodyn.Model.builtin("pendulum").simulate([0.2, 0.0], 2.0, u=u)
    with pytest.raises(ValueError):
        kinodyn.Model.builtin("pendulum").simulate([0.2, 0.0], 2.0, u=lambda t, x: [1.0, 2.0])


def test_a_budget_ends_the_run_with_its_status():
    tr = kinodyn.Model.builtin("pendulum").simulate([0.2, 0.0], 100.0, max_steps=10)
    assert tr.status == "step_budget" and not tr.success
    assert tr.stats["accepted_steps"] + tr.stats["rejected_steps"] == 10
    assert 0 < tr.t[-1] < 100.0
    # a fixed-step grid beyond the budget is refused before the run
    with pytest.raises(ValueError, match="max_steps"):
        kinodyn.Model.builtin("pendulum").simulate([0.2, 0.0], 1.0, method="rk4", dt=0.01, max_steps=10)


def test_a_holonomic_constraint_refuses_an_initial_state_off_it():
    text = """
format = 1
[coordinates]
x = {}
y = {}
[parameters]
l = 1.0
m = 1.0
[inputs]
names = []
[dynamics]
mass_matrix = [["m", "0"], ["0", "m"]]
input_matrix = [[], []]
[constraints]
holonomic = ["x^2 + y^2 - l^2"]
"""
    m = kinodyn.Model.from_toml(text)
    with pytest.raises(ValueError, match="holonomic"):
        m.simulate([0.5, 0.5, 0.0], 1.0)


@pytest.mark.parametrize(
    "x0, tf, kw",
    [
        ([0.1], 1.0, {}),
        ([0.1, 0.0], 0.0, {}),
        ([0.1, 0.0], float("inf"), {}),
        ([0.1, 0.0], 1.0, {"method": "euler"}),
        ([0.1, 0.0], 1.0, {"method": "rk4"}),
        ([0.1, 0.0], 1.0, {"method": "rk4", "dt": 0.1, "rtol": 1e-6}),
        ([0.1, 0.0], 1.0, {"rtol": -1.0}),
        ([0.1, 0.0], 1.0, {"dt": 1e-9, "max_samples": 1000}),
        ([0.1, 0.0], 1.0, {"u": [1.0, 2.0]}),
        ([0.1, 0.0], 1.0, {"u": ["sin("]}),
        ([0.1, 0.0], 1.0, {"u": ["nope"]}),
        ([0.1, float("nan")], 1.0, {}),
        ([0.1, 0.0], 1.0, {"form": "reduced"}),
    ],
)
def test_bad_runs_raise_value_error(x0, tf, kw):
    with pytest.raises(ValueError):
        kinodyn.Model.builtin("pendulum").simulate(x0, tf, **kw)


def test_a_batch_is_the_single_runs_of_its_rows():
    arm = kinodyn.Model.builtin("planar_2link")
    rng = np.random.default_rng(5)
    X0 = rng.uniform(-1, 1, (12, 4))
    runs = arm.simulate_batch(X0, 1.0, u=["0", "-0.2*q2_dot"], dt=0.05)
    assert len(runs) == 12
    one_thread = arm.simulate_batch(X0, 1.0, u=["0", "-0.2*q2_dot"], dt=0.05, threads=1)
    for i, run in enumerate(runs):
        alone = arm.simulate(X0[i], 1.0, u=["0", "-0.2*q2_dot"], dt=0.05)
        assert run.status == alone.status == "finished"
        np.testing.assert_array_equal(run.t, alone.t)
        np.testing.assert_array_equal(run.x, alone.x)
        np.testing.assert_array_equal(run.x, one_thread[i].x)
        np.testing.assert_array_equal(run.x[0], X0[i])


@pytest.mark.parametrize(
    "x0, kw",
    [
        (np.zeros((3, 3)), {}),
        (np.array([[0.1, 0.0], [float("nan"), 0.0]]), {}),
        (np.zeros((2, 2)), {"u": lambda t, x: [0.0]}),
        (np.zeros((2, 2)), {"threads": 0}),
        (np.zeros((2, 2)), {"method": "rk4"}),
    ],
)
def test_bad_batches_raise_value_error(x0, kw):
    with pytest.raises(ValueError):
        kinodyn.Model.builtin("pendulum").simulate_batch(x0, 1.0, **kw)


def assert_same_run(tr, want):
    assert tr.status == want["status"]
    np.testing.assert_array_equal(tr.t, want["t"])
    np.testing.assert_array_equal(tr.x, np.array(want["x"]).reshape(tr.x.shape))
    np.testing.assert_array_equal(tr.u, np.array(want["u"]).reshape(tr.u.shape))


def test_segments_equal_the_command_line(cli):
    want = cli(
        "simulate", "unicycle", "--x0", "0,0,0", "--tf", "4",
        "--segment", "1.5: 1, 0", "--segment", "1: 0, 0.5*t", "--segment", "2: -1, sin(theta)",
        "--json",
    )
    tr = kinodyn.Model.builtin("unicycle").simulate(
        [0, 0, 0], 4.0, segments=[(1.5, [1, 0]), (1.0, [0, "0.5*t"]), (2.0, [-1, "sin(theta)"])]
    )
    assert_same_run(tr, want)


def test_segments_hold_their_inputs():
    # drive 1 m/s for 2 s, then turn in place at 0.5 rad/s for 1 s
    tr = kinodyn.Model.builtin("unicycle").simulate(
        [0, 0, 0], 3.0, segments=[(2.0, [1.0, 0.0]), (1.0, [0.0, 0.5])], rtol=1e-12, atol=1e-12
    )
    np.testing.assert_allclose(tr.x[-1], [2.0, 0.0, 0.5], atol=1e-10)


@pytest.mark.parametrize("hold", [False, True])
def test_a_table_equals_the_command_line(cli, tmp_path, hold):
    t = np.array([0.0, 0.5, 1.25, 2.0])
    U = np.array([[1.0, 0.0], [1.0, 0.5], [0.5, -0.25], [0.0, 0.0]])
    path = tmp_path / "u.csv"
    path.write_text("t,v,omega\n" + "".join(f"{float(a)!r},{float(b)!r},{float(c)!r}\n" for a, (b, c) in zip(t, U)))
    want = cli(
        "simulate", "unicycle", "--x0", "0,0,0", "--tf", "2.5", "--u-table", str(path),
        *(["--hold"] if hold else []), "--json",
    )
    tr = kinodyn.Model.builtin("unicycle").simulate([0, 0, 0], 2.5, table=(t, U), hold=hold)
    assert_same_run(tr, want)
    if hold:
        # held: u at t = 1 is the sample of t = 0.5
        i = np.searchsorted(tr.t, 1.0)
        assert np.all(tr.u[(tr.t >= 0.5) & (tr.t < 1.25)] == [1.0, 0.5])
        assert i > 0


@pytest.mark.parametrize(
    "kw",
    [
        {"segments": []},
        {"segments": [(0.0, [1, 0])]},
        {"segments": [(1.0, [1])]},
        {"segments": [1.0]},
        {"segments": [(1.0, [1, 0])], "u": [1, 0]},
        {"table": ([0.0, 1.0], [[1, 0]])},
        {"table": ([1.0, 0.0], [[1, 0], [0, 1]])},
        {"table": ([0.0], [[1, 0, 0]])},
        {"table": [0.0]},
        {"hold": True},
    ],
)
def test_bad_signals_raise_value_error(kw):
    with pytest.raises(ValueError):
        kinodyn.Model.builtin("unicycle").simulate([0, 0, 0], 1.0, **kw)


@pytest.mark.parametrize("name", BUILTINS)
def test_every_builtin_runs_as_the_command_line(cli, name):
    """One run of every built-in model, from a random state under constant inputs,
    equal to `kinodyn simulate --json` to 1e-12."""
    model = kinodyn.Model.builtin(name)
    rng = np.random.default_rng(zlib.crc32(name.encode()))
    x0 = short(rng.uniform(-0.5, 0.5, len(model.state)))
    u = short(rng.uniform(-0.5, 0.5, len(model.inputs)))
    want = cli("simulate", name, "--x0", csv(x0), "--u", csv(u), "--tf", "1", "--method", "dop853", "--dt", "0.125", "--json")
    got = model.simulate(x0, 1.0, u=u, method="dop853", dt=0.125)
    assert got.status == want["status"] == "finished"
    np.testing.assert_allclose(got.t, want["t"], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(got.x, np.array(want["x"]).reshape(got.x.shape), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(got.u, np.array(want["u"]).reshape(got.u.shape), rtol=1e-12, atol=1e-12)
