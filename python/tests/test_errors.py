"""Every error class, with the command line's one-line message; bad input never crashes the
interpreter."""
import re
import subprocess

import numpy as np
import pytest

import torrt
from conftest import BOX_GOAL, BOX_START, NO_CLOCK, env_path


def cli_error(args, code):
    """torrt_plan's one-line error for the same input (and its exit code)."""
    p = subprocess.run([env_path("TORRT_PLAN"), "--quiet", "--out", "/nonexistent/never-written"] + args,
                       capture_output=True, text=True)
    assert p.returncode == code, p.stderr
    line = p.stderr.strip()
    assert "\n" not in line and line.startswith("torrt_plan: error: ")
    return line[len("torrt_plan: error: "):]


def py_name(cli_message):
    """The CLI names the flag (--start), Python the keyword (start)."""
    m = re.match(r"--([a-z-]+)(.*)", cli_message, re.S)
    return m.group(1).replace("-", "_") + m.group(2) if m else cli_message


def test_the_hierarchy():
    for cls in (torrt.InvalidArgument, torrt.IoError, torrt.MapError, torrt.MapUnusable, torrt.InternalError):
        assert issubclass(cls, torrt.Error)
    assert issubclass(torrt.Error, RuntimeError)
    assert issubclass(torrt.InvalidArgument, ValueError)
    assert issubclass(torrt.IoError, OSError)
    assert issubclass(torrt.MapUnusable, torrt.MapError)
    assert torrt.InvalidArgument.__module__ == "torrt"


def test_missing_file_is_an_io_error_with_the_cli_message():
    with pytest.raises(torrt.IoError) as e:
        torrt.load_map("/nonexistent/site.ply")
    assert str(e.value) == cli_error(["--map", "/nonexistent/site.ply", "--start", "1,1,1", "--goal", "2,2,2"], 3)
    assert isinstance(e.value, OSError)


def test_malformed_file_is_an_io_error_with_the_cli_message(tmp_path):
    f = tmp_path / "bad.ply"
    f.write_text("ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nend_header\n1\n")
    with pytest.raises(torrt.IoError) as e:
        torrt.load_map(str(f))
    assert str(e.value) == cli_error(["--map", str(f), "--start", "1,1,1", "--goal", "2,2,2"], 3)
    g = tmp_path / "cut.xyz"
    g.write_text("1 2 3\n4 5\n")
    with pytest.raises(torrt.IoError, match="cut.xyz"):
        torrt.load_map(str(g))


def test_no_usable_point_is_a_map_error():
    with pytest.raises(torrt.MapError):
        torrt.Map.from_points(np.full((10, 3), np.nan))
    with pytest.raises(torrt.MapError):
        torrt.Map.from_points(np.zeros((0, 3)))


def test_a_too_sparse_map_is_map_unusable(campus, preset1):
    start, goal = preset1
    assert not campus.analyze(min_density=1000).ok  # analyze() reports it
    with pytest.raises(torrt.MapUnusable) as e:
        torrt.plan(campus, start, goal, min_density=1000)
    assert str(e.value) == cli_error(["--start", "230,120,45", "--goal", "150,30,15", "--min-density", "1000"], 5)


def test_a_start_inside_a_structure_is_an_invalid_argument_with_why(campus, preset1):
    _, goal = preset1
    with pytest.raises(torrt.InvalidArgument) as e:
        torrt.plan(campus, (100, 100, 10), goal)
    assert "under the sampled surface" in str(e.value)
    assert str(e.value) == py_name(cli_error(["--start", "100,100,10", "--goal", "150,30,15"], 2))
    with pytest.raises(ValueError, match="^goal"):
        torrt.plan(campus, goal, (100, 100, 10))
    with pytest.raises(torrt.InvalidArgument, match="outside the C-space"):
        torrt.plan(campus, (-50, 0, 10), goal)


@pytest.mark.parametrize("kw,flags", [
    (dict(goal_bias=2.0), ["--goal-bias", "2"]),
    (dict(safe_ratio=0.9), ["--safe-ratio", "0.9"]),
    (dict(max_time=-1.0), ["--max-time", "-1"]),
    (dict(free_space_tries=5000), ["--free-space-tries", "5000"]),
])
def test_bad_plan_options_have_the_cli_message(campus, preset1, kw, flags):
    start, goal = preset1
    with pytest.raises(torrt.InvalidArgument) as e:
        torrt.plan(campus, start, goal, **kw)
    assert str(e.value) == py_name(cli_error(["--start", "230,120,45", "--goal", "150,30,15"] + flags, 2))


