#!/usr/bin/env python3
"""Compare two output trees A B (a baseline binary's and a branch's outputs of casmf path,
calibrate, verify or bench): JSON values with the keys naming times, rates or provenance skipped;
CSV cells with the columns naming times or rates skipped; other text byte for byte but for lines
naming times. Prints each difference; the last line counts them.
Usage: scripts/compare_outputs.py A B"""
import csv, io, json, os, re, sys
SKIP = re.compile(r'(wall|second|time_s|time_per|_s$|provenance|per_s|elapsed|figures)', re.I)
def walk(a, b, path, out):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if SKIP.search(k): continue
            if k not in a or k not in b: out.append(f'{path}/{k}: only in one'); continue
            walk(a[k], b[k], f'{path}/{k}', out)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b): out.append(f'{path}: length {len(a)} vs {len(b)}'); return
        for i, (x, y) in enumerate(zip(a, b)): walk(x, y, f'{path}[{i}]', out)
    elif a != b and not (isinstance(a, str) and isinstance(b, str) and ('/tmp/' in a or '/work/' in a)):
        out.append(f'{path}: {a!r} vs {b!r}')
def csv_cmp(ta, tb, out):
    ra, rb = list(csv.reader(io.StringIO(ta))), list(csv.reader(io.StringIO(tb)))
    if len(ra) != len(rb): out.append(f'rows {len(ra)} vs {len(rb)}'); return
    if not ra: return
    head = ra[0]
    keep = [i for i, h in enumerate(head) if not SKIP.search(h) and not re.search(r'time|rate|pst|speed', h, re.I)]
    for r, (x, y) in enumerate(zip(ra, rb)):
        for i in keep:
            if i < len(x) and i < len(y) and x[i] != y[i]:
                out.append(f'row {r} {head[i]}: {x[i]} vs {y[i]}')
a, b = sys.argv[1], sys.argv[2]
n = bad = 0
for root, _, files in os.walk(a):
    for f in sorted(files):
        pa = os.path.join(root, f); rel = os.path.relpath(pa, a); pb = os.path.join(b, rel)
        if f.endswith(('.png', '.html', '.log')) or '/inputs/' in pa: continue
        n += 1; out = []
        if not os.path.exists(pb): out.append('missing')
        elif f.endswith('.json'): walk(json.load(open(pa)), json.load(open(pb)), '', out)
        elif f.endswith('.csv'): csv_cmp(open(pa).read(), open(pb).read(), out)
        else:
            la = [l for l in open(pa, errors='replace') if not re.search(r'wall|time|second|/tmp/|/work/|commit', l, re.I)]
            lb = [l for l in open(pb, errors='replace') if not re.search(r'wall|time|second|/tmp/|/work/|commit', l, re.I)]
            if la != lb: out.append('text differs')
        if out:
            bad += 1
            print(rel); [print('   ', o) for o in out[:6]]
print(f'{n} files compared, {bad} with differences')
