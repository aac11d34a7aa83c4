"""The Python face of the compiled module casmf._casmf (docs/python.md)."""

import os

import numpy as np

from . import _casmf

ZERO_CELSIUS = 273.15  # K
STATE_FIELDS = _casmf.STATE_FIELDS
STATUS_NAMES = _casmf.STATUS_NAMES
PATH_COLUMNS = tuple(_casmf.PATH_COLUMNS)
DICT_FILE_NAME = "<python dict>"


class Record(dict):
    """A dict whose entries are also attributes (results of integrate, run_path, calibrate)."""

    def __getattr__(self, k):
        try:
            return self[k]
        except KeyError:
            raise AttributeError(k) from None

    def __dir__(self):
        return list(self.keys()) + list(super().__dir__())


def _source(source, base_dir):
    """(object handed to C++, the file name used in messages and to resolve relative paths)."""
    if isinstance(source, dict):
        base = os.fspath(base_dir) if base_dir is not None else os.getcwd()
        return source, os.path.join(base, DICT_FILE_NAME)
    if isinstance(source, (str, os.PathLike)):
        p = os.fspath(source)
        return p, p
    raise TypeError(f"casmf: expected a file path or a dict, got {type(source).__name__}")


def _split(key):
    parts = key.split(".")
    if not all(parts):
        raise KeyError(f"casmf: '{key}' is not a material key (dotted for nested ones)")
    return parts


def _leaves(d, prefix=""):
    for k, v in d.items():
        if isinstance(v, dict):
            yield from _leaves(v, prefix + k + ".")
        else:
            yield prefix + k, v


class Material:
    """A CASM-F material file (docs/material-files.md), validated on load and on every change.

    Material(path) or Material(dict) or casmf.load_material(path). Values are read with
    m["M"], m["sfcc.ga"]; m.set("M", 1.4) changes one (the whole material is validated again and
    stays unchanged when the new value breaks a rule: casmf.InputError names the key)."""

    def __init__(self, source, file=None):
        if isinstance(source, Material):
            self._h = source._h
        elif isinstance(source, dict):
            self._h = _casmf._material_from_dict(source, file or DICT_FILE_NAME)
        elif isinstance(source, (str, os.PathLike)):
            self._h = _casmf._load_material(os.fspath(source))
        else:
            raise TypeError(f"casmf: expected a path, a dict or a Material, "
                            f"got {type(source).__name__}")

    # what it is
    name = property(lambda self: self._h.name)
    source = property(lambda self: self._h.source)
    file = property(lambda self: self._h.file, doc="where it came from (used in messages)")

    def __repr__(self):
        return f"casmf.Material({self.name!r} from {self.file!r})"

    def to_dict(self):
        """The material object (as in the file, with any changes)."""
        return self._h.json()

    def keys(self):
        """Every key, dotted for nested ones ("sfcc.ga")."""
        return [k for k, _ in _leaves(self.to_dict())]

    def parameters(self):
        """The numeric keys and their values (dotted for nested ones)."""
        return {k: v for k, v in _leaves(self.to_dict())
                if isinstance(v, (int, float)) and not isinstance(v, bool)}

    def __getitem__(self, key):
        v = self.to_dict()
        for p in _split(key):
            if not isinstance(v, dict) or p not in v:
                raise KeyError(f"{self.file}: {key}: not in this material")
            v = v[p]
        return v

    def __contains__(self, key):
        try:
            self[key]
            return True
        except KeyError:
            return False

    def with_values(self, values):
        """A new material with the given {key: value} changed (dotted keys for nested ones)."""
        j = self.to_dict()
        for key, value in values.items():
            parts = _split(key)
            node = j
            for p in parts[:-1]:
                node = node.setdefault(p, {})
                if not isinstance(node, dict):
                    raise KeyError(f"{self.file}: {key}: '{p}' is not an object")
            node[parts[-1]] = value.item() if hasattr(value, "item") else value
        label = self.file
        if not label.endswith(" with changes from Python"):
            label += " with changes from Python"
        m = Material.__new__(Material)
        m._h = _casmf._material_from_dict(j, label)
        return m

    def set(self, key, value):
        """Changes one key in place (validated; unchanged if the new value is refused)."""
        self._h = self.with_values({key: value})._h
        return self

    def update(self, values):
        """Changes several keys in place (validated together)."""
        self._h = self.with_values(values)._h
        return self

    def copy(self):
        return Material(self)

    # relations of the material
    def suction(self, T_K):
        """Cryogenic suction si (Pa) at the temperature T (K), Clausius-Clapeyron."""
        return self._h.suction(float(T_K))

    def temperature(self, si):
        """Temperature (K) at the suction si (Pa)."""
        return self._h.temperature(float(si))

    def saturation(self, si):
        """Liquid saturation Sr at the suction si (Pa)."""
        return self._h.saturation(float(si))

    def pc(self, p0, si):
        """Pre-consolidation pressure pc (Pa) of the LC mechanism at p0* and si (Pa)."""
        return self._h.pc(float(p0), float(si))

    def initial_state(self, stress=None, *, p=None, q=0.0, p0=None, OCR=None, s0=None, e=None,
                      si=None, T_C=None, T_K=None):
        """A state vector (casmf.STATE_FIELDS) at a solid-phase stress sigma*.

        stress: sigma* (6,), Pa, tension-positive, xx yy zz xy yz zx (tensor shear); or p, q
        (compression-positive, axial = zz). p0 (Pa) or OCR (p0* = OCR p*), s0 (Pa) and e default
        to the material's initial_state. The suction is si (Pa), or that of T_C / T_K, or 0;
        s0 is raised to it. Raises casmf.ParameterError outside the reference surface."""
        if (stress is None) == (p is None):
            raise TypeError("casmf: give either stress (6,) or p (with q)")
        if stress is None:
            stress = np.array([-(p - q / 3.0), -(p - q / 3.0), -(p + 2.0 * q / 3.0), 0, 0, 0])
        stress = np.asarray(stress, dtype=float)
        d = self._h.initial_defaults()
        if si is None:
            if T_C is not None or T_K is not None:
                si = self.suction(_one_temperature(T_K, T_C))
            else:
                si = 0.0
        if p0 is None:
            ocr = OCR if OCR is not None else (None if d["p0"] is not None else d["OCR"])
            if ocr is not None:
                p0 = ocr * (-(stress[0] + stress[1] + stress[2]) / 3.0)
            else:
                p0 = d["p0"]
        s0 = s0 if s0 is not None else d["s0"]
        e = e if e is not None else d["e0"]
        for k, v in (("p0", p0), ("s0", s0), ("e", e)):
            if v is None:
                err = _casmf.ParameterError(
                    f"initial: {k}: not given here and not in the material's initial_state")
                err.key = "initial"
                raise err
        return self._h.initial_state(stress, float(p0), max(float(s0), float(si)), float(e),
                                     float(si))

    def integrate(self, state, deps, **kw):
        """casmf.integrate(self, state, deps, ...)."""
        return integrate(self, state, deps, **kw)

    def integrate_batch(self, states, deps, **kw):
        """casmf.integrate_batch(self, states, deps, ...)."""
        return integrate_batch(self, states, deps, **kw)


