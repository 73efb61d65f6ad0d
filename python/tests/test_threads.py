"""The GIL is released while torrt loads, plans, smooths and flies, and plans on one Map run in
parallel threads with the results they have alone."""
import sys
import threading
import time

import numpy as np
import pytest

import torrt
from conftest import NO_CLOCK, box_cloud


def enclosed_goal_map():
    """The box room with a closed 12 m cube of points (0.5 m spacing) around the goal (50, 20, 10):
    no plan can reach it, so a plan runs until its iteration budget."""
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


def main_thread_runs_during(make_call, min_duration_s=0.1, attempts=3, max_scale=1024):
    """Runs make_call(scale)() in a thread while this thread keeps time-stamping; True if this
    thread ran in the middle half of the call. With the GIL held through the call it cannot (the
    switch interval is set to 0.5 ms, so at most the call's first and last moments are open),
    whatever the attempt; on a loaded machine the OS may not schedule this thread in one window,
    hence up to `attempts` calls. The call must last min_duration_s for its first and last
    moments to be a small part of it: a call that ends sooner is made again with twice the work
    (`scale`, a size, never a time), so a fast machine lengthens the work instead of failing."""
    scale = 1
    tries = 0
    while True:
        window = {}
        call = make_call(scale)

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
        if d < min_duration_s:
            assert scale < max_scale, f"the call took {d * 1e3:.1f} ms at {scale}x the work: too short to tell"
            scale *= 2
            continue
        stamps = np.array(stamps)
        if np.sum((stamps > t0 + 0.25 * d) & (stamps < t1 - 0.25 * d)) > 0:
            return True, window["result"]
        tries += 1
        if tries == attempts:
            return False, window["result"]


def test_planning_releases_the_gil():
    # The goal is enclosed: every plan runs to its iteration budget (20,000 x scale), never to a clock.
    m = enclosed_goal_map()
    ran, r = main_thread_runs_during(
        lambda k: lambda: torrt.plan(m, (10, 20, 10), (50, 20, 12), step_size=2.0, safe_distance=1.2,
                                     max_time=NO_CLOCK, max_iterations=20000 * k), 0.2)
    assert r.status == "iteration_limit"
    assert ran


def write_copies_ply(path, base, copies):
    width = float(base[:, 0].max() - base[:, 0].min()) + 1.0
    pts = np.concatenate([base + np.array([i * width, 0.0, 0.0]) for i in range(copies)]).astype("<f4")
    with open(path, "wb") as out:
        out.write(f"ply\nformat binary_little_endian 1.0\nelement vertex {len(pts)}\n"
                  "property float x\nproperty float y\nproperty float z\nend_header\n".encode())
        out.write(pts.tobytes())
    return len(pts)


def test_loading_releases_the_gil(tmp_path, campus):
    # Sixteen copies side by side (times the scale): a load long enough to watch (a single campus
    # loads in ~15 ms).
    sizes = {}

    def make(k):
        f = tmp_path / f"campus{k}.ply"
        sizes[k] = write_copies_ply(f, campus.points, 16 * k)
        return lambda: (k, torrt.load_map(str(f)))

    ran, (k, m) = main_thread_runs_during(make, 0.05)
    assert len(m) == sizes[k] == 16 * k * len(campus)
    assert ran


def test_smoothing_and_flying_release_the_gil(campus):
    _, start, goal = torrt.campus_presets()[1]
    r = torrt.plan(campus, start, goal, max_time=NO_CLOCK)
    # slow flight (0.5 m/s, halved with each scale): a long trajectory to certify and a long simulation
    ran, traj = main_thread_runs_during(lambda k: lambda: torrt.smooth(campus, r, smoother="bspline", max_speed=0.5 / k))
    assert traj.certified
    assert ran
    slow = {1: traj}

    def fly(k):  # a longer trajectory (made outside the timed call) for a longer flight
        if k not in slow:
            slow[k] = torrt.smooth(campus, r, smoother="bspline", max_speed=0.5 / k)
        return lambda: torrt.fly(slow[k], log_rate=10.0)

    ran, f = main_thread_runs_during(fly)
    assert f.ok
    assert ran


def test_parallel_plans_on_one_map_give_the_results_they_give_alone(campus):
    queries = [(q[1], q[2], seed) for q in torrt.campus_presets() for seed in (1, 2)]
    alone = [torrt.plan(campus, s, g, seed=seed, max_time=NO_CLOCK) for s, g, seed in queries]
    results = [None] * len(queries)

    def work(i):
        s, g, seed = queries[i]
        r = torrt.plan(campus, s, g, seed=seed, max_time=NO_CLOCK)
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
    ran, _ = main_thread_runs_during(lambda k: lambda: sum(range(4 * 10 ** 7 * k)))
    assert not ran
    ran, _ = main_thread_runs_during(lambda k: lambda: time.sleep(0.15 * k))
    assert ran


def test_ctrl_c_stops_a_plan():
    import os
    import signal
    m = enclosed_goal_map()
    timer = threading.Timer(0.2, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        torrt.plan(m, (10, 20, 10), (50, 20, 12), step_size=2.0, safe_distance=1.2, max_time=NO_CLOCK,
                   max_iterations=10 ** 12)  # no budget ends it: only the interrupt
    timer.join()
    assert time.perf_counter() - t0 < 60.0  # the interrupt ended it: no budget could have