def test_bad_smoothing_options(campus, preset1):
    start, goal = preset1
    r = torrt.plan(campus, start, goal, max_time=NO_CLOCK)
    with pytest.raises(torrt.InvalidArgument) as e:
        torrt.smooth(campus, r, smoother="foo")
    assert str(e.value) == py_name(cli_error(["--start", "230,120,45", "--goal", "150,30,15", "--smoother", "foo"], 2))
    with pytest.raises(torrt.InvalidArgument, match="max_speed"):
        torrt.smooth(campus, r, max_speed=500.0)
    with pytest.raises(torrt.InvalidArgument, match="given with a plan"):
        torrt.smooth(campus, r, safe_distance=2.0)
    with pytest.raises(torrt.InvalidArgument, match="at least 2"):
        torrt.smooth(campus, r.path[:1])
    with pytest.raises(torrt.InvalidArgument, match="another map"):
        torrt.smooth(torrt.campus(), r)


@pytest.mark.parametrize("bad", [(np.nan, 20, 10), (np.inf, 20, 10), (1, 2), "abc", None, [[1, 2, 3]]])
def test_bad_coordinates_raise_instead_of_crashing(box_map, bad):
    with pytest.raises(torrt.InvalidArgument, match="^start"):
        torrt.plan(box_map, bad, BOX_GOAL)


def test_other_bad_input(box_map, tmp_path):
    with pytest.raises(torrt.InvalidArgument, match="same point"):
        torrt.plan(box_map, BOX_START, BOX_START)
    with pytest.raises(torrt.InvalidArgument, match="kind"):
        torrt.Map.from_points(np.zeros((4, 3)), kind="indoor")
    with pytest.raises(torrt.InvalidArgument, match="points"):
        torrt.Map.from_points(np.zeros((4, 2)))
    with pytest.raises(torrt.InvalidArgument, match="step_size"):
        torrt.plan(box_map, BOX_START, BOX_GOAL, step_size=1e6)
    with pytest.raises(torrt.InvalidArgument, match="path"):
        torrt.smooth(box_map, np.array([[0.0, 0, 0], [np.nan, 1, 1]]), step_size=2.0, safe_distance=1.2)
    with pytest.raises(torrt.InvalidArgument, match="wind"):
        torrt.fly(np.zeros((3, 12)), wind=(1, 2))
    rows = np.zeros((3, 12))  # times not increasing
    with pytest.raises(torrt.InvalidArgument):
        torrt.fly(rows)
    with pytest.raises(torrt.InvalidArgument, match="trajectory"):
        torrt.fly(np.zeros((3, 5)))
    for bad in (-1, 1.5, "7", 2 ** 64):
        with pytest.raises(torrt.InvalidArgument, match="^seed"):
            torrt.plan(box_map, BOX_START, BOX_GOAL, seed=bad)
    with pytest.raises(torrt.InvalidArgument, match="^max_iterations"):
        torrt.plan(box_map, BOX_START, BOX_GOAL, max_iterations=-5)
    with pytest.raises(torrt.InvalidArgument, match="^seed"):
        box_map.analyze(seed=-1)
    assert torrt.plan(box_map, BOX_START, BOX_GOAL, step_size=2.0, safe_distance=1.2, seed=2 ** 64 - 1, max_time=NO_CLOCK).seed == 2 ** 64 - 1
    with pytest.raises(TypeError):
        torrt.plan(box_map, BOX_START, BOX_GOAL, 0.1)  # options are keywords only
    with pytest.raises(TypeError):
        torrt.plan(box_map, BOX_START, BOX_GOAL, no_such_option=1)


def test_flight_check_needs_a_trajectory_smoothed_from_a_plan(box_map):
    r = torrt.plan(box_map, BOX_START, BOX_GOAL, step_size=2.0, safe_distance=1.2, max_time=NO_CLOCK)
    from_array = torrt.smooth(box_map, r.path, step_size=2.0, safe_distance=1.2)
    with pytest.raises(torrt.InvalidArgument, match="PlanResult"):
        torrt.flight_check(from_array, wind_envelope=5.0)
    t = torrt.smooth(box_map, r)
    with pytest.raises(torrt.InvalidArgument, match="envelope_directions"):
        torrt.flight_check(t, wind_envelope=5.0, envelope_directions=0)
    with pytest.raises(torrt.InvalidArgument):
        torrt.flight_check(t, wind_envelope=-1.0)
