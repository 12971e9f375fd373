#!/usr/bin/env python3
"""The Python bindings' call overhead on plan() and time_path() against the same C++ calls.

    PYTHONPATH=build/python /usr/bin/python3 benchmarks/python_overhead.py \
        build/benchmarks/bench_python_overhead_baseline [CALLS [ROUNDS]]

Both sides: the factory map, the factory AGV, dock_1 -> dock_3 (a query the default planner answers in
milliseconds, so that the overhead is not hidden in a long search), the planner context built once
beforehand, and time_path on the path Python planned (written to a temporary CSV that the C++ side
reads) with the reachability and the Ipopt solver; one call to warm the caches, then CALLS timed calls,
Python and C++ taking turns ROUNDS times. Prints one line per call with the median of the rounds' medians
and the least time of each side and the ratios Python / C++ (the least time is the one a loaded machine
disturbs least).
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import holoplan

here = os.path.dirname(os.path.abspath(__file__))
source = os.path.dirname(here)
if len(sys.argv) not in (2, 3, 4):
    sys.exit(f"usage: {sys.argv[0]} BASELINE_BINARY [CALLS [ROUNDS]]")
baseline = sys.argv[1]
calls = int(sys.argv[2]) if len(sys.argv) >= 3 else 21
rounds = int(sys.argv[3]) if len(sys.argv) == 4 else 5
map_file = os.path.join(source, "data", "factory", "factory.yaml")
stations_file = os.path.join(source, "data", "factory", "stations.yaml")
vehicle_file = os.path.join(source, "vehicles", "factory-agv.yaml")
start, goal = "dock_1", "dock_3"

vehicle = holoplan.load_vehicle(vehicle_file)
floor = holoplan.load_map(map_file)
stations = holoplan.load_stations(stations_file)


def seconds_per_call(call):
    """(median, least) seconds per call over `calls` calls, after one call that warms the caches."""
    call()
    times = []
    for _ in range(calls):
        a = time.perf_counter()
        call()
        times.append(time.perf_counter() - a)
    return statistics.median(times), min(times)


def line(what, py, cpp_median, cpp_min):
    return (f"{what}: median python {py[0] * 1e3:.3f} ms, C++ {cpp_median * 1e3:.3f} ms, ratio {py[0] / cpp_median:.3f}; "
            f"least python {py[1] * 1e3:.3f} ms, C++ {cpp_min * 1e3:.3f} ms, ratio {py[1] / cpp_min:.3f}")


plan = lambda: holoplan.plan(floor, vehicle, stations[start], stations[goal], time_limit=5.0)
path = plan()  # also builds the map's planner context, outside the measurement
with tempfile.TemporaryDirectory() as folder:
    path_csv = os.path.join(folder, "path.csv")
    np.savetxt(path_csv, path.path, delimiter=",", header="x,y,theta", comments="", fmt="%.17g")
    # Python and C++ take turns, ROUNDS times, so that both see the same mix of the machine's load.
    runs = {"plan": ([], []), "reachability": ([], []), "ipopt": ([], [])}
    for _ in range(rounds):
        for solver in ("reachability", "ipopt"):
            done = subprocess.run([baseline, map_file, stations_file, vehicle_file, start, goal, path_csv, solver, str(calls)],
                                  capture_output=True, text=True, check=True)
            cpp = json.loads(done.stdout)
            runs[solver][0].append(seconds_per_call(lambda: holoplan.time_path(path.path, vehicle, solver=solver)))
            runs[solver][1].append((cpp["time_path_s"], cpp["time_path_min_s"]))
            if solver == "reachability":
                runs["plan"][0].append(seconds_per_call(plan))
                runs["plan"][1].append((cpp["plan_s"], cpp["plan_min_s"]))
                assert cpp["plan_poses"] == len(path.path), "C++ planned another path"


def summary(rows):
    """(median of the rounds' medians, least of the rounds' least times)."""
    return statistics.median(r[0] for r in rows), min(r[1] for r in rows)


print(f"{rounds} rounds of {calls} calls per side")
for name, what in (("plan", f"plan ({start} -> {goal}, {len(path.path)} poses)"),
                   ("reachability", f"time_path (reachability, {len(path.path)} poses)"),
                   ("ipopt", f"time_path (ipopt, {len(path.path)} poses)")):
    py, cpp = summary(runs[name][0]), summary(runs[name][1])
    print(line(what, py, cpp[0], cpp[1]))
