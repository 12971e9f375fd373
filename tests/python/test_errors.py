"""Bad input through Python raises the CLI's message for the same input, with the CLI's exit code."""
import os

import pytest

import holoplan
from conftest import FACTORY, STATIONS, VEHICLE, run_cli, write


def raised(call):
    with pytest.raises(holoplan.Error) as e:
        call()
    return e.value.exit_code, str(e.value)


def same_as_cli(call, *cli_args):
    code, message = run_cli(*cli_args)
    assert code != 0, "the CLI accepted it"
    assert raised(call) == (code, message)


def test_a_missing_vehicle_file():
    missing = os.path.join(os.path.dirname(VEHICLE), "no-such-vehicle.yaml")
    same_as_cli(lambda: holoplan.load_vehicle(missing),
                "plan", "--map", FACTORY, "--vehicle", missing, "--start", "1,1,0", "--goal", "2,2,0")


def test_a_vehicle_file_with_a_typo(fresh_dir):
    with open(VEHICLE) as f:
        text = f.read()
    assert "rod_radius" in text
    bad = write(fresh_dir, "typo.yaml", text.replace("rod_radius", "rod_radios"))
    same_as_cli(lambda: holoplan.load_vehicle(bad),
                "plan", "--map", FACTORY, "--vehicle", bad, "--start", "1,1,0", "--goal", "2,2,0")


def test_a_corrupt_map(fresh_dir):
    bad = write(fresh_dir, "map.yaml", "image: nowhere.pgm\nresolution: -1\norigin: [0, 0, 0]\n")
    same_as_cli(lambda: holoplan.load_map(bad),
                "plan", "--map", bad, "--vehicle", VEHICLE, "--start", "1,1,0", "--goal", "2,2,0")


def test_a_stations_file_with_a_repeated_name(fresh_dir):
    bad = write(fresh_dir, "stations.yaml",
                "stations:\n  - name: a\n    pose: [1, 1, 0]\n  - name: a\n    pose: [2, 2, 0]\n")
    same_as_cli(lambda: holoplan.load_stations(bad),
                "plan", "--map", FACTORY, "--vehicle", VEHICLE, "--stations", bad, "--from", "a", "--to", "a")


def test_an_unknown_station(factory, vehicle):
    same_as_cli(lambda: holoplan.plan(factory, vehicle, "dock_1", "dock_99", stations=STATIONS),
                "plan", "--map", FACTORY, "--vehicle", VEHICLE, "--stations", STATIONS, "--from", "dock_1", "--to", "dock_99")


def test_an_unknown_planner(factory, vehicle):
    same_as_cli(lambda: holoplan.plan(factory, vehicle, (7.6, 1, 0), (20.25, 1, 0), planner="Dijkstra"),
                "plan", "--map", FACTORY, "--vehicle", VEHICLE, "--start", "7.6,1,0", "--goal", "20.25,1,0",
                "--planner", "Dijkstra")


def test_a_start_in_collision(factory, vehicle):
    same_as_cli(lambda: holoplan.plan(factory, vehicle, (0.1, 0.1, 0.0), (20.25, 1.0, 0.0)),
                "plan", "--map", FACTORY, "--vehicle", VEHICLE, "--start", "0.1,0.1,0", "--goal", "20.25,1,0")


def test_a_path_file_with_a_bad_row(vehicle, fresh_dir):
    bad = write(fresh_dir, "path.csv", "x,y,theta\n0,0,0\n1,zero,0\n")
    same_as_cli(lambda: holoplan.time_path(bad, vehicle),
                "timing", "--path", bad, "--vehicle", VEHICLE, "--out", os.path.join(fresh_dir, "t.csv"))


def test_a_start_speed_no_motion_can_have(vehicle, fresh_dir):
    line = write(fresh_dir, "line.csv", "x,y,theta\n0,0,0\n4,0,0\n")
    same_as_cli(lambda: holoplan.time_path(line, vehicle, start_speed=50.0),
                "timing", "--path", line, "--vehicle", VEHICLE, "--out", os.path.join(fresh_dir, "t.csv"),
                "--start-speed", "50")


def test_a_trajectory_with_an_uneven_step(vehicle, fresh_dir):
    rows = "\n".join(f"{t},{0.01 * k},0,0,0.1,0,0,4,0,0" for k, t in enumerate([0, 0.01, 0.02, 0.05, 0.06]))
    bad = write(fresh_dir, "t.csv", ",".join(holoplan.TRAJECTORY_COLUMNS) + "\n" + rows + "\n")
    same_as_cli(lambda: holoplan.execute(bad, vehicle),
                "execute", "--trajectory", bad, "--vehicle", VEHICLE, "--link", "udp://127.0.0.1:9", "--lockstep", "--insecure")


def test_the_classes_say_the_exit_code():
    assert issubclass(holoplan.BadInputError, holoplan.Error) and issubclass(holoplan.BadInputError, ValueError)
    codes = {c.__name__: c.exit_code for c in
             (holoplan.Error, holoplan.BadInputError, holoplan.NoPathError, holoplan.TimingError, holoplan.ExecutionError)}
    assert codes == {"Error": 1, "BadInputError": 2, "NoPathError": 3, "TimingError": 4, "ExecutionError": 5}
