"""No argument, however wrong, ends in anything but a Python exception of the
documented kinds (never a Rust panic, which would surface as PanicException, a
BaseException)."""

import numpy as np
import pytest

import kinodyn
from conftest import BUILTINS

BAD = [
    None,
    "x",
    [],
    [[]],
    np.zeros((0,)),
    np.zeros((0, 4)),
    np.array([1 + 2j, 3]),
    object(),
    [float("inf"), 0.0],
    [float("nan")] * 4,
    np.zeros((2, 2, 2)),
    {"a": 1},
    1.0,
    np.array(["1", "2"]),
    np.zeros(100_000),
]
EXPECTED = (ValueError, TypeError, KeyError, IndexError, NotImplementedError, OverflowError)


@pytest.mark.parametrize("name", BUILTINS)
def test_bad_arguments_raise_documented_exceptions(name):
    m = kinodyn.Model.builtin(name)
    f = m.compile()
    d = m.derive()
    zero_state = np.zeros(len(m.state))
    calls = [
        lambda v: m.eval(q=v),
        lambda v: m.eval(q=np.zeros(len(m.coordinates)), u=v),
        lambda v: f(v),
        lambda v: f(zero_state, v),
        lambda v: f.jacobians(v),
        lambda v: f.energy(v),
        lambda v: m.simulate(v, 0.1),
        lambda v: m.simulate(zero_state, 0.1, u=v),
        lambda v: m.simulate(zero_state, v),
        lambda v: m.simulate(zero_state, 0.1, events=v),
        lambda v: m.simulate(zero_state, 0.1, t0=v),
        lambda v: m.simulate(zero_state, 0.1, events="t - 0.05", event_direction=v),
        lambda v: m.simulate_batch(np.zeros((2, len(m.state))), 0.1, events=v),
        lambda v: m.simulate_batch(v, 0.1),
        lambda v: m.analyze(at=v),
        lambda v: d[v],
        lambda v: d[d.keys()[-1]][v],
        lambda v: m.with_params(v),
        lambda v: m.with_variant(v),
    ]
    for call in calls:
        for v in BAD:
            try:
                call(v)
            except EXPECTED:
                pass
