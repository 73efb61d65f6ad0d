"""examples/plan_numpy_cloud.py runs and writes what it says."""
import os
import subprocess
import sys

import numpy as np

from conftest import env_path


def test_the_example_runs(tmp_path):
    script = os.path.join(env_path("TORRT_SOURCE_DIR"), "examples", "plan_numpy_cloud.py")
    p = subprocess.run([sys.executable, script, str(tmp_path)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "planned" in p.stdout and "flight completed" in p.stdout
    path = np.loadtxt(tmp_path / "path.csv", delimiter=",", skiprows=1)
    assert np.allclose(path[0], (10, 20, 10)) and np.allclose(path[-1], (50, 20, 10))
    rows = np.loadtxt(tmp_path / "trajectory.csv", delimiter=",", skiprows=1)
    assert rows.shape[1] == 12 and len(rows) > 100
