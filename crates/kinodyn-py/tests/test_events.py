"""simulate(..., t0=, events=): a start time other than 0, and a terminal event
g(t, x) = 0 located on the integrator's dense output, against closed forms."""

import math

import numpy as np
import pytest

import kinodyn

# A body falling freely: height y (m, up), V = m g y.
FREE_FALL = """
format = 1
name = "free_fall"
[coordinates]
y = { unit = "m" }
[parameters]
m = 1.0
g = 9.81
[inputs]
names = ["F"]
[dynamics]
mass_matrix = [["m"]]
potential = "m*g*y"
input_matrix = [[1]]
"""


def quarter_period(theta0, g=9.81, l=1.0):
    """The time the pendulum released at rest from theta0 takes to reach the bottom:
    K(k) sqrt(l/g), k = sin(theta0/2), K by the arithmetic-geometric mean."""
    a, b = 1.0, math.sqrt(1 - math.sin(theta0 / 2) ** 2)
    for _ in range(40):
        a, b = (a + b) / 2, math.sqrt(a * b)
    return math.pi / (2 * a) * math.sqrt(l / g)


@pytest.mark.parametrize("method, kw", [("dopri5", {"rtol": 1e-12, "atol": 1e-12}), ("dop853", {"rtol": 1e-12, "atol": 1e-12}), ("rk4", {"dt": 1e-3})])
def test_the_fall_ends_on_the_ground_at_sqrt_2h_over_g(method, kw):
    body = kinodyn.Model.from_toml(FREE_FALL)
    h = 2.0
    run = body.simulate([h, 0.0], 10.0, method=method, events="y", event_direction="falling", **kw)
    assert run.status == "event" and run.success
    assert run.t[-1] == pytest.approx(math.sqrt(2 * h / 9.81), abs=1e-10)
    assert run.x[-1, 0] == pytest.approx(0.0, abs=1e-9)
    assert run.x[-1, 1] == pytest.approx(-math.sqrt(2 * 9.81 * h), rel=1e-9)
    assert np.all(run.x[:-1, 0] > 0)


def test_the_pendulum_reaches_the_bottom_after_a_quarter_period():
    p = kinodyn.Model.builtin("pendulum")
    theta0 = 2.5  # far from small angles: the period is 1.64 times 2 pi sqrt(l/g)
    T4 = quarter_period(theta0)
    run = p.simulate([theta0, 0.0], 10.0, rtol=1e-12, atol=1e-12, events="q", event_direction="falling")
    assert run.status == "event"
    assert run.t[-1] == pytest.approx(T4, abs=1e-9)
    # "rising": the first crossing from below is on the way back, at 3/4 of the period
    back = p.simulate([theta0, 0.0], 10.0, rtol=1e-12, atol=1e-12, events="q", event_direction="rising")
    assert back.t[-1] == pytest.approx(3 * T4, abs=1e-8)
    # "either" (the default): the first crossing
    first = p.simulate([theta0, 0.0], 10.0, rtol=1e-12, atol=1e-12, events="q")
    assert first.t[-1] == pytest.approx(T4, abs=1e-9)


def test_an_event_in_the_parameters_and_in_t():
    """g = y - m/2 with m = 2: the body dropped from 2 m passes 1 m at sqrt(2/g)."""
    body = kinodyn.Model.from_toml(FREE_FALL, params={"g": 4.0, "m": 2.0})
    run = body.simulate([2.0, 0.0], 5.0, rtol=1e-12, atol=1e-12, events="y - m/2", event_direction="falling")
    assert run.t[-1] == pytest.approx(math.sqrt(2 * 1.0 / 4.0), abs=1e-10)
    # an event in t alone: the clock reaching 0.3 s
    clock = body.simulate([2.0, 0.0], 5.0, events="t - 0.3")
    assert clock.status == "event" and clock.t[-1] == pytest.approx(0.3, abs=1e-12)


