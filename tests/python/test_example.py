"""examples/fit_triaxial.py runs (--quick), fits Table 2 back from its synthetic data, agrees
with run_path on the calibrated material, and draws its PNG."""

import os
import re
import subprocess
import sys

from conftest import BUILD, ROOT


def test_fit_triaxial_example(tmp_path):
    env = {**os.environ, "PYTHONPATH": os.path.join(BUILD, "python")}
    proc = subprocess.run([sys.executable, os.path.join(ROOT, "examples", "fit_triaxial.py"),
                           "--quick", "--out", str(tmp_path)], capture_output=True, text=True,
                          env=env)
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout
    fitted = {k: float(v) for k, v in re.findall(r"^(M|kt|R0)\s+= (\S+)", out, re.M)}
    # Table 2: M 1.5, kt 0.125, R0 50; the data carry 2 % noise
    assert abs(fitted["M"] / 1.5 - 1) < 0.01 and abs(fitted["kt"] / 0.125 - 1) < 0.05
    assert abs(fitted["R0"] / 50 - 1) < 0.1
    assert re.search(r"relative difference 0\.0e\+00", out), out
    png = tmp_path / "fit_triaxial.png"
    assert png.exists() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (tmp_path / "calibrate" / "summary.json").exists()
