#!/usr/bin/env python3
"""Recomputes a suite's statistics from its runs.csv with scipy, and compares them with the
suite's stats.csv and table.md (docs/suite.md, "Statistics").

    python3 optim/suite/suite_recompute.py RESULTS_DIR [--tolerance 1e-6]

From runs.csv it takes the first line of each (task, method, seed), each run's held-out score
at every budget of table.md (column heldout: BUDGET=SCORE pairs joined by ';'), and
recomputes per task and budget: n, the median (numpy), the two-sided Mann-Whitney U p-value
(scipy.stats.mannwhitneyu, alternative='two-sided', its default method) and Vargha-Delaney
A12 (U1 / (n1 n2)) of each method against pagmo_cmaes and against the method with the best
median, and Holm's correction over each family (every test against the peer; every test
against the best). When the suite ran closed-loop tasks it also recomputes the section
"Controllers compared" of table.md and controllers.csv: each ENV_cpg and ENV_neural task's
held-out scores against ENV_sine's, the same method and budget, Holm over that table. Exit 0
when every figure agrees to the tolerance, 1 otherwise (each difference listed), 2 for bad
input.
"""
import collections
import csv
import math
import os
import re
import sys

import numpy as np
from scipy.stats import mannwhitneyu

PEER = "pagmo_cmaes"


def holm(p):
    """Holm's step-down adjusted p-values in input order; NaN stays NaN, not counted."""
    idx = [i for i, v in enumerate(p) if not math.isnan(v)]
    idx.sort(key=lambda i: p[i])
    m = len(idx)
    out = [math.nan] * len(p)
    running = 0.0
    for j, i in enumerate(idx):
        running = max(running, min(1.0, (m - j) * p[i]))
        out[i] = running
    return out


def read_runs(path):
    runs = {}
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if "heldout" not in (reader.fieldnames or []):
            sys.exit(f"{path}: no heldout column")
        for row in reader:
            key = (row["task"], row["method"], int(row["seed"]))
            if key in runs or not row["heldout"]:
                continue
            runs[key] = {int(b): float(v) for b, v in (pair.split("=") for pair in row["heldout"].split(";"))}
    return runs



def task_runs(runs):
    """task -> (its runs, the runs of a complete task), a task being complete as table.md
    counts it: every method of the folder with every seed. A stopped suite's half-run task
    is not compared or checked; papers/*'s scripts name it with its count instead."""
    methods = {m for (_, m, _) in runs}
    seeds = {s for (_, _, s) in runs}
    have = collections.Counter(task for (task, _, _) in runs)
    return {task: (n, len(methods) * len(seeds)) for task, n in have.items()}

