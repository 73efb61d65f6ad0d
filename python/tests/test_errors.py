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


@pytest.mark.parametrize("bad", [
    np.ones((4, 3), dtype=bool),
    np.ones((4, 3), dtype=complex),
    np.array([[1.0, 2.0, 3.0]] * 4, dtype=object),
    np.array([["1", "2", "3"]] * 4),
    np.ones((4, 3), dtype="datetime64[s]"),
    [[True, False, True]] * 4,
], ids=["bool", "complex", "object", "str", "datetime", "bool-list"])
def test_from_points_refuses_arrays_that_are_not_real_numbers(bad):
    # numpy would cast every one of these to float64 without a word (complex loses its
    # imaginary part): refused, naming the dtype.
    dtype = str(np.asarray(bad).dtype)
    with pytest.raises(torrt.InvalidArgument, match=r"^points: dtype " + re.escape(dtype) + " is not a real number type"):
        torrt.Map.from_points(bad)


@pytest.mark.parametrize("dtype", [np.int32, np.uint16, np.int64, np.float16, np.float32, np.float64])
def test_from_points_takes_integer_and_floating_arrays(dtype):
    pts = np.array([[1, 2, 3], [4, 5, 6], [7, 8, 9], [10, 11, 12]], dtype=dtype)
    m = torrt.Map.from_points(pts, keep_duplicates=True)
    assert m.size == 4
    assert np.array_equal(np.sort(m.points, axis=0), pts.astype(np.float64))
    assert torrt.Map.from_points([[1, 2, 3], [4, 5, 6]]).size == 2  # a list of ints


def test_sample_rates_too_low_for_the_start_and_end_rows_are_refused(box_map):
    r = torrt.plan(box_map, BOX_START, BOX_GOAL, step_size=2.0, safe_distance=1.2, max_time=NO_CLOCK)
    traj = torrt.smooth(box_map, r)
    T = traj.duration_s
    assert T > 0
    for rate in (1e-9, 0.5e-3 / T):  # below 1e-3 / T Trajectory.sample merges the start row into the end
        for call in (traj.sample, traj.trajectory_csv):
            with pytest.raises(torrt.InvalidArgument) as e:
                call(rate_hz=rate)
            msg = str(e.value)
            assert msg.startswith("rate_hz: ") and "fewer than 2 rows" in msg, msg
            assert "over the trajectory's duration of %r s" % T in msg, msg
    # 1 / duration, as the message advises, gives the start and the end rows.
    rows = traj.sample(rate_hz=1.0 / T)
    assert rows.shape[0] >= 2 and rows[0, 0] == 0.0 and rows[-1, 0] == T
    assert len(traj.trajectory_csv(rate_hz=1.0 / T).splitlines()) == rows.shape[0] + 1  # the header
    for bad in (0.0, -1.0, float("inf"), float("nan"), 2e4):
        with pytest.raises(torrt.InvalidArgument, match=r"^rate_hz: must be in \(0, 10000\], got (-?inf|nan|-?[0-9.e+]+)$"):
            traj.sample(rate_hz=bad)


@pytest.mark.parametrize("bad", [-1, 0, 2 ** 64])
def test_max_iterations_message_states_the_range_it_accepts(box_map, bad):
    with pytest.raises(torrt.InvalidArgument) as e:
        torrt.plan(box_map, BOX_START, BOX_GOAL, max_iterations=bad)
    assert str(e.value) == "max_iterations: '%d' must be in [1, 2^64)" % bad


def test_max_iterations_one_is_accepted(box_map):
    # The lower end of the range the message states runs (a budget of one iteration).
    r = torrt.plan(box_map, BOX_START, BOX_GOAL, step_size=2.0, safe_distance=1.2, max_iterations=1, max_time=NO_CLOCK)
    assert r.iterations <= 1


@pytest.mark.parametrize("bad,text", [(float("inf"), "inf"), (float("-inf"), "-inf"), (float("nan"), "nan")])
def test_a_non_finite_max_time_says_it_must_be_finite(box_map, bad, text):
    with pytest.raises(torrt.InvalidArgument) as e:
        torrt.plan(box_map, BOX_START, BOX_GOAL, max_time=bad)
    assert str(e.value) == "max_time: '%s' must be a finite number > 0 [s]" % text


@pytest.mark.parametrize("bad,text", [(float("inf"), "inf"), (float("nan"), "nan"), (0.0, "0"), (-2.0, "-2")])
def test_fly_battery_must_be_a_finite_positive_number(bad, text):
    rows = np.zeros((2, 12))
    rows[1, 0] = 1.0
    with pytest.raises(torrt.InvalidArgument) as e:
        torrt.fly(rows, battery_wh=bad)
    assert str(e.value) == "battery_wh: '%s' must be a finite number > 0 [Wh]" % text
