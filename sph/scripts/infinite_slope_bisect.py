#!/usr/bin/python3
"""The transition angle of the infinite thawing slope, measured (docs/thaw-mechanism.md 15).

For one R, runs the periodic strip of data/scenes/make_infinite_slope.py with its gravity
rotated to tan beta, and classifies each run by its quasi-static relaxation (summary.json
coupled.quasi_static): "lost" when some macro step did not settle, "stands" when every one did.
Bisection on tan beta in [lo, hi] tan beta* (tan beta* the closed form's FS = 1), then the
table of FS(beta) at the given multiples of tan beta*. One run at a time, one thread, nice.

  /usr/bin/python3 sph/scripts/infinite_slope_bisect.py --R 0.05 --out OUT.csv
      [--casmf build/bin/casmf] [--halvings 6] [--end 4.06] [--table 0.8,0.9,1,1.1,1.25]
      [--H 3] [--L 6] [--dx 0.3]

Writes OUT.csv (R, tan_beta, ratio to tan beta*, FS closed form, outcome, first unsettled
time, unsettled macro steps, wall s, kind = bisection or table) through a temporary file and
prints the bracket. Exit 0 when the bracket's middle is within 10 % of tan beta*, else 1;
2 for bad usage, 3 when a run fails.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "data", "scenes"))
import make_infinite_slope as mis  # noqa: E402


def run_strip(casmf, R, tan_beta, a, work):
    name = f"strip_R{R:g}_tb{tan_beta:.6f}"
    s = mis.strip(name, R, tan_beta, H=a.H, L=a.L, dx=a.dx, end=a.end, outs=(a.end,))
    scene = os.path.join(work, name + ".json")
    mis.write(s, scene)
    out = os.path.join(work, name)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    t0 = time.time()
    p = subprocess.run(["nice", "-n", "10", casmf, "sph", scene, "--out", out],
                       env=env, capture_output=True, text=True)
    wall = time.time() - t0
    if p.returncode != 0:
        sys.stderr.write(p.stderr[-2000:])
        raise RuntimeError(f"{scene}: casmf exited {p.returncode}")
    with open(os.path.join(out, "summary.json")) as f:
        q = json.load(f)["coupled"]["quasi_static"]
    lost = q["unsettled_macro_steps"] > 0
    return {"R": R, "tan_beta": tan_beta, "FS": mis.fs(R, tan_beta),
            "outcome": "lost" if lost else "stands",
            "first_unsettled_s": q["first_unsettled_s"],
            "unsettled": q["unsettled_macro_steps"], "wall_s": wall}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--R", type=float, required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--casmf", default=os.path.join(HERE, "..", "..", "build", "bin", "casmf"))
    ap.add_argument("--halvings", type=int, default=6)
    ap.add_argument("--lo", type=float, default=0.8)
    ap.add_argument("--hi", type=float, default=1.25)
    ap.add_argument("--end", type=float, default=4.06)
    ap.add_argument("--table", default="0.8,0.9,1.0,1.1,1.25")
    ap.add_argument("--H", type=float, default=3.0)
    ap.add_argument("--L", type=float, default=6.0)
    ap.add_argument("--dx", type=float, default=0.3)
    a = ap.parse_args()
    if not (a.R > 0 and 0 < a.lo < a.hi and a.halvings >= 0):
        ap.error("expected R > 0, 0 < lo < hi, halvings >= 0")
    star = mis.tan_beta_for(a.R, 1.0)
    rows = []
    with tempfile.TemporaryDirectory(prefix="strip_bisect_") as work:
        def run(tb, kind):
            r = run_strip(a.casmf, a.R, tb, a, work)
            r["kind"] = kind
            rows.append(r)
            print(f"{kind}: tan beta {tb:.5f} ({tb / star:.4f} tan beta*), FS {r['FS']:.4f}: "
                  f"{r['outcome']} (first unsettled {r['first_unsettled_s']}, "
                  f"{r['wall_s']:.0f} s)", flush=True)
            return r["outcome"] == "lost"
        lo, hi = a.lo * star, a.hi * star
        try:
            if run(lo, "bisection") or not run(hi, "bisection"):
                print("the bracket does not hold the transition")
            else:
                for _ in range(a.halvings):
                    mid = 0.5 * (lo + hi)
                    if run(mid, "bisection"):
                        hi = mid
                    else:
                        lo = mid
            for f in (float(v) for v in a.table.split(",") if v):
                if not any(abs(r["tan_beta"] - f * star) < 1e-12 for r in rows):
                    run(f * star, "table")
        except RuntimeError as e:
            print(e, file=sys.stderr)
            return 3
    mid = 0.5 * (lo + hi)
    tmp = a.out + ".tmp"
    with open(tmp, "w") as f:
        f.write("R,tan_beta,ratio,FS_closed_form,outcome,first_unsettled_s,unsettled_steps,"
                "wall_s,kind\n")
        for r in rows:
            f.write(f"{r['R']},{r['tan_beta']:.6f},{r['tan_beta'] / star:.5f},{r['FS']:.5f},"
                    f"{r['outcome']},{r['first_unsettled_s']},{r['unsettled']},"
                    f"{r['wall_s']:.1f},{r['kind']}\n")
        f.write(f"# bracket [{lo:.6f}, {hi:.6f}], middle {mid:.6f}, tan beta* {star:.6f}, "
                f"ratio {mid / star:.4f}\n")
    os.replace(tmp, a.out)
    print(f"R = {a.R}: bracket [{lo:.5f}, {hi:.5f}], middle {mid:.5f} = {mid / star:.4f} "
          f"tan beta* ({star:.5f}); FS there {mis.fs(a.R, mid):.4f}")
    return 0 if abs(mid / star - 1.0) <= 0.10 else 1


if __name__ == "__main__":
    sys.exit(main())
