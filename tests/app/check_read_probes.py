#!/usr/bin/python3
"""sph/scripts/plot_probes.py read_probes(): the three forms probes.csv has had read to the
same table (docs/sph-scenes.md, "Output files"). usage: check_read_probes.py SCRIPTS_DIR"""
import os
import sys
import tempfile

sys.path.insert(0, sys.argv[1])
from plot_probes import read_probes  # noqa: E402

FORMS = {
    # current: long, unit-suffixed names; a probe name with a comma, quoted
    "long": "t_s,probe,T_C,ux_m\r\n0,top,20,0\r\n0,\"mid, left\",21,0\r\n"
            "0.5,top,19.5,1e-6\r\n0.5,\"mid, left\",20.5,2e-6\r\n",
    # the mechanical scenes' long form with bare names (ux -> ux_m)
    "bare": "t_s,probe,ux,status\n0,top,0,elastic\n0.5,top,1e-6,plastic\n",
}


def main():
    d = tempfile.mkdtemp()
    tables = {}
    for name, text in FORMS.items():
        path = os.path.join(d, name + ".csv")
        with open(path, "w", newline="") as f:
            f.write(text)
        tables[name] = read_probes(path)
    long = tables["long"]
    assert list(long) == ["top", "mid, left"], list(long)
    assert long["top"]["t_s"] == [0.0, 0.5]
    assert long["mid, left"]["T_C"] == [21.0, 20.5]
    assert long["top"]["ux_m"] == [0.0, 1e-6]
    bare = tables["bare"]["top"]
    assert bare["ux_m"] == [0.0, 1e-6] and bare["status"] == ["elastic", "plastic"], bare
    # the wide form of runs before the change
    path = os.path.join(d, "wide2.csv")
    with open(path, "w") as f:
        f.write("time,top.T_C,top.ux_m,mid.T_C,mid.ux_m\n0,20,0,21,0\n0.5,19.5,1e-6,20.5,2e-6\n")
    wide = read_probes(path)
    assert wide["top"] == {"t_s": [0.0, 0.5], "T_C": [20.0, 19.5], "ux_m": [0.0, 1e-6]}, wide
    assert wide["mid"]["T_C"] == [21.0, 20.5]
    print("read_probes: long, wide and bare forms read")


if __name__ == "__main__":
    main()
