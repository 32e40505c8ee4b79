#!/usr/bin/env python3
"""The evidence for `adam optimize`'s default algorithm: two methods of a suite folder compared
task by task on held-out scores (runs.csv) and on the fidelity of their final robots
(fidelity.csv), with Mann-Whitney U (two-sided, scipy), A12 and Holm's correction over tasks.

usage: default_choice.py RESULTS_DIR [A [B [BUDGET]]]
       (defaults: GN_DIRECT_L, the current default; GN_CRS2_LM, the candidate; 200)

Only complete tasks are compared, as table.md tables them (every method with every seed; a
stopped suite's half-run task is named and skipped), so Holm's family is table.md's tasks.
Needs scipy; reads runs.csv with optim/suite/suite_recompute.py's reader.
"""
import csv
import os
import sys

import numpy as np
from scipy.stats import mannwhitneyu

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "optim", "suite"))
from suite_recompute import holm, read_runs, task_runs  # noqa: E402  (the suite's own recomputation)


def main():
    folder = sys.argv[1]
    a = sys.argv[2] if len(sys.argv) > 2 else "GN_DIRECT_L"
    b = sys.argv[3] if len(sys.argv) > 3 else "GN_CRS2_LM"
    budget = sys.argv[4] if len(sys.argv) > 4 else "200"
    runs = read_runs(os.path.join(folder, "runs.csv"))
    scores = {}  # (task, method) -> {seed: held-out}
    for (task, method, seed), heldout in runs.items():
        if method in (a, b) and int(budget) in heldout:
            scores.setdefault((task, method), {})[seed] = heldout[int(budget)]
    # Only complete tasks are compared, so the Holm family here is over table.md's tasks.
    counts = task_runs(runs)
    trusted = {}  # (task, method) -> (trustworthy, checked)
    fpath = os.path.join(folder, "fidelity.csv")
    if os.path.exists(fpath):
        with open(fpath) as f:
            for r in csv.DictReader(f):
                if r["method"] in (a, b) and r["trustworthy"] in ("0", "1"):
                    t, n = trusted.get((r["task"], r["method"]), (0, 0))
                    trusted[(r["task"], r["method"])] = (t + int(r["trustworthy"]), n + 1)
    rows, skipped = [], []
    for task, (n, full) in counts.items():
        x, y = scores.get((task, a), {}), scores.get((task, b), {})
        if n < full or not x or not y:
            skipped.append("%s (%d of %d runs)" % (task, n, full))
            continue
        xv, yv = list(x.values()), list(y.values())
        res = mannwhitneyu(yv, xv, alternative="two-sided")
        a12 = float(res.statistic) / (len(yv) * len(xv))  # U1 / (n1 n2), as suite_recompute.py
        rows.append([task, len(xv), float(np.median(xv)), float(np.median(yv)), a12, float(res.pvalue)])
    adjusted = holm([r[5] for r in rows]) if rows else []
    print("%s (default) against %s (candidate), held-out score at %s evaluations\n" % (a, b, budget))
    print("| task | n | %s median | %s median | A12 (%s beats %s) | p | Holm p | trustworthy %s | trustworthy %s |"
          % (a, b, b, a, a, b))
    print("|---|---|---|---|---|---|---|---|---|")

    def fid(task, m):
        t, n = trusted.get((task, m), (0, 0))
        return "%d/%d" % (t, n) if n else "-"

    for r, ph in zip(rows, adjusted):
        print("| %s | %d | %.3f | %.3f | %.2f | %.3g | %.3g | %s | %s |"
              % (r[0], r[1], r[2], r[3], r[4], r[5], ph, fid(r[0], a), fid(r[0], b)))
    if skipped:
        print("\nnot compared (incomplete): " + ", ".join(skipped))


if __name__ == "__main__":
    main()
