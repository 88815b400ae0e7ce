#!/usr/bin/env python3
"""Reference values for kinodyn's built-in models, computed with SymPy alone.

For every model file models/*.toml (and each of its variants) this script derives the
model's equations independently of kinodyn and evaluates them at three fixed states,
writing crates/kinodyn/tests/data/golden/<model>[.<variant>].json.

- Dynamic models: T from the mass matrix (T = 1/2 q_dot^T M q_dot) or from the bodies
  (sympy.physics.mechanics particles and rigid bodies, T = sum 1/2 m |p_dot|^2 +
  1/2 I theta_dot^2), V = potential - sum m g^T p, f_ext = forces - dR/dq_dot; the
  Euler-Lagrange equations d/dt dL/dq_dot - dL/dq = f_ext + B u come from SymPy's
  LagrangesMethod, written as M(q) q_ddot + b(q, q_dot) = B(q) u.
- Kinematic models: q_dot = G(q) v, with A^T G = 0 checked.
- Nonholonomic dynamic models: K q_ddot + n = A lambda + S u + f_ext, A^T q_dot = 0,
  reduced with q_dot = G v to M v_dot + b = B u (M = G^T K G, b = G^T K G_dot v +
  G^T (n - f_ext), B = G^T S), and cross-checked against the multiplier form.

Every result is checked by a second route (Christoffel symbols, a hand-written
Euler-Lagrange expansion, the lecture's closed forms); a failed check stops the script.

Run: python3 tools/golden_models.py            (writes the files)
     python3 tools/golden_models.py --check    (compares, exit status 1 if stale)
The output is deterministic: the same SymPy version gives the same bytes.
"""

import os
import sys

# Set iteration order inside SymPy depends on string hashing; fix it so that the
# symbolic strings written out are the same on every run.
if os.environ.get("PYTHONHASHSEED") != "0":
    os.environ["PYTHONHASHSEED"] = "0"
    os.execv(sys.executable, [sys.executable] + sys.argv)

import random  # noqa: E402
import tomllib  # noqa: E402
import zlib  # noqa: E402
from pathlib import Path  # noqa: E402

import sympy as sp  # noqa: E402
from sympy.parsing.sympy_parser import (  # noqa: E402
    convert_xor,
    parse_expr,
    standard_transformations,
)
from sympy.physics.mechanics import (  # noqa: E402
    LagrangesMethod,
    Particle,
    Point,
    ReferenceFrame,
    RigidBody,
    dynamicsymbols,
    inertia,
    kinetic_energy,
    msubs,
)

ROOT = Path(__file__).resolve().parent.parent
MODELS = ROOT / "models"
OUT = ROOT / "crates" / "kinodyn" / "tests" / "data" / "golden"

DIGITS = 40  # working precision of the evaluations
TOL = sp.Float("1e-25", DIGITS)  # agreement required between two routes

FUNCTIONS = {
    "sin": sp.sin,
    "cos": sp.cos,
    "tan": sp.tan,
    "exp": sp.exp,
    "ln": sp.log,
    "log": sp.log,
    "sqrt": sp.sqrt,
    "abs": sp.Abs,
    "sign": sp.sign,
    "atan2": sp.atan2,
    "tanh": sp.tanh,
    "asin": sp.asin,
    "acos": sp.acos,
}


# ---------------------------------------------------------------------------------
# Model files
# ---------------------------------------------------------------------------------


def merge_variant(raw, name):
    """The model file `raw` with [variants.NAME] merged in, as kinodyn does: each key a
    section gives replaces that key; parameters and coordinates are merged entry by
    entry (new ones appended); inputs and bodies are replaced whole."""
    v = raw["variants"][name]
    out = {k: (dict(val) if isinstance(val, dict) else val) for k, val in raw.items()}
    for key, val in v.items():
        if key == "doc":
            continue
        if key in ("coordinates", "parameters", "dynamics", "constraints", "kinematics"):
            section = dict(out.get(key, {}))
            section.update(val)
            out[key] = section
        else:  # title, inputs, bodies
            out[key] = val
    return out


