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


def obstacle_distances(points_xyz, queries, airborne, cap=10.0, presorted=False):
    """Brute-force distance of each query to the obstacle set: the map points (full3d) or, on
    airborne maps, the points together with the vertical column below each of them. Distances
    above `cap` come back as inf (only points within cap horizontally are looked at).
    presorted: points_xyz is already sorted by x (saves the sort on repeated calls)."""
    pts = points_xyz if presorted else points_xyz[np.argsort(points_xyz[:, 0], kind="stable")]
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


def _local_distances(points_xyz, queries, airborne, cap):
    """obstacle_distances of queries in any order, capped at `cap` (still 1-Lipschitz): grouped
    by 20 m cells first, so that each batch of 64 looks at the points near one place only.
    points_xyz: sorted by x."""
    if len(queries) == 0:
        return np.zeros(0)
    cells = np.floor(queries[:, :2] / 20.0)
    order = np.lexsort((cells[:, 1], cells[:, 0]))
    d = np.empty(len(queries))
    d[order] = obstacle_distances(points_xyz, queries[order], airborne, cap, presorted=True)
    return np.minimum(d, cap)


def polyline_clearance(points_xyz, path, airborne, spacing=0.1, tol=1e-4):
    """(clearance, tolerance) of the polyline from the obstacle set: the true minimum lies in
    [clearance - tolerance, clearance], clearance being the distance of a point of the path and
    tolerance <= tol (inf, 0 when nothing is within 10 m). Full3d: exact (closest point of each
    segment to each map point), tolerance 0. Airborne: samples at most `spacing` apart, then every
    interval between neighbouring samples a, b whose 1-Lipschitz bound (d(a) + d(b) - |ab|) / 2
    is more than tol below the least sample is bisected until none is: a certified bound, not
    a sampled minimum (which can overstate the truth by half the spacing)."""
    path = np.asarray(path, dtype=float)
    cap = 10.0
    if airborne:
        points_xyz = points_xyz[np.argsort(points_xyz[:, 0], kind="stable")]  # once, for every pass
        q = _segment_samples(path, spacing)  # neighbouring samples lie on one segment
        c = _local_distances(points_xyz, q, True, cap)
        upper = c.min()
        if upper >= cap:
            return np.inf, 0.0
        a, b, ca, cb = q[:-1], q[1:], c[:-1], c[1:]
        lower = upper
        while len(a):
            length = np.linalg.norm(b - a, axis=1)
            bound = np.maximum(0.0, 0.5 * (ca + cb - length))
            done = (bound >= upper - tol) | (length < 1e-12)
            if done.any():
                lower = min(lower, bound[done].min())
            a, b, ca, cb = a[~done], b[~done], ca[~done], cb[~done]
            if not len(a):
                break
            m = 0.5 * (a + b)
            cm = _local_distances(points_xyz, m, True, cap)
            upper = min(upper, cm.min())
            # interleave the halves (a, m), (m, b) to keep the intervals in path order
            a, b = np.stack([a, m], 1).reshape(-1, 3), np.stack([m, b], 1).reshape(-1, 3)
            ca, cb = np.stack([ca, cm], 1).reshape(-1), np.stack([cm, cb], 1).reshape(-1)
        return upper, upper - lower
    best = np.inf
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


def trajectory_clearance(points_xyz, rows, airborne, max_accel):
    """(clearance, tolerance) of a sampled trajectory (rows of Trajectory.sample(): t, x, y, z, v,
    a): the true minimum lies in [clearance - tolerance, clearance]. Between two samples dt apart
    the curve strays from their chord by at most a dt^2 / 8 (a: the larger of `max_accel`, the
    limit it was smoothed under, and the largest sampled acceleration), so the polyline through
    the samples, bounded as polyline_clearance does, less that sagitta bounds the curve."""
    rows = np.asarray(rows, dtype=float)
    dt = np.diff(rows[:, 0]).max()
    a = max(max_accel, np.linalg.norm(rows[:, 7:10], axis=1).max())
    sagitta = a * dt * dt / 8.0
    clearance, tol = polyline_clearance(points_xyz, rows[:, 1:4], airborne)
    # the samples are points of the curve: the least of them is an upper bound too
    samples = obstacle_distances(points_xyz, rows[:, 1:4], airborne).min()
    upper = min(clearance + sagitta, samples)
    return upper, upper - (clearance - tol - sagitta)