def test_a_callable_event_equals_the_same_expression():
    p = kinodyn.Model.builtin("pendulum")
    a = p.simulate([1.0, 0.0], 5.0, events="q - 0.5*q_dot")
    b = p.simulate([1.0, 0.0], 5.0, events=lambda t, x: x[0] - 0.5 * x[1])
    assert a.status == b.status == "event"
    np.testing.assert_allclose(b.t, a.t, rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(b.x, a.x, rtol=1e-15, atol=1e-15)


def test_an_exception_in_the_event_is_raised():
    def g(t, x):
        if t > 0.1:
            raise ArithmeticError("condition failed")
        return 1.0

    with pytest.raises(ArithmeticError, match="condition failed"):
        kinodyn.Model.builtin("pendulum").simulate([1.0, 0.0], 1.0, events=g)


def test_no_crossing_finishes_the_run():
    run = kinodyn.Model.builtin("pendulum").simulate([0.5, 0.0], 0.1, events="q + 1")
    assert run.status == "finished" and run.t[-1] == 0.1


def test_a_batch_with_an_event_ends_each_run_on_the_ground():
    body = kinodyn.Model.from_toml(FREE_FALL)
    heights = np.array([0.5, 1.0, 2.0, 4.0])
    x0 = np.stack([heights, np.zeros(4)], axis=1)
    runs = body.simulate_batch(x0, 5.0, rtol=1e-12, atol=1e-12, events="y", event_direction="falling", threads=2)
    for h, run in zip(heights, runs):
        assert run.status == "event"
        assert run.t[-1] == pytest.approx(math.sqrt(2 * h / 9.81), abs=1e-10)
    single = body.simulate(x0[2], 5.0, rtol=1e-12, atol=1e-12, events="y", event_direction="falling")
    np.testing.assert_array_equal(runs[2].x, single.x)


def test_a_start_time_shifts_the_clock():
    """The kinematic unicycle under v = t from t0 = 1: x(t) = (t^2 - t0^2) / 2."""
    uni = kinodyn.Model.builtin("unicycle")
    run = uni.simulate([0, 0, 0], 3.0, u=["t", "0"], t0=1.0, rtol=1e-12, atol=1e-12, dt=0.5)
    np.testing.assert_allclose(run.t, [1.0, 1.5, 2.0, 2.5, 3.0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(run.x[:, 0], (run.t**2 - 1.0) / 2, atol=1e-11)
    # segments start at t0: v = 1 for 1 s, then v = 2
    seg = uni.simulate([0, 0, 0], 7.0, segments=[(1.0, [1.0, 0.0]), (1.0, [2.0, 0.0])], t0=5.0, method="rk4", dt=0.01)
    assert seg.t[0] == 5.0 and seg.t[-1] == pytest.approx(7.0)
    assert seg.x[-1, 0] == pytest.approx(3.0, abs=1e-12)
    # an event's t is the time of the run: the clock passing 5.5 from t0 = 5
    ev = uni.simulate([0, 0, 0], 7.0, u=[1.0, 0.0], t0=5.0, events="t - 5.5")
    assert ev.status == "event" and ev.t[-1] == pytest.approx(5.5, abs=1e-12)
    assert ev.x[-1, 0] == pytest.approx(0.5, abs=1e-12)


@pytest.mark.parametrize(
    "kw",
    [
        {"events": 5.0},
        {"events": ["q", "q_dot"]},
        {"events": "q + nope"},
        {"events": "q +"},
        {"events": "q", "event_direction": "up"},
        {"t0": float("nan")},
        {"t0": 2.0},
        {"t0": 1.0},
    ],
)
def test_bad_events_and_start_times_raise_value_error(kw):
    with pytest.raises(ValueError):
        kinodyn.Model.builtin("pendulum").simulate([0.5, 0.0], 1.0, **kw)


def test_a_batch_refuses_a_callable_event():
    with pytest.raises(ValueError, match="callable"):
        kinodyn.Model.builtin("pendulum").simulate_batch(np.zeros((2, 2)), 1.0, events=lambda t, x: x[0])
