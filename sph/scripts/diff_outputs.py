#!/usr/bin/env python3
"""Compare the numeric outputs of two run folders (CSV and JSON files, recursively).

usage: diff_outputs.py DIR_A DIR_B [--rtol 1e-10] [--atol 1e-300]

Every number in a CSV cell or a JSON value is compared with |a - b| <= rtol max(|a|, |b|) + atol;
text must be equal. Keys that hold wall-clock times, thread counts, dates, paths or versions
are skipped (their names match SKIP). Prints one line per differing file with the largest
relative difference and where it is, and exits 1 when any file differs or is missing.
"""
import csv
import json
import math
import os
import re
import sys

SKIP = re.compile(r"(wall|^time_s$|^t_(heat|water|mech|geom|ckpt)$|seconds|threads|date|host|git|"
                  r"version|commit|argv|command|path|^file$|files|started|finished|elapsed|per_s|"
                  r"provenance|inputs|sha|timers)", re.I)


def num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return None


class Diff:
    def __init__(self, rtol, atol):
        self.rtol, self.atol = rtol, atol
        self.worst, self.where, self.text = 0.0, "", []

    def value(self, a, b, where):
        fa, fb = num(a), num(b)
        if fa is None or fb is None or isinstance(a, bool) or isinstance(b, bool):
            if a != b:
                self.text.append(f"{where}: {a!r} != {b!r}")
            return
        if math.isnan(fa) and math.isnan(fb):
            return
        d = abs(fa - fb)
        scale = max(abs(fa), abs(fb))
        rel = d / scale if scale > 0 else 0.0
        if d > self.rtol * scale + self.atol and rel > self.worst or (math.isnan(fa) != math.isnan(fb)):
            self.worst, self.where = (rel if not math.isnan(rel) else math.inf), f"{where}: {a} vs {b}"

    def json(self, a, b, where):
        if isinstance(a, dict) and isinstance(b, dict):
            for k in sorted(set(a) | set(b)):
                if SKIP.search(k):
                    continue
                if k not in a or k not in b:
                    self.text.append(f"{where}/{k}: only in one")
                    continue
                self.json(a[k], b[k], f"{where}/{k}")
        elif isinstance(a, list) and isinstance(b, list):
            if len(a) != len(b):
                self.text.append(f"{where}: length {len(a)} != {len(b)}")
            for i, (x, y) in enumerate(zip(a, b)):
                self.json(x, y, f"{where}[{i}]")
        else:
            self.value(a, b, where)

    def csv(self, fa, fb):
        ra = list(csv.reader(open(fa)))
        rb = list(csv.reader(open(fb)))
        if len(ra) != len(rb):
            self.text.append(f"rows {len(ra)} != {len(rb)}")
        head = ra[0] if ra else []
        for r, (x, y) in enumerate(zip(ra, rb)):
            for c, (u, v) in enumerate(zip(x, y)):
                name = head[c] if c < len(head) else str(c)
                if r > 0 and SKIP.search(name):
                    continue
                self.value(u, v, f"row {r} {name}")


def main():
    args = sys.argv[1:]
    rtol, atol = 1e-10, 1e-300
    if "--rtol" in args:
        i = args.index("--rtol"); rtol = float(args[i + 1]); del args[i:i + 2]
    if "--atol" in args:
        i = args.index("--atol"); atol = float(args[i + 1]); del args[i:i + 2]
    if len(args) != 2:
        print(__doc__)
        return 2
    da, db = args
    bad = 0
    files = []
    for root, _, names in os.walk(da):
        for n in names:
            if n.endswith((".csv", ".json")):
                files.append(os.path.relpath(os.path.join(root, n), da))
    for rel in sorted(files):
        fb = os.path.join(db, rel)
        if not os.path.exists(fb):
            print(f"MISSING {rel}")
            bad += 1
            continue
        d = Diff(rtol, atol)
        fa = os.path.join(da, rel)
        try:
            if rel.endswith(".json"):
                d.json(json.load(open(fa)), json.load(open(fb)), "")
            else:
                d.csv(fa, fb)
        except (json.JSONDecodeError, UnicodeDecodeError) as e:
            print(f"UNREADABLE {rel}: {e}")
            bad += 1
            continue
        if d.worst > 0 or d.text:
            bad += 1
            print(f"DIFF {rel}: max rel {d.worst:.3g} at {d.where}" +
                  (f"; {len(d.text)} text differences, first: {d.text[0]}" if d.text else ""))
    print(f"{len(files)} files compared, {bad} differ (rtol {rtol:g})")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