class Model:
    """A model file read with tomllib, its symbols declared as real SymPy symbols."""

    def __init__(self, raw, variant):
        self.raw = raw
        self.name = raw["name"]
        self.variant = variant
        self.coords = list(raw.get("coordinates", {}).keys())
        self.q = [sp.Symbol(c, real=True) for c in self.coords]
        self.qd = [sp.Symbol(c + "_dot", real=True) for c in self.coords]
        self.params = {}
        for p, val in raw.get("parameters", {}).items():
            value = val["value"] if isinstance(val, dict) else val
            self.params[p] = float(value)
        self.psyms = {p: sp.Symbol(p, real=True) for p in self.params}
        # parameter values as exact rationals: the binary value of the f64 kinodyn uses
        self.pvals = {self.psyms[p]: sp.Rational(v) for p, v in self.params.items()}
        self.inputs = list(raw.get("inputs", {}).get("names", []))
        self.dynamics = raw.get("dynamics")
        self.bodies = raw.get("bodies", [])
        constraints = raw.get("constraints", {})
        self.pfaffian_raw = constraints.get("pfaffian", [])
        self.holonomic_raw = constraints.get("holonomic", [])
        kin = raw.get("kinematics", {})
        self.g_raw = kin.get("G")
        has_dyn = self.dynamics is not None or bool(self.bodies)
        constrained = bool(self.pfaffian_raw) or bool(self.holonomic_raw) or self.g_raw is not None
        if raw.get("extension") == "dynamic":
            assert not has_dyn and self.g_raw is not None, f"{self.name}: extension needs G"
            self.kind = "dynamic_extension"
        elif not has_dyn:
            self.kind = "kinematic"
        elif constrained:
            self.kind = "nonholonomic_dynamic"
        else:
            self.kind = "dynamic"
        m = len(self.g_raw[0]) if self.g_raw else 0
        self.pseudo = list(kin.get("inputs", [f"v{j + 1}" for j in range(m)]))
        if self.kind == "dynamic_extension":
            self.inputs = [v + "_dot" for v in self.pseudo]
        self.names = dict(zip(self.coords, self.q))
        self.names.update({c + "_dot": s for c, s in zip(self.coords, self.qd)})
        self.names.update(self.psyms)

    def expr(self, text, velocities=False):
        """Parses one expression of the model file (a string or a TOML number)."""
        if isinstance(text, bool):
            raise ValueError(f"{self.name}: a boolean is not an expression")
        if isinstance(text, int):
            return sp.Integer(text)
        if isinstance(text, float):
            return sp.Rational(text)
        local = dict(self.names)
        glob = {"Integer": sp.Integer, "Float": sp.Float, "Rational": sp.Rational,
                "Symbol": sp.Symbol, "pi": sp.pi}
        glob.update(FUNCTIONS)
        e = parse_expr(text, local_dict=local, global_dict=glob,
                       transformations=standard_transformations + (convert_xor,),
                       evaluate=True)
        e = sp.nsimplify(e, rational=True) if e.has(sp.Float) else e
        allowed = set(self.q) | set(self.psyms.values())
        if velocities:
            allowed |= set(self.qd)
        stray = e.free_symbols - allowed
        assert not stray, f"{self.name}: `{text}` uses {stray}"
        return e

    def vector(self, rows, velocities=False):
        return sp.Matrix([self.expr(e, velocities) for e in rows])

    def matrix(self, rows, ncols=None):
        if not rows:
            return sp.zeros(len(self.q), ncols or 0)
        return sp.Matrix([[self.expr(e) for e in row] for row in rows])


# ---------------------------------------------------------------------------------
# Numbers
# ---------------------------------------------------------------------------------


def evaluate(e, at):
    """The value of `e` at the exact point `at`, to DIGITS digits."""
    v = sp.sympify(e).xreplace(at)
    v = sp.N(v, DIGITS)
    assert v.is_number, f"not a number after substitution: {v}"
    v = sp.re(v) if abs(sp.im(v)) < TOL else v
    assert v.is_real and v.is_finite, f"not a finite real number: {v}"
    return v


def values(m, at):
    """A matrix or vector evaluated at `at`."""
    return [[evaluate(x, at) for x in row] for row in m.tolist()]


def close(a, b, what):
    """Asserts that two evaluated values agree to TOL relative."""
    scale = 1 + max(abs(a), abs(b))
    assert abs(a - b) <= TOL * scale, f"{what}: {a} != {b}"


def same(a, b, points, what):
    """Asserts that two symbolic matrices take equal values at every point."""
    a, b = sp.Matrix(a), sp.Matrix(b)
    assert a.shape == b.shape, f"{what}: shapes {a.shape} != {b.shape}"
    for at in points:
        for i in range(a.rows):
            for j in range(a.cols):
                close(evaluate(a[i, j], at), evaluate(b[i, j], at), f"{what}[{i}][{j}]")


def draw(rng, n, lo, hi, nonzero=True):
    """n exact decimals with 4 places, uniform in [lo, hi), away from 0 if asked."""
    out = []
    while len(out) < n:
        x = round(rng.uniform(lo, hi), 4)
        if nonzero and abs(x) < 0.1:
            continue
        out.append(sp.Rational(repr(x)))
    return out


def rng_for(model, variant, salt=""):
    key = f"{model}.{variant or ''}{salt}".encode()
    return random.Random(zlib.crc32(key))


