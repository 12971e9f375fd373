"""holoplan.plan between poses and stations, with the planner name and time limit."""
import numpy as np
import pytest

import holoplan
from conftest import STATIONS


def test_plan_between_stations_ends_at_the_goal_and_is_free(factory, vehicle, stations):
    r = holoplan.plan(factory, vehicle, "dock_1", "dock_3", stations=stations, time_limit=5.0)
    assert r.solved and r.status == "solved"
    assert r.path.shape[1] == 3 and r.path.shape[0] >= 2
    np.testing.assert_allclose(r.path[0], stations["dock_1"], atol=1e-9)
    np.testing.assert_allclose(r.path[-1], stations["dock_3"], atol=1e-9)
    assert factory.is_free(vehicle, r.path).all()
    assert r.length > 0 and r.planner == "holoplan"


def test_plan_between_poses_and_with_a_stations_file(factory, vehicle, stations):
    by_pose = holoplan.plan(factory, vehicle, tuple(stations["dock_1"]), np.array(stations["dock_3"]), time_limit=5.0)
    by_file = holoplan.plan(factory, vehicle, "dock_1", "dock_3", stations=STATIONS, time_limit=5.0)
    np.testing.assert_allclose(by_pose.path[-1], by_file.path[-1], atol=1e-9)


def test_the_planner_name_is_used(factory, vehicle, stations):
    assert "RRT*" in holoplan.planner_names()
    r = holoplan.plan(factory, vehicle, "dock_1", "dock_3", stations=stations, planner="RRTstar", time_limit=5.0, seed=3)
    assert r.planner == "RRT*"
    assert factory.is_free(vehicle, r.path).all()


def test_the_context_is_built_once_per_footprint(vehicle, stations):
    from conftest import FACTORY
    fresh = holoplan.load_map(FACTORY)
    first = holoplan.plan(fresh, vehicle, "dock_1", "dock_3", stations=stations, time_limit=5.0)
    again = holoplan.plan(fresh, vehicle, "dock_1", "dock_3", stations=stations, time_limit=5.0)
    assert first.context_build_time_s > 0 and again.context_build_time_s == 0


def test_a_start_in_collision_is_bad_input_and_check_false_returns_the_status(factory, vehicle, stations):
    with pytest.raises(holoplan.BadInputError) as e:
        holoplan.plan(factory, vehicle, (0.0, 0.0, 0.0), stations["dock_3"])
    assert e.value.exit_code == 2
    r = holoplan.plan(factory, vehicle, (0.0, 0.0, 0.0), stations["dock_3"], check=False)
    assert not r.solved and r.status != "solved" and r.message == str(e.value)
    assert r.path.shape == (0, 3)


def test_a_station_name_needs_stations(factory, vehicle):
    with pytest.raises(holoplan.BadInputError, match="needs stations="):
        holoplan.plan(factory, vehicle, "dock_1", "dock_3")


def test_bad_numbers_are_bad_input(factory, vehicle, stations):
    with pytest.raises(holoplan.BadInputError, match="--time-limit must be > 0"):
        holoplan.plan(factory, vehicle, "dock_1", "dock_3", stations=stations, time_limit=0)
    with pytest.raises(holoplan.BadInputError, match="--start: x nan is not finite"):
        holoplan.plan(factory, vehicle, (float("nan"), 1.0, 0.0), stations["dock_3"])
    with pytest.raises(holoplan.BadInputError, match="--goal: expected three numbers"):
        holoplan.plan(factory, vehicle, stations["dock_1"], (1.0, 2.0))
