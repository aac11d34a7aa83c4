"""Readers of the SPH outputs: profiles.csv, both layouts of probes.csv, summary.json.

data/sph/ holds the outputs of three short runs of today's `casmf sph` (see its README.md);
one more run of the built executable checks the readers on what the code writes now."""

import csv
import json
import os

import numpy as np
import pytest

import casmf
from conftest import FIXTURES, data, run_cli

SPH = os.path.join(FIXTURES, "sph")


def raw(file):
    with open(file, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def test_thermal_profiles_and_wide_probes():
    d = os.path.join(SPH, "thermal_conduction")
    prof = casmf.read_profiles(d)
    c = prof["centre"]
    assert c["time"].tolist() == [0.0, 1.0, 2.0]
    assert c["x"].shape == (100,) and c["T_C"].shape == (3, 100)
    header, rows = raw(os.path.join(d, "profiles.csv"))
    for i, r in enumerate(rows):  # every entry where the layout says it is
        k, j = divmod(i, 100)
        assert (c["time"][k], c["x"][j], c["y"][j], c["T_C"][k, j]) == tuple(
            float(v) for v in r[1:5])
    probes = casmf.read_probes(os.path.join(d, "probes.csv"))
    assert sorted(probes) == ["quarter", "three_quarter"]
    header, rows = raw(os.path.join(d, "probes.csv"))
    assert np.array_equal(probes["quarter"]["time"], [float(r[0]) for r in rows])
    assert np.array_equal(probes["three_quarter"]["T_C"], [float(r[2]) for r in rows])
    s = casmf.read_summary(d)
    assert isinstance(s, dict) and s == casmf.read_summary(os.path.join(d, "summary.json"))


def test_coupled_profiles_and_wide_probes_with_many_fields():
    d = os.path.join(SPH, "coupled_terzaghi")
    out = casmf.read_sph(d)
    c = out.profiles["centre"]
    header, rows = raw(os.path.join(d, "profiles.csv"))
    fields = header[4:]
    assert "pl_Pa" in fields and "q_Pa" in fields
    assert c["pl_Pa"].shape == (len(c["time"]), len(c["y"]))
    assert c["pl_Pa"][-1, 3] == float(rows[len(c["y"]) * (len(c["time"]) - 1) + 3][5])
    p = out.probes
    assert sorted(p) == ["bottom", "top"]
    ph, prow = raw(os.path.join(d, "probes.csv"))
    col = ph.index("bottom.uy_m")
    assert np.array_equal(p["bottom"]["uy_m"], [float(r[col]) for r in prow])
    assert set(p["top"]) == {"time"} | {h.split(".", 1)[1] for h in ph[1:] if h.startswith("top.")}
    assert out.summary is not None


def test_mechanical_long_probes():
    d = os.path.join(SPH, "mechanical_simple_shear")
    out = casmf.read_sph(d)
    assert out.profiles is None
    p = out.probes["centre"]
    header, rows = raw(os.path.join(d, "probes.csv"))
    assert header[:2] == ["t_s", "probe"]
    assert np.array_equal(p["t_s"], [float(r[0]) for r in rows]) and p["time"] is p["t_s"]
    # a file of an earlier run with bare names: read under the suffixed names
    assert np.array_equal(p["sxy_Pa"], [float(r[header.index("sxy")]) for r in rows])
    assert p["status"].dtype.kind == "U" and p["status"][0] == "elastic"
    assert isinstance(out.summary["time_s"], dict) and out.summary["particles"] == 324


def test_a_run_of_the_built_executable(tmp_path):
    """A mechanical scene cut to 1 ms (a few tenths of a second)."""
    proc = run_cli("sph", data("scenes", "simple_shear_s1.json"), "--out", tmp_path,
                   "--end", "0.001", "--dx", "0.02", "--threads", "1")
    assert proc.returncode == 0, proc.stderr
    out = casmf.read_sph(tmp_path)
    p = out.probes["centre"]
    assert p["time"][0] == 0.0 and p["time"][-1] == pytest.approx(0.001)
    assert np.all(np.isfinite(p["q_Pa"])) and p["q_Pa"][-1] > 0.0
    assert out.summary["steps"] > 0


def test_bad_files(tmp_path):
    f = tmp_path / "probes.csv"
    f.write_text("when,a.T_C\n0,1\n")
    with pytest.raises(casmf.InputError) as e:
        casmf.read_probes(f)
    assert str(e.value).startswith(f"{f}: header: expected 'time,<probe>.<field>,...'")
    f.write_text("time,a.T_C\n0,warm\n")
    with pytest.raises(casmf.InputError, match=r"row 2, column a.T_C: expected a number"):
        casmf.read_probes(f)
    g = tmp_path / "profiles.csv"
    g.write_text("profile,time,x,y,T_C\nc,0,0,0,1\nc,0,1,0,1\nc,1,0,0,2\n")
    with pytest.raises(casmf.InputError, match="profile c, time 1: expected the 2 points"):
        casmf.read_profiles(g)
    with pytest.raises(casmf.InputError, match="cannot be read"):
        casmf.read_summary(tmp_path / "nothing.json")
    (tmp_path / "summary.json").write_text("{bad")
    with pytest.raises(casmf.InputError, match="not valid JSON"):
        casmf.read_summary(tmp_path)