# ---------------------------------------------------------------------------------
# Dynamic models: Euler-Lagrange
# ---------------------------------------------------------------------------------


class Lagrangian:
    """T, V, f_ext, B of a model, and M, b from SymPy's LagrangesMethod."""

    def __init__(self, md):
        self.md = md
        n = len(md.q)
        self.t = dynamicsymbols._t
        self.qf = [dynamicsymbols(c, real=True) for c in md.coords]
        qfd = [f.diff(self.t) for f in self.qf]
        qfdd = [f.diff(self.t, 2) for f in self.qf]
        self.qdd = [sp.Symbol(c + "_ddot", real=True) for c in md.coords]
        # plain symbols <-> functions of t (highest derivative first)
        self.to_plain = dict(zip(qfdd, self.qdd))
        self.to_plain.update(zip(qfd, md.qd))
        self.to_plain.update(zip(self.qf, md.q))
        self.to_time = dict(zip(md.q, self.qf))
        d = md.dynamics or {}
        # kinetic energy
        if "mass_matrix" in d:
            self.M_file = md.matrix(d["mass_matrix"])
            qd = sp.Matrix(md.qd)
            T = (qd.T * self.M_file * qd)[0, 0] / 2
            self.T_time = msubs(T, dict(zip(md.qd, qfd)), self.to_time)
        else:
            self.M_file = None
            self.T_time = self.bodies_kinetic_energy()
        self.T = msubs(self.T_time, self.to_plain)
        # potential: the file's, plus gravity's on the bodies
        V = md.expr(d["potential"]) if "potential" in d else sp.Integer(0)
        if md.bodies:
            gvec = md.vector(d.get("gravity", [0] * len(md.bodies[0]["position"])))
            for b in md.bodies:
                p = md.vector(b["position"])
                V -= md.expr(b["mass"]) * (gvec.T * p)[0, 0]
        self.V = V
        # external forces
        f_ext = sp.zeros(n, 1)
        if "forces" in d:
            f_ext += md.vector(d["forces"], velocities=True)
        if "dissipation" in d:
            R = md.expr(d["dissipation"], velocities=True)
            f_ext -= sp.Matrix([sp.diff(R, v) for v in md.qd])
        self.f_ext = f_ext
        self.B = md.matrix(d.get("input_matrix", []), 0)
        # Euler-Lagrange of L = T - V with SymPy's LagrangesMethod: M q_ddot = forcing
        L = self.T_time - msubs(self.V, self.to_time)
        lm = LagrangesMethod(L, self.qf)
        lm.form_lagranges_equations()
        self.M = msubs(lm.mass_matrix, self.to_plain)
        self.n_conservative = -msubs(lm.forcing, self.to_plain)  # Mdot qd - grad T + grad V
        self.b = self.n_conservative - self.f_ext
        self.gravity = sp.Matrix([sp.diff(self.V, x) for x in md.q])
        self.C = christoffel(self.M, md.q, md.qd)

    def bodies_kinetic_energy(self):
        """T = sum 1/2 m |p_dot|^2 + 1/2 I theta_dot^2 with sympy.physics.mechanics."""
        md = self.md
        N = ReferenceFrame("N")
        O = Point("O")
        O.set_vel(N, 0)
        axes = [N.x, N.y, N.z]
        parts = []
        for b in md.bodies:
            pos = [msubs(md.expr(e), self.to_time) for e in b["position"]]
            offset = pos[0] * axes[0]
            for c, a in zip(pos[1:], axes[1:]):
                offset += c * a
            P = O.locatenew(b["name"], offset)
            P.set_vel(N, P.pos_from(O).dt(N))
            mass = md.expr(b["mass"])
            if "inertia" in b:
                F = ReferenceFrame(b["name"] + "_frame")
                F.orient_axis(N, N.z, msubs(md.expr(b["angle"]), self.to_time))
                Izz = md.expr(b["inertia"])
                parts.append(RigidBody(b["name"], P, F, mass, (inertia(F, 0, 0, Izz), P)))
            else:
                parts.append(Particle(b["name"], P, mass))
        return kinetic_energy(N, *parts)

    def by_hand(self):
        """M and b from the Euler-Lagrange equations expanded with the chain rule in
        plain symbols: d/dt p = sum dp/dq_k q_dot_k + dp/dq_dot_k q_ddot_k, p = dL/dq_dot."""
        md = self.md
        L = self.T - self.V
        el = []
        for i in range(len(md.q)):
            p = sp.diff(L, md.qd[i])
            dpdt = sum(sp.diff(p, md.q[k]) * md.qd[k] + sp.diff(p, md.qd[k]) * self.qdd[k]
                       for k in range(len(md.q)))
            el.append(dpdt - sp.diff(L, md.q[i]))
        el = sp.Matrix(el)
        M = el.jacobian(self.qdd)
        b = el.xreplace({a: 0 for a in self.qdd}) - self.f_ext
        return M, b


