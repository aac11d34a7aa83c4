"""Shared fixtures of the Python module's tests: where the data, the build and the casmf
executable are (ctest sets CASMF_DATA_DIR, CASMF_BUILD_DIR, CASMF_BIN and PYTHONPATH; run by
hand from the repository, the defaults find build/)."""

import os
import subprocess
import sys

import pytest

sys.dont_write_bytecode = True
ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DATA = os.environ.get("CASMF_DATA_DIR", os.path.join(ROOT, "data"))
BUILD = os.environ.get("CASMF_BUILD_DIR", os.path.join(ROOT, "build"))
BIN = os.environ.get("CASMF_BIN", os.path.join(BUILD, "bin", "casmf"))
FIXTURES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
if os.path.join(BUILD, "python") not in sys.path:
    sys.path.insert(0, os.path.join(BUILD, "python"))


def data(*parts):
    return os.path.join(DATA, *parts)


def run_cli(*args, cwd=None):
    """Runs build/bin/casmf; returns the CompletedProcess (text)."""
    return subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, cwd=cwd,
                          env={**os.environ, "OMP_NUM_THREADS": "1"})


def cli_bad_input_message(proc, command):
    """The message after "casmf COMMAND: bad input: " on stderr (exit code 3 checked)."""
    assert proc.returncode == 3, (proc.returncode, proc.stderr)
    prefix = f"casmf {command}: bad input: "
    line = proc.stderr.strip().splitlines()[0]
    assert line.startswith(prefix), proc.stderr
    return line[len(prefix):]


@pytest.fixture(scope="session")
def table2():
    import casmf
    return casmf.load_material(data("params", "table2.json"))
