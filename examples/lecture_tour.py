"""The lecture end to end from Python, with the package `kinodyn`.

    pip install ./crates/kinodyn-py        # once, from the repository's root
    python examples/lecture_tour.py [--plot PATH.png]

1. The two-link arm (Example 2): derive M(q) and print it (and, with SymPy
   installed, simplify it as SymPy sees it).
2. The car (rear-wheel drive): its growth vector (2, 3, 4), so it is controllable.
3. The unicycle: steer it from one pose to another and check the pose reached.
4. A batch: 200 runs of the arm, swinging under gravity from random states, in
   parallel; the energy each run keeps.
5. With matplotlib installed, a picture of the arm's batch and the unicycle's path,
   written to PATH.png (default: lecture_tour.png in the system's temporary
   directory); without it, the tour says so and ends normally.
"""

import argparse
import math
import os
import tempfile

import numpy as np

import kinodyn


def arm_mass_matrix():
    arm = kinodyn.Model.builtin("planar_2link")
    d = arm.derive()
    M = d["M"]
    print(f"1. {arm.title}: {M.title}, shape {M.shape}")
    for row in M.tolist():
        print("     [" + ",  ".join(row) + "]")
    try:
        import sympy
    except ImportError:
        print("   (SymPy not installed: M stays as expression strings)")
    else:
        Ms = M.to_sympy()
        print(f"   as SymPy: det M = {sympy.factor(sympy.simplify(Ms.det()))}")
    # the numbers at a configuration, and the symmetry and positivity they must have
    values = arm.eval(q=[0.3, -1.2])["M"]
    assert np.allclose(values, values.T) and np.all(np.linalg.eigvalsh(values) > 0)
    print("   M(0.3, -1.2) =\n   " + np.array2string(values, precision=4, prefix="   "))
    return arm


def car_growth_vector():
    car = kinodyn.Model.builtin("car_rwd")
    report = car.analyze()
    growth = report["growth_vector"]
    print(f"2. {car.title}: growth vector {growth}, degree of nonholonomy "
          f"{report['degree_of_nonholonomy']}, controllable: {report['controllable']}")
    assert growth == [2, 3, 4] and report["controllable"]
    return report


def steer_unicycle():
    uni = kinodyn.Model.builtin("unicycle")
    start, goal = [0.0, 0.0, 0.0], [1.0, 2.0, math.pi / 2]
    plan = kinodyn.steer(uni, start, goal)
    print(f"3. {uni.title}: {plan['method']} in {len(plan['segments'])} segments, "
          f"reached {np.round(plan['reached'], 9).tolist()} (error {plan['error']:.1e}), "
          f"status {plan['status']}")
    assert plan["status"] == "reached"
    # the plan's segments run again through simulate: the same path, sampled for a plot
    segments = [(s["duration"], s["inputs"]) for s in plan["segments"]]
    total = sum(d for d, _ in segments)
    path = uni.simulate(start, total, segments=segments, rtol=1e-12, atol=1e-12, dt=total / 200)
    assert np.allclose(path.x[-1], plan["reached"], atol=1e-6)
    return path


def arm_batch(arm, count=200):
    rng = np.random.default_rng(2)
    x0 = np.column_stack([rng.uniform(-math.pi, math.pi, (count, 2)), np.zeros((count, 2))])
    runs = arm.simulate_batch(x0, 3.0, rtol=1e-10, atol=1e-10, dt=0.01)
    drift = max(np.ptp(r.energy) for r in runs)
    finals = np.stack([r.x[-1] for r in runs])
    finished = sum(r.status == "finished" for r in runs)
    print(f"4. a batch of {count} runs of the arm, 3 s each: {finished} finished, "
          f"the largest energy drift {drift:.1e} J")
    assert all(r.success for r in runs) and drift < 1e-6
    return runs, finals


def plot(path, runs, unicycle_path):
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("5. matplotlib not installed: no picture")
        return None
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    for r in runs[:20]:
        left.plot(r.t, r.x[:, 1], lw=0.8)
    left.set(xlabel="t (s)", ylabel="q2 (rad)", title="two-link arm: 20 runs of the batch")
    right.plot(unicycle_path.x[:, 0], unicycle_path.x[:, 1])
    right.set(xlabel="x (m)", ylabel="y (m)", title="unicycle steered to (1, 2, pi/2)", aspect="equal")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    print(f"5. picture written to {path}")
    return path


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plot", default=os.path.join(tempfile.gettempdir(), "lecture_tour.png"),
                        help="where to write the picture (PNG), if matplotlib is installed")
    args = parser.parse_args(argv)
    arm = arm_mass_matrix()
    car_growth_vector()
    path = steer_unicycle()
    runs, _ = arm_batch(arm)
    plot(args.plot, runs, path)


if __name__ == "__main__":
    main()
