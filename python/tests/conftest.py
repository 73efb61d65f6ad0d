"""Shared fixtures and the independent (numpy brute force) safety oracle of the Python tests.

ctest (python/CMakeLists.txt) runs these with PYTHONPATH=build/python and sets TORRT_PLAN (the
torrt_plan binary), TORRT_SOURCE_DIR, TORRT_BINARY_DIR, TORRT_CMAKE and TORRT_PYTHON_INSTALL_DIR.
"""
import os

import numpy as np
import pytest

import torrt


def env_path(name):
    if name == "TORRT_PLAN" and os.environ.get("TORRT_PLAN_MISSING"):
        pytest.skip(f"torrt_plan is not built ({os.environ['TORRT_PLAN_MISSING']}): no comparison with it")
    value = os.environ.get(name)
    if not value:
        pytest.fail(f"${name} is not set: run these tests through ctest (python_pytest)")
    return value


@pytest.fixture(scope="session")
def campus():
    return torrt.campus()


@pytest.fixture(scope="session")
def preset1():
    _, start, goal = torrt.campus_presets()[0]
    return start, goal


def box_cloud(seed=0):
    """A full3d test scene: a 60 x 40 x 30 m room (floor and walls, 0.5 m spacing) with a
    15 m wide, 20 m tall wall across it that leaves 6 m gaps at both ends."""
    rng = np.random.default_rng(seed)
    s = 0.5
    xs, ys, zs = np.arange(0, 60 + s, s), np.arange(0, 40 + s, s), np.arange(0, 30 + s, s)
    floor = np.array(np.meshgrid(xs, ys, [0.0])).reshape(3, -1).T
    wall_x0 = np.array(np.meshgrid([0.0], ys, zs)).reshape(3, -1).T
    wall_x1 = np.array(np.meshgrid([60.0], ys, zs)).reshape(3, -1).T
    wall_y0 = np.array(np.meshgrid(xs, [0.0], zs)).reshape(3, -1).T
    wall_y1 = np.array(np.meshgrid(xs, [40.0], zs)).reshape(3, -1).T
    inner = np.array(np.meshgrid([30.0], np.arange(6, 34 + s, s), np.arange(0, 20 + s, s))).reshape(3, -1).T
    pts = np.vstack([floor, wall_x0, wall_x1, wall_y0, wall_y1, inner])
    pts += rng.uniform(-0.01, 0.01, pts.shape)  # not on a lattice: no exact ties in the kd-tree
    return pts


# Plans and CLI runs in these tests are bounded by their iterations (max_iterations, 10^6 by
# default), never by the wall clock: a time budget this large cannot run out first, so neither a
# loaded machine nor a fast one changes an outcome.
NO_CLOCK = 600.0

BOX_START = (10.0, 20.0, 10.0)
BOX_GOAL = (50.0, 20.0, 10.0)


@pytest.fixture(scope="session")
def box_points():
    return box_cloud()


@pytest.fixture(scope="session")
def box_map(box_points):
    return torrt.Map.from_points(box_points, kind="full3d")


def _segment_samples(path, spacing):
    """Points along the polyline, at most `spacing` apart (vertices included)."""
    out = [path[:1]]
    for a, b in zip(path[:-1], path[1:]):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / spacing)))
        t = np.arange(1, n + 1)[:, None] / n
        out.append(a + t * (b - a))
    return np.vstack(out)


def obstacle_distances(points_xyz, queries, airborne, cap=10.0):
    """Brute-force distance of each query to the obstacle set: the map points (full3d) or, on
    airborne maps, the points together with the vertical column below each of them. Distances
    above `cap` come back as inf (only points within cap horizontally are looked at)."""
    pts = points_xyz[np.argsort(points_xyz[:, 0], kind="stable")]
    xs = pts[:, 0]
    out = np.full(len(queries), np.inf)
    for i in range(0, len(queries), 64):
        q = queries[i:i + 64]
        lo, hi = q[:, :2].min(axis=0) - cap, q[:, :2].max(axis=0) + cap
        cand = pts[np.searchsorted(xs, lo[0], "left"):np.searchsorted(xs, hi[0], "right")]
        near = cand[(cand[:, 1] >= lo[1]) & (cand[:, 1] <= hi[1])]
        if len(near) == 0:
            continue
        d_xy = q[:, None, :2] - near[None, :, :2]
        dz = q[:, None, 2] - near[None, :, 2]
        if airborne:
            dz = np.maximum(dz, 0.0)  # below a point is solid: only the height above it counts
        d = np.sqrt(np.sum(d_xy ** 2, axis=2) + dz ** 2).min(axis=1)
        out[i:i + 64] = np.where(d <= cap, d, np.inf)
    return out


def polyline_clearance(points_xyz, path, airborne, spacing=0.1):
    """(clearance, tolerance) of the polyline from the obstacle set. Full3d: exact (closest point of
    each segment to each map point), tolerance 0. Airborne: the minimum over samples at most
    `spacing` apart, which bounds the true minimum to [clearance - spacing / 2, clearance] (the
    distance is 1-Lipschitz)."""
    path = np.asarray(path, dtype=float)
    if airborne:
        q = _segment_samples(path, spacing)
        return obstacle_distances(points_xyz, q, True).min(), spacing / 2
    best = np.inf
    cap = 10.0
    for a, b in zip(path[:-1], path[1:]):
        lo, hi = np.minimum(a, b) - cap, np.maximum(a, b) + cap
        near = points_xyz[np.all((points_xyz >= lo) & (points_xyz <= hi), axis=1)]
        if len(near) == 0:
            continue
        ab = b - a
        t = np.clip((near - a) @ ab / max(ab @ ab, 1e-300), 0.0, 1.0)
        d = np.linalg.norm(near - (a + t[:, None] * ab), axis=1).min()
        best = min(best, d)
    return (best if best <= cap else np.inf), 0.0