def main():
    args = sys.argv[1:]
    tol = 1e-6
    if "--tolerance" in args:
        i = args.index("--tolerance")
        tol = float(args[i + 1])
        del args[i : i + 2]
    if len(args) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    folder = args[0]
    runs = read_runs(folder + "/runs.csv")
    with open(folder + "/stats.csv", newline="") as f:
        stats = list(csv.DictReader(f))
    if not stats:
        print("stats.csv has no rows", file=sys.stderr)
        return 2

    # The groups of stats.csv: (task, budget) -> methods in table order.
    groups = {}
    for r in stats:
        groups.setdefault((r["task"], int(r["budget"])), []).append(r["method"])
    mine = {}  # (task, method, budget) -> dict of recomputed figures
    for (task, budget), methods in groups.items():
        samples = {}
        for m in methods:
            samples[m] = [v[budget] for (t, mm, s), v in sorted(runs.items()) if t == task and mm == m and budget in v]
        medians = {m: float(np.median(samples[m])) for m in methods}
        best = max(methods, key=lambda m: (medians[m], -methods.index(m)))
        for m in methods:
            fig = {"n": len(samples[m]), "median": medians[m]}
            for name, other in (("peer", PEER), ("best", best)):
                if m == other or other not in samples:
                    fig["p_" + name] = fig["a12_" + name] = math.nan
                    continue
                res = mannwhitneyu(samples[m], samples[other], alternative="two-sided")
                fig["p_" + name] = float(res.pvalue)
                fig["a12_" + name] = float(res.statistic) / (len(samples[m]) * len(samples[other]))
            mine[(task, m, budget)] = fig
    keys = [(r["task"], r["method"], int(r["budget"])) for r in stats]
    for name in ("peer", "best"):
        adjusted = holm([mine[k]["p_" + name] for k in keys])
        for k, v in zip(keys, adjusted):
            mine[k]["holm_" + name] = v

    bad = []

    def compare(where, got_text, want):
        got = math.nan if got_text in ("", "-") else float(got_text)
        if math.isnan(want) and math.isnan(got):
            return
        if math.isnan(want) != math.isnan(got) or abs(got - want) > tol:
            bad.append(f"{where}: {got_text} against recomputed {want!r}")

    columns = (("n", "n"), ("median", "median"), ("p_vs_peer", "p_peer"), ("p_holm", "holm_peer"),
               ("a12_vs_peer", "a12_peer"), ("p_vs_best", "p_best"), ("p_best_holm", "holm_best"),
               ("a12_vs_best", "a12_best"))
    for r, k in zip(stats, keys):
        for col, fig in columns:
            compare(f"stats.csv {k} {col}", r[col], float(mine[k][fig]))

    # table.md: | method | n | median [ci] | training | mark | p | Holm p | A12 | p vs best | Holm p | A12 |
    task = budget = None
    checked = 0
    controller_rows = []  # the cells of table.md's "Controllers compared"
    in_controllers = False
    with open(folder + "/table.md") as f:
        for line in f:
            if line.startswith("## Controllers compared"):
                in_controllers = True
                task = budget = None
                continue
            if in_controllers:
                if line.startswith("| ") and not line.startswith("| environment"):
                    controller_rows.append([c.strip() for c in line.strip().strip("|").split("|")])
                continue
            if line.startswith("## "):
                task = line[3:].split(" ")[0]
            elif line.startswith("### "):
                budget = int(re.match(r"### (\d+) ", line).group(1))
            elif line.startswith("| ") and task and budget and not line.startswith("| method"):
                cells = [c.strip() for c in line.strip().strip("|").split("|")]
                k = (task, cells[0], budget)
                if k not in mine:
                    bad.append(f"table.md {k}: not in stats.csv")
                    continue
                for text, fig in zip(cells[5:11], ("p_peer", "holm_peer", "a12_peer", "p_best", "holm_best", "a12_best")):
                    compare(f"table.md {k} {fig}", text, mine[k][fig])
                checked += 1
    if checked != len(stats):
        bad.append(f"table.md has {checked} rows, stats.csv {len(stats)}")

    # Controllers compared: recomputed from runs.csv in table order, Holm over the table.
    def sample(task, method, budget):
        return [v[budget] for (t, m, s), v in sorted(runs.items()) if t == task and m == method and budget in v]

    figs = []
    for cells in controller_rows:
        env, method, budget, controller = cells[0], cells[1], int(cells[2]), cells[3]
        x, y = sample(env + "_" + controller, method, budget), sample(env + "_sine", method, budget)
        res = mannwhitneyu(x, y, alternative="two-sided")
        figs.append({"p": float(res.pvalue), "a12": float(res.statistic) / (len(x) * len(y)), "n": len(x)})
    for fig, adj in zip(figs, holm([f["p"] for f in figs])):
        fig["holm"] = adj
    for cells, fig in zip(controller_rows, figs):
        where = f"table.md controllers {tuple(cells[:4])}"
        compare(where + " n", cells[4], float(fig["n"]))
        for text, name in zip(cells[8:11], ("p", "holm", "a12")):
            compare(f"{where} {name}", text, fig[name])
    csv_path = folder + "/controllers.csv"
    if controller_rows or os.path.exists(csv_path):
        with open(csv_path, newline="") as f:
            ctrl = list(csv.DictReader(f))
        if len(ctrl) != len(controller_rows):
            bad.append(f"controllers.csv has {len(ctrl)} rows, table.md {len(controller_rows)}")
        for r, fig in zip(ctrl, figs):
            for col, name in (("p_vs_sine", "p"), ("p_holm", "holm"), ("a12_vs_sine", "a12")):
                compare(f"controllers.csv {r['environment']},{r['method']},{r['budget']},{r['controller']} {col}", r[col], fig[name])
    for b in bad:
        print(b)
    extra = f" and {len(controller_rows)} controller comparisons" if controller_rows else ""
    print(f"{len(stats)} rows{extra} recomputed from runs.csv with scipy: {'all agree' if not bad else str(len(bad)) + ' differ'}"
          f" (tolerance {tol:g})")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
