"""steer(): the dict of `kinodyn steer --json`."""

import math

import pytest

import kinodyn


def test_the_unicycle_equals_the_command_line(cli):
    want = cli("steer", "unicycle", "--from", "0,0,0", "--to", "1,2,1.5", "--json")
    got = kinodyn.steer(kinodyn.Model.builtin("unicycle"), [0, 0, 0], [1, 2, 1.5])
    assert got == want
    assert got["method"] == "rotate-drive-rotate" and got["status"] == "reached"


def test_the_unicycle_by_sinusoids_equals_the_command_line(cli):
    want = cli(
        "steer", "unicycle", "--from", "0,0,0", "--to", "0.5,0.25,0.5",
        "--method", "sinusoids", "--json",
    )
    got = kinodyn.steer(
        kinodyn.Model.builtin("unicycle"), [0, 0, 0], [0.5, 0.25, 0.5], method="sinusoids"
    )
    assert got == want


@pytest.mark.parametrize("name", ["car_rwd", "car_fwd"])
def test_the_car_equals_the_command_line(cli, name):
    want = cli("steer", name, "--from", "0,0,0", "--to", "2,1,0.5", "--json")
    got = kinodyn.steer(kinodyn.Model.builtin(name), (0.0, 0.0, 0.0), (2.0, 1.0, 0.5))
    assert got == want
    assert got["method"] == "reeds-shepp" and got["status"] == "reached"


def test_the_car_with_its_bounds_equals_the_command_line(cli):
    want = cli(
        "steer", "car_rwd", "--from", "0,0,0", "--to", "2,1,0.5", "--method", "dubins",
        "--v-max", "2", "--omega-max", "0.5", "--phi-max", "0.25", "--json",
    )
    got = kinodyn.steer(
        kinodyn.Model.builtin("car_rwd"), [0, 0, 0], [2, 1, 0.5],
        method="dubins", v_max=2.0, omega_max=0.5, phi_max=0.25,
    )
    assert got == want


def test_the_reached_pose_is_the_goal():
    # Independent of the command line: the simulated end is the goal within the
    # tolerance, the error its largest coordinate difference.
    goal = [1.0, -2.0, 3.0]
    got = kinodyn.steer(kinodyn.Model.builtin("unicycle"), [0, 0, 0], goal)
    diff = [abs(a - b) for a, b in zip(got["reached"], goal)]
    assert max(diff) <= 1e-6
    assert got["error"] == pytest.approx(max(diff[0], diff[1], abs(
        math.remainder(got["reached"][2] - goal[2], 2 * math.pi))), abs=1e-15)


def test_a_model_that_is_no_vehicle_is_a_value_error():
    with pytest.raises(ValueError, match="steer plans for kinematic models"):
        kinodyn.steer(kinodyn.Model.builtin("pendulum"), [0, 0, 0], [1, 0, 0])


def test_a_planner_the_vehicle_does_not_offer_is_a_value_error():
    with pytest.raises(ValueError, match="not for the front-wheel-drive car"):
        kinodyn.steer(kinodyn.Model.builtin("car_fwd"), [0, 0, 0], [1, 0, 0], method="sinusoids")
    with pytest.raises(ValueError, match="expected one of"):
        kinodyn.steer(kinodyn.Model.builtin("unicycle"), [0, 0, 0], [1, 0, 0], method="nope")


def test_a_pose_of_two_numbers_is_a_value_error():
    with pytest.raises(ValueError, match="expected 3 numbers"):
        kinodyn.steer(kinodyn.Model.builtin("unicycle"), [0, 0], [1, 0, 0])
