"""calibrate from Python against `casmf calibrate` on the same config: the same fitted values,
a usable calibrated material, and the command line's error messages."""

import json

import numpy as np
import pytest

import casmf
from conftest import cli_bad_input_message, data, run_cli


def small_config():
    """The synthetic Table 2 demonstration cut down: M and R0 free (started 30 % off), the
    -5 degC test fitted, -2 degC predicted, 40 increments per stage."""
    j = json.load(open(data("calibration", "table2_synthetic.json")))
    j["material"] = data("params", "table2.json")
    j["parameters"] = [p for p in j["parameters"] if p["name"] in ("M", "R0")]
    exps = {e["name"]: e for e in j["experiments"]}
    j["experiments"] = [exps["-5 degC"], exps["-2 degC"]]
    j["experiments"][0]["role"] = "fit"
    j["experiments"][1]["role"] = "predict"
    for e in j["experiments"]:
        e["data"] = data("triaxial", "synthetic_table2", e["data"].rsplit("/", 1)[1])
    j["solver"] = {"increments": 40, "threads": 1, "max_iterations": 30}
    return j


def test_calibrate_matches_the_command_line(tmp_path):
    j = small_config()
    cf = tmp_path / "config.json"
    cf.write_text(json.dumps(j))
    proc = run_cli("calibrate", cf, "--out", tmp_path / "cli", "--no-plots", "--quiet")
    assert proc.returncode == 0, proc.stderr
    cli = json.load(open(tmp_path / "cli" / "summary.json"))
    r = casmf.calibrate(j, out=tmp_path / "py", base_dir=tmp_path)
    assert r.usable and r.names == ["M", "R0"]
    fitted = {p["name"]: p["fitted"] for p in cli["parameters"]}
    for name, x in zip(r.names, r.x):
        assert x == pytest.approx(fitted[name], rel=1e-12), name
    # the fit finds Table 2 again (M = 1.5, R0 = 50) within the 2 % noise of the data
    print(f"fitted M = {r.fitted['M']:.6g} (Table 2: 1.5), R0 = {r.fitted['R0']:.6g} (50); "
          f"cost {r.cost:.3e}, {r.iterations} iterations, {r.evaluations} evaluations, "
          f"{r.seconds:.2f} s")
    assert abs(r.fitted["M"] / 1.5 - 1) < 0.02 and abs(r.fitted["R0"] / 50 - 1) < 0.2
    assert r.correlation.shape == (2, 2) and np.allclose(np.diag(r.correlation), 1.0)
    assert np.all(r.standard_error > 0)
    fit, pred = r.experiments
    assert (fit.role, pred.role) == ("fit", "predict") and fit.model_ok and pred.model_ok
    assert len(fit.measured["ea"]) == len(fit.model_at_measured["q"]) > 10
    assert fit.rmse_q_rel < 0.05
    cli_exp = {e["name"]: e for e in cli["experiments"]}
    assert fit.rmse_q_rel == pytest.approx(cli_exp["-5 degC"]["rmse_q_rel"], rel=1e-12)
    # the outputs written through Python are those of the command line
    for f in ("fit.csv", "model_curves.csv", "calibrated.json"):
        assert (tmp_path / "py" / f).read_text().replace(str(tmp_path / "py"), "") == (
            tmp_path / "cli" / f).read_text().replace(str(tmp_path / "cli"), "").replace(
            str(cf), str(tmp_path / casmf.DICT_FILE_NAME)), f
    # the calibrated material is a material
    m = casmf.Material(r.material)
    assert m["M"] == r.fitted["M"] and m["R0"] == r.fitted["R0"]


def test_bad_config_raises_the_command_line_message(tmp_path):
    j = small_config()
    j["experiments"][0]["data"] = str(tmp_path / "missing.csv")
    j["parameters"][0]["lower"] = 3.0  # above its upper bound
    cf = tmp_path / "config.json"
    cf.write_text(json.dumps(j))
    cli = cli_bad_input_message(run_cli("calibrate", cf, "--out", tmp_path / "o"), "calibrate")
    with pytest.raises(casmf.InputError) as e:
        casmf.calibrate(cf)
    assert str(e.value) == cli and e.value.file == str(cf)
    assert "parameters[0]" in e.value.key
