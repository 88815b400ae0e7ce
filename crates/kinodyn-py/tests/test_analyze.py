"""analyze(): the dict of `kinodyn analyze --json`."""

import pytest

import kinodyn
from conftest import BUILTINS


@pytest.mark.parametrize("name", BUILTINS)
def test_analyze_equals_the_command_line(cli, name):
    assert kinodyn.Model.builtin(name).analyze() == cli("analyze", name, "--json")


def test_analyze_at_a_point_equals_the_command_line(cli):
    want = cli("analyze", "pendulum", "--at", "q=pi,q_dot=0", "--json")
    got = kinodyn.Model.builtin("pendulum").analyze(at={"q": "pi", "q_dot": 0.0})
    assert got == want
    assert got["linearization"]["equilibrium"] is True


def test_the_unicycle_is_controllable():
    a = kinodyn.Model.builtin("unicycle").analyze()
    assert a["growth_vector"] == [2, 3] and a["controllable"] is True
    assert a["nonholonomic_count"] == 1


def test_a_point_naming_no_state_is_a_value_error():
    with pytest.raises(ValueError):
        kinodyn.Model.builtin("pendulum").analyze(at={"nope": 1.0})
