"""Model.simulate_batch with parameters per run and final states only."""

import numpy as np
import pytest

import kinodyn

RK4 = {"method": "rk4", "dt": 0.01}


def test_final_only_is_the_last_sample_of_each_run():
    arm = kinodyn.Model.builtin("planar_2link")
    x0 = np.random.default_rng(3).uniform(-1, 1, (9, 4))
    runs = arm.simulate_batch(x0, 0.7, u=[0.1, "-0.3*q2_dot"])
    xf = arm.simulate_batch(x0, 0.7, u=[0.1, "-0.3*q2_dot"], final_only=True, threads=1)
    assert isinstance(xf, np.ndarray) and xf.shape == (9, 4)
    for i, run in enumerate(runs):
        assert run.status == "finished"
        np.testing.assert_array_equal(xf[i], run.x[-1])
        # the last sample is x(tf) of the single run, and it moved away from x0
        assert run.t[-1] == 0.7
        assert np.abs(xf[i] - x0[i]).max() > 1e-3


def test_parameters_per_run_equal_the_model_built_at_them():
    arm = kinodyn.Model.builtin("planar_2link")
    x0 = np.array([0.4, -0.3, 0.2, 0.1])
    l1 = np.array([0.5, 1.0, 1.7])
    m2 = 2.5
    xf = arm.simulate_batch(x0, 0.5, params={"l1": l1, "m2": m2}, final_only=True, **RK4)
    assert xf.shape == (3, 4)
    for i, v in enumerate(l1):
        alone = kinodyn.Model.builtin("planar_2link", params={"l1": float(v), "m2": m2})
        want = alone.simulate(x0, 0.5, **RK4).x[-1]
        # tape inputs against folded constants: equal to rounding
        np.testing.assert_allclose(xf[i], want, rtol=1e-11, atol=1e-12)
    # the runs differ: l1 changes the dynamics
    assert np.abs(xf[0] - xf[2]).max() > 1e-2


def test_rows_and_parameters_pair_up_and_chunks_give_the_same_bits():
    arm = kinodyn.Model.builtin("planar_2link")
    rng = np.random.default_rng(11)
    x0 = rng.uniform(-1, 1, (40, 4))
    lc2 = rng.uniform(0.3, 0.7, 40)
    whole = arm.simulate_batch(x0, 0.4, params={"lc2": lc2}, final_only=True)
    parts = [
        arm.simulate_batch(x0[a:a + 7], 0.4, params={"lc2": lc2[a:a + 7]}, final_only=True, threads=1)
        for a in range(0, 40, 7)
    ]
    assert np.array_equal(whole, np.concatenate(parts))
    one = arm.simulate_batch(x0[5], 0.4, params={"lc2": lc2[5:6]}, final_only=True)
    assert np.array_equal(one[0], whole[5])


def test_a_run_that_does_not_finish_is_a_row_of_nan():
    arm = kinodyn.Model.builtin("planar_2link")
    x0 = np.array([[0.1, 0.0, 0.0, 0.0], [0.2, 0.0, 0.0, 0.0]])
    xf = arm.simulate_batch(x0, 5.0, max_steps=3, final_only=True)
    assert np.isnan(xf).all()
    runs = arm.simulate_batch(x0, 5.0, max_steps=3)
    assert [r.status for r in runs] == ["step_budget", "step_budget"]


@pytest.mark.parametrize(
    "x0, params",
    [
        (np.zeros(4), {"nope": 1.0}),
        (np.zeros(4), {"l1": [1.0, 2.0], "l2": [1.0, 2.0, 3.0]}),
        (np.zeros((3, 4)), {"l1": [1.0, 2.0]}),
        (np.zeros(4), {"l1": float("nan")}),
        (np.zeros(4), {"l1": [[1.0]]}),
        (np.zeros(4), {"l1": "one"}),
        (np.zeros(4), [("l1", 1.0)]),
        (np.zeros(4), {1: 1.0}),
    ],
)
def test_bad_parameters_raise_value_error(x0, params):
    with pytest.raises(ValueError):
        kinodyn.Model.builtin("planar_2link").simulate_batch(x0, 0.1, params=params)


def test_a_misaligned_array_reads_as_its_values():
    # a contiguous float64 array one byte into a buffer, as an unpickled array can be
    arm = kinodyn.Model.builtin("planar_2link")
    x0 = np.random.default_rng(8).uniform(-1, 1, (5, 4))
    raw = bytearray(x0.nbytes + 1)
    odd = np.frombuffer(raw, dtype=np.float64, count=x0.size, offset=1).reshape(5, 4)
    odd[...] = x0
    assert not odd.flags.aligned and odd.flags.c_contiguous
    want = arm.simulate_batch(x0, 0.2, final_only=True)
    assert np.array_equal(arm.simulate_batch(odd, 0.2, final_only=True), want)
    f = arm.compile()
    assert np.array_equal(f(odd), f(x0))
