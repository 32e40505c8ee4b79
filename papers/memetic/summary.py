#!/usr/bin/env python3
"""Summarises papers/memetic runs: OUT/summary.csv and a table on stdout.

For every task and seed, E is the smallest final evaluation count of its methods; each
method's figures are those of the last log.csv row with evaluations <= E: the training best
and its held-out median (best_held_out). Per task and method: medians over seeds; for each
method against the plain GA, the exact two-sided Mann-Whitney U test of the held-out
medians (ties counted one half) and the Vargha-Delaney A12 (probability that the method's
held-out score beats the GA's). With n seeds per side the smallest possible p is
2 / C(2n, n): 0.1 for 3 seeds, 0.0079 for 5.
"""
import csv
import glob
import itertools
import math
import os
import re
import sys
from statistics import median


def rows(log):
    with open(log) as f:
        return list(csv.DictReader(f))


def at_budget(log, e):
    last = None
    for r in rows(log):
        if int(r["evaluations"]) <= e:
            last = r
    return last


def mann_whitney(x, y):
    """Exact two-sided p of U (x's rank sum statistic), enumerating all splits."""
    def u_of(a, b):
        return sum((1.0 if ai > bi else 0.5 if ai == bi else 0.0) for ai in a for bi in b)
    pooled = list(x) + list(y)
    n = len(x)
    u_obs = u_of(x, y)
    mean_u = len(x) * len(y) / 2.0
    count = extreme = 0
    for idx in itertools.combinations(range(len(pooled)), n):
        a = [pooled[i] for i in idx]
        b = [pooled[i] for i in range(len(pooled)) if i not in idx]
        count += 1
        if abs(u_of(a, b) - mean_u) >= abs(u_obs - mean_u) - 1e-12:
            extreme += 1
    return extreme / count, u_obs / (len(x) * len(y))


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "papers/memetic/results_protocol"
    runs = {}
    for d in sorted(glob.glob(os.path.join(out, "*_seed*"))):
        m = re.match(r"(\w+?)_(\w+)_seed(\d+)$", os.path.basename(d))
        if not m or not os.path.exists(os.path.join(d, "log.csv")):
            continue
        runs[(m.group(1), m.group(2), int(m.group(3)))] = d
    tasks = sorted({k[0] for k in runs})
    methods = [m for m in ("ga", "memetic", "sbplx") if any(k[1] == m for k in runs)]
    table = []
    for t in tasks:
        for s in sorted({k[2] for k in runs if k[0] == t}):
            ds = {m: runs[(t, m, s)] for m in methods if (t, m, s) in runs}
            if len(ds) < 2:
                continue
            e = min(int(rows(os.path.join(d, "log.csv"))[-1]["evaluations"]) for d in ds.values())
            for m, d in ds.items():
                r = at_budget(os.path.join(d, "log.csv"), e)
                wall = open(os.path.join(d, "wall_time.txt")).read().strip() if os.path.exists(
                    os.path.join(d, "wall_time.txt")) else ""
                table.append({"task": t, "seed": s, "method": m, "evaluations": e,
                              "best_m": float(r["best"]), "held_out_m": float(r["best_held_out"]),
                              "wall_s": wall})
    with open(os.path.join(out, "summary.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["task", "seed", "method", "evaluations", "best_m", "held_out_m", "wall_s"])
        w.writeheader()
        w.writerows(table)
    print("| task | method | seeds | training best (median) | held-out (median) | held-out per seed | p vs GA | A12 vs GA |")
    print("|---|---|---|---|---|---|---|---|")
    for t in tasks:
        ga = [r["held_out_m"] for r in table if r["task"] == t and r["method"] == "ga"]
        for m in methods:
            sel = [r for r in table if r["task"] == t and r["method"] == m]
            if not sel:
                continue
            h = [r["held_out_m"] for r in sel]
            p = a12 = ""
            if m != "ga" and ga and len(ga) == len(h):
                pv, a = mann_whitney(h, ga)
                p, a12 = "%.3g" % pv, "%.2f" % a
            print("| %s | %s | %d | %.2f | %.2f | %s | %s | %s |" % (
                t, m, len(sel), median(r["best_m"] for r in sel), median(h),
                " ".join("%.2f" % x for x in h), p or "-", a12 or "-"))


if __name__ == "__main__":
    main()
