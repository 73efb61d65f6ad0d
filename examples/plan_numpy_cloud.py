"""Plan, smooth and fly on a point cloud made with numpy: a walled yard with a wall across it.

    PYTHONPATH=build/python /usr/bin/python3 examples/plan_numpy_cloud.py [OUT]   # build folder
    /usr/bin/python3 examples/plan_numpy_cloud.py [OUT]                           # after cmake --install

Prints the plan, the trajectory and the flight, and writes the waypoints, the trajectory (in
trajectory.csv's columns) and the flown positions as CSV into OUT (default torrt_out_py/).
Plotting is left to the user's tool of choice (matplotlib, Open3D, CloudCompare).
"""
import os
import sys

import numpy as np

import torrt


def yard(spacing=0.5):
    """Floor and four walls (60 x 40 x 30 m) and a 20 m tall wall across the middle with gaps."""
    xs, ys, zs = (np.arange(0, n + spacing, spacing) for n in (60, 40, 30))
    grid = lambda *axes: np.array(np.meshgrid(*axes)).reshape(3, -1).T  # noqa: E731
    return np.vstack([
        grid(xs, ys, [0.0]),
        grid([0.0, 60.0], ys, zs), grid(xs, [0.0, 40.0], zs),
        grid([30.0], np.arange(6, 34 + spacing, spacing), np.arange(0, 20 + spacing, spacing)),
    ])


def main(out_dir):
    m = torrt.Map.from_points(yard(), kind="full3d")  # indoor-like scene: only the points are solid
    a = m.analyze(step_size=2.0, safe_distance=1.2)
    print(f"{m}: density {a.density:.1f} pts/m^2, C-space {a.cspace[0]} .. {a.cspace[1]}")

    r = torrt.plan(m, (10, 20, 10), (50, 20, 10), step_size=2.0, safe_distance=1.2, seed=1)
    if not r.solved:
        sys.exit(f"no path: {r.status}: {r.message}")
    print(f"planned {len(r.path)} waypoints, {r.length_m:.1f} m, clearance {r.min_clearance_m:.2f} m "
          f">= S {r.safe_distance_m} m, {r.planning_time_s * 1e3:.1f} ms")

    traj = torrt.smooth(m, r, smoother="minsnap", max_speed=3.0, max_accel=2.0)
    rows = traj.sample(rate_hz=100)  # (T, 12), trajectory.csv's columns
    print(f"trajectory {traj.status}: {traj.duration_s:.1f} s, {traj.length_m:.1f} m, "
          f"max {np.linalg.norm(rows[:, 4:7], axis=1).max():.2f} m/s, clearance {traj.min_clearance_m:.2f} m")

    f = torrt.fly(traj, wind=(3, 0, 0), gust_intensity=1.0, seed=9)
    print(f"flight {f.status}: rms tracking error {f.rms_error_m:.3f} m, max {f.max_error_m:.3f} m")

    os.makedirs(out_dir, exist_ok=True)
    np.savetxt(os.path.join(out_dir, "path.csv"), traj.waypoints, fmt="%.4f", delimiter=",",
               header="x_m,y_m,z_m", comments="")
    np.savetxt(os.path.join(out_dir, "trajectory.csv"), rows, fmt="%.6f", delimiter=",",
               header=",".join(traj.columns), comments="")
    np.savetxt(os.path.join(out_dir, "flight.csv"), np.column_stack([f.times, f.positions]), fmt="%.6f",
               delimiter=",", header="t_s,x_m,y_m,z_m", comments="")
    print(f"wrote {out_dir}/{{path.csv, trajectory.csv, flight.csv}}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "torrt_out_py")