def christoffel(M, q, qd):
    """C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) q_dot_k."""
    n = len(q)
    return sp.Matrix(n, n, lambda i, j: sum(
        sp.Rational(1, 2) * (sp.diff(M[i, j], q[k]) + sp.diff(M[i, k], q[j])
                             - sp.diff(M[j, k], q[i])) * qd[k]
        for k in range(n)))


def time_derivative(e, q, qd):
    """d/dt of e(q) along q_dot."""
    return e.applyfunc(lambda x: sum(sp.diff(x, a) * v for a, v in zip(q, qd)))


def dynamic_model(md):
    lag = Lagrangian(md)
    n, m = len(md.q), len(md.inputs)
    rng = rng_for(md.name, md.variant)
    states = [
        ("generic", draw(rng, n, -2, 2), draw(rng, n, -2, 2)),
        ("wide", draw(rng, n, -3.1, 3.1), draw(rng, n, -5, 5)),
        ("rest", draw(rng, n, -2, 2), [sp.Integer(0)] * n),
    ]
    x = md.q + md.qd
    Minv = lag.M.inv()
    f = sp.Matrix.vstack(sp.Matrix(md.qd), -Minv * lag.b)
    g = sp.Matrix.vstack(sp.zeros(n, m), Minv * lag.B)
    energy = lag.T + lag.V
    M_hand, b_hand = lag.by_hand()
    cases, points = [], []
    for label, qv, qdv in states:
        u = draw(rng, m, -2, 2)
        qdd = draw(rng, n, -2, 2)
        at = dict(lag.md.pvals)
        at.update(zip(md.q, qv))
        at.update(zip(md.qd, qdv))
        points.append(at)
        uvec = sp.Matrix(u) if m else sp.zeros(0, 1)
        F = f + g * uvec
        case = {
            "label": label,
            "q": qv,
            "qdot": qdv,
            "u": u,
            "qddot": qdd,
            "M": values(lag.M, at),
            "b": col(values(lag.b, at)),
            "B": values(lag.B, at),
            "C": values(lag.C, at),
            "gravity": col(values(lag.gravity, at)),
            "f": col(values(f, at)),
            "g": values(g, at),
            "xdot": col(values(F, at)),
            "tau": col(values(lag.M * sp.Matrix(qdd) + lag.b, at)),
            "dfdx": values(F.jacobian(x), at),
            "dfdu": values(g, at),
            "energy": evaluate(energy, at),
        }
        cases.append(case)
    # a second route for every derived quantity
    extra = [random_point(md, rng, velocities=True) for _ in range(3)]
    pts = points + extra
    same(lag.M, M_hand, pts, f"{md.label}: M, LagrangesMethod vs chain rule")
    same(lag.b, b_hand, pts, f"{md.label}: b, LagrangesMethod vs chain rule")
    same(lag.M, lag.M.T, pts, f"{md.label}: M symmetric")
    if lag.M_file is not None:
        same(lag.M, lag.M_file, pts, f"{md.label}: M = Hessian of T is the file's M")
    qd = sp.Matrix(md.qd)
    same(lag.C * qd + lag.gravity - lag.f_ext, lag.b, pts, f"{md.label}: b = C q_dot + grad V - f_ext")
    Mdot = time_derivative(lag.M, md.q, md.qd)
    skew = Mdot - 2 * lag.C
    same(skew, -skew.T, pts, f"{md.label}: Mdot - 2C skew-symmetric")
    # the control form solves the equations of motion: M xdot[n:] + b = B u
    for case in cases:
        Mv, bv, Bv = (sp.Matrix(case[k]) for k in ("M", "b", "B"))
        res = Mv * sp.Matrix(case["xdot"][n:]) + bv - Bv * sp.Matrix(case["u"] or sp.zeros(0, 1))
        for i in range(n):
            close(res[i], 0, f"{md.label}: M (f + g u)[n:] + b = B u")
            close(case["xdot"][i], case["qdot"][i], f"{md.label}: xdot[:n] = q_dot")
    lecture_checks_dynamic(md, lag, pts)
    symbolic = {"M": strings(lag.M), "b": [s[0] for s in strings(lag.b)]}
    return cases, symbolic


def random_point(md, rng, velocities):
    """A random point for the second routes: parameters too are drawn (in [0.5, 2)),
    so that parameters equal by default (I1 = I2) cannot hide a mix-up."""
    at = {s: v for s, v in zip(md.pvals, draw(rng, len(md.pvals), 0.5, 2))}
    at.update(zip(md.q, draw(rng, len(md.q), -3, 3)))
    if velocities:
        at.update(zip(md.qd, draw(rng, len(md.qd), -3, 3)))
    return at