def load_material(path):
    """Reads and validates a material file; casmf.InputError names the file, key and unit."""
    return Material(os.fspath(path))


def _material(m):
    return m if isinstance(m, Material) else Material(m)


def _one_temperature(T_K, T_C):
    if (T_K is None) == (T_C is None):
        raise TypeError("casmf: give exactly one of T_K (kelvin) and T_C (degrees Celsius)")
    return float(T_K) if T_K is not None else float(T_C) + ZERO_CELSIUS


def _pair(T_K, T_C):
    """(T_n, T_np1) in kelvin from a scalar or a pair, in K or degC."""
    if (T_K is None) == (T_C is None):
        raise TypeError("casmf: give exactly one of T_K (kelvin) and T_C (degrees Celsius)")
    t = np.asarray(T_K if T_K is not None else T_C, dtype=float).reshape(-1)
    if t.size not in (1, 2):
        raise ValueError("casmf: the temperature is a scalar or a pair (T_n, T_np1)")
    if T_C is not None:
        t = t + ZERO_CELSIUS
    return float(t[0]), float(t[-1])


def _columns(v, n, what, offset=0.0):
    """Per-point (start, end) arrays of length n from a scalar, (n,) or (n, 2)."""
    a = np.asarray(v, dtype=float) + offset
    if a.ndim == 0:
        a = np.full(n, float(a))
    if a.ndim == 1 and a.shape[0] == n:
        return a, a
    if a.ndim == 2 and a.shape == (n, 2):
        return np.ascontiguousarray(a[:, 0]), np.ascontiguousarray(a[:, 1])
    raise ValueError(f"casmf: {what} must be a scalar, shape ({n},) or ({n}, 2), "
                     f"got shape {a.shape}")


def integrate(material, state, deps, *, T_K=None, T_C=None, si=None, tangent=True,
              tolerance=1e-10, max_iterations=30, max_substep_level=8, elastic_only=False):
    """One constitutive step from `state` (13,) under the strain increment `deps` (6,).

    The temperature goes from T_n to T_np1: T_K or T_C a scalar (constant) or a pair. The
    suction follows from the temperature unless si = (si_n, si_np1) (Pa) prescribes it.
    Returns a Record: stress (6,) sigma*, state (13,), tangent (6, 6) d sigma*/d eps,
    dsig_dT (6,), dsig_dsi (6,), si, Sr, pc, si_active, status (str), iterations, substeps,
    step_factor (the proposed scaling of the next step)."""
    m = _material(material)
    T_n, T_np1 = _pair(T_K, T_C)
    prescribed = si is not None
    si_n, si_np1 = _pair(si, None) if prescribed else (0.0, 0.0)
    r = _casmf._integrate(m._h, state, deps, T_n, T_np1, prescribed, si_n, si_np1, tangent,
                          tolerance, max_iterations, max_substep_level, elastic_only)
    return Record(r)


