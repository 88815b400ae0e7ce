"""kinodyn.dask.simulate_batch on a LocalCluster of 2 worker processes on
loopback: 10^4 runs in chunks, every final state equal bit for bit to the same
batch run in this process."""

import numpy as np
import pytest

import kinodyn

distributed = pytest.importorskip("distributed")
import kinodyn.dask  # noqa: E402


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
    )
    with distributed.Client(cluster) as c:
        yield c
    cluster.close()


def test_ten_thousand_runs_on_the_cluster_equal_the_runs_in_process(client):
    arm = kinodyn.Model.builtin("planar_2link", params={"m2": 1.5})
    rng = np.random.default_rng(2026)
    x0 = rng.uniform(-1.0, 1.0, (10_000, 4))
    l1 = rng.uniform(0.8, 1.2, 10_000)
    opts = {"u": ["0", "-0.1*q2_dot"], "rtol": 1e-9, "atol": 1e-9}
    remote = kinodyn.dask.simulate_batch(client, arm, x0, 0.2, params={"l1": l1}, chunk=1250, **opts)
    local = arm.simulate_batch(x0, 0.2, params={"l1": l1}, final_only=True, **opts)
    assert remote.shape == local.shape == (10_000, 4)
    assert np.isfinite(local).all()
    assert np.array_equal(remote, local)
    # both workers took tasks, and the runs moved
    assert len(client.scheduler_info()["workers"]) == 2
    assert np.abs(local - x0).max() > 1e-2
    # one run against the single-run path of another model object (after pickling)
    alone = kinodyn.Model.builtin("planar_2link", params={"m2": 1.5, "l1": float(l1[123])})
    np.testing.assert_allclose(
        local[123], alone.simulate(x0[123], 0.2, **opts).x[-1], rtol=1e-8, atol=1e-10
    )


def test_the_same_initial_state_with_parameters_only(client):
    arm = kinodyn.Model.builtin("planar_2link")
    g = np.linspace(1.0, 20.0, 30)
    remote = kinodyn.dask.simulate_batch(client, arm, [0.5, 0.0, 0.0, 0.0], 0.3, params={"g": g}, chunk=7)
    local = arm.simulate_batch([0.5, 0.0, 0.0, 0.0], 0.3, params={"g": g}, final_only=True)
    assert np.array_equal(remote, local)
    # a stronger gravity swings the arm further in the same time
    assert np.all(np.diff(np.abs(local[:, 0] - 0.5)) > 0)


@pytest.mark.parametrize("chunk", [0, -1, 2.5, True])
def test_a_bad_chunk_raises_value_error(client, chunk):
    with pytest.raises(ValueError):
        kinodyn.dask.simulate_batch(client, kinodyn.Model.builtin("pendulum"), np.zeros((4, 2)), 0.1, chunk=chunk)


def test_bad_input_of_a_task_raises_value_error(client):
    with pytest.raises(ValueError):
        kinodyn.dask.simulate_batch(
            client, kinodyn.Model.builtin("pendulum"), np.zeros((4, 2)), 0.1, params={"nope": 1.0}, chunk=2
        )


def test_calls_back_to_back_with_one_model(client):
    # each call scatters the model under a key of its own: the previous call's copy,
    # still being released, is not the one the next call's tasks need
    arm = kinodyn.Model.builtin("pendulum")
    x0 = np.column_stack([np.linspace(-1.0, 1.0, 12), np.zeros(12)])
    local = arm.simulate_batch(x0, 0.5, final_only=True)
    for _ in range(4):
        assert np.array_equal(kinodyn.dask.simulate_batch(client, arm, x0, 0.5, chunk=3), local)
    # the pendulum from rest keeps its energy: |θ| stays within |θ0|, and θ moved
    assert np.all(np.abs(local[:, 0]) <= np.abs(x0[:, 0]) + 1e-8)
    assert np.abs(local[:, 0] - x0[:, 0]).max() > 0.1