def col(rows):
    return [r[0] for r in rows]


def strings(m):
    """Each entry simplified and printed by SymPy's str printer."""
    return [[str(tidy(x)) for x in row] for row in sp.Matrix(m).tolist()]


def tidy(x):
    """sp.simplify(x), unless that brings in a Piecewise (as it may around Abs)."""
    s = sp.simplify(x)
    return x if s.has(sp.Piecewise) else s


# ---------------------------------------------------------------------------------
# The lecture's closed forms (and two textbook ones), as a second route
# ---------------------------------------------------------------------------------


def P(md, name):
    return md.psyms[name]


def rotation(theta):
    c, s = sp.cos(theta), sp.sin(theta)
    return sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def two_link_closed_form(md):
    """Lecture 2, Example 2: M(q) and b(q, q_dot) as printed (l_2c read as l_c2)."""
    q1, q2 = md.q
    q1d, q2d = md.qd
    l1, lc1, lc2 = P(md, "l1"), P(md, "lc1"), P(md, "lc2")
    m1, m2, I1, I2, g = (P(md, k) for k in ("m1", "m2", "I1", "I2", "g"))
    M = sp.Matrix([
        [m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * sp.cos(q2)) + I1 + I2,
         m2 * (lc2**2 + l1 * lc2 * sp.cos(q2)) + I2],
        [m2 * (lc2**2 + l1 * lc2 * sp.cos(q2)) + I2, m2 * lc2**2 + I2],
    ])
    h = m2 * l1 * lc2 * sp.sin(q2)
    C = sp.Matrix([[-h * q2d, -h * (q1d + q2d)], [h * q1d, 0]])
    grav = sp.Matrix([(m1 * lc1 + m2 * l1) * g * sp.sin(q1) + m2 * lc2 * g * sp.sin(q1 + q2),
                      m2 * lc2 * g * sp.sin(q1 + q2)])
    b = C * sp.Matrix(md.qd) + grav
    return M, C, b


def lecture_checks_dynamic(md, lag, pts):
    name, var = md.name, md.variant
    if name in ("planar_2link", "acrobot"):
        M, C, b = two_link_closed_form(md)
        same(lag.M, M, pts, f"{md.label}: M as printed in Lecture 2, Example 2")
        same(lag.b, b, pts, f"{md.label}: b as printed in Lecture 2, Example 2")
        # the printed C is the Christoffel one
        same(lag.C, C, pts, f"{md.label}: C as printed in Lecture 2, Example 2")
        assert sp.simplify(lag.M - M) == sp.zeros(2, 2), f"{md.label}: M symbolically"
        want_B = {("planar_2link", None): sp.eye(2),
                  ("planar_2link", "joint1_only"): sp.Matrix([[1, 0], [0, 0]]),
                  ("acrobot", None): sp.Matrix([[0], [1]])}[(name, var)]
        assert lag.B == want_B, f"{md.label}: B = {lag.B}"
    elif name == "boat":
        theta = md.q[2]
        R = rotation(theta)
        m, J, r = P(md, "m"), P(md, "J"), P(md, "r")
        d1, d2, d3 = P(md, "d1"), P(md, "d2"), P(md, "d3")
        body = R.T * sp.Matrix(md.qd)  # (surge u, sway w, yaw rate)
        if var is None:
            D = sp.diag(d1, d2, d3)
        else:
            assert var == "quadratic_drag"
            D = sp.diag(d1 * sp.Abs(body[0]), d2 * sp.Abs(body[1]), d3 * sp.Abs(body[2]))
        same(lag.M, sp.diag(m, m, J), pts, f"{md.label}: M = diag(m, m, J)")
        same(lag.b, R * D * R.T * sp.Matrix(md.qd), pts, f"{md.label}: b = R D R^T q_dot")
        same(lag.B, R * sp.Matrix([[1, 1], [0, 0], [-r, r]]), pts,
             f"{md.label}: B = R [[1, 1], [0, 0], [-r, r]]")
    elif name == "pendulum":
        m, l, g = P(md, "m"), P(md, "l"), P(md, "g")
        q, qd = md.q[0], md.qd[0]
        b = m * g * l * sp.sin(q) + (P(md, "c") * qd if var == "damped" else 0)
        same(lag.M, sp.Matrix([[m * l**2]]), pts, f"{md.label}: M = m l^2")
        same(lag.b, sp.Matrix([b]), pts, f"{md.label}: b = m g l sin q (+ c q_dot)")
    elif name == "cart_pole":
        mc, mp, lc, Ip, g = (P(md, k) for k in ("mc", "mp", "lc", "Ip", "g"))
        th, th_d = md.q[1], md.qd[1]
        M = sp.Matrix([[mc + mp, mp * lc * sp.cos(th)], [mp * lc * sp.cos(th), mp * lc**2 + Ip]])
        b = sp.Matrix([-mp * lc * sp.sin(th) * th_d**2, mp * g * lc * sp.sin(th)])
        same(lag.M, M, pts, f"{md.label}: cart-pole M")
        same(lag.b, b, pts, f"{md.label}: cart-pole b")
        assert lag.B == sp.Matrix([[1], [0]])
    else:
        raise AssertionError(f"{md.label}: no closed form to check against")


