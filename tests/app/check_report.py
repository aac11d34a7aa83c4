#!/usr/bin/python3
"""Reads a `casmf reproduce` / `casmf verify` output folder back: the CSV with Python's csv
module (every row the header's width, statuses pass/FAIL/info, no NaN among the passes, a
tolerance on every check, none on information rows), and report.md / report.html naming every
row. usage: check_report.py DIR CSV_NAME"""
import csv
import html.parser
import math
import os
import sys


class Nesting(html.parser.HTMLParser):
    """Every element of report.html closed, in order."""

    def __init__(self):
        super().__init__()
        self.stack, self.bad = [], 0

    def handle_starttag(self, tag, attrs):
        if tag not in ("img", "meta", "br"):
            self.stack.append(tag)

    def handle_endtag(self, tag):
        if not self.stack or self.stack.pop() != tag:
            self.bad += 1


def main(d, name):
    with open(os.path.join(d, name), newline="") as f:
        rows = list(csv.reader(f))
    head = rows[0]
    assert head == ["section", "case", "status", "error", "tolerance", "seconds", "note"], head
    assert len(rows) > 1, "no rows"
    md = open(os.path.join(d, "report.md")).read()
    html = open(os.path.join(d, "report.html")).read()
    n = Nesting()
    n.feed(html)
    assert not n.stack and not n.bad, "report.html: unclosed %s, %d mismatched" % (n.stack, n.bad)
    for r in rows[1:]:
        assert len(r) == len(head), "row of %d fields: %r" % (len(r), r)
        sec, case, status, err, tol, secs, note = r
        assert status in ("pass", "FAIL", "info"), status
        if status == "pass":
            assert not math.isnan(float(err)), r
            assert float(tol) > 0, r
        if status == "info":
            assert tol == "", r
        if secs:
            assert float(secs) > 0, r
        assert case.replace("|", "\\|") in md, case
        assert case.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;") in html, case
    print("%s: %d rows read back" % (name, len(rows) - 1))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
