#!/usr/bin/env python3
"""Whole-process `kinodyn simulate` against SciPy's solve_ivp, interleaved.

Usage: python3 tools/simulate_whole_process.py KINODYN_BINARY PEERS_SCIPY_SIM.py [ROUNDS]

Each round times, back to back:
- `kinodyn simulate planar_2link --x0 3pi/4,0,0,0 --tf 200 --rtol 1e-9 --out sim.csv`
  (the whole process: start, derivation, compilation, integration, CSV), by default
  and with `--no-jit`;
- `kinodyn simulate planar_2link --x0 3pi/4,0,0,0 --tf 10 --method rk4 --dt 1e-4`
  (100,000 RK4 steps, whole process, no output file);
- SciPy `solve_ivp(method="RK45", rtol=atol=1e-9)` of the same arm (the peer
  script's scalar right-hand side, rod parameters, q0 = (pi/4, 0) from the
  horizontal, which is 3pi/4 from the downward vertical of planar_2link) over
  200 s, the solve alone (the interpreter's start and imports not counted).
Prints the median and the fastest of each, and the ratios.
"""
import importlib.util
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time


def load_peer(path):
    spec = importlib.util.spec_from_file_location("scipy_sim", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def run(cmd):
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main():
    binary, peer = sys.argv[1], sys.argv[2]
    rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 11
    sim = load_peer(peer)
    rhs, _, _ = sim.make_2link(l1=1, lc1=.5, lc2=.5, m1=1, m2=1, I1=1 / 12, I2=1 / 12)
    out = os.path.join(tempfile.mkdtemp(), "sim.csv")
    x0 = f"{3 * math.pi / 4!r},0,0,0"
    dopri = [binary, "simulate", "planar_2link", "--x0", x0, "--tf", "200", "--rtol", "1e-9",
             "--out", out]
    rk4 = [binary, "simulate", "planar_2link", "--x0", x0, "--tf", "10", "--method", "rk4",
           "--dt", "1e-4"]
    times = {k: [] for k in ("jit", "no_jit", "rk4", "rk4_no_jit", "scipy")}
    for _ in range(rounds):
        times["jit"].append(run(dopri))
        times["no_jit"].append(run(dopri + ["--no-jit"]))
        times["rk4"].append(run(rk4))
        times["rk4_no_jit"].append(run(rk4 + ["--no-jit"]))
        t0 = time.perf_counter()
        sol = sim.solve_ivp(rhs, (0, 200), [math.pi / 4, 0, 0, 0], method="RK45",
                            rtol=1e-9, atol=1e-9)
        times["scipy"].append(time.perf_counter() - t0)
        assert sol.success
    for k, v in times.items():
        print(f"{k:12} median {statistics.median(v) * 1e3:8.1f} ms  fastest {min(v) * 1e3:8.1f} ms")
    s = times["scipy"]
    for k in ("jit", "no_jit"):
        print(f"scipy / {k}: median {statistics.median(s) / statistics.median(times[k]):.0f}x, "
              f"fastest {min(s) / min(times[k]):.0f}x")
    print(f"scipy nfev {sol.nfev}")


if __name__ == "__main__":
    main()