def lecture_g(md):
    """G(q) as printed: Lecture 2, Examples 1 and 5 (and the unicycle in wheel speeds)."""
    th = md.q[2] if len(md.q) > 2 else None
    uni = sp.Matrix([[sp.cos(th), 0], [sp.sin(th), 0], [0, 1]])
    if md.name in ("unicycle", "unicycle_dynamic"):
        return uni
    if md.name == "differential_drive":
        r, bb = P(md, "r"), P(md, "b")
        return uni * sp.Matrix([[r / 2, r / 2], [r / bb, -r / bb]])
    phi, l = md.q[3], P(md, "l")
    if md.name == "car_rwd":
        return sp.Matrix([[sp.cos(th), 0], [sp.sin(th), 0], [sp.tan(phi) / l, 0], [0, 1]])
    if md.name == "car_fwd":
        return sp.Matrix([[sp.cos(th) * sp.cos(phi), 0], [sp.sin(th) * sp.cos(phi), 0],
                          [sp.sin(phi) / l, 0], [0, 1]])
    raise AssertionError(f"{md.label}: no printed G")


# ---------------------------------------------------------------------------------
# Kinematic and nonholonomic dynamic models
# ---------------------------------------------------------------------------------


def constraint_pieces(md):
    """G (given), the Pfaffian rows A^T, with A^T G = 0 and rank G = n - k checked."""
    assert md.g_raw is not None, f"{md.label}: the script needs G given in [kinematics]"
    assert not md.holonomic_raw, f"{md.label}: holonomic constraints are not handled"
    G = md.matrix(md.g_raw)
    At = md.matrix(md.pfaffian_raw, len(md.q)) if md.pfaffian_raw else sp.zeros(0, len(md.q))
    if At.rows:
        AtG = sp.simplify(At * G)
        assert AtG == sp.zeros(*AtG.shape), f"{md.label}: A^T G = {AtG}"
    same(G, lecture_g(md), [random_point(md, rng_for(md.name, md.variant, "G"), False)
                            for _ in range(4)], f"{md.label}: G as printed")
    return G, At


def kinematic_model(md):
    G, At = constraint_pieces(md)
    n, m = G.shape
    rng = rng_for(md.name, md.variant)
    states = [
        ("generic", draw(rng, n, -2, 2)),
        ("wide", draw(rng, n, -3.1, 3.1)),
        ("origin", [sp.Integer(0)] * n),
    ]
    cases = []
    for label, qv in states:
        v = draw(rng, m, -2, 2)
        at = dict(md.pvals)
        at.update(zip(md.q, qv))
        F = G * sp.Matrix(v)
        Gv = values(G, at)
        assert sp.Matrix(Gv).rank(iszerofunc=lambda x: abs(x) < TOL) == n - At.rows, \
            f"{md.label}: rank G at {qv}"
        cases.append({
            "label": label,
            "q": qv,
            "v": v,
            "G": Gv,
            "xdot": col(values(F, at)),
            "AtG": values(At * G, at) if At.rows else [],
            "f": [sp.Integer(0)] * n,
            "g": Gv,
            "dfdx": values(F.jacobian(md.q), at),
            "dfdu": Gv,
        })
    return cases, {"G": strings(G)}


