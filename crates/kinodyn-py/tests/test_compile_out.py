"""System.__call__(x, u, out=): the result written into a given array."""

import numpy as np
import pytest

import kinodyn


def test_out_receives_the_values_of_the_call_and_is_returned():
    f = kinodyn.Model.builtin("planar_2link").compile()
    rng = np.random.default_rng(4)
    x = rng.uniform(-2, 2, (10_000, 4))
    u = rng.uniform(-1, 1, (10_000, 2))
    out = np.full((10_000, 4), np.nan)
    got = f(x, u, out=out)
    assert got is out
    assert np.array_equal(out, f(x, u))
    # q-dot rows are the velocities: an independent check of where the values went
    assert np.array_equal(out[:, :2], x[:, 2:])
    one = np.empty(4)
    assert f(x[7], u[7], out=one) is one
    assert np.array_equal(one, out[7])


@pytest.mark.parametrize(
    "out",
    [
        np.empty((5, 3)),
        np.empty((4, 4)),
        np.empty((5, 4), dtype=np.float32),
        np.empty((4, 5)).T,
        [[0.0] * 4] * 5,
    ],
)
def test_a_wrong_out_raises_value_error(out):
    f = kinodyn.Model.builtin("planar_2link").compile()
    with pytest.raises(ValueError):
        f(np.zeros((5, 4)), out=out)


def test_a_read_only_out_raises_value_error():
    f = kinodyn.Model.builtin("planar_2link").compile()
    out = np.empty((5, 4))
    out.flags.writeable = False
    with pytest.raises(ValueError):
        f(np.zeros((5, 4)), out=out)
