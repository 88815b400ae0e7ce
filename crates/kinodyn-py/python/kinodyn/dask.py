"""A batch of rollouts spread over a Dask cluster.

    >>> import numpy as np
    >>> from dask.distributed import Client, LocalCluster
    >>> import kinodyn, kinodyn.dask
    >>> arm = kinodyn.Model.builtin("planar_2link")
    >>> x0s = np.random.default_rng(0).uniform(-1, 1, (10_000, 4))
    >>> with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster) as client:
    ...     xf = kinodyn.dask.simulate_batch(client, arm, x0s, tf=10.0, chunk=1000)
    >>> xf.shape
    (10000, 4)

The N runs are cut into chunks of `chunk` rows; each chunk is one Dask task that
runs one native `Model.simulate_batch(..., final_only=True)` on its worker (the
model travels pickled, as its model text and parameter values). The final
states come back in row order, an (N, n) array equal bit for bit to
`model.simulate_batch(x0s, tf, ..., final_only=True)` in one process: a run
depends only on its own initial state and parameters.

Dask is an optional dependency (`pip install ./crates/kinodyn-py[dask]`); it is
imported only when this module's functions are called.
"""

import numpy as np

__all__ = ["simulate_batch"]


def _run_chunk(model, x0, params, tf, threads, options):
    """One task: the native batch of one chunk, its final states (rows, n)."""
    if threads is None:
        try:
            from distributed import get_worker

            worker = get_worker()
            threads = getattr(worker, "nthreads", None) or worker.state.nthreads
        except (ImportError, ValueError, AttributeError):
            threads = None
    return model.simulate_batch(
        x0, tf, params=params, threads=threads, final_only=True, **options
    )


def _rows(x0, params):
    """N, the number of runs, from x0 (n,) or (N, n) and params (numbers or N each)."""
    counts = set()
    if x0.ndim == 2:
        counts.add(x0.shape[0])
    for name, v in (params or {}).items():
        a = np.asarray(v, dtype=float)
        if a.ndim == 1:
            counts.add(a.shape[0])
        elif a.ndim > 1:
            raise ValueError(f"params[{name!r}]: expected a number or N numbers, got shape {a.shape}")
    if len(counts) > 1:
        raise ValueError(
            f"x0 and params give different numbers of runs {sorted(counts)}: "
            "give one x0 or one per run, and one value or one per run"
        )
    return counts.pop() if counts else 1


def _slice_params(params, lo, hi):
    """The chunk [lo, hi) of each per-run column of params (numbers kept)."""
    if not params:
        return None
    out = {}
    for name, v in params.items():
        a = np.asarray(v, dtype=float)
        out[name] = a[lo:hi] if a.ndim == 1 else float(a)
    return out


def simulate_batch(client, model, x0, tf, *, params=None, chunk=1000, threads=None, **options):
    """Final states of N runs of `model`, computed on the Dask cluster of `client`.

    Parameters
    ----------
    client : dask.distributed.Client
        The cluster to run on.
    model : kinodyn.Model
        The model (pickled to each task).
    x0 : array_like, shape (N, n) or (n,)
        Initial states, one per run or one for every run.
    tf : float
        Final time (s) of every run (each starts at t = 0).
    params : dict, optional
        Parameter name -> a number (every run) or N numbers (one per run), as
        `Model.simulate_batch` takes it.
    chunk : int
        Runs per Dask task (>= 1); each task runs one native batch of this many
        rows, so a task carries milliseconds to seconds of work, not one run.
    threads : int, optional
        Threads of each native batch; by default the worker's own thread count
        (`nthreads` of the Dask worker), so that tasks do not oversubscribe cores.
    **options
        The other keywords of `Model.simulate_batch` (`u`, `method`, `rtol`,
        `atol`, `dt`, `form`, `max_steps`, `segments`, `table`, `hold`, ...).

    Returns
    -------
    numpy.ndarray, shape (N, n)
        x(tf) of each run in row order; a row of NaN for a run that did not
        succeed (rerun it with `Model.simulate` to see its status).

    Raises
    ------
    ValueError
        For bad arguments (raised here, or by the task that met them).
    ImportError
        When dask.distributed is not installed.
    """
    import distributed  # noqa: F401  (the optional dependency, needed by client)

    if isinstance(chunk, bool) or not isinstance(chunk, (int, np.integer)) or chunk < 1:
        raise ValueError(f"chunk = {chunk!r}: runs per task, an integer >= 1")
    for key in ("final_only", "x0", "tf"):
        if key in options:
            raise ValueError(f"{key}: given by simulate_batch itself")
    x0 = np.ascontiguousarray(x0, dtype=float)
    if x0.ndim not in (1, 2):
        raise ValueError(f"x0: expected shape (n,) or (N, n), got {x0.shape}")
    n_runs = _rows(x0, params)
    # a key of its own (hash=False): a scatter of the same model by the call before,
    # still being released, must not be the one this call depends on
    remote_model = client.scatter(model, broadcast=True, hash=False)
    futures = []
    for lo in range(0, n_runs, int(chunk)):
        hi = min(lo + int(chunk), n_runs)
        rows = x0[lo:hi] if x0.ndim == 2 else x0
        futures.append(
            client.submit(
                _run_chunk,
                remote_model,
                rows,
                _slice_params(params, lo, hi),
                tf,
                threads,
                options,
                pure=False,
            )
        )
    parts = client.gather(futures)
    n = x0.shape[-1]
    if not parts:
        return np.empty((0, n))
    return np.concatenate(parts, axis=0)
