#!/usr/bin/env python3
"""Reference values for kinodyn's analysis tests, computed with SymPy.

Writes crates/kinodyn/tests/data/analysis_reference.json (run from the repository
root: `python3 tools/analysis_reference.py`). The Rust test
crates/kinodyn/tests/analysis_reference.rs reads it; the Rust suite never runs Python.

What it computes, each by SymPy's own routes:
- Lie brackets [f, g] = (dg/dq) f - (df/dq) g of the vehicles' vector fields;
- null spaces of A(q)^T (Matrix.nullspace) as feasible directions G(q);
- growth vectors: exact ranks of the bracket filtration at a random rational point;
- potentials h with grad h = a (sympy.integrate, one coordinate at a time);
- the linearisation A, B of the 2-link arm actuated at joint 1, upright, derived from
  the Lagrangian L = 1/2 qd^T M qd - V with the lecture's M and V;
- the accessibility growth vectors of the vehicles' dynamic extensions
  x = (q, v), x_dot = (G(q) v, 0) + (0, I) a, at a random rational point with v != 0.
"""

import json
import random
from fractions import Fraction

import sympy as sp

OUT = "crates/kinodyn/tests/data/analysis_reference.json"


def text(e):
    """An expression in kinodyn's expression language."""
    return str(e).replace("**", "^")


def bracket(f, g, q):
    f, g = sp.Matrix(f), sp.Matrix(g)
    return list(g.jacobian(q) * f - f.jacobian(q) * g)


def growth_vector(fields, q, point):
    """Exact ranks at `point` of the filtration of left-normed brackets."""
    n = len(q)
    subs = dict(zip(q, point))
    kept, level, ranks, rank = [], [], [], 0
    gens = [list(map(sp.sympify, f)) for f in fields]
    for k in range(1, n + 1):
        cands = gens if k == 1 else [bracket(g, y, q) for g in gens for y in level]
        new = []
        for c in cands:
            trial = kept + [c]
            r = sp.Matrix([[sp.nsimplify(sp.sympify(x).subs(subs)) for x in v] for v in trial]).rank()
            if r > rank:
                rank = r
                kept.append(c)
                new.append(c)
        if not new:
            break
        ranks.append(rank)
        level = new
        if rank == n:
            break
    return ranks


