"""One constitutive step and batches through the Python API: the consistent tangent against
central finite differences, the batch against single calls, a parameter change taking effect,
and bad arguments."""

import json

import numpy as np
import pytest

import casmf
from conftest import data

T1 = casmf.load_material(data("params", "table1.json"))


def sheared(m, si, p=2e5):
    """A state on the subloading surface after some frozen shearing at suction si."""
    s = m.initial_state(p=p, p0=0.65e6, s0=1.2e6, e=1.21, si=si)
    deps = np.array([2e-4, 1.5e-4, -8e-4, 1e-4, 0.5e-4, -0.3e-4])
    for _ in range(20):
        s = casmf.integrate(m, s, deps, T_C=0.0, si=si)["state"]
    return s


def fd_tangent(m, s, deps, h=1e-7, **kw):
    C = np.empty((6, 6))
    for j in range(6):
        a, b = deps.copy(), deps.copy()
        a[j] += h
        b[j] -= h
        sa = casmf.integrate(m, s, a, tangent=False, tolerance=1e-12, **kw).stress
        sb = casmf.integrate(m, s, b, tangent=False, tolerance=1e-12, **kw).stress
        C[:, j] = (sa - sb) / (2 * h)
    return C


def rel_err(A, B):
    return np.abs(A - B).max() / np.abs(B).max()


CASES = [
    # name, deps, suction (si_n, si_np1), expected status, SI mechanism active
    ("elastic", [-1e-4, -2e-4, 3e-4, -1e-4, 0, 2e-5], (0.5e6, 0.5e6), "elastic", False),
    ("lc", [4e-4, 2e-4, -1.5e-3, 2e-4, 1e-4, 0], (0.5e6, 0.5e6), "plastic", False),
    ("lc+si", [2e-4, 2e-4, -1e-3, 1e-4, 0, 0], (1.1e6, 1.5e6), "plastic", True),
]


@pytest.mark.parametrize("name,deps,si,status,si_active", CASES, ids=[c[0] for c in CASES])
def test_tangent_against_finite_differences(name, deps, si, status, si_active):
    s = sheared(T1, 0.5e6 if name != "lc+si" else 1.1e6)
    deps = np.array(deps)
    r = casmf.integrate(T1, s, deps, T_C=0.0, si=si, tolerance=1e-12)
    assert r.status == status and r.si_active == si_active
    assert r.tangent.shape == (6, 6) and r.stress.shape == (6,) and r.state.shape == (13,)
    assert np.array_equal(r.stress, r.state[:6])
    assert np.all(np.isfinite(r.tangent)) and r.step_factor > 0
    fd = fd_tangent(T1, s, deps, T_C=0.0, si=si)
    err = rel_err(r.tangent, fd)
    print(f"{name}: |C - C_fd| / |C_fd| = {err:.2e}, {r.iterations} Newton iterations")
    assert err < 1e-6
    if si[1] > 0:  # d sigma* / d si at the end of the step
        h = 1e-6 * si[1]
        a = casmf.integrate(T1, s, deps, T_C=0.0, si=(si[0], si[1] + h), tangent=False,
                            tolerance=1e-12).stress
        b = casmf.integrate(T1, s, deps, T_C=0.0, si=(si[0], si[1] - h), tangent=False,
                            tolerance=1e-12).stress
        d = (a - b) / (2 * h)
        assert np.abs(r.dsig_dsi - d).max() / max(np.abs(d).max(), 1e-3) < 1e-6


def test_temperature_step_and_its_sensitivity():
    """A step driven by the temperature (suction from Clausius-Clapeyron): dsig_dT against
    central differences in T_np1."""
    Tn, Tnp1 = casmf.ZERO_CELSIUS - 1.0, casmf.ZERO_CELSIUS - 0.5
    s = sheared(T1, T1.suction(Tn))
    deps = np.array([2e-4, 2e-4, -1e-3, 1e-4, 0, 0])
    r = casmf.integrate(T1, s, deps, T_K=(Tn, Tnp1), tolerance=1e-12)
    assert r.si == pytest.approx(T1.suction(Tnp1), rel=1e-14)
    assert r.Sr == pytest.approx(T1.saturation(r.si), rel=1e-14)
    # the same step with the temperatures in degC
    rc = casmf.integrate(T1, s, deps, T_C=(-1.0, -0.5), tolerance=1e-12)
    np.testing.assert_allclose(rc.state, r.state, rtol=1e-13, atol=1e-6)
    h = 1e-5
    a = casmf.integrate(T1, s, deps, T_K=(Tn, Tnp1 + h), tangent=False, tolerance=1e-12).stress
    b = casmf.integrate(T1, s, deps, T_K=(Tn, Tnp1 - h), tangent=False, tolerance=1e-12).stress
    d = (a - b) / (2 * h)
    assert np.abs(d).max() > 1.0  # the temperature matters in this step (Pa/K)
    assert np.abs(r.dsig_dT - d).max() / np.abs(d).max() < 1e-6