def extension_model(md):
    """The dynamic extension of q_dot = G(q) v: x = (q, v), input a = v_dot,
    x_dot = (G v, a), written out directly (f = (G v, 0), g = (0, I))."""
    G, At = constraint_pieces(md)
    n, m = G.shape
    v = [sp.Symbol(name, real=True) for name in md.pseudo]
    a = [sp.Symbol(name, real=True) for name in md.inputs]
    x = md.q + v
    f = sp.Matrix.vstack(G * sp.Matrix(v), sp.zeros(m, 1))
    g = sp.Matrix.vstack(sp.zeros(n, m), sp.eye(m))
    F = f + g * sp.Matrix(a)
    assert F[n:, 0] == sp.Matrix(a), f"{md.label}: v_dot = a"
    rng = rng_for(md.name, md.variant)
    states = [
        ("generic", draw(rng, n, -2, 2), draw(rng, m, -2, 2)),
        ("wide", draw(rng, n, -3.1, 3.1), draw(rng, m, -5, 5)),
        ("rest", draw(rng, n, -2, 2), [sp.Integer(0)] * m),
    ]
    cases = []
    for label, qv, vval in states:
        u = draw(rng, m, -2, 2)
        at = dict(md.pvals)
        at.update(zip(md.q, qv))
        at.update(zip(v, vval))
        at.update(zip(a, u))
        cases.append({
            "label": label,
            "q": qv,
            "v": vval,
            "u": u,
            "G": values(G, at),
            "AtG": values(At * G, at) if At.rows else [],
            "f": col(values(f, at)),
            "g": values(g, at),
            "xdot": col(values(F, at)),
            "dfdx": values(F.jacobian(x), at),
            "dfdu": values(F.jacobian(a), at),
        })
    return cases, {"G": strings(G)}


def nonholonomic_model(md):
    lag = Lagrangian(md)
    G, At = constraint_pieces(md)
    n, m = G.shape
    k = At.rows
    mu = len(md.inputs)
    K, S = lag.M, lag.B
    assert lag.M_file is not None
    v = [sp.Symbol(name, real=True) for name in md.pseudo]
    vv = sp.Matrix(v)
    qd_of_v = dict(zip(md.qd, G * vv))
    Gdot = time_derivative(G, md.q, list(G * vv))  # sum_k dG/dq_k q_dot_k, q_dot = G v
    n_minus_f = (lag.n_conservative - lag.f_ext).xreplace(qd_of_v)
    Mr = G.T * K * G
    br = G.T * K * Gdot * vv + G.T * n_minus_f
    Br = G.T * S
    x = md.q + v
    Mr_inv = Mr.inv()
    f = sp.Matrix.vstack(G * vv, -Mr_inv * br)
    g = sp.Matrix.vstack(sp.zeros(n, mu), Mr_inv * Br)
    energy = ((G * vv).T * K * (G * vv))[0, 0] / 2 + lag.V
    rng = rng_for(md.name, md.variant)
    states = [
        ("generic", draw(rng, n, -2, 2), draw(rng, m, -2, 2)),
        ("wide", draw(rng, n, -3.1, 3.1), draw(rng, m, -5, 5)),
        ("rest", draw(rng, n, -2, 2), [sp.Integer(0)] * m),
    ]
    cases, points = [], []
    for label, qv, vval in states:
        u = draw(rng, mu, -2, 2)
        vdot = draw(rng, m, -2, 2)
        at = dict(md.pvals)
        at.update(zip(md.q, qv))
        at.update(zip(v, vval))
        points.append(at)
        F = f + g * sp.Matrix(u)
        case = {
            "label": label,
            "q": qv,
            "v": vval,
            "u": u,
            "vdot": vdot,
            "K": values(K, at),
            "S": values(S, at),
            "n": col(values(n_minus_f, at)),
            "A": values(At.T, at),
            "G": values(G, at),
            "AtG": values(At * G, at),
            "M": values(Mr, at),
            "b": col(values(br, at)),
            "B": values(Br, at),
            "f": col(values(f, at)),
            "g": values(g, at),
            "xdot": col(values(F, at)),
            "tau": col(values(Mr * sp.Matrix(vdot) + br, at)),
            "dfdx": values(F.jacobian(x), at),
            "dfdu": values(g, at),
            "energy": evaluate(energy, at),
        }
        # the multiplier form: [K -A; A^T 0] [q_ddot; lambda] = [S u + f_ext - n; -(d/dt A^T) q_dot]
        qdot = G * vv
        A = At.T
        rhs_top = (S * sp.Matrix(u) - n_minus_f)
        rhs_bot = -time_derivative(At, md.q, list(qdot)) * qdot
        KKT = sp.Matrix.vstack(sp.Matrix.hstack(K, -A), sp.Matrix.hstack(At, sp.zeros(k, k)))
        rhs = sp.Matrix.vstack(rhs_top, rhs_bot)
        sol = KKT.xreplace(at).LUsolve(rhs.xreplace(at)).applyfunc(lambda e: sp.N(e, DIGITS))
        case["lambda"] = [sp.N(s, DIGITS) for s in sol[n:, 0]]
        # the reduced form gives the same q_ddot = G v_dot + G_dot v, v_dot = M^-1 (B u - b)
        vdot_r = Mr_inv * (Br * sp.Matrix(u) - br)
        qdd_r = values(G * vdot_r + Gdot * vv, at)
        for i in range(n):
            close(sol[i, 0], qdd_r[i][0], f"{md.label}: q_ddot, reduced vs multipliers")
        cases.append(case)
    pts = points + [random_point_v(md, v, rng) for _ in range(3)]
    if md.name == "unicycle_dynamic":
        mm, J = P(md, "m"), P(md, "J")
        same(Mr, sp.diag(mm, J), pts, f"{md.label}: reduced M = diag(m, J)")
        same(br, sp.zeros(2, 1), pts, f"{md.label}: reduced b = 0")
        same(Br, sp.eye(2), pts, f"{md.label}: reduced B = I")
        same(G, S, pts, f"{md.label}: G = S")
    else:
        raise AssertionError(f"{md.label}: no closed form to check against")
    symbolic = {"K": strings(K), "M": strings(Mr), "b": [s[0] for s in strings(br)],
                "B": strings(Br), "G": strings(G)}
    return cases, symbolic


