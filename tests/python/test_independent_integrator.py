"""The C++ library (through `casmf path`) against an independent pure-Python integrator of the
CASM-F rate equations written from docs/casmf-model.md alone (tests/python/independent/).

What, how and the measured numbers: docs/independent-check.md. The C++ binary comes from
CASMF_BIN (ctest sets it) or build/bin/casmf.
"""

import json
import math
import os
import sys

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "independent"))

from casmf_path import MUTANTS, run_path  # noqa: E402
from compare import PATHS, casmf_binary, differences, run_cpp  # noqa: E402

# Largest allowed difference per quantity (normalisation in compare.differences). Four to ten
# times the largest difference measured over the paths, which is mostly the C++ discretisation
# (it shrinks when the C++ is refined; docs/independent-check.md).
# s0 is looser: libcasmf's path driver keeps s0 from the half steps (first order), measured up
# to 3.5e-4 and closing with refinement.
TOL = {"stress": 1e-5, "ev": 2e-5, "e": 4e-5, "p0": 2e-5, "s0": 1e-3, "R": 2e-5, "eq_p": 1e-5}
RTOL = 1e-8  # the Python integrator's relative tolerance (its error: below 1e-6, measured)

PATH_NAMES = ["iso_freeze", "drained_unfrozen", "drained_frozen", "undrained_unfrozen",
              "undrained_frozen", "thaw_deviatoric", "thaw_clay", "drained_associated",
              "undrained_reference", "iso_freeze_literal", "oedometric_unfrozen",
              "simple_shear_s1", "simple_shear_s3", "drained_frozen_si"]

# For each deliberate mistake, a path on which it matters.
MUTANT_PATHS = {"no_Ki": "undrained_frozen", "lambda0_s0": "drained_frozen",
                "patm0": "drained_unfrozen", "p0_no_Sr": "iso_freeze",
                "R_q_only": "undrained_unfrozen", "no_thermal": "thaw_clay",
                "literal": "thaw_deviatoric", "voigt_weight": "simple_shear_s1"}


@pytest.fixture(scope="module")
def cpp_out(tmp_path_factory):
    return tmp_path_factory.mktemp("casmf_path")


@pytest.fixture(scope="module")
def binary():
    b = casmf_binary()
    if b is None:
        pytest.skip("no casmf binary: set CASMF_BIN or build build/bin/casmf")
    return b


@pytest.fixture(scope="module")
def cpp_rows(binary, cpp_out):
    out = cpp_out
    cache = {}

    def get(name):
        if name not in cache:
            cache[name] = run_cpp(binary, os.path.join(PATHS, name + ".json"),
                                  str(out / name))
        return cache[name]

    return get


def _report(name, d):
    return "%s: " % name + ", ".join("%s %.2e (tol %.0e)" % (k, d[k], TOL[k]) for k in TOL)


@pytest.mark.parametrize("name", PATH_NAMES)
def test_matches_cpp(name, cpp_rows):
    cpp = cpp_rows(name)
    assert all(r["status"] != "failed" for r in cpp), "the C++ path failed"
    mine = run_path(os.path.join(PATHS, name + ".json"), rtol=RTOL)
    d = differences(mine, cpp)
    print(_report(name, d))
    for k, tol in TOL.items():
        assert not math.isnan(d[k]), "%s: NaN in %s" % (name, k)
        assert d[k] <= tol, _report(name, d)


def test_python_integrator_converged():
    """Tightening the Python tolerance 100x changes the path by much less than TOL."""
    f = os.path.join(PATHS, "thaw_deviatoric.json")
    coarse, fine = run_path(f, rtol=RTOL), run_path(f, rtol=RTOL * 1e-2)
    d = differences(coarse, fine)
    print(_report("rtol %g vs %g" % (RTOL, RTOL * 1e-2), d))
    for k, tol in TOL.items():
        assert d[k] <= 0.1 * tol, _report("self-convergence", d)


def test_python_integrator_order():
    """The rate form integrated by fixed-step RK4: halving the step shrinks the change by at
    least 2^3 (measured 18, order 4.2) on a path without the onset of freezing."""
    f = os.path.join(PATHS, "undrained_unfrozen.json")
    r1, r2, r4 = (run_path(f, method="rk4", substeps=s, increments=60) for s in (1, 2, 4))
    d12, d24 = differences(r1, r2)["stress"], differences(r2, r4)["stress"]
    print("RK4 stress change: 1->2 substeps %.2e, 2->4 substeps %.2e" % (d12, d24))
    assert d24 <= d12 / 8.0


@pytest.mark.parametrize("mutant", sorted(MUTANTS))
def test_tolerances_catch_a_wrong_equation(mutant, cpp_rows):
    """Each deliberate mistake of casmf_path.MUTANTS exceeds a tolerance on its path."""
    name = MUTANT_PATHS[mutant]
    d = differences(run_path(os.path.join(PATHS, name + ".json"), rtol=RTOL, mutant=mutant),
                    cpp_rows(name))
    print(_report("%s (%s)" % (name, MUTANTS[mutant]), d))
    assert any(d[k] > TOL[k] for k in TOL), "mutant %s passes: %s" % (mutant, _report(name, d))


def test_thaw_failure_suction(binary, cpp_out):
    """Thaw at q = 0.5 MPa until the stress controls cannot be met: the suction at which the
    loss of controllability happens. casmf path's is first order in the increment (1.05e-2
    off at 1000 thaw increments, 2.2e-3 at 4000, 3.0e-4 at 16000, the path's); tolerance 1e-3."""
    f = os.path.join(PATHS, "thaw_failure.json")
    out = str(cpp_out / "thaw_failure")
    run_cpp(binary, f, out)
    with open(os.path.join(out, "summary.json"), encoding="utf-8") as fh:
        si_cpp = json.load(fh)["failure"]["suction_Pa"]
    stats = {}
    run_path(f, rtol=RTOL, stats=stats)
    assert stats.get("failure_stage") == 5, stats
    rel = abs(stats["failure_si"] - si_cpp) / si_cpp
    print("failure suction: python %.1f Pa, C++ %.1f Pa, relative difference %.2e"
          % (stats["failure_si"], si_cpp, rel))
    assert rel <= 1e-3