def batch_inputs(n, seed=3):
    rng = np.random.default_rng(seed)
    base = sheared(T1, 0.8e6)
    states = np.tile(base, (n, 1))
    states[:, :3] *= rng.uniform(0.8, 1.0, (n, 1))  # inside the surface, some of them elastic
    deps = rng.normal(0.0, 3e-4, (n, 6))
    deps[:, 2] -= 6e-4
    T = np.column_stack([rng.uniform(-2.0, -0.5, n), rng.uniform(-2.0, -0.5, n)])
    return states, deps, T


def test_batch_equals_single_calls():
    states, deps, T = batch_inputs(200)
    b = casmf.integrate_batch(T1, states, deps, T_C=T)
    assert b.state.shape == (200, 13) and b.tangent.shape == (200, 6, 6)
    names = set(b.status_names)
    assert {"elastic", "plastic"} <= names, names
    for k in range(200):
        r = casmf.integrate(T1, states[k], deps[k], T_C=T[k])
        assert np.array_equal(b.state[k], r.state), k  # bit for bit
        assert np.array_equal(b.tangent[k], r.tangent), k
        assert casmf.STATUS_NAMES[b.status[k]] == r.status
        assert (b.step_factor[k], b.iterations[k], b.substeps[k], b.si[k], b.Sr[k]) == (
            r.step_factor, r.iterations, r.substeps, r.si, r.Sr)


def test_batch_prescribed_suction_and_broadcasting():
    states, deps, _ = batch_inputs(50)
    si = np.column_stack([np.full(50, 0.8e6), np.linspace(0.8e6, 1.4e6, 50)])
    b = casmf.integrate_batch(T1, states, deps, T_C=0.0, si=si, tangent=False)
    for k in (0, 17, 49):
        r = casmf.integrate(T1, states[k], deps[k], T_C=0.0, si=si[k], tangent=False)
        assert np.array_equal(b.state[k], r.state)
    assert np.array_equal(b.si, si[:, 1])


def test_parameter_change_takes_effect(tmp_path):
    s = sheared(T1, 0.5e6)
    deps = np.array([4e-4, 2e-4, -1.5e-3, 2e-4, 1e-4, 0])
    m = T1.copy().set("M", 0.9)
    r0 = casmf.integrate(T1, s, deps, T_C=0.0, si=0.5e6)
    r1 = casmf.integrate(m, s, deps, T_C=0.0, si=0.5e6)
    assert r0.status == r1.status == "plastic"
    q = lambda sig: np.sqrt(1.5 * np.sum((sig[:3] - sig[:3].mean()) ** 2)
                            + 3.0 * np.sum(sig[3:] ** 2))
    assert q(r1.stress) > q(r0.stress) * 1.01  # a larger M carries more deviatoric stress
    # the same as a material file with that M
    j = json.load(open(data("params", "table1.json")))
    j["M"] = 0.9
    f = tmp_path / "m09.json"
    f.write_text(json.dumps(j))
    r2 = casmf.integrate(casmf.load_material(f), s, deps, T_C=0.0, si=0.5e6)
    assert np.array_equal(r1.state, r2.state) and np.array_equal(r1.tangent, r2.tangent)


def test_elastic_only_and_options():
    s = sheared(T1, 0.5e6)
    deps = np.array([4e-4, 2e-4, -1.5e-3, 2e-4, 1e-4, 0])
    r = casmf.integrate(T1, s, deps, T_C=0.0, si=0.5e6, elastic_only=True)
    assert r.status == "elastic"
    # the tangent of the elastic step maps a small further strain increment (to first order)
    d = 1e-9 * np.array([1, -2, 3, 1, 0, -1])
    r2 = casmf.integrate(T1, s, deps + d, T_C=0.0, si=0.5e6, elastic_only=True)
    np.testing.assert_allclose(r2.stress - r.stress, r.tangent @ d, rtol=1e-5,
                               atol=1e-9 * np.abs(r.stress).max())
    assert np.all(r.state[6:9] == s[6:9])  # p0*, s0 and R kept


