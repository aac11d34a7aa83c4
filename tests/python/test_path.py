"""run_path against `casmf path`: the same rows, to the 12 significant digits path.csv holds,
from files and dicts, with a material changed in Python, and the same errors."""

import csv
import json
import os

import numpy as np
import pytest

import casmf
from conftest import cli_bad_input_message, data, run_cli

PATHS = ["fig5_path_a.json", "fig9_simple_shear_s1.json", "table2_drained_m5C.json",
         "fig6_path_b.json"]


def read_path_csv(file):
    with open(file, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def compare_with_csv(run, csv_file):
    """Every entry of path.csv against the numpy columns: integers and status equal, reals
    equal after the %.12g formatting path.csv uses (an error of one unit in the 12th digit
    fails). Returns the largest relative difference of the unrounded values."""
    header, rows = read_path_csv(csv_file)
    assert tuple(header) == casmf.PATH_COLUMNS
    worst = 0.0
    for c, name in enumerate(header):
        col = run[name]
        assert len(col) == len(rows), name
        text = [r[c] for r in rows]
        if name in ("stage", "step", "iters"):
            assert col.dtype.kind == "i" and [str(v) for v in col] == text, name
        elif name == "status":
            assert list(col) == text
        else:
            for v, t in zip(col, text):
                if t == "":
                    assert np.isnan(v), name  # u_exc outside undrained unfrozen stages
                    continue
                assert "%.12g" % v == t, (name, v, t)
                ref = float(t)
                if ref != 0.0:
                    worst = max(worst, abs(v - ref) / abs(ref))
    return worst


@pytest.mark.parametrize("name", PATHS)
def test_round_trip_against_casmf_path(tmp_path, name):
    f = data("paths", name)
    proc = run_cli("path", f, "--out", tmp_path / "cli", "--no-plots")
    assert proc.returncode == 0, proc.stderr
    r = casmf.run_path(f, out=tmp_path / "py")
    worst = compare_with_csv(r, tmp_path / "cli" / "path.csv")
    print(f"{name}: {len(r['step'])} rows, largest relative difference from path.csv's "
          f"12 digits {worst:.2e}")
    assert worst <= 5e-12  # the rounding of %.12g, nothing more
    # the files written by run_path(out=) are those of the command line, byte for byte
    assert (tmp_path / "py" / "path.csv").read_bytes() == (tmp_path / "cli" / "path.csv").read_bytes()
    s_cli = json.load(open(tmp_path / "cli" / "summary.json"))
    for k in ("stages", "failed", "increments", "newton_iterations", "sub_increments", "final"):
        assert r.summary[k] == s_cli[k], k
    assert r.failed == s_cli["failed"]


def test_dict_source_and_overrides(tmp_path):
    f = data("paths", "table2_drained_m5C.json")
    j = json.load(open(f))
    j["stages"][1]["increments"] = 200
    r = casmf.run_path(j, base_dir=os.path.dirname(f))
    pf = tmp_path / "p.json"
    j["material"] = data("params", "table2.json")
    pf.write_text(json.dumps(j))
    proc = run_cli("path", pf, "--out", tmp_path / "cli", "--no-plots")
    assert proc.returncode == 0, proc.stderr
    compare_with_csv(r, tmp_path / "cli" / "path.csv")
    # a relative material without base_dir resolves against the working folder: not found
    with pytest.raises(casmf.InputError) as e:
        casmf.run_path(json.load(open(f)), base_dir=tmp_path)
    assert e.value.key == "material" and "not found" in str(e.value)
    assert str(e.value).startswith(os.path.join(str(tmp_path), casmf.DICT_FILE_NAME))


def test_material_changed_in_python_takes_effect(tmp_path):
    f = data("paths", "table2_drained_m5C.json")
    m = casmf.load_material(data("params", "table2.json")).set("M", 1.3)
    r = casmf.run_path(f, material=m, increments=100)
    r0 = casmf.run_path(f, increments=100)
    assert r["q"][-1] < 0.95 * r0["q"][-1]  # a lower critical-state ratio: a weaker soil
    # the command line on a material file holding M = 1.3 gives the same rows
    (tmp_path / "m.json").write_text(json.dumps(m.to_dict()))
    j = json.load(open(f))
    j["material"] = "m.json"
    for st in j["stages"]:
        st["increments"] = 100
    (tmp_path / "p.json").write_text(json.dumps(j))
    proc = run_cli("path", tmp_path / "p.json", "--out", tmp_path / "cli", "--no-plots")
    assert proc.returncode == 0, proc.stderr
    compare_with_csv(r, tmp_path / "cli" / "path.csv")


def test_explicit_integrator_close_to_implicit():
    f = data("paths", "fig9_simple_shear_s1.json")
    a = casmf.run_path(f)
    b = casmf.run_path(f, integrator="explicit")
    assert np.array_equal(a["step"], b["step"])
    assert np.abs(a["q"] - b["q"]).max() / np.abs(a["q"]).max() < 1e-3
    assert not np.array_equal(a["q"], b["q"])


def test_unexpected_failure_raises_with_the_rows(tmp_path):
    f = data("paths", "fig6_path_b.json")
    j = json.load(open(f))
    for st in j["stages"]:
        st.pop("on_failure", None)
    pf = tmp_path / "p.json"
    j["material"] = os.path.join(os.path.dirname(f), j["material"])
    pf.write_text(json.dumps(j))
    proc = run_cli("path", pf, "--out", tmp_path / "cli", "--no-plots")
    assert proc.returncode == 1
    with pytest.raises(casmf.NumericalError) as e:
        casmf.run_path(pf)
    assert "failure (loss of controllability) in stage 5" in str(e.value)
    assert "not expected by the path file" in str(e.value)
    compare_with_csv(e.value.result, tmp_path / "cli" / "path.csv")
    r = casmf.run_path(pf, raise_on_failure=False)
    assert r.failed and r.failure_is_error and r["status"][-1] == "failed"


BAD = [
    ({"stages": [{"type": "isotropic", "increments": 10}]}, "p"),
    ({"stages": [{"type": "triaxial_drained", "axial_strain": 0.1}]}, "increments"),
    ({"stages": [{"type": "temperature", "to": -2.0, "increments": 10}]}, "to"),
    ({"initial": {"p": "100 kPa"}}, "p"),
    ({"stagez": []}, "stagez"),
]


@pytest.mark.parametrize("change,key", BAD)
def test_bad_path_files_raise_the_command_line_message(tmp_path, change, key):
    j = json.load(open(data("paths", "table2_drained_m5C.json")))
    j["material"] = data("params", "table2.json")
    j.update(change)
    pf = tmp_path / "bad.json"
    pf.write_text(json.dumps(j))
    proc = run_cli("path", pf, "--out", tmp_path / "out", "--no-plots")
    if proc.returncode == 0:
        pytest.fail(f"the command line accepted {change}")
    cli = cli_bad_input_message(proc, "path")
    with pytest.raises(casmf.InputError) as e:
        casmf.run_path(pf, out=tmp_path / "py")
    assert str(e.value) == cli
    assert e.value.file == str(pf)
    if key:
        assert key in e.value.key
    assert not (tmp_path / "py").exists() and not (tmp_path / "out").exists()
    # the same content as a dict names the dict's stand-in file instead
    with pytest.raises(casmf.InputError) as e2:
        casmf.run_path(j, base_dir=tmp_path)
    assert str(e2.value) == cli.replace(str(pf), str(tmp_path / casmf.DICT_FILE_NAME))


def test_bad_options():
    f = data("paths", "fig9_simple_shear_s1.json")
    with pytest.raises(ValueError, match="integrator"):
        casmf.run_path(f, integrator="rk4")
    with pytest.raises(TypeError):
        casmf.run_path(42)