def integrate_batch(material, states, deps, *, T_K=None, T_C=None, si=None, tangent=True,
                    tolerance=1e-10, max_iterations=30, max_substep_level=8, elastic_only=False):
    """integrate over N points at once (one C++ loop, the GIL released).

    states (N, 13), deps (N, 6); T_K or T_C: a scalar, (N,) (constant per point) or (N, 2)
    pairs; si likewise to prescribe the suction. Returns a Record of arrays: stress (N, 6),
    state (N, 13), tangent (N, 6, 6), status (N,) codes into casmf.STATUS_NAMES and
    status_names (N,) str, iterations, substeps, step_factor, si, Sr."""
    m = _material(material)
    states = np.asarray(states, dtype=float)
    if states.ndim != 2:
        raise ValueError(f"casmf: states must have shape (N, 13), got {states.shape}")
    n = states.shape[0]
    if (T_K is None) == (T_C is None):
        raise TypeError("casmf: give exactly one of T_K (kelvin) and T_C (degrees Celsius)")
    T_n, T_np1 = _columns(T_K if T_K is not None else T_C, n, "T_K" if T_K is not None else "T_C",
                          0.0 if T_K is not None else ZERO_CELSIUS)
    prescribed = si is not None
    si_n, si_np1 = _columns(si, n, "si") if prescribed else (np.zeros(0), np.zeros(0))
    r = Record(_casmf._integrate_batch(m._h, states, deps, T_n, T_np1, prescribed, si_n, si_np1,
                                       tangent, tolerance, max_iterations, max_substep_level,
                                       elastic_only))
    r["stress"] = r["state"][:, :6]
    r["status_names"] = np.array(STATUS_NAMES)[r["status"]]
    return r


class PathRun(Record):
    """Result of run_path: r["q"] (or r.columns["q"]) is a column of path.csv as numpy (stage,
    step, iters int; status str; u_exc NaN where path.csv leaves it empty); r.summary is
    summary.json's content (without provenance unless written with out=)."""

    def __getitem__(self, k):
        if k in PATH_COLUMNS and not dict.__contains__(self, k):
            return dict.__getitem__(self, "columns")[k]
        return dict.__getitem__(self, k)

    def __repr__(self):
        n = len(dict.__getitem__(self, "columns")["step"])
        return f"casmf.PathRun({n} rows, failed={dict.__getitem__(self, 'failed')})"


def run_path(source, *, material=None, integrator="implicit", increments=0,
             substep_tolerance=None, out=None, plots=False, base_dir=None,
             raise_on_failure=True):
    """A laboratory stress path (docs/path-files.md) as `casmf path` runs it.

    source: a path file or a dict of the same content (its relative paths resolve against
    base_dir, default the working folder). material: a Material, dict or file replacing the
    path's "material". integrator "implicit" (default) or "explicit"; increments > 0 overrides
    every stage's; substep_tolerance overrides the file's (0: off). out: also write path.csv and
    summary.json there (plots: and the figures). A failure the path does not expect raises
    casmf.NumericalError (its .result holds the rows up to it) unless raise_on_failure is
    False."""
    obj, file = _source(source, base_dir)
    mat = None if material is None else _material(material).to_dict()
    argv = ["python:casmf.run_path", file]
    tol = -1.0 if substep_tolerance is None else float(substep_tolerance)
    try:
        r = _casmf._run_path(obj, file, mat, integrator, int(increments), tol,
                             "" if out is None else os.fspath(out), bool(plots), argv,
                             bool(raise_on_failure))
    except _casmf.NumericalError as e:
        e.result = PathRun(e.result)
        raise
    return PathRun(r)


def calibrate(config, *, out=None, plots=False, quiet=True, base_dir=None):
    """Fits the config's free parameters (docs: README "Calibrating", `casmf calibrate`).

    config: a config file or a dict (relative paths against base_dir, default the working
    folder). Returns a Record: names, x (fitted), standard_error, correlation (n, n), cost,
    iterations, evaluations, usable, termination, material (the calibrated material as a dict,
    casmf.Material(r.material) to use it), experiments (each with measured ea, q, ev and the
    model's curve, SI, compression-positive), summary (when out= writes the command's outputs).
    Raises casmf.NumericalError when the solver returns no usable solution."""
    obj, file = _source(config, base_dir)
    argv = ["python:casmf.calibrate", file]
    try:
        r = _casmf._calibrate(obj, file, bool(quiet), "" if out is None else os.fspath(out),
                              bool(plots), argv)
    except _casmf.NumericalError as e:
        e.result = Record(e.result)
        raise
    r = Record(r)
    r["experiments"] = [Record(e) for e in r["experiments"]]
    r["fitted"] = dict(zip(r["names"], r["x"].tolist()))
    return r
