"""Every returned path and trajectory keeps the safe distance it reports: checked by numpy brute
force over the map points (conftest.obstacle_distances), not by torrt."""
import numpy as np
import pytest

import torrt
from conftest import BOX_GOAL, BOX_START, NO_CLOCK, obstacle_distances, polyline_clearance, trajectory_clearance


def check_polyline(points, path, airborne, safe, reported):
    truth, tol = polyline_clearance(points, path, airborne)
    # every point of the path keeps S from the map: the oracle's certified lower bound shows it
    # (to its tolerance, <= 0.1 mm), not a sampled minimum that may overstate it by 5 cm
    assert tol <= 1e-4
    assert truth - tol >= safe - 1e-4, f"the path comes within {truth - tol} m of the map, S = {safe}"
    # the reported clearance is the truth, within the oracle's tolerance
    if np.isfinite(truth):
        assert truth - tol - 1e-4 <= reported <= truth + 1e-4
    else:  # nothing within the oracle's cap
        assert reported >= 10.0 - tol


@pytest.mark.parametrize("seed", [1])
def test_campus_plans_are_safe(campus, seed):
    points = campus.points
    for _, start, goal in torrt.campus_presets():
        r = torrt.plan(campus, start, goal, seed=seed, max_time=NO_CLOCK)
        assert r.solved
        check_polyline(points, r.path, True, r.safe_distance_m, r.min_clearance_m)
        traj = torrt.smooth(campus, r)
        assert traj.certified
        check_polyline(points, traj.waypoints, True, r.safe_distance_m, traj.waypoints_min_clearance_m)
        rows = traj.sample()
        d = obstacle_distances(points, rows[:, 1:4], True)
        assert d.min() >= r.safe_distance_m - 1e-6  # every sample, exactly
        # and the curve between them: certified lower bound, sagitta included
        truth, tol = trajectory_clearance(points, rows, True, max_accel=3.0)
        assert tol <= 2e-4
        assert truth - tol >= r.safe_distance_m - 2e-4, f"trajectory within {truth - tol} m of the map"
        assert traj.min_clearance_m <= truth + 1e-6  # a lower bound of the truth


def test_full3d_plans_are_safe(box_map, box_points):
    for seed in (1, 2, 3):
        r = torrt.plan(box_map, BOX_START, BOX_GOAL, step_size=2.0, safe_distance=1.2, seed=seed, max_time=NO_CLOCK)
        assert r.solved
        # the scene's inner wall blocks the straight line: the path must go around it
        assert r.length_m > np.linalg.norm(np.subtract(BOX_GOAL, BOX_START)) + 1.0
        check_polyline(box_points, r.path, False, 1.2, r.min_clearance_m)
        traj = torrt.smooth(box_map, r, smoother="minsnap", max_speed=3.0)
        check_polyline(box_points, traj.waypoints, False, 1.2, traj.waypoints_min_clearance_m)
        rows = traj.sample()
        d = obstacle_distances(box_points, rows[:, 1:4], False)
        assert d.min() >= 1.2 - 1e-6  # every sample, exactly
        truth, tol = trajectory_clearance(box_points, rows, False, max_accel=3.0)
        assert tol <= 2e-4
        assert truth - tol >= 1.2 - 2e-4, f"trajectory within {truth - tol} m of the map"


