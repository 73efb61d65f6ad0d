"""Same seed and options, same bytes: twice in Python, and Python against the torrt_plan binary
on the same map (path.csv and trajectory.csv compared byte for byte)."""
import os
import subprocess

import numpy as np
import pytest

import torrt
from conftest import BOX_GOAL, BOX_START, NO_CLOCK, env_path


def path_csv(waypoints):
    """path.csv as torrt_plan writes it."""
    return "x_m,y_m,z_m\n" + "".join("%.4f,%.4f,%.4f\n" % tuple(p) for p in waypoints)


def trajectory_csv(traj, rows):
    """trajectory.csv as torrt_plan writes it: '%.6f', |v| < 5e-7 written as 0."""
    def num(v):
        return "%.6f" % (0.0 if abs(v) < 5e-7 else v)
    return ",".join(traj.columns) + "\n" + "".join(",".join(num(v) for v in row) + "\n" for row in rows)


def run_torrt_plan(out_dir, args):
    cmd = [env_path("TORRT_PLAN"), "--quiet", "--max-time", str(NO_CLOCK), "--out", str(out_dir)] + args
    p = subprocess.run(cmd, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    with open(os.path.join(out_dir, "path.csv")) as f:
        path = f.read()
    with open(os.path.join(out_dir, "trajectory.csv")) as f:
        traj = f.read()
    return path, traj


def test_same_seed_same_results(campus, preset1):
    start, goal = preset1
    a = torrt.plan(campus, start, goal, seed=7, max_time=NO_CLOCK)
    b = torrt.plan(campus, start, goal, seed=7, max_time=NO_CLOCK)
    assert np.array_equal(a.path, b.path) and a.iterations == b.iterations
    ta, tb = torrt.smooth(campus, a), torrt.smooth(campus, b)
    assert np.array_equal(ta.waypoints, tb.waypoints)
    assert np.array_equal(ta.sample(), tb.sample())
    others = [torrt.plan(campus, start, goal, seed=s, max_time=NO_CLOCK).path for s in (8, 9)]
    assert any(p.shape != a.path.shape or not np.array_equal(p, a.path) for p in others)


def test_campus_matches_torrt_plan(tmp_path, campus, preset1):
    start, goal = preset1
    cli_path, cli_traj = run_torrt_plan(tmp_path, ["--start", "%r,%r,%r" % tuple(start),
                                                   "--goal", "%r,%r,%r" % tuple(goal), "--seed", "3"])
    r = torrt.plan(campus, start, goal, seed=3, max_time=NO_CLOCK)
    traj = torrt.smooth(campus, r)
    assert path_csv(traj.waypoints) == cli_path
    assert trajectory_csv(traj, traj.sample()) == cli_traj
    assert len(cli_traj.splitlines()) > 100
    # the writers the module offers give the same text
    assert traj.path_csv() == cli_path and traj.trajectory_csv() == cli_traj


def test_map_file_matches_torrt_plan_with_options(tmp_path, box_points):
    f = tmp_path / "box.xyz"
    np.savetxt(f, box_points, fmt="%.17g")
    opts = dict(step_size=2.0, safe_distance=1.2, seed=5, goal_bias=0.2, bidirectional=True, random_steps=4)
    flags = ["--step-size", "2", "--safe-dist", "1.2", "--seed", "5", "--goal-bias", "0.2", "--bidirectional",
             "--random-steps", "4", "--smoother", "bspline", "--max-speed", "3", "--max-accel", "2",
             "--sample-rate", "50", "--yaw", "fixed", "--fixed-yaw", "0.5"]
    cli_path, cli_traj = run_torrt_plan(tmp_path / "out", ["--map", str(f), "--map-kind", "full3d",
                                                           "--start", "10,20,10", "--goal", "50,20,10"] + flags)
    m = torrt.load_map(str(f), kind="full3d")
    r = torrt.plan(m, BOX_START, BOX_GOAL, **opts)
    traj = torrt.smooth(m, r, smoother="bspline", max_speed=3.0, max_accel=2.0, sample_rate=50.0, yaw="fixed",
                        fixed_yaw=0.5)
    assert path_csv(traj.waypoints) == cli_path
    assert trajectory_csv(traj, traj.sample()) == cli_traj
    assert traj.path_csv() == cli_path and traj.trajectory_csv() == cli_traj
    # the same cloud handed over as an array plans the same
    a = torrt.Map.from_points(box_points, kind="full3d")
    assert np.array_equal(torrt.plan(a, BOX_START, BOX_GOAL, **opts).path, r.path)


def test_flight_check_matches_torrt_plan_wind_envelope(tmp_path, box_points):
    import json
    f = tmp_path / "box.xyz"
    np.savetxt(f, box_points, fmt="%.17g")
    out = tmp_path / "out"
    cli_path, cli_traj = run_torrt_plan(out, [
        "--map", str(f), "--map-kind", "full3d", "--start", "10,20,10", "--goal", "50,20,10", "--step-size", "2",
        "--safe-dist", "1.2", "--seed", "5", "--smoother", "shortcut", "--wind-envelope", "8",
        "--envelope-directions", "4"])
    with open(out / "plan.json") as fh:
        cli = json.load(fh)["flight_check"]
    m = torrt.load_map(str(f), kind="full3d")
    r = torrt.plan(m, BOX_START, BOX_GOAL, step_size=2.0, safe_distance=1.2, seed=5, max_time=NO_CLOCK)
    first = torrt.smooth(m, r, smoother="shortcut")
    fc = torrt.flight_check(first, wind_envelope=8.0, envelope_directions=4)
    assert fc.status == cli["status"] == "passed" and fc.passed
    assert fc.margin_m == cli["margin_m"] > 0  # this case re-plans with a margin
    assert len(fc.rounds) == len(cli["rounds"]) >= 2
    assert fc.rounds[-1]["worst_clearance_m"] >= 1.2
    # the returned path and trajectory are torrt_plan's files, and are certified
    assert fc.trajectory.path_csv() == cli_path and fc.trajectory.trajectory_csv() == cli_traj
    assert not np.array_equal(fc.trajectory.waypoints, first.waypoints)
    assert fc.trajectory.certified and fc.plan.solved and fc.plan.min_clearance_m >= 1.2
    # each flight's clearance is what torrt_plan measured
    for a, b in zip(fc.rounds, cli["rounds"]):
        assert [x["min_clearance_m"] for x in a["flights"]] == [x["min_clearance_m"] for x in b["flights"]]
