"""`cmake --install` puts the package into the interpreter's site-packages under the prefix, and
it imports and plans from there, with the installed libtorrt (RPATH), not the build tree's."""
import os
import subprocess
import sys
import sysconfig

import pytest

from conftest import env_path

PROBE = r"""
import os, sys, numpy as np, torrt
pts = np.array(np.meshgrid(np.arange(0, 40.0, 0.5), np.arange(0, 40.0, 0.5), [0.0, 10.0])).reshape(3, -1).T
m = torrt.Map.from_points(pts, kind="full3d")
r = torrt.plan(m, (5, 5, 5), (35, 35, 5), step_size=2.0, safe_distance=1.2, max_time=600.0)
libs = sorted({l.split()[-1] for l in open("/proc/self/maps") if "libtorrt.so" in l})
print(torrt.__file__)
print(r.status)
print("\n".join(libs))
"""


def test_install_into_a_prefix_and_import_from_there(tmp_path):
    prefix = tmp_path / "prefix"
    build = env_path("TORRT_BINARY_DIR")
    p = subprocess.run([env_path("TORRT_CMAKE"), "--install", build, "--prefix", str(prefix)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    site = prefix / env_path("TORRT_PYTHON_INSTALL_DIR")
    for f in ("__init__.py", "__init__.pyi", "py.typed"):
        assert (site / "torrt" / f).is_file()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "LD_LIBRARY_PATH")}
    env["PYTHONPATH"] = str(site)
    p = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, env=env, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    module, status, *libs = p.stdout.split("\n")
    assert module.startswith(str(site / "torrt")), module
    assert status == "solved"
    libs = [l for l in libs if l]
    assert libs and all(l.startswith(str(prefix)) for l in libs), libs  # the installed libtorrt


def test_the_default_install_directory_is_on_the_interpreters_path():
    rel = env_path("TORRT_PYTHON_INSTALL_DIR")
    if os.path.isabs(rel):
        pytest.skip(f"TORRT_PYTHON_INSTALL_DIR is absolute ({rel}): nothing to check against a prefix")
    scheme = sysconfig.get_default_scheme()
    prefix = sysconfig.get_config_var("prefix")
    if scheme == "posix_local":  # Debian: pip and cmake installs go to /usr/local
        prefix = os.path.join(prefix, "local")
    assert os.path.join(prefix, rel) in sys.path
