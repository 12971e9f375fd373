"""Long calls release the GIL: Python threads keep running while plan, time_path and execute run."""
import threading

import numpy as np

import holoplan


def iterations_during(call):
    """How many times the main thread got to run its loop while `call` ran on another thread."""
    done = threading.Event()
    worker = threading.Thread(target=lambda: (call(), done.set()))
    count = 0
    worker.start()
    while not done.is_set():
        count += 1
        done.wait(0.001)
    worker.join()
    return count


def test_plan_releases_the_gil(factory, vehicle, stations):
    # dock_1 -> dock_2 keeps improving its path until the time limit: a call of about half a second.
    call = lambda: holoplan.plan(factory, vehicle, "dock_1", "dock_2", stations=stations, time_limit=0.5)
    call()  # the map's planner context is built once, outside the measurement
    # Holding the GIL, the loop would run at most a few times (only before and after the call).
    assert iterations_during(call) >= 20


def test_time_path_and_execute_release_the_gil(factory, vehicle, stations):
    path = holoplan.plan(factory, vehicle, "dock_1", "dock_2", stations=stations, time_limit=0.5)
    assert iterations_during(lambda: holoplan.time_path(path, vehicle, dt=0.001)) >= 20
    timed = holoplan.time_path(path, vehicle)
    assert iterations_during(lambda: holoplan.execute(timed, vehicle)) >= 20
    assert np.isfinite(timed.duration)
