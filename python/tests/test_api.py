"""The documented API: loading every map format, analysis, plan, smooth, sample, fly."""
import re

import numpy as np
import pytest

import torrt
from conftest import BOX_GOAL, BOX_START, NO_CLOCK


def write_ascii_ply(path, pts):
    with open(path, "w") as f:
        f.write(f"ply\nformat ascii 1.0\nelement vertex {len(pts)}\n"
                "property float x\nproperty float y\nproperty float z\nend_header\n")
        np.savetxt(f, pts, fmt="%.3f")


def write_ascii_pcd(path, pts):
    with open(path, "w") as f:
        f.write("VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                f"WIDTH {len(pts)}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {len(pts)}\nDATA ascii\n")
        np.savetxt(f, pts, fmt="%.3f")


def write_binary_ply(path, pts):
    with open(path, "wb") as f:
        f.write(f"ply\nformat binary_little_endian 1.0\nelement vertex {len(pts)}\n"
                "property float x\nproperty float y\nproperty float z\nend_header\n".encode())
        f.write(pts.astype("<f4").tobytes())


@pytest.mark.parametrize("ext,writer", [
    (".xyz", lambda p, x: np.savetxt(p, x, fmt="%.3f")),
    (".txt", lambda p, x: np.savetxt(p, x, fmt="%.3f")),
    (".csv", lambda p, x: np.savetxt(p, x, fmt="%.3f", delimiter=",", header="x,y,z", comments="")),
    (".ply", write_ascii_ply),
    ("bin.ply", write_binary_ply),
    (".pcd", write_ascii_pcd),
])
def test_load_map_reads_every_text_and_binary_format(tmp_path, box_points, ext, writer):
    pts = np.round(box_points[::7], 3)
    f = tmp_path / f"cloud{ext}"
    writer(f, pts)
    m = torrt.load_map(str(f), kind="full3d")
    assert m.kind == "full3d"
    assert m.source == str(f)
    assert len(m) == len(pts) == m.size
    got = m.points
    assert got.shape == (len(pts), 3) and got.dtype == np.float64
    # float32 storage: the points come back within float precision, in the file's order or not
    assert np.allclose(np.sort(got, axis=0), np.sort(pts, axis=0), atol=1e-4)
    assert np.allclose(m.bounds, [pts.min(axis=0), pts.max(axis=0)], atol=1e-4)


def test_load_map_reads_a_3dmap_voxel_map(tmp_path):
    f = tmp_path / "tiny.3dmap"
    f.write_text("voxel 4 4 4\n0 0 0\n1 2 3\n3 3 3\n")
    m = torrt.load_map(str(f), kind="full3d")
    assert len(m) == 3


def test_from_points_takes_array_likes(box_points):
    a = torrt.Map.from_points(box_points, kind="full3d")
    b = torrt.Map.from_points(box_points.tolist(), kind="full3d")  # a list of lists
    c = torrt.Map.from_points(np.asfortranarray(box_points), kind="full3d")  # converted once
    d = torrt.Map.from_points(box_points.astype(np.float32), kind="full3d")
    assert len(a) == len(b) == len(c) == len(box_points)
    assert np.array_equal(a.points, b.points) and np.array_equal(a.points, c.points)
    assert len(d) == len(box_points)
    assert a.cleaning["points_kept"] == len(box_points)
    assert a.format == "array"


def test_from_points_drops_non_finite_and_duplicates():
    pts = np.array([[0, 0, 0], [1, 0, 0], [1, 0, 0], [np.nan, 0, 0], [0, np.inf, 0], [0, 1, 0]], dtype=float)
    m = torrt.Map.from_points(pts, kind="full3d")
    assert len(m) == 3
    assert m.cleaning["non_finite_dropped"] == 2 and m.cleaning["duplicates_dropped"] == 1
    assert len(torrt.Map.from_points(pts, kind="full3d", keep_duplicates=True)) == 4


def test_utm_sized_coordinates_come_back_in_the_file_frame(box_points):
    shift = np.array([500000.0, 5400000.0, 100.0])
    m = torrt.Map.from_points(box_points + shift, kind="full3d")
    assert np.linalg.norm(m.offset) > 1e5  # planned in a local frame internally
    assert np.allclose(m.bounds[0], box_points.min(axis=0) + shift, atol=1e-2)
    r = torrt.plan(m, np.add(BOX_START, shift), np.add(BOX_GOAL, shift), step_size=2.0, safe_distance=1.2, max_time=NO_CLOCK)
    assert r.solved
    assert np.allclose(r.path[0], np.add(BOX_START, shift)) and np.allclose(r.path[-1], np.add(BOX_GOAL, shift))
    assert np.all(r.analysis.cspace[0] > shift - 1.0)


def test_analyze_reports_the_map_analysis(campus):
    a = campus.analyze()
    assert a.ok and a.failure == ""
    assert a.points == len(campus)
    assert a.density > 0.25 and a.density_class in ("sparse", "low", "medium", "high", "extremely_dense")
    assert a.step_size_m > 0 and np.isclose(a.safe_distance_m, 0.6 * a.step_size_m)
    assert a.cspace.shape == (2, 3) and np.all(a.cspace[1] > a.cspace[0])
    assert a.spacing["median_m"] > 0
    assert a.map_kind == "airborne" and a.seed == 1
    b = campus.analyze(step_size=4.0, safe_distance=2.5, ceiling=50.0)
    assert b.step_size_m == 4.0 and b.safe_distance_m == 2.5 and b.cspace[1, 2] == 50.0


def test_plan_returns_a_solved_path_as_an_array(campus, preset1):
    start, goal = preset1
    r = torrt.plan(campus, start, goal, step_size=5.0, safe_distance=3.0, seed=1, goal_bias=0.1, max_time=5.0)
    assert r.solved is True and r.status == "solved" and r.message == ""
    assert isinstance(r.path, np.ndarray) and r.path.dtype == np.float64
    assert r.path.ndim == 2 and r.path.shape[1] == 3 and len(r.path) >= 2
    assert np.array_equal(r.path[0], start) and np.array_equal(r.path[-1], goal)
    assert np.isclose(r.length_m, np.sum(np.linalg.norm(np.diff(r.path, axis=0), axis=1)))
    assert r.min_clearance_m >= 3.0
    assert r.seed == 1 and r.iterations >= 1 and r.tree_size >= 2 and r.collision_queries > 0
    assert r.planning_time_s >= 0.0
    assert r.step_size_m == 5.0 and r.safe_distance_m == 3.0
    assert np.array_equal(r.start, start) and np.array_equal(r.goal, goal)


def test_plan_keywords_are_torrt_plans_flags_with_its_defaults():
    sig = torrt.plan.__doc__.splitlines()[0]
    defaults = dict(re.findall(r"(\w+): [\w\[\]\.]+ = ([^,)]+)", sig))
    assert defaults == {"goal_bias": "0.1", "step_size": "None", "safe_distance": "None", "safe_ratio": "0.6",
                        "seed": "1", "max_time": "5.0", "max_iterations": "1000000", "bidirectional": "False",
                        "free_space_tries": "10", "random_steps": "0", "ceiling": "None", "min_density": "0.25"}
    doc = torrt.plan.__doc__
    assert "[m]" in doc and "[s]" in doc  # units


def test_an_exhausted_budget_is_a_status_not_an_error(box_map):
    r = torrt.plan(box_map, BOX_START, BOX_GOAL, step_size=2.0, safe_distance=1.2, max_iterations=1, goal_bias=0.0)
    assert not r.solved and r.status == "iteration_limit"
    assert r.path.shape == (0, 3) and r.min_clearance_m is None and r.message


def test_smooth_and_sample(campus, preset1):
    start, goal = preset1
    r = torrt.plan(campus, start, goal, step_size=5.0, safe_distance=3.0, seed=1, max_time=NO_CLOCK)
    traj = torrt.smooth(campus, r.path, smoother="minsnap", max_speed=5.0, max_accel=3.0, safe_distance=3.0,
                        step_size=5.0, seed=1)
    assert traj.ok and traj.status == "ok" and traj.certified and not traj.empty
    assert traj.smoother == "minsnap"
    w = traj.waypoints
    assert w.shape[1] == 3 and np.array_equal(w[0], start) and np.array_equal(w[-1], goal)
    rows = traj.sample(rate_hz=100)
    assert rows.shape == (int(np.floor(traj.duration_s * 100 + 1e-9)) + 1 + (0 if np.isclose(
        traj.duration_s * 100, round(traj.duration_s * 100)) else 1), 12)
    assert traj.columns[0] == "t_s" and traj.columns[-1] == "yaw_rate_radps" and len(traj.columns) == 12
    assert rows[0, 0] == 0.0 and rows[-1, 0] == traj.duration_s
    assert np.allclose(rows[0, 1:4], start) and np.allclose(rows[-1, 1:4], goal)
    speed = np.linalg.norm(rows[:, 4:7], axis=1)
    accel = np.linalg.norm(rows[:, 7:10], axis=1)
    assert speed.max() <= 5.0 * (1 + 1e-4) and accel.max() <= 3.0 * (1 + 1e-4)
    assert traj.max_speed_mps <= 5.0 * (1 + 1e-4)
    assert traj.min_clearance_m >= 3.0 - 1e-6 and traj.safe_distance_m == 3.0
    assert traj.sample(rate_hz=10).shape[0] < rows.shape[0]
    # from the plan itself: its analysis, S and seed are reused, so the result is the same
    same = torrt.smooth(campus, r)
    assert np.array_equal(same.waypoints, w) and np.array_equal(same.sample(), rows)


@pytest.mark.parametrize("kind", ["none", "shortcut", "bspline"])
def test_every_smoother(box_map, kind):
    r = torrt.plan(box_map, BOX_START, BOX_GOAL, step_size=2.0, safe_distance=1.2, seed=2, max_time=NO_CLOCK)
    traj = torrt.smooth(box_map, r, smoother=kind, max_speed=3.0)
    assert traj.smoother == kind and traj.certified and not traj.empty
    assert traj.sample().shape[1] == 12


def test_unreachable_limits_are_a_status(box_map):
    r = torrt.plan(box_map, BOX_START, BOX_GOAL, step_size=2.0, safe_distance=1.2, seed=2, max_time=NO_CLOCK)
    traj = torrt.smooth(box_map, r, smoother="shortcut", max_speed=1e-6)
    assert traj.status == "limits_unreachable" and traj.empty and not traj.ok
    assert traj.sample().shape == (0, 12) and traj.min_clearance_m is None
    with pytest.raises(torrt.InvalidArgument, match="empty"):
        torrt.fly(traj)


def test_fly(campus, preset1):
    start, goal = preset1
    r = torrt.plan(campus, start, goal, step_size=5.0, safe_distance=3.0, seed=1, max_time=NO_CLOCK)
    traj = torrt.smooth(campus, r, max_speed=5.0, max_accel=3.0)
    f = torrt.fly(traj, wind=(5, 0, 0), gust_intensity=1.5, seed=9)
    assert f.ok and f.status == "completed"
    p = f.positions
    assert isinstance(p, np.ndarray) and p.ndim == 2 and p.shape[1] == 3 and len(p) == len(f.times)
    assert np.all(np.diff(f.times) > 0)
    assert np.linalg.norm(p[0] - start) < 0.05 and np.linalg.norm(p[-1] - goal) < 0.5
    err = np.linalg.norm(p - f.desired_positions, axis=1)
    assert 0 < f.rms_error_m < 0.5 and err.max() <= f.max_error_m + 1e-9
    assert f.flight_time_s > traj.duration_s and f.energy_wh > 0
    calm = torrt.fly(traj)
    assert calm.rms_error_m < f.rms_error_m  # the wind and gusts are felt
    again = torrt.fly(traj, wind=(5, 0, 0), gust_intensity=1.5, seed=9)
    assert np.array_equal(again.positions, p)  # seeded
    other = torrt.fly(traj, wind=(5, 0, 0), gust_intensity=1.5, seed=10)
    assert not np.array_equal(other.positions, p)
    # the trajectory.csv rows fly too (interpolated, as torrt_fly does)
    rows = torrt.fly(traj.sample())
    assert rows.ok and abs(rows.rms_error_m - calm.rms_error_m) < 0.05


def test_help_is_useful():
    for f in (torrt.plan, torrt.smooth, torrt.fly, torrt.load_map, torrt.Map.from_points):
        assert len(f.__doc__) > 200
    assert "GIL" in torrt.plan.__doc__
    assert "[m]" in torrt.Map.from_points.__doc__


def test_fly_reports_the_clearance_of_the_flown_path(campus, preset1):
    from conftest import obstacle_distances
    start, goal = preset1
    r = torrt.plan(campus, start, goal, max_time=NO_CLOCK)
    traj = torrt.smooth(campus, r)
    f = torrt.fly(traj, map=campus)
    assert f.status == "completed" and f.ok and f.simulation_status == "completed"
    c = f.clearance
    assert c["safe_distance_m"] == r.safe_distance_m and np.isclose(c["body_radius_m"], 0.352)
    assert not c["margin_violated"] and not c["collided"] and c["samples_outside_map"] == 0
    # the exact clearance of the flown polyline: at most the brute-force distance of its samples
    d = obstacle_distances(campus.points, f.positions, True)
    assert c["min_clearance_m"] <= d.min() + 1e-6 and c["min_clearance_m"] >= d.min() - 0.1
    assert f.times[0] <= c["min_clearance_t_s"] <= f.times[-1]
    assert torrt.fly(traj).clearance is None
    # each failure is torrt_fly's status, not an exception
    tight = torrt.fly(traj, map=campus, safe_distance=c["min_clearance_m"] + 0.5)
    assert tight.status == "margin_violated" and not tight.ok and "safe distance" in tight.message
    fat = torrt.fly(traj, map=campus, body_radius=c["min_clearance_m"] + 0.5)
    assert fat.status == "collided" and "body radius" in fat.message
    poor = torrt.fly(traj, battery_wh=1e-3)
    assert poor.status == "battery_exhausted" and poor.simulation_status == "completed"
    with pytest.raises(torrt.InvalidArgument, match="need map"):
        torrt.fly(traj, safe_distance=2.0)
