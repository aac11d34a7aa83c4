"""Material files from Python: load, inspect, change a parameter, validation errors with the
command line's messages."""

import json
import os

import numpy as np
import pytest

import casmf
from conftest import cli_bad_input_message, data, run_cli


def test_load_and_inspect(table2):
    raw = json.load(open(data("params", "table2.json")))
    assert table2.file == data("params", "table2.json")
    assert table2.name == raw["name"]
    assert table2["M"] == raw["M"] == 1.5
    assert table2["sfcc.ga"] == raw["sfcc"]["ga"]
    assert table2["initial_state.p0"] == 7.55e6
    assert table2.to_dict() == raw
    p = table2.parameters()
    assert p["kappa"] == 0.02 and p["sfcc.gn"] == 0.75 and "subloading" not in p
    assert "sfcc.gc" in table2.keys() and "flow_rule" in table2.keys()
    assert "sfcc.nope" not in table2
    with pytest.raises(KeyError, match="nope"):
        table2["nope"]


def test_relations(table2):
    # Clausius-Clapeyron: si = -rho_i Lf ln(T / Tf) (docs/casmf-model.md), Tf = 0 degC here
    T = casmf.ZERO_CELSIUS - 5.0
    si = table2.suction(T)
    assert si == pytest.approx(-917 * 3.34e5 * np.log(T / casmf.ZERO_CELSIUS), rel=1e-12)
    assert table2.temperature(si) == pytest.approx(T, abs=1e-10)
    # van Genuchten, Simax = 1: Sr = [1 + (ga si)^gn]^(-gc)
    sr = (1.0 + (3.33e-6 * si) ** 0.75) ** -0.85
    assert table2.saturation(si) == pytest.approx(sr, rel=1e-12)


def test_change_parameter_validated(table2):
    m = table2.copy()
    m.set("M", 1.2)
    assert m["M"] == 1.2 and table2["M"] == 1.5
    m2 = m.with_values({"sfcc.ga": 1e-6, "kt": 0.2})
    assert (m2["sfcc.ga"], m2["kt"], m["kt"]) == (1e-6, 0.2, 0.125)
    assert m2.file.endswith("table2.json with changes from Python")
    with pytest.raises(casmf.InputError) as e:
        m.set("nu", 0.6)
    assert e.value.key == "nu" and "0.5" in str(e.value)
    assert str(e.value).startswith(table2.file + " with changes from Python: nu: ")
    assert m["nu"] == 0.31  # unchanged after a refused change
    with pytest.raises(casmf.InputError) as e:
        m.set("kappa", 0.3)  # the rule lambda0 > kappa is reported under lambda0
    assert e.value.key == "lambda0" and "kappa" in str(e.value)
    assert m["kappa"] == 0.02
    with pytest.raises(casmf.InputError, match="Mx"):
        m.set("Mx", 1.0)  # unknown key


def _bad_material_file(tmp_path, changes):
    j = json.load(open(data("params", "table2.json")))
    j.update(changes)
    mat = tmp_path / "bad.json"
    mat.write_text(json.dumps(j))
    path = json.load(open(data("paths", "table2_drained_m5C.json")))
    path["material"] = "bad.json"
    pf = tmp_path / "path.json"
    pf.write_text(json.dumps(path))
    return mat, pf


@pytest.mark.parametrize("changes,key,unit", [({"M": -1.0}, "M", None),
                                              ({"Pr": "big"}, "Pr", "Pa"),
                                              ({"Tf": 0.0}, "Tf", "_C")])
def test_bad_material_messages_match_the_command_line(tmp_path, changes, key, unit):
    mat, pf = _bad_material_file(tmp_path, changes)
    with pytest.raises(casmf.InputError) as e:
        casmf.load_material(mat)
    msg = str(e.value)
    assert msg.startswith(str(mat) + ": " + key)
    assert e.value.file == str(mat) and e.value.key == key
    if unit:
        assert unit in msg
    # `casmf path` on a path file using that material says the same inside its message
    cli = cli_bad_input_message(run_cli("path", pf, "--out", tmp_path / "out"), "path")
    assert cli == f"{pf}: material: material does not validate: {msg}"
    with pytest.raises(casmf.InputError) as e2:
        casmf.run_path(pf)
    assert str(e2.value) == cli
    assert not (tmp_path / "out").exists()


def test_dict_material_and_missing_file(tmp_path):
    j = json.load(open(data("params", "table1.json")))
    m = casmf.Material(j)
    assert m.file == casmf.DICT_FILE_NAME and m["M"] == 0.75
    j["nu"] = 0.7
    with pytest.raises(casmf.InputError) as e:
        casmf.Material(j, file="mine")
    assert str(e.value).startswith("mine: nu: ") and "0.5" in str(e.value)
    missing = tmp_path / "none.json"
    with pytest.raises(casmf.InputError) as e:
        casmf.load_material(missing)
    assert str(missing) in str(e.value)
