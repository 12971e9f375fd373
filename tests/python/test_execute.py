"""holoplan.execute: the simulator and the executor in lock-step, and the executed log."""
import numpy as np
import pytest

import holoplan
from conftest import write


@pytest.fixture(scope="module")
def timed(factory, vehicle, stations):
    path = holoplan.plan(factory, vehicle, "dock_1", "dock_3", stations=stations, time_limit=5.0)
    return holoplan.time_path(path, vehicle)


def test_a_timed_trajectory_is_executed_to_its_end(timed, vehicle):
    run = holoplan.execute(timed, vehicle)
    assert run.completed and run.status == "completed" and run.stop_reason == "completed"
    assert run.errors_from_ground_truth
    assert run.final_position_error_m < 0.01
    log = run.log
    assert list(log)[:10] == list(holoplan.TRAJECTORY_COLUMNS)
    assert {"ref_x", "cmd_rod_front", "true_x", "true_theta"} <= set(log)
    assert len(log["t"]) == run.cycles
    end = timed.trajectory
    assert log["true_x"][-1] == pytest.approx(end["x"][-1], abs=0.01)
    assert run.true_pose.y == pytest.approx(end["y"][-1], abs=0.01)


def test_lock_step_runs_are_repeatable(timed, vehicle):
    a = holoplan.execute(timed, vehicle, seed=4)
    b = holoplan.execute(timed, vehicle, seed=4)
    np.testing.assert_array_equal(a.log["true_x"], b.log["true_x"])


def test_a_mapping_of_columns_and_a_file_are_executed_too(timed, vehicle, fresh_dir):
    columns = dict(timed.trajectory)
    assert holoplan.execute(columns, vehicle).completed
    rows = np.column_stack([columns[c] for c in holoplan.TRAJECTORY_COLUMNS])
    path = write(fresh_dir, "t.csv", ",".join(holoplan.TRAJECTORY_COLUMNS) + "\n")
    with open(path, "a") as f:
        np.savetxt(f, rows, delimiter=",", fmt="%.17g")
    assert holoplan.execute(path, vehicle).completed


def test_a_run_that_loses_track_raises_and_check_false_returns_it(timed, vehicle):
    # A tracking bound far below the simulator's noise aborts the run at once.
    with pytest.raises(holoplan.ExecutionError, match="execution aborted: tracking_error") as e:
        holoplan.execute(timed, vehicle, max_tracking_error=1e-6)
    assert e.value.exit_code == 5
    run = holoplan.execute(timed, vehicle, max_tracking_error=1e-6, check=False)
    assert run.status == "aborted" and len(run.log["t"]) > 0


def test_a_trajectory_without_a_column_is_bad_input(timed, vehicle):
    columns = dict(timed.trajectory)
    del columns["psi_r_dot"]
    with pytest.raises(holoplan.BadInputError, match="trajectory: no column 'psi_r_dot'"):
        holoplan.execute(columns, vehicle)