def test_the_oracle_sees_obstacles(box_points):
    # the brute force is not vacuous: a line through the inner wall is reported as touching it
    exact, _ = polyline_clearance(box_points, np.array([BOX_START, BOX_GOAL]), False)
    assert exact < 0.05
    sampled, _ = polyline_clearance(box_points, np.array([BOX_START, BOX_GOAL]), True)
    assert sampled < 0.05
    # and the airborne rule counts the column under a point
    pts = np.array([[0.0, 0.0, 10.0]])
    assert np.isclose(obstacle_distances(pts, np.array([[3.0, 0.0, 5.0]]), True)[0], 3.0)
    assert np.isclose(obstacle_distances(pts, np.array([[3.0, 0.0, 5.0]]), False)[0], np.hypot(3, 5))
    # the airborne bound is certified between samples: a column top 0.5 m beside the line, midway
    # between two 0.1 m samples, is found to the tolerance (a sampled minimum would say ~0.502)
    top = np.array([[0.05, 0.5, 10.0]])
    clearance, tol = polyline_clearance(top, np.array([[0.0, 0.0, 10.0], [1.0, 0.0, 10.0]]), True)
    assert clearance - tol <= 0.5 <= clearance and tol <= 1e-4


def test_voxel_cleaning_keeps_the_certificate_against_the_points_as_read():
    # Each obstacle voxel (2 m) holds one point at the corner facing the straight line and many at
    # the far corner: its centroid lies almost a voxel diagonal (3.46 m) from the near point, so a
    # checker on the centroids alone with S = 2 m would let the straight line pass 0.5 m from it.
    floor = [(x, y, 0.0) for x in np.arange(0.0, 40.01, 0.5) for y in np.arange(0.0, 20.01, 0.5)]
    obstacles = []
    for cell in range(8, 12):
        x0 = 2.0 * cell
        obstacles.append((x0, 10.0, 10.0))
        obstacles += [(x0 + 1.99 - 0.0005 * k, 11.99 - 0.0003 * k, 11.99) for k in range(40)]
    points = np.array(floor + obstacles, dtype=float)
    start, goal = (2.0, 9.5, 10.0), (38.0, 9.5, 10.0)
    plain = torrt.Map.from_points(points, kind="full3d")
    cleaned = torrt.Map.from_points(points, kind="full3d", voxel_size=2.0)
    for m in (plain, cleaned):
        r = torrt.plan(m, start, goal, safe_distance=2.0, ceiling=14.0, min_density=0.01, seed=1, max_time=NO_CLOCK)
        assert r.solved, r.message
        check_polyline(points, r.path, False, 2.0, r.min_clearance_m)
        traj = torrt.smooth(m, r)
        rows = traj.sample()
        d = obstacle_distances(points, rows[:, 1:4], False)
        assert d.min() >= 2.0 - 1e-6  # every sample, exactly
        truth, tol = trajectory_clearance(points, rows, False, max_accel=3.0)
        assert tol <= 2e-4
        assert truth - tol >= 2.0 - 2e-4, f"trajectory within {truth - tol} m of the map"


def test_a_missing_tile_is_kept_out_as_unknown_space():
    # An 80 m ground in 40 m quadrants with a 20 m block 15 m tall in the north-east one, and that
    # quadrant missing from the points given: the plan must keep S from the hole, so it keeps S
    # from every point of the complete scan, the block included (brute force).
    s = 0.5
    g = np.arange(0, 80 + s, s)
    x, y = [a.ravel() for a in np.meshgrid(g, g)]
    block = (x >= 50) & (x <= 70) & (y >= 50) & (y <= 70)
    full = np.column_stack([x, y, np.where(block, 15.0, 0.0)])
    three = full[(x < 40) | (y < 40)]
    m = torrt.Map.from_points(three)
    r = torrt.plan(m, (30, 75, 8), (75, 30, 8), step_size=5.0, safe_distance=3.0, ceiling=30.0, seed=1,
                   max_time=NO_CLOCK)
    assert r.solved
    clearance, tol = polyline_clearance(full, r.path, True)
    assert clearance - tol >= 3.0 - 1e-6
    # and every sample of the path keeps S from the missing quadrant x, y >= 40
    for a, b in zip(r.path[:-1], r.path[1:]):
        for t in np.linspace(0.0, 1.0, 201):
            q = a + t * (b - a)
            assert np.hypot(max(0.0, 40 - q[0]), max(0.0, 40 - q[1])) >= 3.0 - 1e-3
