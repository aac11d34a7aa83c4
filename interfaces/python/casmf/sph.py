"""Readers of the SPH outputs of `casmf sph` into numpy (docs/python.md, "SPH outputs").

The files are those described in docs/sph-scenes.md:

- ``profiles.csv``: ``profile,time,x,y,<fields>``, the same points at every output time;
- ``probes.csv`` in one of two layouts: wide, ``time,<probe>.<field>,...`` (thermal,
  thermal-hydraulic and coupled scenes), or long, ``t_s,probe,<fields>...`` (mechanical
  scenes), one row per probe and time;
- ``summary.json``.

Errors raise casmf.InputError naming the file, the row or column, and what was expected.
"""

import csv
import json
import math
import os

import numpy as np

from . import _casmf

__all__ = ["read_profiles", "read_probes", "read_summary", "read_sph", "SphOutputs"]


def _fail(file, key, what):
    err = _casmf.InputError(f"{file}: {key + ': ' if key else ''}{what}")
    err.file, err.key = file, key
    raise err


def _resolve(path, name):
    path = os.fspath(path)
    return os.path.join(path, name) if os.path.isdir(path) else path


def _read_rows(file):
    try:
        with open(file, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        _fail(file, "", f"cannot be read ({e.strerror})")
    if not rows or not rows[0]:
        _fail(file, "", "expected a CSV header line")
    return rows[0], rows[1:]


def _number(file, row, column, text):
    if text == "":
        return math.nan  # an empty field (a quantity not defined there)
    try:
        return float(text)
    except ValueError:
        _fail(file, f"row {row}, column {column}", f"expected a number, got '{text}'")


def _numeric_or_text(file, name, values, first_row):
    """A column as float64, or as str when it holds words (a status)."""
    try:
        return np.array([math.nan if v == "" else float(v) for v in values])
    except ValueError:
        if name in ("status", "probe", "profile"):
            return np.array(values, dtype=str)
        for i, v in enumerate(values):
            _number(file, first_row + i, name, v)
        raise  # not reached


def read_profiles(path):
    """profiles.csv (or a folder holding it) as {profile: {"time": (nt,), "x": (np,), "y": (np,),
    field: (nt, np)}}; fields are the file's columns after x, y (T_C, Sr, Si, pl_Pa, ...)."""
    file = _resolve(path, "profiles.csv")
    header, rows = _read_rows(file)
    if header[:4] != ["profile", "time", "x", "y"] or len(header) < 5:
        _fail(file, "header", "expected 'profile,time,x,y,<fields>', got '" + ",".join(header) + "'")
    fields = header[4:]
    groups = {}  # profile -> time text -> list of rows
    for i, r in enumerate(rows, start=2):
        if len(r) != len(header):
            _fail(file, f"row {i}", f"expected {len(header)} columns, got {len(r)}")
        groups.setdefault(r[0], {}).setdefault(r[1], []).append((i, r))
    out = {}
    for name, by_time in groups.items():
        times = list(by_time)
        first = by_time[times[0]]
        npts = len(first)
        x = np.array([_number(file, i, "x", r[2]) for i, r in first])
        y = np.array([_number(file, i, "y", r[3]) for i, r in first])
        prof = {"time": np.array([_number(file, by_time[t][0][0], "time", t) for t in times]),
                "x": x, "y": y}
        data = np.empty((len(fields), len(times), npts))
        for k, t in enumerate(times):
            pts = by_time[t]
            if len(pts) != npts:
                _fail(file, f"profile {name}, time {t}",
                      f"expected the {npts} points of time {times[0]}, got {len(pts)}")
            for j, (i, r) in enumerate(pts):
                if r[2] != first[j][1][2] or r[3] != first[j][1][3]:
                    _fail(file, f"row {i}", f"expected point {j} of profile {name} at "
                          f"x = {first[j][1][2]}, y = {first[j][1][3]}, got {r[2]}, {r[3]}")
                for c in range(len(fields)):
                    data[c, k, j] = _number(file, i, fields[c], r[4 + c])
        for c, f in enumerate(fields):
            prof[f] = data[c]
        out[name] = prof
    return out


def _wide_probes(file, header, rows):
    probes = {}
    for c, h in enumerate(header[1:], start=1):
        if "." not in h:
            _fail(file, "header", f"column {c + 1} '{h}': expected '<probe>.<field>'")
        name, field = h.rsplit(".", 1)
        probes.setdefault(name, {})[field] = c
    for i, r in enumerate(rows, start=2):
        if len(r) != len(header):
            _fail(file, f"row {i}", f"expected {len(header)} columns, got {len(r)}")
    time = np.array([_number(file, i, "time", r[0]) for i, r in enumerate(rows, start=2)])
    out = {}
    for name, cols in probes.items():
        p = {"time": time}
        for field, c in cols.items():
            p[field] = np.array([_number(file, i, header[c], r[c])
                                 for i, r in enumerate(rows, start=2)])
        out[name] = p
    return out


# The bare names that mechanical-only scenes wrote before the one output convention
# (docs/sph-scenes.md), read under their suffixed names.
_BARE = {"ux": "ux_m", "uy": "uy_m", "vx": "vx_m_per_s", "vy": "vy_m_per_s", "p_star": "p_star_Pa",
         "q": "q_Pa", "sxx": "sxx_Pa", "syy": "syy_Pa", "szz": "szz_Pa", "sxy": "sxy_Pa"}


def _long_probes(file, header, rows):
    if "T_C" not in header:  # a mechanical-only file: old bare names take their suffixes
        header = [_BARE.get(h, h) for h in header]
    groups = {}
    for i, r in enumerate(rows, start=2):
        if len(r) != len(header):
            _fail(file, f"row {i}", f"expected {len(header)} columns, got {len(r)}")
        groups.setdefault(r[1], []).append((i, r))
    out = {}
    for name, members in groups.items():
        p = {}
        for c, h in enumerate(header):
            if c == 1:
                continue
            p[h] = _numeric_or_text(file, h, [r[c] for _, r in members], members[0][0])
        p["time"] = p["t_s"]
        out[name] = p
    return out


def read_probes(path):
    """probes.csv (or a folder holding it) as {probe: {"time": (n,), field: (n,), ...}} in
    either layout. Wide files give the fields after the probe's name (T_C, Sr, pl_Pa, ...); long
    files give their columns (t_s, ux, ..., status as str) with "time" the same array as t_s."""
    file = _resolve(path, "probes.csv")
    header, rows = _read_rows(file)
    if header[0] == "time":
        return _wide_probes(file, header, rows)
    if header[:2] == ["t_s", "probe"]:
        return _long_probes(file, header, rows)
    _fail(file, "header", "expected 'time,<probe>.<field>,...' or 't_s,probe,<fields>', got '"
          + ",".join(header[:4]) + (",...'" if len(header) > 4 else "'"))


def _arrays(v):
    if isinstance(v, dict):
        return {k: _arrays(x) for k, x in v.items()}
    if isinstance(v, list):
        if v and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
            return np.array(v, dtype=float)
        if v and all(isinstance(x, list) for x in v):
            try:
                a = np.array(v, dtype=float)
                if a.ndim > 1:
                    return a
            except (ValueError, TypeError):
                pass
        return [_arrays(x) for x in v]
    return v


def read_summary(path, arrays=True):
    """summary.json (or a folder holding it) as a dict; lists of numbers become numpy arrays
    unless arrays is False."""
    file = _resolve(path, "summary.json")
    try:
        with open(file) as f:
            j = json.load(f)
    except OSError as e:
        _fail(file, "", f"cannot be read ({e.strerror})")
    except json.JSONDecodeError as e:
        _fail(file, "", f"not valid JSON (line {e.lineno}, column {e.colno}: {e.msg})")
    return _arrays(j) if arrays else j


class SphOutputs:
    """The outputs of one `casmf sph` run folder: .profiles, .probes, .summary (None for a file
    the run did not write)."""

    def __init__(self, folder):
        folder = os.fspath(folder)
        if not os.path.isdir(folder):
            _fail(folder, "", "expected the output folder of a casmf sph run")
        self.folder = folder

        def maybe(reader, name):
            return reader(folder) if os.path.exists(os.path.join(folder, name)) else None

        self.profiles = maybe(read_profiles, "profiles.csv")
        self.probes = maybe(read_probes, "probes.csv")
        self.summary = maybe(read_summary, "summary.json")

    def __repr__(self):
        have = [n for n in ("profiles", "probes", "summary") if getattr(self, n) is not None]
        return f"SphOutputs({self.folder!r}: {', '.join(have) or 'nothing'})"


def read_sph(folder):
    """All of profiles.csv, probes.csv and summary.json found in a casmf sph output folder."""
    return SphOutputs(folder)
