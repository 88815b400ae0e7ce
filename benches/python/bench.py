"""The Python package against Pinocchio, NumPy, SciPy and itself on Dask, side by
side in one run (the figures of BENCHMARKS.md, "The Python package").

Needs, in the Python that runs it: the package (`pip install ./crates/kinodyn-py`)
and `pip install numpy scipy pin dask distributed` (pin is Pinocchio). It
installs nothing. From the repository root:

    python benches/python/bench.py            # everything, a few minutes
    python benches/python/bench.py --rust     # also `cargo bench --bench codegen`'s 2-link xdot

What it measures (the planar_2link model, its default parameters):

1. ẋ = f(x, u) at N = 10^6 random states, u = 0, time per state:
   - `model.compile()` called once on the (N, 4) array (the native batch path:
     GIL released, rows split over the machine's cores), and again writing into
     an array given as `out=` (no result allocated);
   - a vectorised NumPy ẋ written here (M(q), b(q, q̇) in closed form, the 2×2
     solve by Cramer's rule), equal to compile() to 1e-12;
   - `pin.aba` called per state from Python on the same arm built with
     Pinocchio's Python API (q̈ checked equal to compile()'s first);
   - with --rust, the generated Rust ẋ (`cargo bench -p kinodyn --bench codegen`,
     criterion's estimate of one call at one state on one thread).
2. `simulate_batch` of 10^4 rollouts of 10 s at rtol = atol = 1e-9 (dopri5,
   Dormand–Prince 5(4)), final states only, against a loop of SciPy
   `solve_ivp(method="RK45")` (the same pair) at the same tolerances with a
   math-module ẋ: the SciPy loop is run on the first 20 rollouts and scaled to
   10^4.
3. The same batch by `kinodyn.dask.simulate_batch` on a LocalCluster of 2
   worker processes of 1 thread each (loopback, no dashboard): its time over the
   in-process batch's, and the final states compared bit for bit.
"""

import argparse
import math
import os
import re
import subprocess
import sys
import time

import numpy as np

import kinodyn

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

P = dict(l1=1.0, l2=1.0, lc1=0.5, lc2=0.5, m1=1.0, m2=1.0, I1=1 / 12, I2=1 / 12, g=9.81)


def best(fn, repeat):
    """The fastest of `repeat` calls of fn (s), and its last result."""
    t, out = math.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        t = min(t, time.perf_counter() - t0)
    return t, out


def xdot_numpy(x, p=P):
    """ẋ = (q̇, M(q)⁻¹(−b(q, q̇))) of the 2-link arm at the rows of x (N, 4), u = 0.

    M11 = m1 lc1² + m2(l1² + lc2² + 2 l1 lc2 cos q2) + I1 + I2,
    M12 = m2(lc2² + l1 lc2 cos q2) + I2, M22 = m2 lc2² + I2 (kg m²);
    b = C(q, q̇)q̇ + ∂V/∂q with h = m2 l1 lc2 sin q2:
    b1 = −h(2 q̇1 q̇2 + q̇2²) + (m1 lc1 + m2 l1) g sin q1 + m2 lc2 g sin(q1 + q2),
    b2 = h q̇1² + m2 lc2 g sin(q1 + q2) (N m).
    """
    q1, q2, v1, v2 = x[:, 0], x[:, 1], x[:, 2], x[:, 3]
    m1, m2, l1, lc1, lc2, g = p["m1"], p["m2"], p["l1"], p["lc1"], p["lc2"], p["g"]
    c2, s2 = np.cos(q2), np.sin(q2)
    a = m2 * l1 * lc2
    m11 = m1 * lc1**2 + m2 * (l1**2 + lc2**2) + p["I1"] + p["I2"] + 2 * a * c2
    m12 = m2 * lc2**2 + p["I2"] + a * c2
    m22 = m2 * lc2**2 + p["I2"]
    s12 = np.sin(q1 + q2)
    h = a * s2
    b1 = -h * (2 * v1 * v2 + v2 * v2) + (m1 * lc1 + m2 * l1) * g * np.sin(q1) + m2 * lc2 * g * s12
    b2 = h * v1 * v1 + m2 * lc2 * g * s12
    det = m11 * m22 - m12 * m12
    out = np.empty_like(x)
    out[:, 0] = v1
    out[:, 1] = v2
    out[:, 2] = (-b1 * m22 + b2 * m12) / det
    out[:, 3] = (b1 * m12 - b2 * m11) / det
    return out