def test_bad_arguments():
    s = T1.initial_state(p=1e5, si=0.0)
    with pytest.raises(ValueError, match=r"deps must have shape \(6,\), got \(5,\)"):
        casmf.integrate(T1, s, np.zeros(5), T_C=0.0)
    bad = s.copy()
    bad[9] = np.nan
    with pytest.raises(ValueError, match="state has a non-finite entry"):
        casmf.integrate(T1, bad, np.zeros(6), T_C=0.0)
    with pytest.raises(TypeError, match="exactly one of T_K"):
        casmf.integrate(T1, s, np.zeros(6))
    with pytest.raises(TypeError, match="exactly one of T_K"):
        casmf.integrate(T1, s, np.zeros(6), T_K=273.15, T_C=0.0)
    with pytest.raises(ValueError, match="tolerance must be > 0"):
        casmf.integrate(T1, s, np.zeros(6), T_C=0.0, tolerance=0.0)
    with pytest.raises(ValueError, match=r"deps must have shape \(3, 6\)"):
        casmf.integrate_batch(T1, np.tile(s, (3, 1)), np.zeros((2, 6)), T_C=0.0)
    with pytest.raises(ValueError, match=r"T_C must be a scalar, shape \(3,\) or \(3, 2\)"):
        casmf.integrate_batch(T1, np.tile(s, (3, 1)), np.zeros((3, 6)), T_C=np.zeros(4))
    with pytest.raises(ValueError, match=r"stress must have shape \(6,\), got \(2, 3\)"):
        T1.initial_state(np.zeros((2, 3)))
    # outside the reference surface: the library's ParameterError, key "initial"
    with pytest.raises(casmf.ParameterError) as e:
        T1.initial_state(p=5e6, p0=0.65e6, si=0.0)
    assert e.value.key == "initial"


def test_batch_releases_the_gil():
    """Another Python thread runs while a batch is integrated: it wakes every 0.1 ms and counts;
    with the GIL held through the C++ loop it could not count at all until the call returned."""
    import threading
    import time

    states, deps, T = batch_inputs(200)
    reps = 100
    states, deps, T = np.tile(states, (reps, 1)), np.tile(deps, (reps, 1)), np.tile(T, (reps, 1))
    count, stop = [0], threading.Event()

    def tick():
        while not stop.is_set():
            count[0] += 1
            time.sleep(1e-4)

    t = threading.Thread(target=tick)
    t.start()
    time.sleep(0.01)
    c0, t0 = count[0], time.perf_counter()
    casmf.integrate_batch(T1, states, deps, T_C=T)
    c1, dt = count[0], time.perf_counter() - t0
    stop.set()
    t.join()
    print(f"{len(states)} points in {dt:.3f} s ({len(states) / dt:.0f} per second, machine "
          f"shared); the other thread counted {c1 - c0} times meanwhile")
    assert dt > 0.02 and c1 - c0 >= 10


def test_initial_state_defaults_and_missing_values():
    # Table 1's initial_state: p0 = 0.65 MPa, s0 = 1.2 MPa, e0 = 1.21
    s = T1.initial_state(p=2e5, q=1e5, T_C=-1.0)
    si = T1.suction(casmf.ZERO_CELSIUS - 1.0)
    assert s[6] == 0.65e6 and s[7] == max(1.2e6, si) and s[9] == 1.21
    np.testing.assert_allclose(s[:6], [-(2e5 - 1e5 / 3)] * 2 + [-(2e5 + 2e5 / 3), 0, 0, 0],
                               rtol=1e-15)
    assert 0.0 < s[8] <= 1.0  # R through the stress
    assert T1.initial_state(p=2e5, OCR=2.0, si=0.0)[6] == pytest.approx(4e5, rel=1e-14)
    j = T1.to_dict()
    del j["initial_state"]
    bare = casmf.Material(j)
    with pytest.raises(casmf.ParameterError) as e:
        bare.initial_state(p=2e5, s0=1e6, e=1.0)
    assert e.value.key == "initial" and "p0" in str(e.value)