def random_point_v(md, v, rng):
    at = random_point(md, rng, velocities=False)
    at.update(zip(v, draw(rng, len(v), -3, 3)))
    return at


# ---------------------------------------------------------------------------------
# Output: JSON with numbers printed with 17 significant digits
# ---------------------------------------------------------------------------------


def number(x):
    x = float(sp.N(x, DIGITS))
    assert x == x and abs(x) != float("inf")
    s = format(x, ".17g")
    if s == "-0":
        s = "0"
    return s


def dump(v, indent=0):
    pad = "  " * indent
    if isinstance(v, dict):
        if not v:
            return "{}"
        items = [f'{pad}  {dump_str(k)}: {dump(val, indent + 1)}' for k, val in v.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(v, list):
        if all(not isinstance(x, (list, dict)) for x in v):
            return "[" + ", ".join(dump(x, indent) for x in v) + "]"
        items = [pad + "  " + dump(x, indent + 1) for x in v]
        return "[\n" + ",\n".join(items) + "\n" + pad + "]"
    if isinstance(v, str):
        return dump_str(v)
    if v is None:
        return "null"
    return number(v)


def dump_str(s):
    out = ['"']
    for ch in s:
        if ch in '"\\':
            out.append("\\" + ch)
        elif ord(ch) < 0x20:
            out.append(f"\\u{ord(ch):04x}")
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)


def golden(raw, variant):
    md = Model(raw if variant is None else merge_variant(raw, variant), variant)
    md.label = md.name + (f".{variant}" if variant else "")
    if md.kind == "dynamic":
        cases, symbolic = dynamic_model(md)
        inputs = md.inputs
    elif md.kind == "kinematic":
        cases, symbolic = kinematic_model(md)
        inputs = md.pseudo
    elif md.kind == "dynamic_extension":
        cases, symbolic = extension_model(md)
        inputs = md.inputs
    else:
        cases, symbolic = nonholonomic_model(md)
        inputs = md.inputs
    doc = {
        "generated_by": "tools/golden_models.py",
        "sympy": sp.__version__,
        "model": md.name,
        "variant": variant,
        "kind": md.kind,
        "coordinates": md.coords,
        "pseudo_velocities": md.pseudo if md.kind != "dynamic" else [],
        "inputs": inputs,
        "parameters": {p: sp.Rational(v) for p, v in md.params.items()},
        "symbolic": symbolic,
        "cases": cases,
    }
    return md.label, dump(doc) + "\n"


def main():
    """Writes the golden files; with --check, only compares them with the files there
    and exits with status 1 if any differs, is missing, or has no model."""
    check = sys.argv[1:] == ["--check"]
    if sys.argv[1:] and not check:
        sys.exit("usage: python3 tools/golden_models.py [--check]")
    OUT.mkdir(parents=True, exist_ok=True)
    written, differ = [], []
    for path in sorted(MODELS.glob("*.toml")):
        with open(path, "rb") as fh:
            raw = tomllib.load(fh)
        for variant in [None] + sorted(raw.get("variants", {})):
            label, text = golden(raw, variant)
            target = OUT / f"{label}.json"
            rel = target.relative_to(ROOT).as_posix()
            written.append(rel)
            if check:
                same_bytes = target.exists() and target.read_text(encoding="utf-8") == text
                print(f"{'up to date' if same_bytes else 'DIFFERS'}: {rel}", flush=True)
                if not same_bytes:
                    differ.append(rel)
            else:
                target.write_text(text, encoding="utf-8")
                print(f"wrote {rel}", flush=True)
    stale = sorted(set(p.relative_to(ROOT).as_posix() for p in OUT.glob("*.json")) - set(written))
    for s in stale:
        print(f"warning: {s} was not written by this run (no such model)", file=sys.stderr)
    if check and (differ or stale):
        sys.exit(1)


if __name__ == "__main__":
    main()
