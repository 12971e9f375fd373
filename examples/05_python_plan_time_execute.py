#!/usr/bin/env python3
"""05: plan -> time -> execute -> plot, from Python (the holoplan package: build/python or an installed one).

    PYTHONPATH=build/python /usr/bin/python3 examples/05_python_plan_time_execute.py run.png [FROM TO]

Plans between two stations of the bundled factory map, times the path under the factory AGV's limits,
runs it on the simulated vehicle (lock-step) and draws the map, the path, the planned and the executed
trajectory, and the motor rates against their limits into the PNG.
"""
import os
import sys

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import holoplan  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
source = os.path.dirname(here)
if len(sys.argv) not in (2, 4):
    sys.exit(f"usage: {sys.argv[0]} OUT.png [FROM TO]")
out = sys.argv[1]
start, goal = (sys.argv[2], sys.argv[3]) if len(sys.argv) == 4 else ("dock_1", "mill_1")

# %% Load the vehicle, the map and its stations.
vehicle = holoplan.load_vehicle(os.path.join(source, "vehicles", "factory-agv.yaml"))
floor = holoplan.load_map(os.path.join(source, "data", "factory", "factory.yaml"))
stations = holoplan.load_stations(os.path.join(source, "data", "factory", "stations.yaml"))

# %% Plan, time, execute. Each raises a holoplan.Error with the CLI's message when it cannot.
try:
    planned = holoplan.plan(floor, vehicle, start, goal, stations=stations, time_limit=2.0)
    timed = holoplan.time_path(planned, vehicle, solver="ipopt", dt=0.01, map=floor)
    run = holoplan.execute(timed, vehicle, seed=1)
except holoplan.Error as e:
    sys.exit(f"{sys.argv[0]}: {e}")
traj, log = timed.trajectory, run.log
print(f"path {planned.length:.2f} m, {len(planned.path)} poses ({planned.planner})")
print(f"trajectory {timed.duration:.2f} s ({timed.solver}), largest limit ratio {timed.max_limit_ratio:.3f} on {timed.limiting}")
print(f"executed: {run.status}, final error {1000 * run.final_position_error_m:.1f} mm, "
      f"RMS {1000 * run.rms_tracking_error_m:.1f} mm")

# %% Plot: the map with the path and both trajectories; the motor rates against their limits.
fig, (ax_map, ax_rates) = plt.subplots(1, 2, figsize=(13, 5.5), gridspec_kw={"width_ratios": [1.2, 1]})
blocked = (floor.cells != 0).astype(float)
w, h = floor.width * floor.resolution, floor.height * floor.resolution
ax_map.imshow(blocked, origin="lower", cmap="Greys", extent=(floor.origin.x, floor.origin.x + w, floor.origin.y, floor.origin.y + h))
ax_map.plot(planned.path[:, 0], planned.path[:, 1], color="tab:blue", lw=3, alpha=0.4, label="path")
ax_map.plot(traj["x"], traj["y"], color="tab:blue", lw=1, label="planned trajectory")
ax_map.plot(log["true_x"], log["true_y"], color="tab:red", lw=1, ls="--", label="executed (ground truth)")
for name in (start, goal):
    ax_map.annotate(name, stations[name][:2], color="tab:green")
ax_map.set_aspect("equal")
ax_map.set_xlabel("x [m]")
ax_map.set_ylabel("y [m]")
ax_map.legend(loc="upper right", fontsize=8)

limits = vehicle.limits
for column, limit, colour in (("phi_dot", limits["rod_speed"], "tab:blue"), ("psi_f_dot", limits["sprocket_speed"], "tab:orange"),
                              ("psi_r_dot", limits["sprocket_speed"], "tab:green")):
    ax_rates.plot(traj["t"], traj[column], color=colour, label=f"{column} planned")
    ax_rates.plot(log["t"], log[column], color=colour, lw=0.6, alpha=0.7, label=f"{column} executed")
    ax_rates.axhline(limit, color=colour, ls=":", lw=0.8)
    ax_rates.axhline(-limit, color=colour, ls=":", lw=0.8)
ax_rates.set_xlabel("t [s]")
ax_rates.set_ylabel("rate [rad/s]")
ax_rates.legend(fontsize=7, ncol=2)
fig.suptitle(f"holoplan from Python: {start} -> {goal}")
fig.tight_layout()
fig.savefig(out, dpi=90)
print(f"wrote {out}")
assert np.isfinite(timed.duration)
