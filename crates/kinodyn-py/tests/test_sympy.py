"""to_sympy(): the derived objects as SymPy matrices, equal by SymPy's own
simplify(a - b) == 0 to the expressions that `kinodyn derive --json` prints, read
back from their text."""

import re
import sys

import pytest

import kinodyn

sympy = pytest.importorskip("sympy")

HEADER = {"kind", "state", "inputs", "control_form"}
# the functions of the expression language, by SymPy's names
FUNCTIONS = {
    "sin": sympy.sin,
    "cos": sympy.cos,
    "tan": sympy.tan,
    "exp": sympy.exp,
    "ln": sympy.log,
    "log": sympy.log,
    "sqrt": sympy.sqrt,
    "abs": sympy.Abs,
    "sign": sympy.sign,
    "atan2": sympy.atan2,
    "tanh": sympy.tanh,
    "asin": sympy.asin,
    "acos": sympy.acos,
    "pi": sympy.pi,
}


def parse(text):
    """An expression string of the command line as SymPy reads its text: every other
    name a plain Symbol, `^` a power."""
    names = {w: sympy.Symbol(w) for w in re.findall(r"[A-Za-z_][A-Za-z_0-9]*", text)}
    names.update({k: v for k, v in FUNCTIONS.items() if k in names})
    return sympy.parse_expr(text.replace("^", "**"), local_dict=names, evaluate=True)


def as_matrix(value):
    """A JSON vector (a column) or list of rows as a SymPy matrix."""
    if value and isinstance(value[0], list):
        return sympy.Matrix([[parse(e) for e in row] for row in value])
    return sympy.Matrix([[parse(e)] for e in value])


@pytest.mark.parametrize("name", ["planar_2link", "boat", "car_rwd", "car_fwd", "unicycle_dynamic"])
def test_to_sympy_equals_derive_json(cli, name):
    want = cli("derive", name, "--json")
    got = kinodyn.Model.builtin(name).derive().to_sympy()
    keys = [k for k in want if k not in HEADER]
    assert list(got) == keys
    for k in keys:
        w = as_matrix(want[k])
        g = got[k]
        assert isinstance(g, sympy.MatrixBase), k
        assert g.shape == w.shape, k
        for a, b in zip(g, w):
            assert sympy.simplify(a - b) == 0, (k, a, b)


def test_the_arm_mass_matrix_is_the_closed_form():
    """M(q) of the two-link arm (the lecture's Example 2), written here by hand."""
    m1, m2, l1, lc1, lc2, I1, I2, q2 = sympy.symbols("m1 m2 l1 lc1 lc2 I1 I2 q2")
    c2 = sympy.cos(q2)
    m11 = m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * c2) + I1 + I2
    m12 = m2 * (lc2**2 + l1 * lc2 * c2) + I2
    m22 = m2 * lc2**2 + I2
    want = sympy.Matrix([[m11, m12], [m12, m22]])
    M = kinodyn.Model.builtin("planar_2link").derive()["M"].to_sympy()
    assert sympy.simplify(M - want) == sympy.zeros(2, 2)


def test_a_vector_is_a_column_and_parameters_stay_exact():
    d = kinodyn.Model.builtin("pendulum", params={"l": "pi/4", "m": 0.1}).derive()
    b = d["b"].to_sympy()
    assert b.shape == (1, 1)
    q, g = sympy.symbols("q g")
    # b = m g l sin(q) with m = 1/10 and l = pi/4 exact
    assert sympy.simplify(b[0] - sympy.Rational(1, 10) * g * sympy.pi / 4 * sympy.sin(q)) == 0
    assert d["M"].to_sympy()[0, 0] == sympy.Rational(1, 10) * sympy.pi**2 / 16


def test_without_sympy_to_sympy_is_an_import_error(monkeypatch):
    monkeypatch.setitem(sys.modules, "sympy", None)
    d = kinodyn.Model.builtin("unicycle").derive()
    with pytest.raises(ImportError, match="pip install sympy"):
        d.to_sympy()
    with pytest.raises(ImportError, match="pip install sympy"):
        d["G"].to_sympy()
