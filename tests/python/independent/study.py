"""Convergence and comparison study behind docs/independent-check.md (minutes, not a test).

usage: /usr/bin/python3 tests/python/independent/study.py CASMF_BIN OUT_DIR [path names]
"""

import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from casmf_path import MUTANTS, run_path  # noqa: E402
from compare import PATHS, differences, refined_path, run_cpp  # noqa: E402


def fmt(d):
    return " | ".join("%.1e" % d[k] for k in ("stress", "ev", "e", "p0", "s0", "R", "eq_p"))


def main():
    binary, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    # thaw_failure ends in a loss of controllability: compared by its failure suction (test)
    names = sys.argv[3:] or sorted(f[:-5] for f in os.listdir(PATHS)
                                   if f.endswith(".json") and f != "thaw_failure.json")
    print("| path | compared | stress | ev | e | p0 | s0 | R | eq_p |")
    print("|---|---|---|---|---|---|---|---|---|")
    for n in names:
        f = os.path.join(PATHS, n + ".json")
        cpp1 = run_cpp(binary, f, os.path.join(out, n + "_x1"))
        f4 = refined_path(f, 4, os.path.join(out, n + "_x4.json"))
        cpp4 = run_cpp(binary, f4, os.path.join(out, n + "_x4"))[::4]
        mine = {}
        for rtol in (1e-6, 1e-8, 1e-10):
            t0 = time.time()
            mine[rtol] = run_path(f, rtol=rtol)
            print("<!-- %s rtol %g: %.2f s -->" % (n, rtol, time.time() - t0))
        rows = [("python rtol 1e-6 vs 1e-10", differences(mine[1e-6], mine[1e-10])),
                ("python rtol 1e-8 vs 1e-10", differences(mine[1e-8], mine[1e-10])),
                ("C++ N vs 4N increments", differences(cpp1, cpp4)),
                ("python (1e-10) vs C++ N", differences(mine[1e-10], cpp1)),
                ("python (1e-10) vs C++ 4N", differences(mine[1e-10], cpp4))]
        for label, d in rows:
            print("| %s | %s | %s |" % (n, label, fmt(d)))
    if os.environ.get("MUTANTS"):
        print("\n| path | mutant | stress | ev | e | p0 | s0 | R | eq_p |")
        print("|---|---|---|---|---|---|---|---|---|")
        for n in names:
            f = os.path.join(PATHS, n + ".json")
            cpp1 = run_cpp(binary, f, os.path.join(out, n + "_x1"))
            for m in MUTANTS:
                try:
                    d = differences(run_path(f, rtol=1e-8, mutant=m), cpp1)
                    print("| %s | %s | %s |" % (n, m, fmt(d)))
                except Exception as e:  # a mutant may also fail to integrate
                    print("| %s | %s | failed: %s |" % (n, m, e))


if __name__ == "__main__":
    main()
