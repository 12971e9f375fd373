"""holoplan.Vehicle: the vehicle file, the Jacobian, its inverse and the rates of a twist."""
import math

import numpy as np
import pytest

import holoplan
from conftest import VEHICLE


def test_load_vehicle_reads_the_file(vehicle):
    assert vehicle.name == "factory-agv"
    assert vehicle.geometry["rod_radius"] == pytest.approx(0.025)
    assert vehicle.slip_ratio == pytest.approx(0.5 * vehicle.geometry["track_length"])
    assert vehicle.limits["slip_speed"] > 0


def test_load_vehicle_takes_a_pathlike():
    import pathlib

    assert holoplan.load_vehicle(pathlib.Path(VEHICLE)).name == "factory-agv"


def test_inverse_jacobian_inverts_the_jacobian(vehicle):
    product = vehicle.jacobian() @ vehicle.inverse_jacobian()
    np.testing.assert_allclose(product, np.eye(3), atol=1e-12)


def test_actuator_rates_of_a_body_twist_are_the_inverse_jacobian_applied(vehicle):
    twist = np.array([0.3, 0.1, 0.2])
    np.testing.assert_allclose(vehicle.actuator_rates(twist), vehicle.inverse_jacobian() @ twist, rtol=1e-12)
    np.testing.assert_allclose(vehicle.body_twist(vehicle.actuator_rates(twist)), twist, rtol=1e-12)


def test_a_world_twist_at_a_heading_is_rotated_into_the_body_frame(vehicle):
    # examples/01: world (0.3, 0.1) m/s at heading 0.5 rad is 0.3 cos 0.5 + 0.1 sin 0.5 m/s along body x.
    rod = vehicle.actuator_rates([0.3, 0.1, 0.2], heading=0.5)[0]
    assert rod == pytest.approx((0.3 * math.cos(0.5) + 0.1 * math.sin(0.5)) / vehicle.geometry["rod_radius"])
    np.testing.assert_allclose(vehicle.world_to_actuator(0.5) @ [0.3, 0.1, 0.2],
                               vehicle.actuator_rates([0.3, 0.1, 0.2], heading=0.5), rtol=1e-12)


def test_rates_of_many_twists_are_row_by_row(vehicle):
    rng = np.random.default_rng(7)
    twists = rng.uniform(-1, 1, size=(50, 3))
    headings = rng.uniform(-3, 3, size=50)
    rows = vehicle.actuator_rates(twists, heading=headings)
    assert rows.shape == (50, 3)
    for k in (0, 17, 49):
        np.testing.assert_allclose(rows[k], vehicle.actuator_rates(twists[k], heading=headings[k]), rtol=1e-12)
    motors = vehicle.motor_rates(twists)
    assert motors.shape == (50, 4)
    np.testing.assert_allclose(motors[:, 0], motors[:, 1])  # both rod motors turn at phi_dot (eq. 7)
    assert holoplan.MOTORS == ("rod_front", "rod_rear", "sprocket_front", "sprocket_rear")


def test_a_twist_of_the_wrong_shape_is_bad_input(vehicle):
    with pytest.raises(holoplan.BadInputError, match="twist: expected three numbers"):
        vehicle.actuator_rates([1.0, 2.0])
