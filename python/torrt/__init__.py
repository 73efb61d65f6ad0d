"""torrt: certified target-oriented RRT path planning for quadrotors on point-cloud maps.

The pipeline of the torrt_plan and torrt_fly command-line tools, from Python:

    import numpy as np, torrt
    m = torrt.load_map("site.ply", kind="airborne")     # or torrt.Map.from_points(points), torrt.campus()
    a = m.analyze()                                      # density, StepSize, safe distance S, C-space
    r = torrt.plan(m, (20, 35, 40), (240, 180, 25), seed=1)
    traj = torrt.smooth(m, r)                            # traj.waypoints: path.csv's rows
    rows = traj.sample()                                 # (T, 12): trajectory.csv's rows
    f = torrt.fly(traj, wind=(5, 0, 0), gust_intensity=1.5, seed=9)

Coordinates are the map file's frame in metres. Errors are torrt.Error subclasses carrying the
command line's one-line messages. The GIL is released while torrt works: plans on one Map may run
in parallel threads. See docs/python.md.
"""
from ._torrt import (  # noqa: F401
    Analysis,
    Error,
    Flight,
    FlightCheck,
    InternalError,
    InvalidArgument,
    IoError,
    Map,
    MapError,
    MapUnusable,
    PlanResult,
    Trajectory,
    __version__,
    campus,
    campus_presets,
    flight_check,
    fly,
    load_map,
    plan,
    smooth,
)

__all__ = [
    "Analysis", "Error", "Flight", "FlightCheck", "InternalError", "InvalidArgument", "IoError", "Map", "MapError",
    "MapUnusable", "PlanResult", "Trajectory", "campus", "campus_presets", "flight_check", "fly", "load_map", "plan",
    "smooth",
]