def growth_vector_mp(fields, q, point, digits=60):
    """As growth_vector, with ranks from singular values in `digits`-digit arithmetic
    (relative threshold 10^-(digits/2)): exact ranks of matrices whose entries are
    transcendental numbers, where nsimplify would round and break exact dependencies."""
    import mpmath

    mpmath.mp.dps = digits
    n = len(q)
    subs = dict(zip(q, point))

    def rank(vectors):
        rows = [[mpmath.mpf(str(sp.N(sp.sympify(x).subs(subs), digits))) for x in v] for v in vectors]
        sv = mpmath.svd_r(mpmath.matrix(rows), compute_uv=False)
        big = max(abs(x) for x in sv)
        return sum(1 for x in sv if abs(x) > big * mpmath.mpf(10) ** (-digits // 2))

    kept, level, ranks, r = [], [], [], 0
    gens = [list(map(sp.sympify, f)) for f in fields]
    for k in range(1, n + 1):
        cands = gens if k == 1 else [bracket(g, y, q) for g in gens for y in level]
        new = []
        for c in cands:
            if all(sp.simplify(x) == 0 for x in c):
                continue
            rr_ = rank(kept + [c])
            if rr_ > r:
                r = rr_
                kept.append(c)
                new.append(c)
        if not new:
            break
        ranks.append(r)
        level = new
        if r == n:
            break
    return ranks


def rational_point(q, seed):
    rnd = random.Random(seed)
    return [sp.Rational(Fraction(rnd.randint(-90, 90), 73)) for _ in q]


def symbols(names):
    return sp.symbols(names)


x, y, theta, phi, z = symbols("x y theta phi z")
l, r, d1 = sp.symbols("l r d1", positive=True)
th0, th1 = symbols("theta0 theta1")

vehicles = {
    "unicycle": ([x, y, theta], [[sp.cos(theta), sp.sin(theta), 0], [0, 0, 1]], {}),
    "car_rwd": ([x, y, theta, phi], [[sp.cos(theta), sp.sin(theta), sp.tan(phi) / l, 0], [0, 0, 0, 1]], {"l": 2.5}),
    "car_fwd": (
        [x, y, theta, phi],
        [[sp.cos(theta) * sp.cos(phi), sp.sin(theta) * sp.cos(phi), sp.sin(phi) / l, 0], [0, 0, 0, 1]],
        {"l": 2.5},
    ),
    "rolling_disk": ([x, y, theta, phi], [[r * sp.cos(theta), r * sp.sin(theta), 0, 1], [0, 0, 1, 0]], {"r": 0.3}),
    "car_trailer": (
        [x, y, phi, th0, th1],
        [[sp.cos(th0), sp.sin(th0), 0, sp.tan(phi) / l, sp.sin(th0 - th1) / d1], [0, 0, 1, 0, 0]],
        {"l": 2.5, "d1": 3.0},
    ),
}
for n in range(3, 7):
    xs = sp.symbols(" ".join(f"x{i}" for i in range(1, n + 1)))
    g1 = [1, 0] + [xs[i - 2] for i in range(3, n + 1)]
    g2 = [0, 1] + [0] * (n - 2)
    vehicles[f"chained_{n}"] = (list(xs), [g1, g2], {})

data = {
    "generated_by": "tools/analysis_reference.py",
    "sympy": sp.__version__,
    "vehicles": [],
    "null_spaces": [],
    "potentials": [],
    "linearization": None,
    "extensions": [],
}

for name, (q, fields, params) in vehicles.items():
    g1, g2 = fields
    b12 = bracket(g1, g2, q)
    b112 = bracket(g1, b12, q)
    b212 = bracket(g2, b12, q)
    pt = rational_point(q, 1)
    numeric_params = {sp.Symbol(k, positive=True): sp.nsimplify(v) for k, v in params.items()}
    subs_fields = [[sp.sympify(e).subs(numeric_params) for e in f] for f in fields]
    data["vehicles"].append(
        {
            "name": name,
            "state": [str(s) for s in q],
            "parameters": params,
            "fields": [[text(e) for e in f] for f in fields],
            "brackets": {
                "[g1, g2]": [text(sp.simplify(e)) for e in b12],
                "[g1, [g1, g2]]": [text(sp.simplify(e)) for e in b112],
                "[g2, [g1, g2]]": [text(sp.simplify(e)) for e in b212],
            },
            "growth_vector": growth_vector(subs_fields, q, pt),
        }
    )

constraint_sets = {
    "unicycle": ([x, y, theta], [[sp.sin(theta), -sp.cos(theta), 0]], {}),
    "car": (
        [x, y, theta, phi],
        [[sp.sin(theta), -sp.cos(theta), 0, 0], [sp.sin(theta + phi), -sp.cos(theta + phi), -l * sp.cos(phi), 0]],
        {"l": 2.5},
    ),
    "rolling_disk": ([x, y, theta, phi], [[1, 0, 0, -r * sp.cos(theta)], [0, 1, 0, -r * sp.sin(theta)]], {"r": 0.3}),
}
for name, (q, rows, params) in constraint_sets.items():
    ns = sp.Matrix(rows).nullspace()
    g = [[text(sp.simplify(v[i])) for v in ns] for i in range(len(q))]
    data["null_spaces"].append(
        {"name": name, "state": [str(s) for s in q], "parameters": params, "a": [[text(e) for e in r_] for r_ in rows], "G": g}
    )

q1, q2, q3 = symbols("q1 q2 q3")
for vars_, h in [
    ([x, y], x**2 + y**2),
    ([q1, q2], sp.sin(q1) * sp.cos(q2) + q1 * q2),
    ([x, y], x**2 * sp.sin(x) + y * sp.cos(x + y)),
    ([q1, q2, q3], sp.cos(q1 - 2 * q3) * q2**2 + q3**3),
]:
    a = [sp.diff(h, v) for v in vars_]
    # integrate one coordinate at a time, as a textbook would
    hh = sp.Integer(0)
    for v, ai in zip(vars_, a):
        rest = sp.simplify(ai - sp.diff(hh, v))
        hh += sp.integrate(rest, v)
    assert all(sp.simplify(sp.diff(hh, v) - ai) == 0 for v, ai in zip(vars_, a))
    data["potentials"].append({"state": [str(v) for v in vars_], "a": [text(e) for e in a], "h": text(sp.expand(hh))})

# The 2-link arm of Example 2, actuated at joint 1 only, upright (q1 = pi, q2 = 0).
m1, m2, l1, lc1, lc2, I1, I2, g = sp.symbols("m1 m2 l1 lc1 lc2 I1 I2 g")
qd1, qd2, tau1 = sp.symbols("q1_dot q2_dot tau1")
M = sp.Matrix(
    [
        [m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * sp.cos(q2)) + I1 + I2, m2 * (lc2**2 + l1 * lc2 * sp.cos(q2)) + I2],
        [m2 * (lc2**2 + l1 * lc2 * sp.cos(q2)) + I2, m2 * lc2**2 + I2],
    ]
)
V = -(m1 * lc1 + m2 * l1) * g * sp.cos(q1) - m2 * lc2 * g * sp.cos(q1 + q2)
qv, qdv = sp.Matrix([q1, q2]), sp.Matrix([qd1, qd2])
L = (qdv.T * M * qdv)[0] / 2 - V
# Euler-Lagrange: M qdd + b = B u, b = (d/dt dL/dqd - M qdd) - dL/dq
dLdqd = sp.Matrix([sp.diff(L, v) for v in qdv])
b = dLdqd.jacobian(qv) * qdv - sp.Matrix([sp.diff(L, v) for v in qv])
B = sp.Matrix([[1], [0]])
qdd = M.LUsolve(B * sp.Matrix([tau1]) - b)
fx = sp.Matrix([qd1, qd2, qdd[0], qdd[1]])
state = [q1, q2, qd1, qd2]
values = {m1: 1, m2: 1, l1: 1, lc1: sp.Rational(1, 2), lc2: sp.Rational(1, 2), I1: sp.Rational(1, 12), I2: sp.Rational(1, 12), g: sp.Rational(981, 100)}
at = {q1: sp.pi, q2: 0, qd1: 0, qd2: 0, tau1: 0}
A_num = fx.jacobian(state).subs(values).subs(at)
B_num = fx.jacobian([tau1]).subs(values).subs(at)
K = sp.Matrix.hstack(*[A_num**k * B_num for k in range(4)])
data["linearization"] = {
    "system": "planar_2link, B = [[1], [0]], q1 = pi, q2 = 0",
    "parameters": {str(k): float(v) for k, v in values.items()},
    "A": [[float(sp.nsimplify(A_num[i, j])) for j in range(4)] for i in range(4)],
    "B": [[float(B_num[i, 0])] for i in range(4)],
    "kalman_rank": int(K.rank()),
}

# Dynamic extensions of the built-in vehicles: generators f = (G v, 0), g_j = e_{n+j}.
rr, bb = sp.symbols("r b", positive=True)
extended = {
    "unicycle": (vehicles["unicycle"][0], vehicles["unicycle"][1], {}),
    "car_rwd": vehicles["car_rwd"],
    "car_fwd": vehicles["car_fwd"],
    "differential_drive": (
        [x, y, theta],
        [[rr / 2 * sp.cos(theta), rr / 2 * sp.sin(theta), rr / bb], [rr / 2 * sp.cos(theta), rr / 2 * sp.sin(theta), -rr / bb]],
        {"r": 0.05, "b": 0.3},
    ),
}
for name, (q, cols, params) in extended.items():
    m = len(cols)
    v = list(sp.symbols(" ".join(f"v{j + 1}" for j in range(m))))
    state = list(q) + v
    numeric = {sp.Symbol(k, positive=True): sp.nsimplify(val) for k, val in params.items()}
    Gv = [sum(sp.sympify(cols[j][i]) * v[j] for j in range(m)) for i in range(len(q))]
    f = [sp.sympify(e).subs(numeric) for e in Gv] + [0] * m
    gens = [f] + [[0] * len(q) + [1 if k == j else 0 for k in range(m)] for j in range(m)]
    pt = rational_point(state, 2)
    data["extensions"].append(
        {"model": name, "state": [str(s_) for s_ in state], "growth_vector": growth_vector_mp(gens, state, pt)}
    )

with open(OUT, "w") as f:
    json.dump(data, f, indent=1, sort_keys=False)
    f.write("\n")
print(f"wrote {OUT}")