def xdot_math(t, x, p=P):
    """The same ẋ at one state with the math module (SciPy's right-hand side)."""
    q1, q2, v1, v2 = x
    m1, m2, l1, lc1, lc2, g = p["m1"], p["m2"], p["l1"], p["lc1"], p["lc2"], p["g"]
    c2, s2 = math.cos(q2), math.sin(q2)
    a = m2 * l1 * lc2
    m11 = m1 * lc1**2 + m2 * (l1**2 + lc2**2) + p["I1"] + p["I2"] + 2 * a * c2
    m12 = m2 * lc2**2 + p["I2"] + a * c2
    m22 = m2 * lc2**2 + p["I2"]
    s12 = math.sin(q1 + q2)
    h = a * s2
    b1 = -h * (2 * v1 * v2 + v2 * v2) + (m1 * lc1 + m2 * l1) * g * math.sin(q1) + m2 * lc2 * g * s12
    b2 = h * v1 * v1 + m2 * lc2 * g * s12
    det = m11 * m22 - m12 * m12
    return [v1, v2, (-b1 * m22 + b2 * m12) / det, (b1 * m12 - b2 * m11) / det]


def pinocchio_arm(pin, p=P):
    """The 2-link arm in Pinocchio: revolute joints about z, the links hanging
    along −y at q = 0 (angles from the downward vertical, q2 relative to link 1),
    gravity −g ŷ; link i of mass mi, centre of mass lci down the link, inertia Ii
    about z through it."""
    model = pin.Model()
    model.gravity.linear = np.array([0.0, -p["g"], 0.0])
    parent = 0
    for i, offset in ((1, 0.0), (2, p["l1"])):
        m, lc, inertia = p[f"m{i}"], p[f"lc{i}"], p[f"I{i}"]
        placement = pin.SE3(np.eye(3), np.array([0.0, -offset, 0.0]))
        joint = model.addJoint(parent, pin.JointModelRZ(), placement, f"joint{i}")
        body = pin.Inertia(m, np.array([0.0, -lc, 0.0]), np.diag([inertia, inertia, inertia]))
        model.appendBodyToJoint(joint, body, pin.SE3.Identity())
        parent = joint
    return model, model.createData()


def section(title):
    print(f"\n## {title}\n", flush=True)


def bench_xdot(args, rows):
    section(f"xdot at N = {args.states:.0e} states")
    arm = kinodyn.Model.builtin("planar_2link")
    f = arm.compile()
    rng = np.random.default_rng(1)
    x = rng.uniform(-2.0, 2.0, (args.states, 4))
    f(x[:1000])
    t_compile, dx = best(lambda: f(x), args.repeat)
    t_numpy, dx_np = best(lambda: xdot_numpy(x), args.repeat)
    err = np.abs(dx - dx_np).max() / np.abs(dx).max()
    print(f"compile() vs NumPy: max |difference| / max |xdot| = {err:.1e}")
    assert err < 1e-12, err
    buffer = np.empty_like(x)
    t_out, _ = best(lambda: f(x, out=buffer), args.repeat)
    assert np.array_equal(buffer, dx)
    rows.append(("compile() on the (N, 4) array, per state", t_compile / args.states))
    rows.append(("compile() on the (N, 4) array into out=, per state", t_out / args.states))
    rows.append(("vectorised NumPy xdot, per state", t_numpy / args.states))
    try:
        import pinocchio as pin
    except ImportError:
        print("pinocchio not installed: `pip install pin`; pin.aba skipped")
        return
    model, data = pinocchio_arm(pin)
    tau = np.zeros(2)
    for i in range(100):
        qdd = pin.aba(model, data, x[i, :2], x[i, 2:], tau)
        assert np.allclose(qdd, dx[i, 2:], rtol=1e-12, atol=1e-12), (qdd, dx[i, 2:])
    k = args.pin_states
    q, v = x[:k, :2].copy(), x[:k, 2:].copy()

    def loop():
        aba = pin.aba
        for i in range(k):
            aba(model, data, q[i], v[i], tau)

    t_pin, _ = best(loop, args.repeat)
    print(f"pin.aba: q̈ equal to compile()'s to 1e-12 at 100 states; timed on {k} states")
    rows.append((f"pin.aba per state from Python ({k} states timed)", t_pin / k))


def bench_rust(rows):
    section("generated Rust xdot (cargo bench -p kinodyn --bench codegen)")
    cmd = ["cargo", "bench", "-p", "kinodyn", "--bench", "codegen", "--", "--noplot", "xdot/2link"]
    print(" ".join(cmd), flush=True)
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stderr[-2000:])
        return
    units = {"ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ps": 1e-12}
    for name, mid, unit in re.findall(
        r"xdot/(2link/\w+)\s+time:\s+\[\S+ \S+ (\S+) (\S+) \S+ \S+\]", r.stdout
    ):
        rows.append((f"Rust {name} (criterion, one call, one thread)", float(mid) * units[unit]))


