#!/usr/bin/env python3
"""The evidence for `adam optimize`'s default algorithm: two methods of a suite folder compared
task by task on held-out scores (runs.csv) and on the fidelity of their final robots
(fidelity.csv), with Mann-Whitney U (two-sided, scipy), A12 and Holm's correction over tasks.

usage: default_choice.py RESULTS_DIR [A [B [BUDGET]]]
       (defaults: GN_DIRECT_L, the current default; GN_CRS2_LM, the candidate; 200)

Only tasks on which both methods have every seed of the suite are compared (a stopped suite's
half-run task is named and skipped). Needs scipy.
"""
import csv
import os
import sys

from scipy.stats import mannwhitneyu


def heldout_at(row, budget):
    for pair in row["heldout"].split(";"):
        b, _, v = pair.partition("=")
        if b == budget:
            return float(v)
    return None


def a12(x, y):
    """Vargha-Delaney A: the chance that a draw from x beats one from y (ties count half)."""
    wins = sum((a > b) + 0.5 * (a == b) for a in x for b in y)
    return wins / (len(x) * len(y))


def median(v):
    s = sorted(v)
    n = len(s)
    return s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])


def holm(ps):
    order = sorted(range(len(ps)), key=lambda i: ps[i])
    out = [0.0] * len(ps)
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (len(ps) - rank) * ps[i]))
        out[i] = running
    return out


def main():
    folder = sys.argv[1]
    a = sys.argv[2] if len(sys.argv) > 2 else "GN_DIRECT_L"
    b = sys.argv[3] if len(sys.argv) > 3 else "GN_CRS2_LM"
    budget = sys.argv[4] if len(sys.argv) > 4 else "200"
    scores = {}  # (task, method) -> {seed: held-out}
    seeds_of = {}  # task -> every seed of any method
    with open(os.path.join(folder, "runs.csv")) as f:
        for r in csv.DictReader(f):
            seeds_of.setdefault(r["task"], set()).add(r["seed"])
            if r["method"] in (a, b):
                v = heldout_at(r, budget)
                if v is not None:
                    scores.setdefault((r["task"], r["method"]), {})[r["seed"]] = v
    trusted = {}  # (task, method) -> (trustworthy, checked)
    fpath = os.path.join(folder, "fidelity.csv")
    if os.path.exists(fpath):
        with open(fpath) as f:
            for r in csv.DictReader(f):
                if r["method"] in (a, b) and r["trustworthy"] in ("0", "1"):
                    t, n = trusted.get((r["task"], r["method"]), (0, 0))
                    trusted[(r["task"], r["method"])] = (t + int(r["trustworthy"]), n + 1)
    rows, skipped = [], []
    for task in seeds_of:
        x, y = scores.get((task, a), {}), scores.get((task, b), {})
        if len(x) < len(seeds_of[task]) or len(y) < len(seeds_of[task]):
            skipped.append("%s (%s %d, %s %d of %d seeds)" % (task, a, len(x), b, len(y), len(seeds_of[task])))
            continue
        xv, yv = list(x.values()), list(y.values())
        p = mannwhitneyu(yv, xv, alternative="two-sided").pvalue
        rows.append([task, len(xv), median(xv), median(yv), a12(yv, xv), p])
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
