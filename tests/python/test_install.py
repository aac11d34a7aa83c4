"""`cmake --install` puts the package under the prefix (CASMF_PYTHON_INSTALL_DIR) where a fresh
interpreter imports it and integrates a step, away from the build tree."""

import os
import subprocess
import sys

import pytest

from conftest import BUILD, data


def test_installed_package_imports_and_runs(tmp_path):
    rel = os.environ.get("CASMF_PYTHON_INSTALL_DIR")
    if rel is None:
        pytest.skip("CASMF_PYTHON_INSTALL_DIR is set by ctest")
    prefix = tmp_path / "prefix"
    proc = subprocess.run(["cmake", "--install", BUILD, "--prefix", str(prefix)],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    site = prefix / rel
    assert (site / "casmf" / "__init__.py").exists()
    assert list((site / "casmf").glob("_casmf*.so"))
    code = (
        "import casmf, numpy as np\n"
        f"m = casmf.load_material({data('params', 'table1.json')!r})\n"
        "s = m.initial_state(p=2e5, si=0.0)\n"
        "r = casmf.integrate(m, s, np.array([0, 0, -1e-3, 0, 0, 0]), T_C=0.0)\n"
        "print(casmf.__file__, r.status, r.stress[2])\n")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                         cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    where, status, szz = run.stdout.split()
    assert where.startswith(str(site)) and float(szz) < -2e5