def bench_simulate(args, rows):
    section(f"simulate_batch: {args.rollouts} rollouts of {args.tf} s at rtol = atol = 1e-9")
    arm = kinodyn.Model.builtin("planar_2link")
    rng = np.random.default_rng(7)
    x0 = rng.uniform(-1.0, 1.0, (args.rollouts, 4))
    opts = dict(rtol=1e-9, atol=1e-9)
    arm.simulate_batch(x0[:8], args.tf, final_only=True, **opts)
    t_batch, xf = best(lambda: arm.simulate_batch(x0, args.tf, final_only=True, **opts), 1)
    runs = arm.simulate_batch(x0[:20], args.tf, **opts)
    steps = np.mean([r.stats["accepted_steps"] for r in runs])
    evals = np.mean([r.stats["rhs_evaluations"] for r in runs])
    print(f"kinodyn dopri5: {steps:.0f} accepted steps, {evals:.0f} ẋ evaluations per rollout (mean of 20)")
    rows.append((f"simulate_batch, {args.rollouts} rollouts, final states", t_batch))
    rows.append(("simulate_batch, per rollout", t_batch / args.rollouts))
    stats = {"xf": xf, "t_batch": t_batch, "x0": x0, "opts": opts}
    try:
        from scipy.integrate import solve_ivp
    except ImportError:
        print("scipy not installed; the solve_ivp loop skipped")
        return stats
    k = args.scipy_rollouts
    nfev, diffs = [], []

    def loop():
        nfev.clear()
        diffs.clear()
        for i in range(k):
            s = solve_ivp(xdot_math, (0.0, args.tf), x0[i], method="RK45", rtol=1e-9, atol=1e-9)
            nfev.append(s.nfev)
            diffs.append(np.abs(s.y[:, -1] - xf[i]).max())

    t_scipy, _ = best(loop, 1)
    per = t_scipy / k
    print(
        f"solve_ivp RK45: {np.mean(nfev):.0f} ẋ evaluations per rollout; final states differ "
        f"from kinodyn's by median {np.median(diffs):.1e}, max {np.max(diffs):.1e}"
    )
    rows.append((f"solve_ivp RK45 loop, per rollout ({k} timed)", per))
    rows.append((f"solve_ivp RK45 loop, scaled to {args.rollouts}", per * args.rollouts))
    rows.append(("speed-up of simulate_batch over the solve_ivp loop", per * args.rollouts / t_batch))
    return stats


def bench_dask(args, rows, stats):
    section("the same batch on a 2-worker Dask LocalCluster")
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        print("dask.distributed not installed; skipped")
        return
    import kinodyn.dask

    arm = kinodyn.Model.builtin("planar_2link")
    t0 = time.perf_counter()
    cluster = LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    )
    client = Client(cluster)
    t_start = time.perf_counter() - t0
    try:
        x0, opts = stats["x0"], stats["opts"]
        kinodyn.dask.simulate_batch(client, arm, x0[:16], args.tf, chunk=8, **opts)
        chunk = args.rollouts // 8
        t_dask, xf = best(
            lambda: kinodyn.dask.simulate_batch(client, arm, x0, args.tf, chunk=chunk, **opts), 1
        )
        same = np.array_equal(xf, stats["xf"])
        print(f"cluster started in {t_start:.1f} s; {args.rollouts // chunk} tasks of {chunk}; bit for bit equal: {same}")
        assert same
        rows.append((f"kinodyn.dask.simulate_batch, {args.rollouts} rollouts, chunk {chunk}", t_dask))
        rows.append(("Dask time / in-process time", t_dask / stats["t_batch"]))
    finally:
        client.close()
        cluster.close()


def fmt(v, name):
    if "speed-up" in name or "/ in-process" in name:
        return f"{v:,.2f}x" if v < 100 else f"{v:,.0f}x"
    if v < 1e-6:
        return f"{v * 1e9:.1f} ns"
    if v < 1e-3:
        return f"{v * 1e6:.2f} µs"
    if v < 1:
        return f"{v * 1e3:.1f} ms"
    return f"{v:.2f} s"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--states", type=int, default=1_000_000)
    ap.add_argument("--pin-states", type=int, default=20_000)
    ap.add_argument("--rollouts", type=int, default=10_000)
    ap.add_argument("--scipy-rollouts", type=int, default=20)
    ap.add_argument("--tf", type=float, default=10.0)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--rust", action="store_true", help="also run cargo bench --bench codegen")
    ap.add_argument("--skip", default="", help="comma list of xdot,simulate,dask to leave out")
    args = ap.parse_args()
    skip = set(filter(None, args.skip.split(",")))
    print(f"kinodyn {kinodyn.__version__}, Python {sys.version.split()[0]}, NumPy {np.__version__}, "
          f"{os.cpu_count()} cores")
    print("load:", subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip())
    rows = []
    if "xdot" not in skip:
        bench_xdot(args, rows)
    if args.rust:
        bench_rust(rows)
    stats = None
    if "simulate" not in skip:
        stats = bench_simulate(args, rows)
    if stats is not None and "dask" not in skip:
        bench_dask(args, rows, stats)
    print("load:", subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip())
    section("summary")
    print("| case | time |\n| --- | --- |")
    for name, v in rows:
        print(f"| {name} | {fmt(v, name)} |")


if __name__ == "__main__":
    main()
