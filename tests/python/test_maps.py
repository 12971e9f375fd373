"""holoplan.load_map (every format), the footprint check and clearance, and load_stations."""
import os

import numpy as np
import pytest

import holoplan
from conftest import SHARED, SOURCE


def test_the_factory_map_is_read_as_map_server(factory):
    assert factory.format == "map_server"
    assert factory.resolution == pytest.approx(0.05)
    assert factory.cells.shape == (factory.height, factory.width)
    assert set(np.unique(factory.cells)) <= {0, 1, 2}


@pytest.mark.parametrize("relative, options, fmt", [
    ("maps/movingai_dao_arena/arena.map", {"resolution": 0.5}, "movingai"),
    ("maps/octomap_fr078_octopy/fr_078_tidyup.bt", {}, "octomap"),
    ("maps/ros_nav2_bringup/depot.yaml", {}, "map_server"),
])
def test_every_format_loads(relative, options, fmt):
    m = holoplan.load_map(os.path.join(SHARED, relative), **options)
    assert m.format == fmt
    assert m.width > 0 and m.height > 0


def test_stations_are_a_mapping_of_poses(stations):
    assert list(stations)[:2] == ["dock_1", "dock_2"]
    assert stations["dock_2"] == pytest.approx((7.6, 29.0, 1.5707963267948966))
    assert isinstance(stations["dock_2"], holoplan.Pose)
    assert stations["dock_2"].y == 29.0


def test_footprint_check_and_clearance(factory, vehicle, stations):
    dock = stations["dock_1"]
    assert factory.is_free(vehicle, dock)
    c = factory.clearance(vehicle, dock)
    assert c["distance"] > 0 and not c["collision"]
    assert len(c["gradient"]) == 3
    outside = (-5.0, -5.0, 0.0)
    assert not factory.is_free(vehicle, outside)
    assert factory.clearance(vehicle, outside)["collision"]
    # A padding as wide as the clearance makes the footprint touch.
    assert not factory.is_free(vehicle, dock, padding=c["distance"] + 0.01)


def test_many_poses_at_once_give_arrays(factory, vehicle, stations):
    checker = factory.footprint_checker(vehicle)
    poses = np.array([stations["dock_1"], (-5.0, -5.0, 0.0), stations["dock_2"]])
    np.testing.assert_array_equal(checker.is_free(poses), [True, False, True])
    distances = checker.clearance(poses)
    assert distances.shape == (3,) and distances[1] < 0 < distances[0]
    assert checker.distance_at(stations["dock_1"].x, stations["dock_1"].y) > 0


def test_a_missing_map_is_bad_input_naming_the_file():
    with pytest.raises(holoplan.BadInputError, match="nowhere.yaml"):
        holoplan.load_map(os.path.join(SOURCE, "nowhere.yaml"))


def test_a_bare_image_without_a_resolution_is_bad_input():
    with pytest.raises(holoplan.BadInputError, match="resolution"):
        holoplan.load_map(os.path.join(SOURCE, "data", "factory", "factory.pgm"))


def test_a_bad_unknown_setting_is_bad_input():
    with pytest.raises(holoplan.BadInputError, match="--unknown must be"):
        holoplan.load_map(os.path.join(SOURCE, "data", "factory", "factory.yaml"), unknown="sometimes")
