"""Coefficients of kinodyn's sine and cosine kernels (kinodyn-sym's trig_kernel.rs).

On |r| <= pi/4 (plus a little, for the reduction's last ulp), with z = r^2:

    sin r ~ r + r z (S0 + S1 z + ... + S5 z^5)
    cos r ~ 1 - z/2 + z^2 (C0 + C1 z + ... + C5 z^5)

Each polynomial minimises the largest relative error of the function it gives
(minimax), found by Lawson's iteratively reweighted least squares on a Chebyshev
grid, at 50 significant digits (mpmath). The coefficients are then rounded to
f64 one at a time, lowest first, each remaining one refitted after the one before
it is rounded, so that the rounding of the large leading coefficients is
compensated by the small ones. The script prints the coefficients and the
largest relative error of the rounded polynomials.

    pip install mpmath        # comes with sympy
    python3 tools/trig_kernel_coefficients.py    # about a minute
"""

import mpmath as mp

mp.mp.dps = 50
R = mp.pi / 4 * (1 + mp.mpf(2) ** -30)
GRID = 600
DEGREE = 6  # coefficients per polynomial
RS = sorted(R * mp.cos(mp.pi * (2 * i + 1) / (4 * GRID)) for i in range(GRID))


def system(name):
    """Rows A and right side b of the relative error E = A c - b on the grid."""
    a, b = [], []
    for r in RS:
        z = r * r
        if name == "S":
            f = mp.sin(r)
            a.append([r * z * z**k / f for k in range(DEGREE)])
            b.append((f - r) / f)
        else:
            f = mp.cos(r)
            a.append([z * z * z**k / f for k in range(DEGREE)])
            b.append((f - 1 + z / 2) / f)
    return a, b


def lawson(a, b, iterations=40):
    """Minimax solution of a c ~ b: least squares with weights w_i e_i / sum."""
    m, n = len(a), len(a[0])
    w = [mp.mpf(1) / m] * m
    for _ in range(iterations):
        normal, rhs = mp.matrix(n, n), mp.matrix(n, 1)
        for i in range(m):
            for j in range(n):
                rhs[j] += w[i] * a[i][j] * b[i]
                for k in range(n):
                    normal[j, k] += w[i] * a[i][j] * a[i][k]
        c = mp.lu_solve(normal, rhs)
        e = [abs(sum(a[i][j] * c[j] for j in range(n)) - b[i]) for i in range(m)]
        total = sum(w[i] * e[i] for i in range(m))
        w = [w[i] * e[i] / total for i in range(m)]
    return [c[j] for j in range(n)]


def rounded_fit(name):
    a, b = system(name)
    fixed = []
    for j in range(DEGREE):
        rest = [row[j:] for row in a]
        rhs = [b[i] - sum(a[i][k] * fixed[k] for k in range(j)) for i in range(len(a))]
        fixed.append(mp.mpf(float(lawson(rest, rhs)[0])))
    return [float(c) for c in fixed]


def worst_relative_error(name, c):
    worst = mp.mpf(0)
    for i in range(1, 3001):
        r = R * i / 3000
        z = r * r
        p = sum(mp.mpf(ck) * z**k for k, ck in enumerate(c))
        if name == "S":
            approx, exact = r + r * z * p, mp.sin(r)
        else:
            approx, exact = 1 - z / 2 + z * z * p, mp.cos(r)
        worst = max(worst, abs(approx / exact - 1))
    return worst


if __name__ == "__main__":
    for name in ["S", "C"]:
        c = rounded_fit(name)
        worst = worst_relative_error(name, c)
        ulp = worst / mp.mpf(2) ** -53
        print(f"{name}: largest relative error {mp.nstr(worst, 3)} ({mp.nstr(ulp, 2)} ulp)")
        for ck in c:
            print(f"    {ck!r},")
