"""The GIL is released while torrt loads, plans, smooths and flies, and plans on one Map run in
parallel threads with the results they have alone."""
import sys
import threading
import time

import numpy as np
import pytest

import torrt
from conftest import box_cloud


def enclosed_goal_map():
    """The box room with a closed 12 m cube of points (0.5 m spacing) around the goal (50, 20, 10):
    no plan can reach it, so a plan runs until its time budget."""
    s = 0.5
    g = np.arange(-6, 6 + s, s)
    faces = []
    for axis in range(3):
        for side in (-6.0, 6.0):
            u, v = np.meshgrid(g, g)
            f = np.zeros((u.size, 3))
            f[:, axis] = side
            f[:, (axis + 1) % 3] = u.ravel()
            f[:, (axis + 2) % 3] = v.ravel()
            faces.append(f)
    cube = np.vstack(faces) + np.array([50.0, 20.0, 12.0])
    return torrt.Map.from_points(np.vstack([box_cloud(), cube]), kind="full3d")


def main_thread_runs_during(call, min_duration_s=0.1, attempts=3):
    """Runs call() in a thread while this thread keeps time-stamping; True if this thread ran in
    the middle half of the call. With the GIL held through the call it cannot (the switch interval
    is set to 0.5 ms, so at most the call's first and last moments are open), whatever the
    attempt; on a loaded machine the OS may not schedule this thread in one window, hence up to
    `attempts` calls."""
    for _ in range(attempts):
        window = {}

        def worker():
            window["t0"] = time.perf_counter()
            window["result"] = call()
            window["t1"] = time.perf_counter()

        old = sys.getswitchinterval()
        sys.setswitchinterval(0.0005)
        try:
            stamps = []
            t = threading.Thread(target=worker)
            t.start()
            while t.is_alive():
                stamps.append(time.perf_counter())
            t.join()
        finally:
            sys.setswitchinterval(old)
        t0, t1 = window["t0"], window["t1"]
        d = t1 - t0
        assert d >= min_duration_s, f"the call took {d * 1e3:.1f} ms: too short to tell"
        stamps = np.array(stamps)
        if np.sum((stamps > t0 + 0.25 * d) & (stamps < t1 - 0.25 * d)) > 0:
            return True, window["result"]
    return False, window["result"]


def test_planning_releases_the_gil():
    m = enclosed_goal_map()
    ran, r = main_thread_runs_during(
        lambda: torrt.plan(m, (10, 20, 10), (50, 20, 12), step_size=2.0, safe_distance=1.2, max_time=0.4), 0.3)
    assert r.status == "timeout"
    assert ran


def test_loading_releases_the_gil(tmp_path, campus):
    # Sixteen copies side by side: a load long enough to watch (a single campus loads in ~15 ms).
    base = campus.points
    width = float(base[:, 0].max() - base[:, 0].min()) + 1.0
    pts = np.concatenate([base + np.array([i * width, 0.0, 0.0]) for i in range(16)]).astype("<f4")
    f = tmp_path / "campus.ply"
    with open(f, "wb") as out:
        out.write(f"ply\nformat binary_little_endian 1.0\nelement vertex {len(pts)}\n"
                  "property float x\nproperty float y\nproperty float z\nend_header\n".encode())
        out.write(pts.tobytes())
    ran, m = main_thread_runs_during(lambda: torrt.load_map(str(f)), 0.05)
    assert len(m) == 16 * len(campus)
    assert ran


def test_smoothing_and_flying_release_the_gil(campus):
    _, start, goal = torrt.campus_presets()[1]
    r = torrt.plan(campus, start, goal)
    # slow flight: a long trajectory to certify and a long simulation
    ran, traj = main_thread_runs_during(lambda: torrt.smooth(campus, r, smoother="bspline", max_speed=0.5))
    assert traj.certified
    assert ran
    ran, f = main_thread_runs_during(lambda: torrt.fly(traj, log_rate=10.0))
    assert f.ok
    assert ran


def test_parallel_plans_on_one_map_give_the_results_they_give_alone(campus):
    queries = [(q[1], q[2], seed) for q in torrt.campus_presets() for seed in (1, 2)]
    alone = [torrt.plan(campus, s, g, seed=seed) for s, g, seed in queries]
    results = [None] * len(queries)

    def work(i):
        s, g, seed = queries[i]
        r = torrt.plan(campus, s, g, seed=seed)
        results[i] = (r, torrt.smooth(campus, r))

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(queries))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, (r, traj) in zip(alone, results):
        assert r.solved and np.array_equal(r.path, a.path) and r.iterations == a.iterations
        assert np.array_equal(traj.waypoints, torrt.smooth(campus, a).waypoints)


def test_the_probe_sees_a_held_gil():
    # sum() over a range runs in C without releasing the GIL: the probe must say so
    ran, _ = main_thread_runs_during(lambda: sum(range(4 * 10 ** 7)))
    assert not ran
    ran, _ = main_thread_runs_during(lambda: time.sleep(0.15))
    assert ran


def test_ctrl_c_stops_a_plan():
    import os
    import signal
    m = enclosed_goal_map()
    timer = threading.Timer(0.2, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        torrt.plan(m, (10, 20, 10), (50, 20, 12), step_size=2.0, safe_distance=1.2, max_time=30.0)
    timer.join()
    assert time.perf_counter() - t0 < 10.0  # long before the 30 s budget
