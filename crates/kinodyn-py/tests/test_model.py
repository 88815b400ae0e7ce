"""Model: loading (built-in, file, text), its names and parameters, variants,
pickling, and bad input raised as typed exceptions."""

import math
import pickle

import numpy as np
import pytest

import kinodyn
from conftest import BUILTINS, MODELS


def test_planar_2link_names_and_parameters():
    arm = kinodyn.Model.builtin("planar_2link")
    assert arm.kind == "dynamic"
    assert arm.coordinates == ["q1", "q2"]
    assert arm.inputs == ["tau1", "tau2"]
    assert arm.state == ["q1", "q2", "q1_dot", "q2_dot"]
    assert list(arm.parameters) == ["l1", "l2", "lc1", "lc2", "m1", "m2", "I1", "I2", "g"]
    assert arm.parameters["g"] == 9.81
    assert "joint1_only" in arm.variants


def test_unicycle_is_kinematic_with_its_pseudo_velocities():
    uni = kinodyn.Model.builtin("unicycle")
    assert uni.kind == "kinematic"
    assert uni.state == ["x", "y", "theta"]
    assert uni.inputs == ["v", "omega"]


@pytest.mark.parametrize("name", BUILTINS)
def test_state_and_inputs_are_those_of_the_derivation(name):
    m = kinodyn.Model.builtin(name)
    d = m.derive()
    assert m.state == d.state
    assert m.inputs == d.inputs
    assert m.kind == d.kind


def test_load_reads_a_file_and_from_toml_reads_text(tmp_path):
    path = MODELS / "pendulum.toml"
    a = kinodyn.Model.load(path)  # a PathLike
    b = kinodyn.Model.from_toml(path.read_text())
    assert a.name == b.name == "pendulum"
    assert a.coordinates == b.coordinates == ["q"]
    copy = tmp_path / "mine.toml"
    copy.write_text(path.read_text().replace('name = "pendulum"', 'name = "mine"'))
    assert kinodyn.Model.load(str(copy)).name == "mine"


def test_params_numbers_and_exact_expressions():
    arm = kinodyn.Model.builtin("planar_2link", params={"l1": 0.5, "lc1": "1/4"})
    assert arm.parameters["l1"] == 0.5
    assert arm.parameters["lc1"] == 0.25
    p = kinodyn.Model.builtin("pendulum", params={"l": "pi/6"})
    assert p.parameters["l"] == pytest.approx(math.pi / 6, rel=1e-15)
    # bound exactly into the derivation: M = m l^2 = m (pi/6)^2
    assert "pi" in p.derive()["M"][0, 0]
    assert "l" not in p.derive().parameters


def test_with_params_and_with_variant():
    arm = kinodyn.Model.builtin("planar_2link")
    arm2 = arm.with_params({"m2": 2.0})
    assert arm2.parameters["m2"] == 2.0 and arm.parameters["m2"] == 1.0
    one = arm2.with_variant("joint1_only")
    assert one.variant == "joint1_only"
    assert one.parameters["m2"] == 2.0
    B = one.eval(q=[0.1, 0.2])["B"]
    np.testing.assert_array_equal(B, [[1.0, 0.0], [0.0, 0.0]])


def test_pickle_keeps_text_variant_and_parameters():
    m = kinodyn.Model.builtin("planar_2link", variant="joint1_only", params={"l1": "1/2", "m2": 1.5})
    back = pickle.loads(pickle.dumps(m))
    assert back.variant == "joint1_only"
    assert back.parameters == m.parameters
    assert back.text == m.text
    assert back.derive().to_dict() == m.derive().to_dict()
    at = dict(q=[0.3, -0.4], qdot=[0.5, 0.1], u=[1.0, 0.0])
    for k, v in m.eval(**at).items():
        np.testing.assert_array_equal(back.eval(**at)[k], v)


def test_a_bad_model_file_is_a_model_error_with_its_place():
    text = '[coordinates]\nx = {}\n[kinematics]\nG = [["cos("]]\n'
    with pytest.raises(kinodyn.ModelError) as e:
        kinodyn.Model.from_toml(text, origin="bad.toml")
    err = e.value
    assert isinstance(err, ValueError)
    assert (err.file, err.line, err.column) == ("bad.toml", 4, 12)
    assert err.kind == "expression"
    assert str(err).startswith("bad.toml:4:12: ")


def test_a_model_error_from_a_file_names_the_file(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text("format = 1\n[coordinates]\nq = {}\n[parameters]\nm = \"x\"\n")
    with pytest.raises(kinodyn.ModelError) as e:
        kinodyn.Model.load(path)
    assert e.value.file == str(path)
    assert e.value.line == 5


def test_a_missing_file_is_a_model_error_of_kind_io(tmp_path):
    with pytest.raises(kinodyn.ModelError) as e:
        kinodyn.Model.load(tmp_path / "nothing.toml")
    assert e.value.kind == "io"
    assert e.value.line is None


@pytest.mark.parametrize(
    "call",
    [
        lambda: kinodyn.Model.builtin("no_such_model"),
        lambda: kinodyn.Model.builtin("pendulum", params={"nope": 1.0}),
        lambda: kinodyn.Model.builtin("pendulum", params={"l": float("nan")}),
        lambda: kinodyn.Model.builtin("pendulum", params={"l": "2*x"}),
        lambda: kinodyn.Model.builtin("pendulum", params={"l": "2*("}),
        lambda: kinodyn.Model.builtin("pendulum", params={"l": [1.0]}),
        lambda: kinodyn.Model.builtin("pendulum", params=[1.0]),
        lambda: kinodyn.Model.builtin("pendulum", variant="no_such_variant"),
    ],
)
def test_bad_arguments_are_value_errors_not_model_errors(call):
    with pytest.raises(ValueError) as e:
        call()
    assert not isinstance(e.value, kinodyn.ModelError)


def test_a_parameter_that_zeroes_a_denominator_is_refused():
    with pytest.raises(ValueError):
        kinodyn.Model.builtin("car_rwd", params={"l": 0.0})
