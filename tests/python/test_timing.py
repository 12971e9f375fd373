"""holoplan.time_path: every solver, the trajectory as the CSV's columns."""
import math
import os

import numpy as np
import pytest

import holoplan
from conftest import write


@pytest.fixture(scope="module")
def dock_path(factory, vehicle, stations):
    return holoplan.plan(factory, vehicle, "dock_1", "dock_3", stations=stations, time_limit=5.0)


def test_a_straight_line_takes_the_jerk_limited_s_curve(vehicle):
    # As tests/install_test.sh: 4 m along body x, rest to rest: T = d / v + v / a + a / j.
    r = holoplan.time_path(np.array([[0.0, 0.0, 0.0], [4.0, 0.0, 0.0]]), vehicle)
    assert r.ok and r.status == "ok"
    assert r.duration == pytest.approx(4 / 1.2 + 2.4 + 0.2, abs=0.006)
    assert r.max_limit_ratio <= 1 + 1e-6


@pytest.mark.parametrize("solver", holoplan.SOLVERS)
def test_every_solver_times_a_planned_path(dock_path, vehicle, solver):
    r = holoplan.time_path(dock_path, vehicle, solver=solver, dt=0.02)
    assert r.ok, r.message
    t = r.trajectory
    assert tuple(t) == holoplan.TRAJECTORY_COLUMNS
    assert list(t)[:4] == ["t", "x", "y", "theta"]
    n = len(t["t"])
    assert all(len(column) == n for column in t.values())
    assert t["t"][-1] == pytest.approx(r.duration)
    np.testing.assert_allclose(np.diff(t["t"])[:-1], 0.02, atol=1e-9)


def test_the_columns_are_what_the_cli_writes(dock_path, vehicle, fresh_dir):
    from conftest import VEHICLE, run_cli

    path_csv = os.path.join(fresh_dir, "path.csv")
    np.savetxt(path_csv, dock_path.path, delimiter=",", header="x,y,theta", comments="", fmt="%.17g")
    out = os.path.join(fresh_dir, "t.csv")
    code, message = run_cli("timing", "--path", path_csv, "--vehicle", VEHICLE, "--out", out, "--solver", "reachability")
    assert code == 0, message
    with open(out) as f:
        header = f.readline().strip().split(",")
    cli = np.loadtxt(out, delimiter=",", skiprows=1)
    r = holoplan.time_path(path_csv, vehicle, solver="reachability")
    assert header[:10] == list(r.trajectory)
    for k, name in enumerate(header[:10]):
        np.testing.assert_allclose(r.trajectory[name], cli[:, k], rtol=1e-6, atol=1e-6)


def test_a_map_makes_the_timing_check_collisions(dock_path, factory, vehicle):
    r = holoplan.time_path(dock_path.path, vehicle, map=factory)
    assert r.ok
    poses = np.column_stack([r.trajectory["x"], r.trajectory["y"], r.trajectory["theta"]])
    assert factory.is_free(vehicle, poses[::10]).all()


def test_bad_options_and_infeasible_speeds(vehicle, fresh_dir):
    line = np.array([[0.0, 0.0, 0.0], [4.0, 0.0, 0.0]])
    with pytest.raises(holoplan.BadInputError, match=r"--dt must be in \[1e-4, 10\] s"):
        holoplan.time_path(line, vehicle, dt=0)
    with pytest.raises(holoplan.BadInputError, match="--solver: "):
        holoplan.time_path(line, vehicle, solver="magic")
    with pytest.raises(holoplan.Error) as e:
        holoplan.time_path(line, vehicle, start_speed=50.0)
    assert e.value.exit_code in (2, 4)
    r = holoplan.time_path(line, vehicle, start_speed=50.0, check=False)
    assert not r.ok and r.message in str(e.value)
    with pytest.raises(holoplan.BadInputError, match="path: row 1: theta inf is not finite"):
        holoplan.time_path([[0, 0, 0], [1, 0, math.inf]], vehicle)
    bad = write(fresh_dir, "bad.csv", "x,y,theta\n0,0,0\n1,zero,0\n")
    with pytest.raises(holoplan.BadInputError, match="bad.csv"):
        holoplan.time_path(bad, vehicle)
