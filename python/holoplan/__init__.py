"""holoplan: plan, time and execute motions of West & Asada's holonomic ball-track vehicle.

    import holoplan
    vehicle = holoplan.load_vehicle("vehicles/factory-agv.yaml")
    floor = holoplan.load_map("data/factory/factory.yaml")
    stations = holoplan.load_stations("data/factory/stations.yaml")
    path = holoplan.plan(floor, vehicle, "dock_1", "dock_2", stations=stations, time_limit=2.0).path
    timed = holoplan.time_path(path, vehicle, solver="ipopt", dt=0.01)
    run = holoplan.execute(timed, vehicle)          # the simulator, in lock-step
    print(timed.duration, run.final_position_error_m, run.log["x"][-1])

Errors are exceptions whose message is the CLI's for the same input and whose class says the CLI's exit
code (BadInputError 2, NoPathError 3, TimingError 4, ExecutionError 5; all are holoplan.Error). Long calls
(load_map, plan, time_path, execute) release the GIL. docs/python.md has the whole interface.
"""

from ._holoplan import (  # noqa: F401  (the package's interface)
    MOTORS,
    SOLVERS,
    TRAJECTORY_COLUMNS,
    BadInputError,
    Error,
    ExecutionError,
    ExecutionResult,
    FootprintChecker,
    Map,
    NoPathError,
    PlanResult,
    Pose,
    TimingError,
    TimingResult,
    Vehicle,
    __version__,
    execute,
    load_map,
    load_stations,
    load_vehicle,
    plan,
    planner_names,
    time_path,
)

__all__ = [
    "BadInputError", "Error", "ExecutionError", "ExecutionResult", "FootprintChecker", "Map", "MOTORS",
    "NoPathError", "PlanResult", "Pose", "SOLVERS", "TimingError", "TimingResult", "TRAJECTORY_COLUMNS",
    "Vehicle", "execute", "load_map", "load_stations", "load_vehicle", "plan", "planner_names", "time_path",
]
